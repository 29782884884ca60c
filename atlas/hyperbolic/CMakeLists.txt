# msp::atlas_hyperbolic — The hyperbolic (real projective) pipeline: hyperbolic triangles, metric and flow, geometry, layout in the Poincare disk, loop holonomies, Fuchsian group, Klein chart frames, Dirichlet domain and length spectrum, Teichmueller coordinates, hyperbolic atlas.
# libqd (double-double, QD::QD from cmake/FindExtendedPrecision.cmake) for the loop holonomies
# (atlas/hyperbolic/dd_sl2.h).
msp_add_layer(msp_atlas_hyperbolic FOLDER atlas/hyperbolic EXPORT_NAME atlas_hyperbolic COMPONENT atlas
  SOURCES dirichlet_domain.cpp fuchsian_group.cpp hyperbolic_atlas.cpp hyperbolic_delaunay_flow.cpp hyperbolic_geometry.cpp hyperbolic_layout.cpp hyperbolic_metric.cpp hyperbolic_placement.cpp hyperbolic_triangle.cpp klein_chart_frames.cpp length_spectrum.cpp loop_holonomy.cpp orbit_index.cpp teichmuller_coordinates.cpp
  PUBLIC msp_atlas_charts msp_atlas_metric
  PRIVATE QD::QD CHOLMOD::CHOLMOD
  INTERNAL_HEADERS dd_development.h dd_sl2.h dirichlet_domain.h hyperbolic_placement.h orbit_index.h)
