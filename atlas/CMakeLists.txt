# msp::atlas — from a metric to an atlas: discrete Ricci flow, cut graph, layout, transition
# maps, signatures, hyperbolic structure (issues 3-5).
add_library(msp_atlas
  intrinsic_triangulation.cpp
  lobachevsky.cpp
  ricci_flow.cpp
  triangle_geometry.cpp
  vertex_scaling_energy.cpp)
add_library(msp::atlas ALIAS msp_atlas)
set_target_properties(msp_atlas PROPERTIES EXPORT_NAME atlas)
target_link_libraries(msp_atlas PUBLIC msp_io Eigen3::Eigen CHOLMOD::CHOLMOD PRIVATE $<BUILD_INTERFACE:msp_options>)
