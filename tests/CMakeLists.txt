# One test executable per algorithm file, named after it (tests/<name>_test.cpp → <name>_test).
# Every test carries one ctest label (docs/testing.md):
#   unit    library tests on generated meshes or the meshes committed under data/;
#   cli     tests that run the msp binary;
#   corpus  tests that read the shared mesh corpus: their suite name ends in "Corpus"
#           (TEST(FlatMetricCorpus, ...)); registered only when MSP_CORPUS_DIR is set.
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/MspCorpus.cmake)

set(MSP_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

add_library(msp_test_support STATIC test_support.cpp)
target_include_directories(msp_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(msp_test_support PUBLIC msp_io nlohmann_json::nlohmann_json GTest::gtest msp_options)
target_compile_definitions(msp_test_support PUBLIC
  MSP_DATA_DIR="${MSP_DATA_DIR}" MSP_CORPUS_DIR="${MSP_CORPUS_DIR}"
  MSP_BINARY="$<TARGET_FILE:msp>"
  MSP_NODE_EXECUTABLE="${MSP_NODE_EXECUTABLE}" MSP_GLTF_VALIDATOR_DIR="${MSP_GLTF_VALIDATOR_DIR}"
  MSP_VALIDATE_GLTF_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/validate-gltf.js")

# msp_add_test(NAME source... [LIBS lib...] [CLI] [CLI_TESTS gtest-filter])
# CLI: every test of the executable runs the msp binary (label cli, and it depends on msp).
# CLI_TESTS: only the tests matching the filter do (label cli); the others are unit tests.
# The suites named *Corpus are registered apart, with label corpus, when MSP_CORPUS_DIR is set.
function(msp_add_test name)
  cmake_parse_arguments(T "CLI" "CLI_TESTS" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE msp_test_support GTest::gtest_main ${T_LIBS} msp_options)
  set(discover DISCOVERY_TIMEOUT 60)
  set(not_corpus "-*Corpus.*")
  if(T_CLI)
    gtest_discover_tests(${name} ${discover} TEST_FILTER "${not_corpus}" PROPERTIES TIMEOUT 600 LABELS cli)
  elseif(T_CLI_TESTS)
    gtest_discover_tests(${name} ${discover} TEST_FILTER "${T_CLI_TESTS}" PROPERTIES TIMEOUT 600 LABELS cli)
    gtest_discover_tests(${name} ${discover} TEST_FILTER "${not_corpus}:${T_CLI_TESTS}"
                         PROPERTIES TIMEOUT 600 LABELS unit)
  else()
    gtest_discover_tests(${name} ${discover} TEST_FILTER "${not_corpus}" PROPERTIES TIMEOUT 600 LABELS unit)
  endif()
  if(T_CLI OR T_CLI_TESTS)
    add_dependencies(${name} msp)
  endif()
  if(MSP_CORPUS_DIR)
    gtest_discover_tests(${name} ${discover} TEST_FILTER "*Corpus.*" PROPERTIES TIMEOUT 600 LABELS corpus)
  endif()
endfunction()

msp_add_test(read_mesh_test read_mesh_test.cpp)
msp_add_test(validate_test validate_test.cpp)
msp_add_test(topology_test topology_test.cpp)
msp_add_test(repair_test repair_test.cpp)
msp_add_test(precision_test precision_test.cpp)
msp_add_test(manifold_repair_test manifold_repair_test.cpp)
msp_add_test(degenerate_repair_test degenerate_repair_test.cpp)
msp_add_test(hole_filling_test hole_filling_test.cpp)
msp_add_test(shared_meshes_test shared_meshes_test.cpp)
msp_add_test(inspect_command_test inspect_command_test.cpp CLI)
msp_add_test(cli_common_test cli_common_test.cpp CLI)
msp_add_test(toolchain_test toolchain_test.cpp LIBS msp_atlas msp_spline CHOLMOD::CHOLMOD Ceres::ceres OpenSubdiv::osdCPU TinyGLTF::TinyGLTF)
msp_add_test(svg_picture_test svg_picture_test.cpp)
msp_add_test(uv_mesh_file_test uv_mesh_file_test.cpp)
# Reads its output back with tinygltf and stb, and runs the Khronos glTF-Validator on it.
msp_add_test(gltf_writer_test gltf_writer_test.cpp LIBS TinyGLTF::TinyGLTF Stb::Stb)

# Tests of atlas/ (the Ricci flow and what follows) register themselves here.
include(${CMAKE_CURRENT_SOURCE_DIR}/atlas_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/spline_tests.cmake)
