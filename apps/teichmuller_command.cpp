// msp teichmuller MESH... [--json FILE]: Teichmüller length coordinates and the length spectrum
// of each mesh's hyperbolic structure (of its double for a surface with boundary), and the
// distances between meshes of the same topology.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/hyperbolic_report.h"
#include "apps/teichmuller_report.h"
#include "apps/load_mesh.h"
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"

namespace msp::cli {

namespace {

struct TeichmullerCommandOptions {
  std::vector<std::string> meshes;
  std::string format, json, scheme = "vertex-scaling";
  int count = 20;
  CommonOptions common;
  RepairChoice repair;
};

void print_summary(const std::string& path, const HyperbolicAtlasResult& r, const SurfaceTopology& topology) {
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
void report_distances(const std::vector<HyperbolicAtlasResult>& results, const std::vector<SurfaceTopology>& topologies,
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
  if (std::count(o.meshes.begin(), o.meshes.end(), "-") > 1)
    throw UsageError("standard input ('-') can be read once only");
  RunContext ctx("teichmuller", o.common, o.json);
  Progress& progress = ctx.progress();
  std::vector<HyperbolicAtlasResult> results;
  std::vector<SurfaceTopology> topologies;  //!< of the input surfaces (results hold the doubles' of open ones)
  nlohmann::json report;
  report["meshes"] = nlohmann::json::array();
  bool all_ok = true;
  for (const std::string& path : o.meshes) {
    const TriangleMesh mesh = load_surface(path, o.format, o.repair, ctx, "teichmuller").mesh;
    HyperbolicAtlasOptions ho;
    ho.scheme = o.scheme == "circle-packing" ? HyperbolicScheme::circle_packing : HyperbolicScheme::vertex_scaling;
    ho.spectrum.count = o.count;
    ho.flow.progress = &progress;
    HyperbolicAtlasResult r;
    SurfaceTopology topology;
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
  ctx.write_report(report);
  return all_ok ? exit_code::success : exit_code::solver_failed;
}

}  // namespace

Command add_teichmuller_command(CLI::App& app) {
  auto o = std::make_shared<TeichmullerCommandOptions>();
  CLI::App* sub = app.add_subcommand("teichmuller", "Teichmüller length coordinates and the length spectrum of "
                                                    "surfaces with chi < 0 (of the double for a surface with "
                                                    "boundary), with distances between meshes");
  sub->add_option("meshes", o->meshes, "Input meshes (.obj, .off, .ply, .stl; one - reads standard input, with "
                                       "--format) with chi < 0")->required();
  add_stdin_format(sub, o->format);
  sub->add_option("--scheme", o->scheme, "vertex-scaling (old name yamabe) or circle-packing (old name thurston)")
      ->transform(scheme_names(false));
  sub->add_option("--count", o->count, "Closed geodesics in the length spectrum (with multiplicity)")
      ->check(integer_range(1, 1000));
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  add_common_options(sub, o->common);
  sub->footer("Exit status: 0 every mesh has a complete, certified length spectrum (length coordinates may be missing and the Fuchsian group above its 1e-8 tolerance: see each mesh's ok and message); 5 a metric, check or spectrum failed (the "
              "report is still written); 3 file errors; 4 unusable mesh or options; 2 bad command line.");
  return {sub, [o] { return run_teichmuller(*o); }};
}

}  // namespace msp::cli
