# Three programs that use msp as a library. Built inside msp's own build (the msp:: targets
# exist) and run by ctest; or on their own against an installed msp, as a user's project would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<msp install prefix>
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED PROJECT_NAME)
  project(msp_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(msp 0.1 REQUIRED COMPONENTS io atlas spline)
  set(_msp_examples_standalone ON)
endif()

add_executable(example_flat_atlas flat_atlas.cpp)
target_link_libraries(example_flat_atlas PRIVATE msp::io msp::atlas)
add_executable(example_projective_atlas projective_atlas.cpp)
target_link_libraries(example_projective_atlas PRIVATE msp::io msp::atlas)
add_executable(example_fit_scan fit_scan.cpp)
target_link_libraries(example_fit_scan PRIVATE msp::io msp::spline)
# The README's library example (also built alone against the atlas component: flat_torus/).
add_executable(example_flat_torus flat_torus/flat_torus.cpp)
target_link_libraries(example_flat_torus PRIVATE msp::atlas)

# Inside msp's build the examples get its warnings and sanitizer flags (an ASan-built shared msp
# needs the ASan runtime linked into the executable).
if(TARGET msp_options)
  foreach(_e IN ITEMS example_flat_atlas example_projective_atlas example_fit_scan example_flat_torus)
    target_link_libraries(${_e} PRIVATE msp_options)
  endforeach()
endif()

if(_msp_examples_standalone)
  # A consumer build also checks that every installed header compiles on its own.
  get_target_property(_inc msp::core INTERFACE_INCLUDE_DIRECTORIES)
  file(GLOB_RECURSE _headers RELATIVE "${_inc}" "${_inc}/msp/*.h")
  set(_tus)
  foreach(_h IN LISTS _headers)
    string(MAKE_C_IDENTIFIER "${_h}" _id)
    set(_tu "${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.cpp")
    file(WRITE "${_tu}" "#include <${_h}>\n#include <${_h}>  // include guard\n")
    list(APPEND _tus "${_tu}")
  endforeach()
  list(LENGTH _headers _n)
  message(STATUS "msp examples: compiling ${_n} installed headers on their own")
  add_library(example_installed_headers OBJECT ${_tus})
  target_link_libraries(example_installed_headers PRIVATE msp::io msp::atlas msp::spline)
  enable_testing()
  set(_data "${CMAKE_CURRENT_SOURCE_DIR}/../data")
else()
  set(_data "${PROJECT_SOURCE_DIR}/data")
endif()

# The bundled eight.off: a closed genus-2 surface (one cone for the flat atlas; hyperbolic metric).
add_test(NAME example.flat_atlas COMMAND example_flat_atlas "${_data}/eight.off")
add_test(NAME example.projective_atlas COMMAND example_projective_atlas "${_data}/eight.off")
add_test(NAME example.fit_scan COMMAND example_fit_scan "${_data}/eight.off" 300)
add_test(NAME example.flat_torus COMMAND example_flat_torus)
set_tests_properties(example.flat_atlas example.projective_atlas example.fit_scan example.flat_torus PROPERTIES LABELS example)
set_tests_properties(example.flat_torus PROPERTIES PASS_REGULAR_EXPRESSION "4 charts, 14 transitions")
