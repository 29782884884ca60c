#pragma once
//! The JSON report of `msp inspect` (a stable contract: tests and users script against its
//! keys). Built only from the Topology and ValidationReport fields, never recomputed.
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"

#include <nlohmann/json.hpp>

#include <string>

namespace msp {

struct InspectInput {
  std::string path;
  std::string format;  //!< "OBJ", "OFF", ...
  bool binary = false;
  std::size_t file_faces = 0;            //!< polygons in the file
  std::size_t polygons_triangulated = 0;
  const RepairResult* repair = nullptr;  //!< set if --repair was applied
};

//! Keys: vertices, faces, edges, components, boundary_loops, euler_characteristic, genus (null
//! unless one component with a genus), orientable, manifold, component_list[{vertices, faces,
//! boundary_loops, euler_characteristic, genus}], defects{degenerate_faces, duplicate_vertices,
//! non_manifold_edges, non_manifold_vertices, isolated_vertices, non_finite_vertices,
//! inconsistently_oriented_edges}, boundary_loop_list[{vertices, length}], valid, file{...},
//! repairs{...} (only with --repair).
nlohmann::json inspect_report_json(const InspectInput& input, const Topology& topology, const ValidationReport& validation);

}  // namespace msp
