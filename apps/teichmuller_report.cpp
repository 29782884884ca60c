#include "apps/teichmuller_report.h"

#include "apps/hyperbolic_report.h"
#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/mesh/surface_double.h"

namespace msp::cli {

//! One mesh's descriptor: its hyperbolic structure, or for a surface with boundary its double's,
//! with the surface's own length coordinates. `bordered` receives the double's block of the report.
HyperbolicAtlasResult describe_surface(const TriangleMesh& mesh, const HyperbolicAtlasOptions& ho, SurfaceTopology& topology,
                                       nlohmann::json& bordered) {
  const IntrinsicTriangulation input = IntrinsicTriangulation::from_mesh(mesh);
  if (!input.has_boundary() || input.euler_characteristic() >= 0) {  // the latter: refused, with its χ
    HyperbolicAtlasResult r = compute_hyperbolic_atlas(input, ho);
    topology = {r.genus, 0};
    return r;
  }
  // A surface with boundary is described through its double (atlas/mesh/surface_double.h): the
  // double's spectrum and coordinates, and the boundary curves' geodesic lengths.
  const SurfaceDouble d = double_along_boundary(input);
  // Both on their own triangles (the double's mirror-symmetric): flips inside Newton would break
  // the double's symmetry and the edge ids the boundary lengths are read from, and the surface
  // must share the double's discretisation for its coordinates to match the double's lengths.
  HyperbolicAtlasOptions fixed = ho;
  fixed.delaunay_flips = false;
  const HyperbolicAtlasResult surface = compute_hyperbolic_atlas(input, fixed);
  HyperbolicAtlasResult r = compute_hyperbolic_atlas(d.triangulation, fixed);
  const std::vector<BoundaryLoopSides> loops = boundary_loops(input);
  topology = {(2 - input.euler_characteristic() - static_cast<int>(loops.size())) / 2, static_cast<int>(loops.size())};
  nlohmann::json lengths = nlohmann::json::array();
  if (r.flow.ok)
    for (const BoundaryLoopSides& b : loops) {
      double l = 0;
      for (int h : b.halfedges) l += r.flow.edge_lengths[static_cast<std::size_t>(input.edge(h))];
      lengths.push_back(l);
    }
  bordered = {{"double_genus", r.genus},
              {"boundary_lengths", lengths},
              {"length_coordinates", r.teichmuller_ok ? length_coordinates_json(r.coordinates) : nlohmann::json::array()}};
  // The surface's own coordinates (6g − 6 + 3r, atlas/hyperbolic/teichmuller_coordinates.h) replace
  // the double's in the report and in the distances.
  r.coordinates = surface.coordinates;
  r.teichmuller_ok = surface.teichmuller_ok;
  if (!surface.teichmuller_ok) r.teichmuller_message = surface.teichmuller_message;
  return r;
}

nlohmann::json mesh_report(const std::string& path, const HyperbolicAtlasResult& r, const SurfaceTopology& topology,
                           const nlohmann::json& bordered) {
  nlohmann::json m = teichmuller_json(r);
  m["genus"] = topology.genus;
  m["boundary_loops"] = topology.boundaries;
  m["descriptor_of"] = topology.boundaries > 0 ? "double" : "surface";
  if (topology.boundaries > 0) m["double"] = bordered;
  m["mesh"] = path;
  m["precision"] = "double";  // as the hyperbolic report: holonomies in double-double, the rest in double
  m["precision_reason"] = "the metric, the Poincare-disk layout and the Klein charts compute in double; the Fuchsian group's holonomies and side pairings are composed chart to chart in double-double (libqd)";
  m["faces"] = r.faces;
  m["ok"] = r.ok;
  m["message"] = r.message;
  m["relation_residual"] = r.group.relation_residual;
  m["seconds"] = r.timings.total;
  return m;
}

}  // namespace msp::cli
