# msp::core — the mesh type and what every layer shares: topology, validation, repair, errors,
# tolerances, stopwatch, progress, parallel loops. Eigen only.
msp_add_layer(msp_core FOLDER core EXPORT_NAME core COMPONENT core
  SOURCES degenerate_repair.cpp edge_table.cpp hole_filling.cpp manifold_repair.cpp precision.cpp progress.cpp repair.cpp
          topology.cpp triangle_mesh.cpp validate.cpp
  PUBLIC Eigen3::Eigen
  INTERNAL_HEADERS extended_real.h parallel_slices.h union_find.h)
