# msp::atlas_mesh — Intrinsic triangulations (edge lengths, Delaunay flips), triangle geometry, cone refinement, boundary loops, the surface double.
msp_add_layer(msp_atlas_mesh FOLDER atlas/mesh EXPORT_NAME atlas_mesh COMPONENT atlas
  SOURCES boundary_loops.cpp cone_refinement.cpp intrinsic_triangulation.cpp surface_double.cpp triangle_geometry.cpp
  PUBLIC msp_core)
