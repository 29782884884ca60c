// msp fit SCAN [-o out.glb|out.step|out.igs] [--units mm|cm|m|in] [--json FILE] [--domain-vertices N] [--fairing λ] [--tessellation K]
// The main job: a manifold spline (Powell–Sabin, DMS or the Loop baseline) fitted to a scan (spline/scan_fit.h).
#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/fit_options.h"
#include "apps/load_mesh.h"
#include "msp/io/atomic_file.h"
#include "msp/io/gltf_writer.h"
#include "msp/io/length_unit.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"
#include "msp/io/step_writer.h"
#include "msp/core/stopwatch.h"
#include "msp/spline/scan_fit.h"
#include "msp/spline/spline_gltf_scene.h"
#include "msp/spline/spline_step_export.h"

namespace msp::cli {

namespace {

struct FitCommandOptions : FitCliOptions {
  std::string format;
  CommonOptions common;
  RepairChoice repair_choice;  //!< the CLI's repair options (FitCliOptions::repair is the Python module's flag)
};

//! The option combinations fit refuses (exit 2) or ignores (a warning), all before any work.
void check_fit_options(const FitCommandOptions& o, const CLI::App& sub, bool step, RunContext& ctx) {
  if (step && !step_support_available())
    throw UsageError("-o " + o.output + ": STEP and IGES support was not built (msp was configured without OpenCASCADE)");
  if (step && o.scheme == "loop")
    throw UsageError("-o " + o.output + ": STEP and IGES export are implemented for powell-sabin (exact) and dms "
                     "(interpolated), not for the loop baseline");
  if (o.grid_fairing && o.scheme != "dms") throw UsageError("--grid-fairing applies to --scheme dms only");
  if (o.scheme != "dms") ctx.warn_ignored(sub, "--degree", "it applies to --scheme dms only (" + o.scheme + " has its own degree)");
  if (o.output.empty() || step)
    for (const char* option : {"--checker", "--colour-max", "--no-control-net"})
      ctx.warn_ignored(sub, option, "it applies to a glTF output (-o .glb or .gltf) only");
}

int run_fit(const FitCommandOptions& o, const CLI::App& sub) {
  std::string ext = std::filesystem::path(o.output).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool iges = ext == ".igs" || ext == ".iges";
  const bool step = ext == ".step" || ext == ".stp" || iges;  // STEP or IGES; the extension was checked at parse time
  RunContext ctx("fit", o.common, o.json);
  check_fit_options(o, sub, step, ctx);
  Progress& progress = ctx.progress();
  const auto t0 = Clock::now();
  const LoadedSurface loaded = load_surface(o.scan, o.format, o.repair_choice, ctx, "fit");
  const TriangleMesh& scan = loaded.mesh;
  if (loaded.repair) std::printf("%s", repair_summary_text(*loaded.repair).c_str());
  const double read_seconds = seconds_since(t0);
  ScanFitOptions so = to_scan_fit_options(o, &progress);
  so.fit.threads = ctx.threads();
  const ScanFitResult r = fit_scan(scan, so);
  if (!r.spline) {  // the metric failed: no surface to print or export, the report still written
    ctx.write_report(with_repairs(fit_report_json(o.scan, o, r, read_seconds), loaded.repair));
    std::fprintf(stderr, "msp fit: %s: %s\n", o.scan.c_str(), r.message.c_str());
    return exit_code::solver_failed;
  }

  std::printf("%s: %d scan vertices: %s spline of degree %d, %d control points on a %d-vertex domain; rms %.3g, max "
              "%.3g of the diagonal (%d unplaced), C1 jump %.2g, %s, %.1f s\n",
              o.scan.c_str(), r.scan_points, r.scheme.c_str(), r.degree, r.spline->n_control_points(), r.domain_vertices, r.rms_error, r.max_error, r.points_unplaced,
              r.continuity.max_jacobian_jump, r.watertight ? "watertight" : "not watertight", r.timings.total);
  if (!o.no_baseline && r.baseline_vertices == 0)
    std::printf("  no piecewise-linear baseline: the scan has no more vertices than the spline has control points\n");
  if (!o.no_baseline && r.baseline_vertices > 0)
    std::printf("  piecewise-linear mesh with %d vertices (same degrees of freedom): rms %.3g, max %.3g (spline/linear "
                "rms %.2f)\n",
                r.baseline_vertices, r.baseline_rms_error, r.baseline_max_error,
                r.baseline_rms_error > 0 ? r.rms_error / r.baseline_rms_error : 0.0);
  nlohmann::json step_report;
  if (step) step_report = export_cad_json(o.output, r, o.units);
  if (!o.output.empty() && !step) {
    SplineGltfOptions eo;
    eo.checkerboard = o.checkerboard;
    eo.colour_max = o.colour_max;
    eo.control_net = !o.no_control_net;
    GltfOptions go;
    go.metres_per_unit = metres_per_unit(parse_length_unit(o.units));
    write_gltf(o.output, spline_gltf_scene(r, eo), go);
  }
  if (!o.json.empty()) {
    nlohmann::json j = with_repairs(fit_report_json(o.scan, o, r, read_seconds), loaded.repair);
    if (step) j[iges ? "iges" : "step"] = step_report;
    ctx.write_report(j);
  }
  if (!r.ok) {
    std::fprintf(stderr, "msp fit: %s: %s\n", o.scan.c_str(), r.message.c_str());
    return exit_code::solver_failed;
  }
  return exit_code::success;
}

}  // namespace

Command add_fit_command(CLI::App& app) {
  auto o = std::make_shared<FitCommandOptions>();
  CLI::App* sub = app.add_subcommand("fit", "Fit a manifold spline surface to a scan (Powell-Sabin, DMS or Loop; one singular "
                                            "point, none for tori and open surfaces) and export it as glTF, STEP or IGES");
  sub->add_option("scan", o->scan, "The scan (.obj, .off, .ply, .stl; - reads standard input, with --format): one "
                                   "connected, oriented, manifold surface")->required();
  add_stdin_format(sub, o->format);
  sub->add_option("-o,--output", o->output, "Write the tessellated spline surface, deviation colours and control net (.glb, .gltf), or the exact "
                  "spline as B-spline faces of one shell, a solid when closed (.step, .stp; .igs, .iges)")
      ->check(output_file({".glb", ".gltf", ".step", ".stp", ".igs", ".iges"}));
  sub->add_option("--units", o->units, "Length unit of the scan's coordinates, recorded in the output: STEP/IGES unit, "
                  "glTF node scale (glTF is metres); coordinates are never changed")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}));
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  sub->add_option("--scheme", o->scheme, "Spline: powell-sabin (C1 quadratic, default), dms (triangular B-splines of "
                  "--degree, C^(degree-1)) or loop (OpenSubdiv Loop limit surface on the domain mesh: the baseline)")
      ->check(CLI::IsMember({"powell-sabin", "dms", "loop"}));
  sub->add_option("--degree", o->degree, "Degree of the dms scheme")->check(integer_range(2, 5));
  sub->add_flag("--grid-fairing", o->grid_fairing, "dms: fairing nodes on the plain grid only, not graded towards the "
                "domain vertices (several times faster on large domains; the surface may overshoot between scan points)");
  sub->add_option("--hole-fill", o->hole_fill, "The singular hole: hermite (cubic Hermite patches, G1 seam; default) or "
                  "subdivision (a fitted Loop limit surface: smooth inside, approximate seam)")
      ->check(CLI::IsMember({"hermite", "subdivision"}));
  sub->add_option("--domain-vertices", o->domain_vertices, "Vertices of the spline domain (the decimated scan)")
      ->check(integer_range(4, 10000000));
  sub->add_option("--control-points", o->control_points, "Size the domain for about this many control points "
                  "(overrides --domain-vertices; compares schemes at equal counts)")
      ->check(integer_range(4, 100000000));
  sub->add_option("--fairing", o->fairing, "Weight of the thin-plate fairing (dimensionless)")->check(non_negative_number());
  sub->add_option("--tessellation", o->tessellation, "Subdivisions per domain edge of the exported surface")
      ->check(integer_range(1, 64));
  sub->add_option("--rounds", o->rounds, "Least-squares fits (parameter correction between them)")->check(integer_range(1, 100));
  sub->add_option("--distance", o->distance, "Data term: point distance or the tangent (Wang-Pottmann-Liu) form")
      ->check(CLI::IsMember({"point", "tangent"}));
  sub->add_option("--solver", o->solver, "Least squares: automatic (split for dms, Ceres otherwise), ceres (sparse "
                  "normal Cholesky on 3-vectors) or split (CHOLMOD per coordinate + conjugate gradients)")
      ->check(CLI::IsMember({"automatic", "ceres", "split"}));
  sub->add_flag("--checker", o->checkerboard, "Texture the surface with a checkerboard in the chart coordinates");
  sub->add_option("--colour-max", o->colour_max, "Deviation (relative to the diagonal) shown as red")
      ->check(positive_number());
  sub->add_flag("--no-control-net", o->no_control_net, "Leave the control net (a LINES mesh) out of the glTF");
  sub->add_flag("--no-baseline", o->no_baseline, "Skip the piecewise-linear comparison");
  add_repair_options(sub, o->repair_choice, "largest");
  add_common_options(sub, o->common);
  sub->footer("Exit status: 0 fitted; 5 a solver did not converge (the report is still written); 3 file errors; 4 "
              "unusable mesh or options; 2 bad command line.");
  return {sub, [o, sub] { return run_fit(*o, *sub); }};
}

}  // namespace msp::cli
