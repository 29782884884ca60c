// msp hyperbolic MESH [-o klein.glb] [--picture tiling.svg] [--json FILE] [flow options]
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/atlas_report.h"
#include "apps/hyperbolic_export.h"
#include "apps/hyperbolic_report.h"
#include "apps/load_mesh.h"
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/io/atomic_file.h"
#include "msp/io/cut_file.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"

namespace msp::cli {

namespace {

struct HyperbolicCommandOptions {
  std::string mesh, format, json, output, picture, cut, scheme = "vertex-scaling", start = "automatic";
  double tolerance = 1e-12;
  int max_iterations = 200;
  HyperbolicPictureOptions picture_options;
  CommonOptions common;
  RepairChoice repair;
  bool no_flips = false;
};

int run_hyperbolic(const HyperbolicCommandOptions& o, const CLI::App& sub) {
  RunContext ctx("hyperbolic", o.common, o.json);
  Progress& progress = ctx.progress();
  if (o.picture.empty()) ctx.warn_ignored(sub, "--tiles", "there is no --picture");
  const auto t0 = std::chrono::steady_clock::now();
  const TriangleMesh mesh = load_surface(o.mesh, o.format, o.repair, ctx, "hyperbolic").mesh;
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  HyperbolicAtlasOptions ho = hyperbolic_atlas_options(o.scheme, o.start, o.tolerance, o.max_iterations, &progress);
  ho.delaunay_flips = !o.no_flips;
  if (!o.cut.empty()) {
    CutFile cut = read_cut_file(o.cut);
    ho.cut_loops = std::move(cut.loops);
    ho.cut_kinds = std::move(cut.kinds);
  }
  const HyperbolicAtlasResult r = compute_hyperbolic_atlas(mesh, ho);
  progress.finish();

  std::printf("%s: genus %d, %d boundary loop%s, chi %d: %s\n", o.mesh.c_str(), r.genus, r.boundary_loops,
              r.boundary_loops == 1 ? "" : "s", r.euler_characteristic,
              r.ok ? "hyperbolic structure verified" : r.message.c_str());
  if (r.flow.ok) {
    if (r.start_triangulation == HyperbolicStart::intrinsic_delaunay)
      std::printf("  on the intrinsic Delaunay triangulation (%zu flips)%s%s\n", r.delaunay_flips,
                  r.mesh_attempt.empty() ? "" : "; ", r.mesh_attempt.c_str());
    std::printf("  %s metric: %d iterations, %zu Delaunay (Ptolemy) flips, max|K| %.3g, area %.12g (-2 pi chi %.12g)\n",
                to_string(r.metric.scheme), r.flow.iterations, r.flow_flips, r.flow.max_curvature_error,
                r.flow.hyperbolic_area, r.flow.target_area);
    std::printf("  layout edge error %.3g, %d flipped, min 1-|z| %.3g; generators %zu, side residual %.3g, relation "
                "residual %.3g\n",
                r.layout.max_relative_edge_error, r.layout.flipped_triangles, r.layout.min_one_minus_radius,
                r.group.generators.size(), r.group.max_side_residual, r.group.relation_residual);
    std::printf("  %zu charts, %zu transitions (%s), max residual %.3g, best affine fit %.3g; %.3f s in all\n",
                r.atlas.charts.size(), r.atlas.transitions.size(), r.verification.transition_group.c_str(),
                r.verification.max_transition_residual, r.verification.max_affine_fit_residual, r.timings.total);
    if (r.spectrum_ok)
      std::printf("  systole %.10g (%s), %zu lengths in the spectrum%s\n", r.spectrum.systole,
                  word_to_string(r.spectrum.systole_word).c_str(), r.spectrum.lengths.size(),
                  r.spectrum.ok ? " (certified)" : "");
  }
  ctx.write_report(hyperbolic_report_json(o.mesh, r, read_seconds));
  if (!r.flow.ok) {
    std::fprintf(stderr, "msp hyperbolic: %s: the hyperbolic metric did not converge: %s\n", o.mesh.c_str(),
                 r.flow.message.c_str());
    return exit_code::solver_failed;
  }
  write_hyperbolic_files(r, mesh, o.output, o.picture, o.picture_options);
  if (!r.ok) {
    std::fprintf(stderr, "msp hyperbolic: %s: %s\n", o.mesh.c_str(), r.message.c_str());
    return exit_code::solver_failed;
  }
  return exit_code::success;
}

}  // namespace

Command add_hyperbolic_command(CLI::App& app) {
  auto o = std::make_shared<HyperbolicCommandOptions>();
  CLI::App* sub = app.add_subcommand("hyperbolic", "Hyperbolic metric (chi < 0), fundamental domain in the Poincare "
                                                   "disk, Fuchsian group and the real projective (Klein) atlas");
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl; - reads standard input, with --format)")->required();
  add_stdin_format(sub, o->format);
  sub->add_option("--scheme", o->scheme, "vertex-scaling (discrete conformal; old name yamabe) or circle-packing "
                                         "(Thurston's; old name thurston)")
      ->transform(scheme_names(false));
  sub->add_option("--start", o->start,
                  "Triangulation of the metric: mesh (its own triangles), delaunay (its intrinsic Delaunay "
                  "triangulation, by edge flips), automatic (mesh; delaunay if the flow stalls there; default)")
      ->check(CLI::IsMember({"mesh", "delaunay", "automatic"}));
  sub->add_option("--tol", o->tolerance, "Stop when max |K| is below this (radians)")->check(positive_number());
  sub->add_option("--max-iterations", o->max_iterations, "Newton iterations at most")->check(integer_range(1, 100000000));
  sub->add_option("--cut", o->cut, "Use this cut graph: loops as vertex lists, one per line, or a report's cut_loops");
  sub->add_option("-o,--output", o->output,
                  "Write the surface as glTF (.glb, .gltf): Poincare-disk UVs (TEXCOORD_0, checkerboard) and Klein "
                  "UVs (TEXCOORD_1)")
      ->check(output_file({".glb", ".gltf"}));
  sub->add_option("--picture", o->picture, "Write an SVG of the fundamental polygon and its tiling of the Poincare disk")
      ->check(output_file({".svg"}));
  sub->add_option("--tiles", o->picture_options.tile_depth, "Copies in the picture: group words up to this length")
      ->check(integer_range(0, 4));
  sub->add_flag("--no-flips", o->no_flips,
                "Vertex scaling on a fixed triangulation (--start), without Delaunay flips inside the flow");
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  add_common_options(sub, o->common);
  sub->footer("Exit status: 0 verified; 5 metric not converged or a check failed (the report is still written); 3 "
              "file errors; 4 unusable mesh (chi >= 0) or options; 2 bad command line.");
  return {sub, [o, sub] { return run_hyperbolic(*o, *sub); }};
}

}  // namespace msp::cli
