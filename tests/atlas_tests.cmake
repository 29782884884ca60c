# Tests of atlas/ (included from tests/CMakeLists.txt); meshes are generated inside the tests.
msp_add_test(intrinsic_triangulation_test intrinsic_triangulation_test.cpp LIBS msp_atlas)
msp_add_test(vertex_scaling_energy_test vertex_scaling_energy_test.cpp LIBS msp_atlas)
msp_add_test(ricci_flow_test ricci_flow_test.cpp LIBS msp_atlas)
