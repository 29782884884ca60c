#include "apps/inspect_report.h"

#include "apps/repair_options.h"

namespace msp {

namespace {
nlohmann::json optional_int(const std::optional<int>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json inspect_report_json(const InspectInput& input, const Topology& t, const ValidationReport& v) {
  nlohmann::json j;
  j["vertices"] = t.stored_vertices;
  j["faces"] = t.faces;
  j["edges"] = t.edges;
  j["components"] = t.components.size();
  j["boundary_loops"] = t.boundary_loops.size();
  j["euler_characteristic"] = t.euler_characteristic;
  j["genus"] = optional_int(t.genus);
  j["orientable"] = t.orientable;
  j["manifold"] = t.manifold;
  j["valid"] = !v.has_errors() && !v.has_repairable();
  j["used_vertices"] = t.used_vertices;
  j["component_list"] = nlohmann::json::array();
  for (const ComponentTopology& c : t.components)
    j["component_list"].push_back({{"vertices", c.vertices},
                                   {"faces", c.faces},
                                   {"edges", c.edges},
                                   {"boundary_loops", c.boundary_loops},
                                   {"euler_characteristic", c.euler_characteristic},
                                   {"genus", optional_int(c.genus)},
                                   {"manifold", c.manifold},
                                   {"orientable", c.orientable}});
  j["boundary_loop_list"] = nlohmann::json::array();
  for (const BoundaryLoop& b : t.boundary_loops)
    j["boundary_loop_list"].push_back({{"vertices", b.vertices.size()}, {"length", b.length}, {"component", b.component}});
  j["defects"] = {{"degenerate_faces", v.degenerate_faces.count},
                  {"duplicate_vertices", v.duplicate_vertices.count},
                  {"non_manifold_edges", v.non_manifold_edges.count},
                  {"non_manifold_vertices", v.non_manifold_vertices.count},
                  {"isolated_vertices", v.isolated_vertices.count},
                  {"non_finite_vertices", v.non_finite_vertices.count},
                  {"inconsistently_oriented_edges", v.inconsistent_edges.count},
                  {"non_orientable_components", v.non_orientable_components.count}};
  j["file"] = {{"path", input.path},
               {"format", input.format},
               {"binary", input.binary},
               {"faces", input.file_faces},
               {"polygons_triangulated", input.polygons_triangulated}};
  if (input.repair) j["repairs"] = cli::repair_report_json(*input.repair);
  return j;
}

}  // namespace msp
