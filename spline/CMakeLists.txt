# msp::spline — spline domain (decimation, scan projection), Powell-Sabin splines on the affine
# atlas, fitting with Ceres, hole fill, tessellation (issue 6); triangular B-splines (DMS) and the
# OpenSubdiv Loop baseline (issue 7) behind the common SplineSpace interface. OpenMesh appears only inside spline_domain.cpp (the
# decimater); no OpenMesh, Ceres or tinygltf type is in a header.
add_library(msp_spline
  spline_space.cpp
  triangle_bvh.cpp
  spline_domain.cpp
  scan_parameterization.cpp
  powell_sabin.cpp
  spline_continuity.cpp
  hole_fill.cpp
  subdivision_hole_fill.cpp
  spline_tessellation.cpp
  parameter_correction.cpp
  split_least_squares.cpp
  spline_fit.cpp
  scan_fit.cpp
  spline_evaluation.cpp
  bezier_conversion.cpp
  spline_step_export.cpp
  simplex_spline.cpp
  dms_space.cpp
  loop_space.cpp)
add_library(msp::spline ALIAS msp_spline)
set_target_properties(msp_spline PROPERTIES EXPORT_NAME spline)
target_link_libraries(msp_spline
  PUBLIC msp_atlas
  PRIVATE Ceres::ceres OpenSubdiv::osdCPU OpenMeshCore OpenMeshTools $<BUILD_INTERFACE:msp_options>)
