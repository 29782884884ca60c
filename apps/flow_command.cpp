// msp flow MESH [--scheme yamabe|thurston|inversive] [--boundary free|fixed|circle|straight] [--cones auto|none|FILE]
//               [--singular-vertex I] [--tol T] [--method newton|gradient] [--json FILE] [-o metric.json]
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flow_options.h"
#include "apps/load_mesh.h"
#include "msp/atlas/metric/flat_metric.h"
#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"
#include "msp/io/metric_file.h"
#include "msp/core/progress.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

namespace msp::cli {

namespace {

struct FlowCommandOptions {
  std::string mesh, json, output;
  FlowCliOptions flow;
  RepairChoice repair;
  bool quiet = false;
};

nlohmann::json report_json(const FlowCommandOptions& o, const FlatMetricResult& r, double read_seconds) {
  const RicciFlowResult& f = r.flow;
  nlohmann::json j;
  j["mesh"] = o.mesh;
  j["scheme"] = o.flow.scheme;
  j["method"] = o.flow.method;
  j["boundary_mode"] = r.boundary_loops > 0 ? o.flow.boundary : "none";
  j["cones"] = o.flow.cones;
  j["genus"] = r.genus;
  j["euler_characteristic"] = r.euler_characteristic;
  j["boundary_loops"] = r.boundary_loops;
  j["converged"] = r.ok;
  j["stop_reason"] = r.stop_reason;
  j["message"] = r.message;
  j["tolerance"] = o.flow.tolerance;
  j["iterations"] = r.total_iterations;
  j["circle_iterations"] = r.circle_iterations;
  j["max_curvature_error"] = r.max_curvature_error;
  j["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
  j["error_history"] = f.error_history;
  j["flips"] = f.n_flips;
  j["vertices"] = r.mesh.n_vertices();
  j["faces"] = r.mesh.n_faces();
  j["connectivity_changed"] = r.connectivity_changed;
  j["singular_vertices"] = nlohmann::json::array();
  for (const SingularVertexReport& s : r.singular_vertices)
    j["singular_vertices"].push_back({{"vertex", s.vertex},
                                      {"target_curvature", s.target_curvature},
                                      {"cone_angle", 2 * std::numbers::pi - s.target_curvature},
                                      {"star_removed", s.star_removed},
                                      {"valence_before", s.valence_before},
                                      {"valence_after", s.valence_after}});
  j["area_distortion"] = {{"log_scale_min", r.log_scale_min},
                          {"log_scale_max", r.log_scale_max},
                          {"orders_of_magnitude", (r.log_scale_max - r.log_scale_min) / std::log(10.0)}};
  const RicciFlowTimings& t = f.timings;
  j["timings_s"] = {{"read", read_seconds},
                    {"validate", r.timings.validate},
                    {"select_singular_vertex", r.timings.select},
                    {"modify_connectivity", r.timings.modify},
                    {"flow", r.timings.flow},
                    {"total", r.timings.total + read_seconds},
                    {"last_flow",
                     {{"setup", t.setup},
                      {"delaunay", t.delaunay},
                      {"evaluate", t.evaluate},
                      {"assemble", t.assemble},
                      {"analyse", t.analyse},
                      {"factorize", t.factorize},
                      {"solve", t.solve},
                      {"total", t.total}}}};
  return j;
}

MetricFileContents metric_contents(const FlowCommandOptions& o, const FlatMetricResult& r) {
  const IntrinsicTriangulation& tri = r.flow.triangulation;
  MetricFileContents c;
  c.source = o.mesh;
  c.scheme = o.flow.scheme;
  c.n_vertices = tri.n_vertices();
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h0 = tri.face_halfedge(f), h1 = tri.next(h0), h2 = tri.next(h1);
    c.faces.push_back({tri.tail(h0), tri.tail(h1), tri.tail(h2)});
    c.face_edges.push_back({tri.edge(h0), tri.edge(h1), tri.edge(h2)});
  }
  c.edge_lengths = tri.edge_lengths();
  c.u = r.flow.u;
  c.target_curvature = r.target_curvature;
  if (r.connectivity_changed) {
    c.modified_mesh = &r.mesh;
    c.input_vertex = r.input_vertex;
  }
  return c;
}

int run_flow(const FlowCommandOptions& o) {
  Progress progress = Progress::for_stderr(o.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const LoadedSurface loaded = load_surface(o.mesh, o.repair, &progress, "flow");
  const TriangleMesh& mesh = loaded.mesh;
  if (loaded.repair) std::printf("%s", repair_summary_text(*loaded.repair).c_str());
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const FlatMetricOptions fo = to_flat_metric_options(o.flow, &progress);

  const FlatMetricResult r = compute_flat_metric(mesh, fo);

  std::printf("%s: genus %d, %d boundary loop%s, %s metric (%s), %s\n", o.mesh.c_str(), r.genus, r.boundary_loops,
              r.boundary_loops == 1 ? "" : "s", o.flow.scheme.c_str(), r.boundary_loops > 0 ? o.flow.boundary.c_str() : "closed",
              r.ok ? "converged" : "NOT converged");
  for (const SingularVertexReport& s : r.singular_vertices)
    std::printf("  singular vertex %d: curvature %.12g (cone angle %.6g pi)%s\n", s.vertex, s.target_curvature,
                (2 * std::numbers::pi - s.target_curvature) / std::numbers::pi,
                s.star_removed ? ", star removed" : (", valence " + std::to_string(s.valence_before) + " -> " +
                                                     std::to_string(s.valence_after)).c_str());
  std::printf("  %d Newton iterations, %zu flips, max |K - K_target| = %.3g, Gauss-Bonnet residual %.3g\n",
              r.total_iterations, r.flow.n_flips, r.max_curvature_error, r.gauss_bonnet_residual);
  std::printf("  conformal scale spans %.3g orders of magnitude; %.3f s\n",
              (r.log_scale_max - r.log_scale_min) / std::log(10.0), r.timings.total + read_seconds);
  if (!r.ok) std::fprintf(stderr, "msp flow: %s: did not converge: %s\n", o.mesh.c_str(), r.message.c_str());

  if (!o.json.empty()) write_file_atomically(o.json, with_repairs(report_json(o, r, read_seconds), loaded.repair).dump(2) + "\n");
  if (!o.output.empty()) {
    if (!r.ok) {
      std::fprintf(stderr, "msp flow: %s not written: the metric did not converge\n", o.output.c_str());
      return exit_code::solver_failed;
    }
    write_metric_file(o.output, metric_contents(o, r));
  }
  return r.ok ? exit_code::success : exit_code::solver_failed;
}

}  // namespace

Command add_flow_command(CLI::App& app) {
  auto o = std::make_shared<FlowCommandOptions>();
  CLI::App* sub = app.add_subcommand("flow", "Compute a flat metric by discrete Ricci flow (one singular vertex, none, or "
                                             "curvature on the boundary)");
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl)")->required();
  add_flow_options(sub, o->flow);
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file");
  sub->add_option("-o,--output", o->output, "Write the metric (edge lengths, u, the modified mesh) as JSON");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display on stderr");
  sub->footer("Exit status: 0 converged; 5 not converged (the report is still written, the metric is not); 3 file "
              "errors; 4 unusable mesh or targets; 2 bad command line.");
  return {sub, [o] { return run_flow(*o); }};
}

}  // namespace msp::cli
