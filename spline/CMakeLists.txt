# msp::spline — splines over the flat atlas: the spline domain (decimation, scan projection),
# Powell–Sabin splines, triangular B-splines (DMS), the OpenSubdiv Loop baseline, fitting with Ceres
# or the split solver, hole fill, tessellation, Bézier and STEP export. OpenMesh, Ceres and
# OpenSubdiv appear only inside .cpp files.
msp_add_layer(msp_spline FOLDER spline EXPORT_NAME spline COMPONENT spline
  SOURCES bezier_conversion.cpp dms_evaluation.cpp dms_space.cpp hole_fill.cpp loop_space.cpp parameter_correction.cpp
          powell_sabin.cpp powell_sabin_split.cpp scan_fit.cpp scan_parameterization.cpp simplex_spline.cpp spline_continuity.cpp
          spline_domain.cpp spline_evaluation.cpp spline_fit.cpp spline_gltf_scene.cpp spline_space.cpp spline_step_export.cpp
          spline_tessellation.cpp split_least_squares.cpp star_frames.cpp subdivision_hole_fill.cpp triangle_bvh.cpp
  PUBLIC msp_atlas msp_io
  PRIVATE Ceres::ceres OpenSubdiv::osdCPU OpenMeshCore OpenMeshTools CHOLMOD::CHOLMOD
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
