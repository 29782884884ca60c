#include "apps/fit_options.h"

#include <cctype>

#include "msp/core/errors.h"
#include "msp/io/length_unit.h"
#include "msp/io/step_writer.h"
#include "msp/spline/spline_step_export.h"

namespace msp::cli {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

bool check_fit_output(const std::string& output) {
  const bool step = ends_with(output, ".step") || ends_with(output, ".stp") || is_iges_output(output);
  if (!output.empty() && !step && !ends_with(output, ".glb") && !ends_with(output, ".gltf"))
    throw InvalidInput("msp fit: -o " + output + ": the output must end in .glb, .gltf, .step, .stp, .igs or .iges");
  if (step && !step_support_available())
    throw IOError("msp fit: -o " + output + ": STEP and IGES support was not built (msp was configured without OpenCASCADE)");
  return step;
}

ScanFitOptions to_scan_fit_options(const FitCliOptions& o, Progress* progress) {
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
  so.progress = progress;
  return so;
}

nlohmann::json fit_report_json(const std::string& scan, const FitCliOptions& o, const ScanFitResult& r, double read_seconds) {
  nlohmann::json j;
  j["scan"] = scan;
  j["units"] = o.units;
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
  j["singular_vertex_retries"] = r.singular_vertex_retries;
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

bool is_iges_output(const std::string& output) {
  std::string e = output.size() >= 5 ? output.substr(output.size() - 5) : output;
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ends_with(e, ".igs") || ends_with(e, ".iges");
}

nlohmann::json export_cad_json(const std::string& path, const ScanFitResult& r, const std::string& units) {
  const LengthUnit unit = parse_length_unit(units);
  const bool iges = is_iges_output(path);
  const std::string format = iges ? "IGES" : "STEP";
  if (r.scheme == "loop")
    throw InvalidInput("msp fit: -o " + path + ": " + format + " export is not implemented for the loop baseline");
  const SplineStepPatches p = spline_step_patches(*r.spline, r.fit.control, r.hole_fill);
  StepWriteOptions wo;
  wo.unit = unit;
  const StepWriteReport w = iges ? write_iges(path, p.patches, wo) : write_step(path, p.patches, wo);
  return {{"file", path},
          {"units", length_unit_name(unit)},
          {"faces", w.faces},
          {"edges", w.edges},
          {"vertices", w.vertices},
          {"degenerated_edges", w.degenerated_edges},
          {"spline_faces", p.spline_patches},
          {"hole_faces", p.hole_patches},
          {"spline_exact", p.spline_exact},
          {"spline_max_error", p.spline_max_error},
          {"hole_exact", p.hole_exact},
          {"hole_max_error", p.hole_max_error},
          {"free_edges", w.free_edges},
          {"multiple_edges", w.multiple_edges},
          {"orientation_conflicts", w.orientation_conflicts},
          {"closed", w.closed},
          {"solid", w.solid},
          {"shells", w.shells},
          {"tolerance", w.tolerance},
          {"max_edge_gap", w.max_edge_gap},
          {"edges_over_tolerance", w.edges_over_tolerance},
          {"knots_removed", w.knots_removed},
          {"bytes", w.bytes},
          {"timings_s", {{"patches", p.seconds}, {"shell", w.build_seconds}, {"topology", w.topology_seconds}, {"orient", w.orient_seconds}, {"write", w.write_seconds}, {"transfer", w.transfer_seconds}}}};
}

}  // namespace msp::cli
