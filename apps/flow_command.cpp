// msp flow MESH [--scheme vertex-scaling|circle-packing|inversive-distance] [--boundary free|fixed|circle|straight] [--cones auto|none|FILE]
//               [--singular-vertex I] [--tol T] [--method newton|gradient] [--json FILE] [-o metric.json]
#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flow_options.h"
#include "apps/flow_report.h"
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
  std::string mesh, format, json, output;
  FlowCliOptions flow;
  CommonOptions common;
  RepairChoice repair;
};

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

int run_flow(const FlowCommandOptions& o, const CLI::App& sub) {
  RunContext ctx("flow", o.common, o.json);
  const auto t0 = std::chrono::steady_clock::now();
  const LoadedSurface loaded = load_surface(o.mesh, o.format, o.repair, ctx, "flow");
  const TriangleMesh& mesh = loaded.mesh;
  if (loaded.repair) std::printf("%s", repair_summary_text(*loaded.repair).c_str());
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const FlatMetricOptions fo = to_flat_metric_options(o.flow, &ctx.progress());

  const FlatMetricResult r = compute_flat_metric(mesh, fo);
  warn_ignored_flow_options(sub, r.boundary_loops, ctx);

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

  ctx.write_report(with_repairs(flow_report_json(o.mesh, o.flow, r, read_seconds), loaded.repair));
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
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl; - reads standard input, with --format)")->required();
  add_stdin_format(sub, o->format);
  add_flow_options(sub, o->flow);
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  sub->add_option("-o,--output", o->output, "Write the metric (edge lengths, u, the modified mesh) as JSON")
      ->check(output_file({".json"}));
  add_common_options(sub, o->common);
  sub->footer("Exit status: 0 converged; 5 not converged (the report is still written, the metric is not); 3 file "
              "errors; 4 unusable mesh or targets; 2 bad command line.");
  return {sub, [o, sub] { return run_flow(*o, *sub); }};
}

}  // namespace msp::cli
