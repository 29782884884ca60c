# Tests of spline/ (included from tests/CMakeLists.txt).
foreach(_t IN ITEMS triangle_bvh_test spline_domain_test scan_parameterization_test powell_sabin_test spline_continuity_test hole_fill_test subdivision_hole_fill_test spline_tessellation_test spline_fit_test split_least_squares_test spline_evaluation_test bezier_conversion_test simplex_spline_test dms_space_test loop_space_test)
  msp_add_test(${_t} ${_t}.cpp LIBS msp_spline)
endforeach()
msp_add_test(scan_fit_test scan_fit_test.cpp LIBS msp_spline)
msp_add_test(fit_command_test fit_command_test.cpp CLI)
# Reads the STEP file back through io/step_writer.h (OpenCASCADE's reader); skips without OCCT.
msp_add_test(step_export_test step_export_test.cpp LIBS msp_spline msp_io CLI_TESTS StepExport.CommandWritesStep)
