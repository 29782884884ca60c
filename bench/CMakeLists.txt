# Benchmarks (not part of ctest): run by hand, print markdown tables.
# msp_bench_flow: the vertex-scaling Ricci flow per phase against one CHOLMOD factorisation.
add_executable(msp_bench_flow flow_bench.cpp)
target_include_directories(msp_bench_flow PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # atlas_test_meshes.h
target_compile_definitions(msp_bench_flow PRIVATE
  MSP_BENCH_SKULL="${PROJECT_SOURCE_DIR}/../shared/data/meshes/skull.obj")
target_link_libraries(msp_bench_flow PRIVATE msp_atlas msp_io CHOLMOD::CHOLMOD msp_options)

# msp_bench_atlas: the affine-atlas pipeline (cut, layout, deck, charts, verify) against the flow.
add_executable(msp_bench_atlas atlas_bench.cpp)
target_include_directories(msp_bench_atlas PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # atlas_test_meshes.h
target_compile_definitions(msp_bench_atlas PRIVATE
  MSP_BENCH_SKULL="${PROJECT_SOURCE_DIR}/../shared/data/meshes/skull.obj")
target_link_libraries(msp_bench_atlas PRIVATE msp_atlas msp_io msp_options)

# msp_bench_hyperbolic: the hyperbolic Ricci flow (both schemes) per phase against one CHOLMOD
# analyse + factorize + solve of the same Hessian.
add_executable(msp_bench_hyperbolic hyperbolic_bench.cpp)
target_include_directories(msp_bench_hyperbolic PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # atlas_test_meshes.h
target_compile_definitions(msp_bench_hyperbolic PRIVATE
  MSP_BENCH_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
target_link_libraries(msp_bench_hyperbolic PRIVATE msp_atlas msp_io CHOLMOD::CHOLMOD msp_options)

# msp_bench_fit: the whole scan fit (msp fit) per phase against the decimation of the same scan.
add_executable(msp_bench_fit fit_bench.cpp)
target_compile_definitions(msp_bench_fit PRIVATE MSP_BENCH_MESH_DIR="${PROJECT_SOURCE_DIR}/../shared/data/meshes")
target_link_libraries(msp_bench_fit PRIVATE msp_spline msp_atlas msp_io msp_options)

# msp_bench_spline_eval: the cost of a basis row and of a surface point per scheme (Powell–Sabin,
# DMS of degree 2..5, Loop) on the repository's eight.off and torus.obj; DMS as a multiple of PS.
add_executable(msp_bench_spline_eval spline_eval_bench.cpp)
target_compile_definitions(msp_bench_spline_eval PRIVATE MSP_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(msp_bench_spline_eval PRIVATE msp_spline msp_atlas msp_io msp_options)
