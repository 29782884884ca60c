// msp atlas MESH [-o atlas.glb|atlas.obj] [--picture domain.svg] [--json FILE] [flow options]
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/atlas_export.h"
#include "apps/atlas_report.h"
#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flow_options.h"
#include "apps/load_mesh.h"
#include "msp/atlas/flat/flat_atlas.h"
#include "msp/io/atomic_file.h"
#include "msp/io/cut_file.h"
#include "msp/core/errors.h"
#include "msp/core/precision.h"
#include "msp/core/progress.h"

namespace msp::cli {

namespace {

struct AtlasCommandOptions {
  std::string mesh, format, json, output, picture, cut, precision = "auto";
  FlowCliOptions flow;
  AtlasPictureOptions picture_options;
  CommonOptions common;
  RepairChoice repair;
};

int run_atlas(const AtlasCommandOptions& o, const CLI::App& sub) {
  RunContext ctx("atlas", o.common, o.json);
  if (o.output.empty() && o.picture.empty()) ctx.warn_ignored(sub, "--checker", "there is no -o or --picture");
  if (o.picture.empty()) ctx.warn_ignored(sub, "--tiles", "there is no --picture");
  const auto t0 = std::chrono::steady_clock::now();
  const LoadedSurface loaded = load_surface(o.mesh, o.format, o.repair, ctx, "atlas");
  const TriangleMesh& mesh = loaded.mesh;
  if (loaded.repair) std::printf("%s", repair_summary_text(*loaded.repair).c_str());
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  FlatAtlasOptions ao;
  ao.metric = to_flat_metric_options(o.flow, &ctx.progress());
  ao.precision = parse_precision_policy(o.precision);
  if (!o.cut.empty()) {
    CutFile cut = read_cut_file(o.cut);
    ao.cut_loops = std::move(cut.loops);
    ao.cut_kinds = std::move(cut.kinds);
  }
  const FlatAtlasResult r = compute_flat_atlas(mesh, ao);
  warn_ignored_flow_options(sub, r.metric.boundary_loops, ctx);

  std::printf("%s: genus %d, %d boundary loop%s: %s\n", o.mesh.c_str(), r.metric.genus, r.metric.boundary_loops,
              r.metric.boundary_loops == 1 ? "" : "s", r.ok ? "atlas verified" : r.message.c_str());
  if (r.metric.ok)
    std::printf("  %zu charts, %zu transitions (%s), max residual %.3g, cocycle %.3g, layout edge error %.3g, %d "
                "flipped; atlas %.3f s after a %.3f s flow\n",
                r.atlas.charts.size(), r.atlas.transitions.size(), r.verification.transition_group.c_str(),
                r.verification.max_transition_residual, r.verification.max_cocycle_residual,
                r.layout.max_relative_edge_error, r.layout.flipped_triangles, r.timings.atlas_total, r.timings.metric);
  ctx.write_report(with_repairs(flat_atlas_report_json(o.mesh, r, read_seconds), loaded.repair));
  if (!r.metric.ok) {
    std::fprintf(stderr, "msp atlas: %s: the flat metric did not converge: %s\n", o.mesh.c_str(),
                 r.metric.message.c_str());
    return exit_code::solver_failed;
  }
  write_atlas_files(r, o.output, o.picture, o.picture_options);
  if (!r.ok) {
    std::fprintf(stderr, "msp atlas: %s: %s\n", o.mesh.c_str(), r.message.c_str());
    return exit_code::solver_failed;
  }
  return exit_code::success;
}

}  // namespace

Command add_atlas_command(CLI::App& app) {
  auto o = std::make_shared<AtlasCommandOptions>();
  CLI::App* sub = app.add_subcommand("atlas", "Flat metric, cut graph, fundamental domain, deck transformations and the "
                                              "affine atlas with explicit, verified transition maps");
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl; - reads standard input, with --format)")->required();
  add_stdin_format(sub, o->format);
  add_flow_options(sub, o->flow);
  sub->add_option("--cut", o->cut, "Use this cut graph: loops as vertex lists, one per line, or an msp atlas report's "
                                   "cut_loops (JSON)");
  sub->add_option("--precision", o->precision,
                  "Arithmetic of the layout and charts: auto (chosen from the layout's dynamic range, default), "
                  "double, double-double, mpfr or mpfr-<bits>")
      ->check([](const std::string& text) {
        try {
          parse_precision_policy(text);
          return std::string();
        } catch (const InvalidInput& e) {
          return std::string(e.what());
        }
      });
  sub->add_option("-o,--output", o->output, "Write the surface with atlas coordinates: glTF (.glb, .gltf) with a checkerboard, or OBJ (.obj) with `vt` per corner (17 digits)")
      ->check(output_file({".glb", ".gltf", ".obj"}));
  sub->add_option("--picture", o->picture, "Write an SVG of the fundamental domain and its neighbouring copies")
      ->check(output_file({".svg"}));
  sub->add_option("--checker", o->picture_options.checker_squares, "Checkerboard squares across the domain")
      ->check(positive_number());
  sub->add_option("--tiles", o->picture_options.tile_depth, "Copies in the picture: deck words up to this length")
      ->check(integer_range(0, 4));
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  add_common_options(sub, o->common);
  sub->footer("Exit status: 0 atlas verified; 5 metric not converged or a check failed (the report is still written); 3 "
              "file errors; 4 unusable mesh or options; 2 bad command line.");
  return {sub, [o, sub] { return run_atlas(*o, *sub); }};
}

}  // namespace msp::cli
