# One test executable per algorithm file, named after it; all run by ctest.
include(GoogleTest)

# Where the tests find meshes: data/ (committed) and, when present, the shared corpus.
set(MSP_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(MSP_SHARED_MESH_DIR "${PROJECT_SOURCE_DIR}/../shared/data/meshes" CACHE PATH
    "The shared mesh corpus with MANIFEST.md (tests that need it skip when it is absent)")

add_library(msp_test_support STATIC test_support.cpp)
target_include_directories(msp_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(msp_test_support PUBLIC msp_io nlohmann_json::nlohmann_json GTest::gtest msp_options)
target_compile_definitions(msp_test_support PUBLIC
  MSP_DATA_DIR="${MSP_DATA_DIR}" MSP_SHARED_MESH_DIR="${MSP_SHARED_MESH_DIR}"
  MSP_BINARY="$<TARGET_FILE:msp>"
  MSP_NODE_EXECUTABLE="${MSP_NODE_EXECUTABLE}" MSP_GLTF_VALIDATOR_DIR="${MSP_GLTF_VALIDATOR_DIR}"
  MSP_VALIDATE_GLTF_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/validate-gltf.js")

# msp_add_test(NAME source... [LIBS lib...])
function(msp_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE msp_test_support GTest::gtest_main ${T_LIBS} msp_options)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

msp_add_test(read_mesh_test read_mesh_test.cpp)
msp_add_test(validate_test validate_test.cpp)
msp_add_test(topology_test topology_test.cpp)
msp_add_test(repair_test repair_test.cpp)
msp_add_test(shared_meshes_test shared_meshes_test.cpp)
msp_add_test(inspect_command_test inspect_command_test.cpp)
add_dependencies(inspect_command_test msp)
msp_add_test(toolchain_test toolchain_test.cpp LIBS msp_atlas msp_spline CHOLMOD::CHOLMOD)
msp_add_test(svg_picture_test svg_picture_test.cpp)
# Reads its output back with tinygltf and stb, and runs the Khronos glTF-Validator on it.
msp_add_test(gltf_writer_test gltf_writer_test.cpp LIBS TinyGLTF::TinyGLTF Stb::Stb)

# Tests of atlas/ (the Ricci flow and what follows) register themselves here.
include(${CMAKE_CURRENT_SOURCE_DIR}/atlas_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/spline_tests.cmake)
