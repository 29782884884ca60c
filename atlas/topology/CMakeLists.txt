# msp::atlas_topology — Cut graphs (tree-cotree and user loops), the cut disk, canonical generators, group words and their holonomies.
msp_add_layer(msp_atlas_topology FOLDER atlas/topology EXPORT_NAME atlas_topology COMPONENT atlas
  SOURCES canonical_generators.cpp cut_disk_development.cpp cut_graph.cpp user_cut_graph.cpp word_holonomy.cpp
  PUBLIC msp_atlas_mesh
  INTERNAL_HEADERS cut_disk_development.h)
