# msp::atlas — from a mesh to a verified atlas, in six layers (each a folder and a target; an
# arrow is "may include and link"):
#   mesh ← metric, mesh ← topology ← charts, {charts, metric} ← flat, {charts, metric} ← hyperbolic
# flat and hyperbolic never see each other. msp::atlas is all of them.
add_subdirectory(mesh)
add_subdirectory(metric)
add_subdirectory(topology)
add_subdirectory(charts)
add_subdirectory(flat)
add_subdirectory(hyperbolic)
add_library(msp_atlas INTERFACE)
add_library(msp::atlas ALIAS msp_atlas)
set_target_properties(msp_atlas PROPERTIES EXPORT_NAME atlas)
target_link_libraries(msp_atlas INTERFACE msp_atlas_flat msp_atlas_hyperbolic)
install(TARGETS msp_atlas EXPORT msp-atlas-targets)
