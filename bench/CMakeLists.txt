# Benchmarks (not part of ctest): run by hand, print markdown tables; --help lists the options.
# The corpus meshes they read are found in MSP_CORPUS_DIR (cmake/MspCorpus.cmake) or --corpus DIR;
# a selected case whose mesh is missing is an error (exit 2).
include(${PROJECT_SOURCE_DIR}/cmake/MspCorpus.cmake)

# msp_add_bench(NAME source LIBS lib...)
function(msp_add_bench name source)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # atlas_test_meshes.h
  target_compile_definitions(${name} PRIVATE MSP_BENCH_CORPUS_DIR="${MSP_CORPUS_DIR}")
  target_link_libraries(${name} PRIVATE ${B_LIBS} CLI11::CLI11 msp_options)
endfunction()

# msp_bench_flow: the vertex-scaling Ricci flow per phase against one CHOLMOD factorisation.
msp_add_bench(msp_bench_flow flow_bench.cpp LIBS msp_atlas msp_io CHOLMOD::CHOLMOD)

# msp_bench_atlas: the flat-atlas pipeline (cut, layout, deck, charts, verify) against the flow.
msp_add_bench(msp_bench_atlas atlas_bench.cpp LIBS msp_atlas msp_io)

# msp_bench_hyperbolic: the hyperbolic Ricci flow (both schemes) per phase against one CHOLMOD
# analyse + factorize + solve of the same Hessian.
msp_add_bench(msp_bench_hyperbolic hyperbolic_bench.cpp LIBS msp_atlas msp_io CHOLMOD::CHOLMOD)

# msp_bench_fit: the whole scan fit (msp fit) per phase against the decimation of the same scan.
msp_add_bench(msp_bench_fit fit_bench.cpp LIBS msp_spline msp_atlas msp_io)

# msp_bench_spline_eval: the cost of a basis row and of a surface point per scheme (Powell–Sabin,
# DMS of degree 2..5, Loop) on the repository's eight.off and torus.obj; DMS as a multiple of PS.
msp_add_bench(msp_bench_spline_eval spline_eval_bench.cpp LIBS msp_spline msp_atlas msp_io)
target_compile_definitions(msp_bench_spline_eval PRIVATE MSP_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# msp_bench_cad_export: STEP/IGES export time (shell from the patches' topology, then OCCT's
# writers) and read-back time against the number of faces: linear, seconds per 10k faces.
msp_add_bench(msp_bench_cad_export cad_export_bench.cpp LIBS msp_io)

# msp_bench_read: read_mesh per format (OBJ, OFF, ASCII/binary PLY, binary STL) on a generated
# ~100k-face torus, against reading the file's bytes alone.
msp_add_bench(msp_bench_read read_bench.cpp LIBS msp_io)
