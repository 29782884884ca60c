// msp fit SCAN [-o out.glb|out.step] [--json FILE] [--domain-vertices N] [--fairing λ] [--tessellation K]
// The main job: a manifold spline (Powell–Sabin, DMS or the Loop baseline) fitted to a scan (spline/scan_fit.h).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/load_mesh.h"
#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"
#include "msp/io/step_writer.h"
#include "msp/core/stopwatch.h"
#include "msp/spline/scan_fit.h"
#include "msp/spline/spline_gltf_scene.h"
#include "msp/spline/spline_step_export.h"

namespace msp::cli {

namespace {

struct FitCommandOptions {
  std::string scan, json, output, distance = "tangent", scheme = "powell-sabin", hole_fill = "hermite", solver = "automatic";
  int domain_vertices = 2000, control_points = 0, degree = 3, tessellation = 8, rounds = SplineFitOptions{}.rounds;
  double fairing = SplineFitOptions{}.fairing, colour_max = SplineGltfOptions{}.colour_max;
  bool checkerboard = false, no_control_net = false, no_baseline = false, quiet = false;
  RepairChoice repair;
  bool grid_fairing = false;
};

nlohmann::json report_json(const FitCommandOptions& o, const ScanFitResult& r, double read_seconds) {
  nlohmann::json j;
  j["scan"] = o.scan;
  j["scheme"] = r.scheme;
  j["degree"] = r.degree;
  j["ok"] = r.ok;
  j["message"] = r.message;
  j["scan_vertices"] = r.scan_points;
  j["genus"] = r.atlas.metric.genus;
  j["boundary_loops"] = r.atlas.metric.boundary_loops;
  j["bounding_box_diagonal"] = r.diagonal;
  j["domain_vertices"] = r.domain_vertices;
  j["domain_faces"] = r.domain_faces;
  j["domain_mesh_vertices"] = r.domain.mesh.n_vertices();
  j["domain_min_angle_deg"] = r.domain.stats.min_angle_deg;
  j["domain_boundary_splits"] = r.domain_boundary_splits;
  j["boundary_mode"] = r.atlas.metric.boundary_loops > 0 ? nlohmann::json(r.boundary_mode) : nlohmann::json();
  j["singular_vertex"] = r.atlas.atlas.singular_vertex >= 0 ? nlohmann::json(r.atlas.atlas.singular_vertex) : nlohmann::json();
  j["atlas_ok"] = r.atlas.ok;
  j["atlas_message"] = r.atlas.message;
  j["flips"] = r.atlas.metric.flow.n_flips;
  // Null when the metric failed and no spline was built.
  j["control_points"] = r.spline ? nlohmann::json(r.spline->n_control_points()) : nlohmann::json();
  j["degrees_of_freedom"] = r.spline ? nlohmann::json(3 * r.spline->n_control_points()) : nlohmann::json();
  j["fairing"] = o.fairing;
  j["graded_fairing"] = r.scheme == "dms" ? nlohmann::json(!o.grid_fairing) : nlohmann::json(nullptr);
  j["distance"] = o.distance;
  // The least-squares solver that ran: "split" (spline/split_least_squares.h) or "ceres".
  j["solver"] = r.fit.solver;
  j["rms_error"] = r.rms_error;
  j["max_error"] = r.max_error;
  j["surface_rms_error"] = r.surface_rms_error;
  j["surface_max_error"] = r.surface_max_error;
  j["output_rms_deviation"] = r.output_rms_deviation;
  j["output_max_deviation"] = r.output_max_deviation;
  j["spline_rms_error"] = r.spline_rms_error;
  j["spline_max_error"] = r.spline_max_error;
  j["points_unplaced"] = r.points_unplaced;
  j["hole_points"] = r.hole_points;
  j["hole_rms_error"] = r.hole_rms_error;
  j["hole_max_error"] = r.hole_max_error;
  // Loop's limit surface is G¹ but parameterised per face (ptex): the Jacobian jump across an edge
  // against the unfolded domain is not a continuity measure there, the normal jump is.
  j["c1_max_jump"] = r.scheme == "loop" ? nlohmann::json() : nlohmann::json(r.continuity.max_jacobian_jump);
  j["c1_max_normal_jump_deg"] = r.continuity.max_normal_jump_deg;
  j["c0_max_jump"] = r.continuity.max_position_jump;
  j["c1_edges_measured"] = r.continuity.edges;
  j["c1_cut_edges_measured"] = r.continuity.cut_edges;
  const bool hole = r.hole_filled;
  j["hole"] = !r.hole.empty();
  j["hole_filled"] = r.hole_filled;
  j["hole_fill"] = r.hole_filled ? nlohmann::json(r.hole_fill.surface ? "subdivision" : "hermite") : nlohmann::json();
  j["hole_gap"] = hole ? nlohmann::json(r.hole_fill.hole_gap) : nlohmann::json();
  j["hole_normal_jump_deg"] = hole ? nlohmann::json(r.hole_fill.hole_normal_jump_deg) : nlohmann::json();
  j["hole_internal_normal_jump_deg"] = hole ? nlohmann::json(r.hole_fill.internal_normal_jump_deg) : nlohmann::json();
  j["hole_patches"] = r.hole_fill.n_patches();
  j["hole_degenerate_seam_samples"] = r.hole_fill.degenerate_seam_samples;
  j["watertight"] = r.watertight;
  j["output_vertices"] = r.surface.mesh.n_vertices();
  j["output_triangles"] = r.surface.mesh.n_faces();
  j["rounds"] = nlohmann::json::array();
  for (const FitRound& f : r.fit.rounds)
    j["rounds"].push_back({{"rms_error", f.rms_error},
                           {"max_error", f.max_error},
                           {"fairing_energy", f.fairing_energy},
                           {"moved", f.correction.moved},
                           {"changed_face", f.correction.changed_face},
                           {"fit_s", f.fit_seconds},
                           {"correction_s", f.correction_seconds},
                           {"solver", f.solver_report}});
  if (!o.no_baseline && r.baseline_vertices == 0)
    j["baseline"] = {{"scheme", "piecewise-linear"}, {"skipped", "the scan has no more vertices than the spline has control points"}};
  if (!o.no_baseline && r.baseline_vertices > 0)
    j["baseline"] = {{"scheme", "piecewise-linear"},
                     {"vertices", r.baseline_vertices},
                     {"degrees_of_freedom", 3 * r.baseline_vertices},
                     {"rms_error", r.baseline_rms_error},
                     {"max_error", r.baseline_max_error},
                     {"rms_ratio", r.baseline_rms_error > 0 ? r.rms_error / r.baseline_rms_error : 0.0},
                     {"surface_rms_ratio", r.baseline_rms_error > 0 ? r.surface_rms_error / r.baseline_rms_error : 0.0}};
  const ScanFitTimings& t = r.timings;
  j["timings_s"] = {{"read", read_seconds},     {"domain", t.domain},           {"atlas", t.atlas},
                    {"space", t.space},         {"projection", t.projection},   {"fit", t.fit},
                    {"hole", t.hole},           {"tessellation", t.tessellation}, {"measure", t.measure},
                    {"baseline", t.baseline},   {"total", t.total}};
  return j;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

//! The spline and hole patches as Bézier surfaces, sewn, in a STEP file; the report's "step".
nlohmann::json export_step(const std::string& path, const ScanFitResult& r) {
  if (r.scheme == "loop")
    throw InvalidInput("msp fit: -o " + path + ": STEP export is not implemented for the loop baseline");
  const SplineStepPatches p = spline_step_patches(*r.spline, r.fit.control, r.hole_fill);
  const StepWriteReport w = write_step(path, p.patches);
  return {{"file", path},
          {"faces", w.faces},
          {"spline_faces", p.spline_patches},
          {"hole_faces", p.hole_patches},
          {"spline_exact", p.spline_exact},
          {"spline_max_error", p.spline_max_error},
          {"hole_exact", p.hole_exact},
          {"hole_max_error", p.hole_max_error},
          {"free_edges", w.free_edges},
          {"multiple_edges", w.multiple_edges},
          {"shells", w.shells},
          {"sewing_tolerance", w.sewing_tolerance},
          {"bytes", w.bytes},
          {"timings_s", {{"patches", p.seconds}, {"faces", w.build_seconds}, {"sewing", w.sew_seconds}, {"write", w.write_seconds}}}};
}

int run_fit(const FitCommandOptions& o) {
  const bool step = ends_with(o.output, ".step") || ends_with(o.output, ".stp");
  if (!o.output.empty() && !step && !ends_with(o.output, ".glb") && !ends_with(o.output, ".gltf"))
    throw InvalidInput("msp fit: -o " + o.output + ": the output must end in .glb, .gltf, .step or .stp");
  if (step && !step_support_available())
    throw IOError("msp fit: -o " + o.output + ": STEP support was not built (msp was configured without OpenCASCADE)");
  Progress progress = Progress::for_stderr(o.quiet);
  const auto t0 = Clock::now();
  const LoadedSurface loaded = load_surface(o.scan, o.repair, &progress, "fit");
  const TriangleMesh& scan = loaded.mesh;
  if (loaded.repair) std::printf("%s", repair_summary_text(*loaded.repair).c_str());
  const double read_seconds = seconds_since(t0);
  ScanFitOptions so;
  so.scheme = o.scheme == "dms" ? SplineScheme::dms : o.scheme == "loop" ? SplineScheme::loop : SplineScheme::powell_sabin;
  so.degree = o.degree;
  so.domain_vertices = o.domain_vertices;
  so.control_points = o.control_points;
  so.subdivision_hole_fill = o.hole_fill == "subdivision";
  if (o.grid_fairing && so.scheme != SplineScheme::dms)
    throw InvalidInput("msp fit: --grid-fairing applies to --scheme dms only");
  so.dms.graded_fairing = !o.grid_fairing;
  so.tessellation = o.tessellation;
  so.fit.fairing = o.fairing;
  so.fit.rounds = o.rounds;
  so.fit.distance = o.distance == "tangent" ? FitDistance::tangent : FitDistance::point;
  so.fit.solver = o.solver == "ceres" ? FitSolver::ceres : o.solver == "split" ? FitSolver::split : FitSolver::automatic;
  so.baseline = !o.no_baseline;
  so.progress = &progress;
  if (step && so.scheme == SplineScheme::loop)
    throw InvalidInput("msp fit: -o " + o.output + ": STEP export is implemented for powell-sabin (exact) and dms "
                       "(interpolated), not for the loop baseline");
  const ScanFitResult r = fit_scan(scan, so);
  if (!r.spline) {  // the metric failed: no surface to print or export, the report still written
    if (!o.json.empty()) write_file_atomically(o.json, with_repairs(report_json(o, r, read_seconds), loaded.repair).dump(2) + "\n");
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
  if (step) step_report = export_step(o.output, r);
  if (!o.output.empty() && !step) {
    SplineGltfOptions eo;
    eo.checkerboard = o.checkerboard;
    eo.colour_max = o.colour_max;
    eo.control_net = !o.no_control_net;
    write_gltf(o.output, spline_gltf_scene(r, eo));
  }
  if (!o.json.empty()) {
    nlohmann::json j = with_repairs(report_json(o, r, read_seconds), loaded.repair);
    if (step) j["step"] = step_report;
    write_file_atomically(o.json, j.dump(2) + "\n");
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
                                            "point, none for tori and open surfaces) and export it as glTF or STEP");
  sub->add_option("scan", o->scan, "The scan (.obj, .off, .ply, .stl): one connected, oriented, manifold surface")->required();
  sub->add_option("-o,--output", o->output, "Write the tessellated spline surface, deviation colours and control net (.glb, .gltf), or the exact "
                  "spline as sewn Bezier surfaces (.step, .stp)");
  sub->add_option("--json", o->json, "Write the report as JSON to this file");
  sub->add_option("--scheme", o->scheme, "Spline: powell-sabin (C1 quadratic, default), dms (triangular B-splines of "
                  "--degree, C^(degree-1)) or loop (OpenSubdiv Loop limit surface on the domain mesh: the baseline)")
      ->check(CLI::IsMember({"powell-sabin", "dms", "loop"}));
  sub->add_option("--degree", o->degree, "Degree of the dms scheme")->check(CLI::Range(2, 5));
  sub->add_flag("--grid-fairing", o->grid_fairing, "dms: fairing nodes on the plain grid only, not graded towards the "
                "domain vertices (several times faster on large domains; the surface may overshoot between scan points)");
  sub->add_option("--hole-fill", o->hole_fill, "The singular hole: hermite (cubic Hermite patches, G1 seam; default) or "
                  "subdivision (a fitted Loop limit surface: smooth inside, approximate seam)")
      ->check(CLI::IsMember({"hermite", "subdivision"}));
  sub->add_option("--domain-vertices", o->domain_vertices, "Vertices of the spline domain (the decimated scan)")
      ->check(CLI::Range(4, 10000000));
  sub->add_option("--control-points", o->control_points, "Size the domain for about this many control points "
                  "(overrides --domain-vertices; compares schemes at equal counts)")
      ->check(CLI::Range(4, 100000000));
  sub->add_option("--fairing", o->fairing, "Weight of the thin-plate fairing (dimensionless)")->check(CLI::NonNegativeNumber);
  sub->add_option("--tessellation", o->tessellation, "Subdivisions per domain edge of the exported surface")
      ->check(CLI::Range(1, 64));
  sub->add_option("--rounds", o->rounds, "Least-squares fits (parameter correction between them)")->check(CLI::Range(1, 100));
  sub->add_option("--distance", o->distance, "Data term: point distance or the tangent (Wang-Pottmann-Liu) form")
      ->check(CLI::IsMember({"point", "tangent"}));
  sub->add_option("--solver", o->solver, "Least squares: automatic (split for dms, Ceres otherwise), ceres (sparse "
                  "normal Cholesky on 3-vectors) or split (CHOLMOD per coordinate + conjugate gradients)")
      ->check(CLI::IsMember({"automatic", "ceres", "split"}));
  sub->add_flag("--checker", o->checkerboard, "Texture the surface with a checkerboard in the chart coordinates");
  sub->add_option("--colour-max", o->colour_max, "Deviation (relative to the diagonal) shown as red")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--no-control-net", o->no_control_net, "Leave the control net (a LINES mesh) out of the glTF");
  sub->add_flag("--no-baseline", o->no_baseline, "Skip the piecewise-linear comparison");
  add_repair_options(sub, o->repair, "largest");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display on stderr");
  sub->footer("Exit status: 0 fitted; 5 a solver did not converge (the report is still written); 3 file errors; 4 "
              "unusable mesh or options; 2 bad command line.");
  return {sub, [o] { return run_fit(*o); }};
}

}  // namespace msp::cli
