// msp teichmuller MESH... [--json FILE]: Teichmüller length coordinates and the length spectrum
// of each mesh's hyperbolic structure (of its double for a surface with boundary), and the
// distances between meshes of the same topology.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/hyperbolic_report.h"
#include "apps/load_mesh.h"
#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/atlas/mesh/surface_double.h"
#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"

namespace msp::cli {

namespace {

struct Topology {
  int genus = 0, boundaries = 0;
  bool operator==(const Topology&) const = default;
};

struct TeichmullerCommandOptions {
  std::vector<std::string> meshes;
  std::string json, scheme = "vertex-scaling";
  int count = 20;
  bool quiet = false;
  RepairChoice repair;
};

//! One mesh's descriptor: its hyperbolic structure, or for a surface with boundary its double's,
//! with the surface's own length coordinates. `bordered` receives the double's block of the report.
HyperbolicAtlasResult describe_surface(const TriangleMesh& mesh, const HyperbolicAtlasOptions& ho, Topology& topology,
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
  const HyperbolicAtlasResult surface = compute_hyperbolic_atlas(input, ho);
  HyperbolicAtlasResult r = compute_hyperbolic_atlas(d.triangulation, ho);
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

nlohmann::json mesh_report(const std::string& path, const HyperbolicAtlasResult& r, const Topology& topology,
                           const nlohmann::json& bordered) {
  nlohmann::json m = teichmuller_json(r);
  m["genus"] = topology.genus;
  m["boundary_loops"] = topology.boundaries;
  m["descriptor_of"] = topology.boundaries > 0 ? "double" : "surface";
  if (topology.boundaries > 0) m["double"] = bordered;
  m["mesh"] = path;
  m["faces"] = r.faces;
  m["ok"] = r.ok;
  m["message"] = r.message;
  m["relation_residual"] = r.group.relation_residual;
  m["seconds"] = r.timings.total;
  return m;
}

void print_summary(const std::string& path, const HyperbolicAtlasResult& r, const Topology& topology) {
  std::printf("%s: genus %d", path.c_str(), topology.genus);
  if (topology.boundaries > 0)
    std::printf(", %d boundary loop%s (described by its double, genus %d)", topology.boundaries,
                topology.boundaries == 1 ? "" : "s", r.genus);
  std::printf(": %s", r.ok ? "ok" : r.message.c_str());
  if (!r.teichmuller_message.empty()) std::printf(" (%s)", r.teichmuller_message.c_str());
  if (r.spectrum_ok)
    std::printf(", systole %.10g, %zu lengths%s", r.spectrum.systole, r.spectrum.lengths.size(),
                r.spectrum.ok ? "" : (" (incomplete: " + r.spectrum.message + ")").c_str());
  std::printf("\n");
}

//! Distances between meshes of the same topology (null across topologies or without a descriptor),
//! into the report and, for two meshes or more, printed.
void report_distances(const std::vector<HyperbolicAtlasResult>& results, const std::vector<Topology>& topologies,
                      nlohmann::json& report) {
  const std::size_t n = results.size();
  nlohmann::json spectrum_d = nlohmann::json::array(), coordinate_d = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    nlohmann::json srow = nlohmann::json::array(), crow = nlohmann::json::array();
    for (std::size_t k = 0; k < n; ++k) {
      const HyperbolicAtlasResult &a = results[i], &b = results[k];
      const bool same = topologies[i] == topologies[k];
      const bool comparable = a.spectrum_ok && b.spectrum_ok && same;
      const bool coordinates = a.teichmuller_ok && b.teichmuller_ok && same;
      const int count = comparable ? static_cast<int>(std::min(a.spectrum.lengths.size(), b.spectrum.lengths.size())) : 0;
      srow.push_back(count > 0 ? nlohmann::json(length_spectrum_distance(a.spectrum, b.spectrum, count))
                               : nlohmann::json());
      crow.push_back(coordinates ? nlohmann::json(coordinate_distance(a.coordinates, b.coordinates)) : nlohmann::json());
    }
    spectrum_d.push_back(srow);
    coordinate_d.push_back(crow);
  }
  if (n < 2) return;
  report["spectrum_distances"] = spectrum_d;
  report["coordinate_distances"] = coordinate_d;
  std::printf("spectrum distances (relative L2 of the sorted lengths):\n");
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < n; ++k)
      std::printf(spectrum_d[i][k].is_null() ? "       -" : " %7.4f",
                  spectrum_d[i][k].is_null() ? 0.0 : spectrum_d[i][k].get<double>());
    std::printf("\n");
  }
}

int run_teichmuller(const TeichmullerCommandOptions& o) {
  Progress progress = Progress::for_stderr(o.quiet);
  std::vector<HyperbolicAtlasResult> results;
  std::vector<Topology> topologies;  //!< of the input surfaces (results hold the doubles' of open ones)
  nlohmann::json report;
  report["meshes"] = nlohmann::json::array();
  bool all_ok = true;
  for (const std::string& path : o.meshes) {
    const TriangleMesh mesh = load_surface(path, o.repair, &progress, "teichmuller").mesh;
    HyperbolicAtlasOptions ho;
    ho.scheme = o.scheme == "circle-packing" ? HyperbolicScheme::circle_packing : HyperbolicScheme::vertex_scaling;
    ho.spectrum.count = o.count;
    ho.flow.progress = &progress;
    HyperbolicAtlasResult r;
    Topology topology;
    nlohmann::json bordered;
    try {
      r = describe_surface(mesh, ho, topology, bordered);
    } catch (const InvalidInput& e) {
      throw InvalidInput(path + ": " + e.what());
    }
    progress.finish();
    report["meshes"].push_back(mesh_report(path, r, topology, bordered));
    all_ok = all_ok && r.spectrum_ok && r.spectrum.ok;
    print_summary(path, r, topology);
    results.push_back(std::move(r));
    topologies.push_back(topology);
  }
  report_distances(results, topologies, report);
  report["ok"] = all_ok;
  if (!o.json.empty()) write_file_atomically(o.json, report.dump(2) + "\n");
  return all_ok ? exit_code::success : exit_code::solver_failed;
}

}  // namespace

Command add_teichmuller_command(CLI::App& app) {
  auto o = std::make_shared<TeichmullerCommandOptions>();
  CLI::App* sub = app.add_subcommand("teichmuller", "Teichmüller length coordinates and the length spectrum of "
                                                    "surfaces with chi < 0 (of the double for a surface with "
                                                    "boundary), with distances between meshes");
  sub->add_option("meshes", o->meshes, "Input meshes (.obj, .off, .ply, .stl) with chi < 0")->required();
  sub->add_option("--scheme", o->scheme, "vertex-scaling (default) or circle-packing")
      ->check(CLI::IsMember({"vertex-scaling", "circle-packing"}));
  sub->add_option("--count", o->count, "Closed geodesics in the length spectrum (with multiplicity)")
      ->check(CLI::Range(1, 1000));
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display on stderr");
  sub->footer("Exit status: 0 every mesh has a complete, certified length spectrum (length coordinates may be missing and the Fuchsian group above its 1e-8 tolerance: see each mesh's ok and message); 5 a metric, check or spectrum failed (the "
              "report is still written); 3 file errors; 4 unusable mesh or options; 2 bad command line.");
  return {sub, [o] { return run_teichmuller(*o); }};
}

}  // namespace msp::cli
