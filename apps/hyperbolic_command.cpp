// msp hyperbolic MESH [-o klein.glb] [--picture tiling.svg] [--json FILE] [flow options]
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>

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
  std::string mesh, json, output, picture, cut, scheme = "vertex-scaling", start = "automatic";
  double tolerance = 1e-12;
  int max_iterations = 200;
  HyperbolicPictureOptions picture_options;
  bool quiet = false;
  RepairChoice repair;
};

nlohmann::json element_json(const FuchsianElement& e) {
  return {{"sl2r", matrix_json(e.sl2r)},
          {"trace", e.trace},
          {"hyperbolic", e.hyperbolic},
          {"translation_length", e.translation_length},
          {"lorentz", matrix_json(e.lorentz)}};
}

nlohmann::json report_json(const HyperbolicCommandOptions& o, const HyperbolicAtlasResult& r, double read_seconds) {
  nlohmann::json j;
  j["mesh"] = o.mesh;
  j["genus"] = r.genus;
  j["boundary_loops"] = r.boundary_loops;
  j["euler_characteristic"] = r.euler_characteristic;
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  j["scheme"] = to_string(r.metric.scheme);
  j["ok"] = r.ok;
  j["message"] = r.message;
  j["converged"] = r.flow.ok;
  j["start_triangulation"] = to_string(r.start_triangulation);
  j["delaunay_flips"] = r.delaunay_flips;
  j["ear_flips"] = r.ear_flips;
  j["mesh_attempt"] = r.mesh_attempt;
  j["iterations"] = r.flow.iterations;
  j["error_history"] = r.flow.error_history;
  j["max_curvature_error"] = r.flow.max_curvature_error;
  j["hyperbolic_area"] = r.flow.hyperbolic_area;
  j["target_area"] = r.flow.target_area;
  if (!r.flow.ok) return j;
  const IntrinsicTriangulation& tri = r.triangulation;
  j["base_vertex"] = r.cut.base_vertex;
  j["cut_loops"] = cut_loops_json(tri, r.cut);
  j["boundary_word"] = r.cut.check.boundary_word;
  j["layout_max_edge_error"] = r.layout.max_relative_edge_error;
  j["flipped_triangles"] = r.layout.flipped_triangles;
  j["layout_closure_mismatch"] = r.layout.max_closure_mismatch;
  j["max_distance_from_origin"] = r.layout.max_distance_from_origin;
  j["min_one_minus_radius"] = r.layout.min_one_minus_radius;
  const FuchsianGroup& g = r.group;
  j["group_applicable"] = g.applicable;
  j["generators"] = nlohmann::json::array();
  for (const FuchsianGenerator& s : g.generators) {
    nlohmann::json e = element_json(s.element);
    e["loop"] = s.loop;
    e["side_residual"] = s.side_residual;
    j["generators"].push_back(e);
  }
  j["max_side_residual"] = g.max_side_residual;
  j["canonical_generators"] = nlohmann::json::array();
  for (std::size_t i = 0; i < g.alpha.size(); ++i)
    j["canonical_generators"].push_back({{"a_word", g.canonical.a[i]},
                                         {"b_word", g.canonical.b[i]},
                                         {"a", element_json(g.alpha[i])},
                                         {"b", element_json(g.beta[i])}});
  if (r.boundary_loops > 0) {
    const OpenSurfaceGroup& og = r.open_group;
    nlohmann::json o{{"computed", og.ok},
                     {"message", og.message},
                     {"relation_residual", og.relation_residual},
                     {"all_hyperbolic", og.all_hyperbolic},
                     {"max_boundary_length_error", og.max_boundary_length_error}};
    o["loops"] = nlohmann::json::array();
    for (const Matrix2ld& h : og.developed.loop) {
      const Eigen::Matrix2d m = h.cast<double>();
      o["loops"].push_back({{"sl2r", matrix_json(m)},
                            {"trace", std::abs(m.trace())},
                            {"translation_length", translation_length_from_trace(std::abs(m.trace()))}});
    }
    o["boundaries"] = nlohmann::json::array();
    for (std::size_t b = 0; b < og.boundary_loop.size(); ++b)
      o["boundaries"].push_back({{"loop", og.boundary_loop[b]},
                                 {"length", og.boundary_length[b]},
                                 {"translation_length", og.boundary_translation_length[b]}});
    j["open_group"] = o;
  }
  j["relation_word"] = g.relation_word;
  j["relation_residual"] = g.relation_residual;
  j["lorentz_relation_residual"] = g.lorentz_relation_residual;
  j["canonical_relation_residual"] = g.canonical_relation_residual;
  j["sl2r_relation_residual"] = g.sl2r_relation_residual;
  j["sl2r_relation_sign"] = g.sl2r_relation_sign;
  add_atlas_json(j, r.atlas, r.verification);
  j["teichmuller"] = teichmuller_json(r);
  const HyperbolicAtlasTimings& t = r.timings;
  j["timings_s"] = {{"read", read_seconds}, {"metric", t.metric}, {"cut_graph", t.cut},
                    {"layout", t.layout},   {"group", t.group},   {"charts", t.charts},
                    {"verify", t.verify},   {"teichmuller", t.teichmuller}, {"total", t.total}};
  return j;
}

int run_hyperbolic(const HyperbolicCommandOptions& o) {
  check_output_names(o.output, o.picture);
  Progress progress = Progress::for_stderr(o.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const TriangleMesh mesh = load_surface(o.mesh, o.repair, &progress, "hyperbolic").mesh;
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  HyperbolicAtlasOptions ho;
  ho.scheme = o.scheme == "circle-packing" ? HyperbolicScheme::circle_packing : HyperbolicScheme::vertex_scaling;
  ho.start = o.start == "mesh"       ? HyperbolicStart::mesh
             : o.start == "delaunay" ? HyperbolicStart::intrinsic_delaunay
                                     : HyperbolicStart::automatic;
  ho.flow.tolerance = o.tolerance;
  ho.flow.max_iterations = o.max_iterations;
  ho.flow.progress = &progress;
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
    std::printf("  %s metric: %d iterations, max|K| %.3g, area %.12g (-2 pi chi %.12g)\n", to_string(r.metric.scheme),
                r.flow.iterations, r.flow.max_curvature_error, r.flow.hyperbolic_area, r.flow.target_area);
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
  if (!o.json.empty()) write_file_atomically(o.json, report_json(o, r, read_seconds).dump(2) + "\n");
  if (!r.flow.ok) {
    std::fprintf(stderr, "msp hyperbolic: %s: the hyperbolic metric did not converge: %s\n", o.mesh.c_str(),
                 r.flow.message.c_str());
    return exit_code::solver_failed;
  }
  if (!o.output.empty()) write_gltf(o.output, hyperbolic_gltf_scene(r, mesh, o.picture_options));
  if (!o.picture.empty()) {
    SvgOptions so;
    so.background = SvgColour(1, 1, 1);
    write_svg_picture(o.picture, poincare_tiling_picture(r, o.picture_options), so);
  }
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
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl)")->required();
  sub->add_option("--scheme", o->scheme, "vertex-scaling (discrete conformal, default) or circle-packing (Thurston)")
      ->check(CLI::IsMember({"vertex-scaling", "circle-packing"}));
  sub->add_option("--start", o->start,
                  "Triangulation of the metric: mesh (its own triangles), delaunay (its intrinsic Delaunay "
                  "triangulation, by edge flips), automatic (mesh; delaunay if the flow stalls there; default)")
      ->check(CLI::IsMember({"mesh", "delaunay", "automatic"}));
  sub->add_option("--tol", o->tolerance, "Stop when max |K| is below this (radians)")->check(CLI::PositiveNumber);
  sub->add_option("--max-iterations", o->max_iterations, "Newton iterations at most")->check(CLI::PositiveNumber);
  sub->add_option("--cut", o->cut, "Use this cut graph: loops as vertex lists, one per line, or a report's cut_loops");
  sub->add_option("-o,--output", o->output,
                  "Write the surface as glTF (.glb, .gltf): Poincare-disk UVs (TEXCOORD_0, checkerboard) and Klein "
                  "UVs (TEXCOORD_1)");
  sub->add_option("--picture", o->picture, "Write an SVG of the fundamental polygon and its tiling of the Poincare disk");
  sub->add_option("--tiles", o->picture_options.tile_depth, "Copies in the picture: group words up to this length")
      ->check(CLI::Range(0, 4));
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display on stderr");
  sub->footer("Exit status: 0 verified; 5 metric not converged or a check failed (the report is still written); 3 "
              "file errors; 4 unusable mesh (chi >= 0) or options; 2 bad command line.");
  return {sub, [o] { return run_hyperbolic(*o); }};
}

}  // namespace msp::cli
