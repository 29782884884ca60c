# msp::atlas — from a metric to an atlas: discrete Ricci flow, cut graph, layout, transition
# maps, signatures, hyperbolic structure (issues 3-5). Header-only for now: the target exists
# so that its dependencies (Eigen, CHOLMOD for the Newton solves) are wired once.
add_library(msp_atlas INTERFACE)
add_library(msp::atlas ALIAS msp_atlas)
set_target_properties(msp_atlas PROPERTIES EXPORT_NAME atlas)
target_link_libraries(msp_atlas INTERFACE msp_io Eigen3::Eigen CHOLMOD::CHOLMOD)
