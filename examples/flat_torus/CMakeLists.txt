# A consumer of msp's atlas component alone: find_package(msp COMPONENTS atlas) must need only
# Eigen (and CHOLMOD for static libraries). scripts/test.sh configures it with
# -DCMAKE_DISABLE_FIND_PACKAGE_<P>=ON for the packages of the other components.
cmake_minimum_required(VERSION 3.20)
project(msp_flat_torus LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(msp 0.1 REQUIRED COMPONENTS atlas)
foreach(_p IN ITEMS Ceres OpenSubdiv OpenMesh TinyGLTF OpenCASCADE nlohmann_json)
  if(${_p}_FOUND)
    message(FATAL_ERROR "find_package(msp COMPONENTS atlas) looked up ${_p}, which only other components need")
  endif()
endforeach()
add_executable(flat_torus flat_torus.cpp)
target_link_libraries(flat_torus PRIVATE msp::atlas)
enable_testing()
add_test(NAME example.flat_torus COMMAND flat_torus)
set_tests_properties(example.flat_torus PROPERTIES LABELS example PASS_REGULAR_EXPRESSION "4 charts, 14 transitions")
