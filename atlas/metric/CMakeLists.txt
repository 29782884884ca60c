# msp::atlas_metric — Discrete metrics: the vertex-scaling and circle-packing Ricci flows, their energies, the Newton driver and flow control, target curvatures, the singular-vertex choice, the flat-metric front end.
msp_add_layer(msp_atlas_metric FOLDER atlas/metric EXPORT_NAME atlas_metric COMPONENT atlas
  SOURCES circle_packing_flow.cpp curvature_newton.cpp flat_metric.cpp flow_control.cpp lobachevsky.cpp singular_vertex_selection.cpp target_curvature.cpp unified_metric.cpp uniform_flat_metric.cpp vertex_scaling_energy.cpp vertex_scaling_flow.cpp
  PUBLIC msp_atlas_mesh
  PRIVATE CHOLMOD::CHOLMOD
  INTERNAL_HEADERS lobachevsky.h uniform_flat_metric.h)
