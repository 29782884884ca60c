cmake_minimum_required(VERSION 3.20)
project(msp VERSION 0.1.0 DESCRIPTION "Manifold splines on computed atlases" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MSP_TOP_LEVEL ON)
else()
  set(MSP_TOP_LEVEL OFF)
endif()
option(MSP_BUILD_TESTS "Build the GoogleTest suite" ${MSP_TOP_LEVEL})
option(MSP_BUILD_BENCH "Build the benchmarks under bench/" ${MSP_TOP_LEVEL})
option(MSP_STRICT_WARNINGS "Treat warnings as errors" OFF)
option(MSP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUILD_SHARED_LIBS "Build msp's libraries as shared libraries" OFF)
option(MSP_BUILD_EXAMPLES "Build the programs under examples/" ${MSP_TOP_LEVEL})
# Position-independent code also in static libraries: they link into shared objects (a Python module).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Warnings and sanitizers apply to msp's own targets only (msp_options).
add_library(msp_options INTERFACE)
target_compile_options(msp_options INTERFACE -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105651).
  target_compile_options(msp_options INTERFACE -Wno-restrict)
endif()
if(MSP_STRICT_WARNINGS)
  target_compile_options(msp_options INTERFACE -Werror)
endif()
if(MSP_SANITIZE)
  target_compile_options(msp_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(msp_options INTERFACE -fsanitize=address,undefined)
endif()

# ---- dependencies (all from Debian packages; docs/design.md lists them and the traps) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)              # no version file shipped: no version argument
find_package(OpenSubdiv 3.5 REQUIRED)        # cmake/FindOpenSubdiv.cmake (Debian's config is broken)
find_package(TinyGLTF REQUIRED)
find_package(Stb REQUIRED)                   # cmake/FindStb.cmake (libstb-dev: PNG encoding)
find_package(Ceres 2.1 REQUIRED)
include(cmake/CeresBlas.cmake)           # CHOLMOD on libblas.so.3, not Ceres's ATLAS
find_package(CHOLMOD REQUIRED)               # cmake/FindCHOLMOD.cmake
find_package(ExtendedPrecision REQUIRED)     # cmake/FindExtendedPrecision.cmake: QD::QD, MPFR::MPFR
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)                   # the CLI's --threads (tbb::global_control); libtbb-dev
# Optional: STEP export (io/step_writer.cpp). Asking for DataExchange alone fails (toolchain.md).
find_package(OpenCASCADE QUIET COMPONENTS FoundationClasses ModelingData ModelingAlgorithms Visualization
             ApplicationFramework DataExchange)
option(MSP_WITH_OCCT "STEP export through OpenCASCADE (default: ON when it is found)" ${OpenCASCADE_FOUND})
if(MSP_WITH_OCCT AND NOT OpenCASCADE_FOUND)
  message(FATAL_ERROR "MSP_WITH_OCCT=ON but OpenCASCADE was not found (scripts/install-deps.sh installs it)")
endif()

include(GNUInstallDirs)
include(cmake/MspLayer.cmake)
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(atlas)
add_subdirectory(spline)
add_subdirectory(apps)

if(MSP_BUILD_TESTS)
  find_package(GTest 1.10 REQUIRED)
  # The Khronos glTF-Validator (npm prefix holding node_modules/gltf-validator), installed by
  # scripts/install-gltf-validator.sh; the glTF tests fail, not skip, when node or it is missing.
  if(DEFINED ENV{MSP_NODE_DIR})
    set(_msp_node_dir "$ENV{MSP_NODE_DIR}")
  else()
    set(_msp_node_dir "$ENV{HOME}/.cache/msp-node")
  endif()
  set(MSP_GLTF_VALIDATOR_DIR "${_msp_node_dir}" CACHE PATH
      "npm prefix of the glTF-Validator (scripts/install-gltf-validator.sh prints it)")
  find_program(MSP_NODE_EXECUTABLE node DOC "Node.js, which runs scripts/validate-gltf.js in the tests")
  enable_testing()
  add_subdirectory(tests)
  # The layer rule of docs/design.md on the sources (cmake/CheckLayering.cmake).
  add_test(NAME Layering.NoIncludeAgainstTheLayerOrder
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
  set_tests_properties(Layering.NoIncludeAgainstTheLayerOrder PROPERTIES LABELS unit)
endif()
if(MSP_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(MSP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# ---- the Python module (python/): pybind11 + Debian's Python 3 with NumPy ----
# /usr/bin/python3 first: a pyenv or virtualenv python3 on PATH may lack NumPy or not match the
# headers of python3-dev. Override with -DPython3_EXECUTABLE=... . Not under the sanitizers: a
# Python interpreter does not load an ASan-instrumented module without LD_PRELOAD (docs/testing.md).
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the msp module and its tests")
endif()
set(_msp_python_default OFF)
if(NOT MSP_SANITIZE)
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(_msp_python_default ON)
  endif()
endif()
option(MSP_BUILD_PYTHON "The Python module msp (default: ON where pybind11, Python 3 and NumPy are found, OFF under MSP_SANITIZE)"
       ${_msp_python_default})
if(MSP_BUILD_PYTHON)
  message(STATUS "Python module msp: for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, NumPy ${Python3_NumPy_VERSION})")
elseif(NOT MSP_SANITIZE)
  message(STATUS "Python module msp: not built (needs pybind11-dev, python3-dev and python3-numpy for ${Python3_EXECUTABLE})")
endif()
if(MSP_BUILD_PYTHON)
  if(MSP_SANITIZE)
    message(FATAL_ERROR "MSP_BUILD_PYTHON=ON with MSP_SANITIZE=ON: an interpreter cannot load an ASan module (docs/testing.md)")
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "MSP_BUILD_PYTHON=ON but pybind11 or Python 3 with NumPy was not found (scripts/install-deps.sh installs them)")
  endif()
  add_subdirectory(python)
endif()

# ---- install and export: find_package(msp [COMPONENTS core io atlas spline]) ----
include(CMakePackageConfigHelpers)
get_property(_msp_components GLOBAL PROPERTY MSP_COMPONENTS)
list(REMOVE_DUPLICATES _msp_components)
foreach(_c IN LISTS _msp_components)
  install(EXPORT msp-${_c}-targets NAMESPACE msp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msp COMPONENT ${_c})
endforeach()
install(FILES cmake/FindOpenSubdiv.cmake cmake/FindCHOLMOD.cmake cmake/FindExtendedPrecision.cmake cmake/CeresBlas.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msp)
configure_package_config_file(cmake/mspConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mspConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mspConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mspConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mspConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/msp)
