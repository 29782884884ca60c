# msp::atlas — from a metric to an atlas: discrete Ricci flow, cut graph, layout, transition
# maps, signatures, hyperbolic structure (issues 3-5).
add_library(msp_atlas
  affine_atlas.cpp
  homography_fit.cpp
  atlas_verification.cpp
  flat_atlas.cpp
  canonical_generators.cpp
  user_cut_graph.cpp
  deck_transformations.cpp
  circle_domain.cpp
  fundamental_polygon.cpp
  conformal_signature.cpp
  cut_graph.cpp
  planar_layout.cpp
  cut_disk_development.cpp
  boundary_loops.cpp
  cone_refinement.cpp
  flat_metric.cpp
  flow_control.cpp
  singular_vertex_selection.cpp
  target_curvature.cpp
  intrinsic_triangulation.cpp
  lobachevsky.cpp
  ricci_flow.cpp
  triangle_geometry.cpp
  uniform_flat_metric.cpp
  vertex_scaling_energy.cpp
  unified_metric.cpp
  circle_packing_flow.cpp
  hyperbolic_triangle.cpp
  hyperbolic_metric.cpp
  curvature_newton.cpp
  hyperbolic_geometry.cpp
  hyperbolic_layout.cpp
  hyperbolic_placement.cpp
  klein_chart_frames.cpp
  loop_holonomy.cpp
  surface_double.cpp
  fuchsian_group.cpp
  length_spectrum.cpp
  teichmuller_coordinates.cpp
  hyperbolic_atlas.cpp)
add_library(msp::atlas ALIAS msp_atlas)
set_target_properties(msp_atlas PROPERTIES EXPORT_NAME atlas)
target_link_libraries(msp_atlas PUBLIC msp_io Eigen3::Eigen CHOLMOD::CHOLMOD PRIVATE $<BUILD_INTERFACE:msp_options>)
