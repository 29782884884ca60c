// msp atlas MESH [-o atlas.glb] [--picture domain.svg] [--json FILE] [flow options]
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/atlas_export.h"
#include "apps/atlas_report.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flow_options.h"
#include "apps/load_mesh.h"
#include "msp/atlas/flat/flat_atlas.h"
#include "msp/io/atomic_file.h"
#include "msp/io/cut_file.h"
#include "msp/core/errors.h"
#include "msp/core/progress.h"

namespace msp::cli {

namespace {

struct AtlasCommandOptions {
  std::string mesh, json, output, picture, cut;
  FlowCliOptions flow;
  AtlasPictureOptions picture_options;
  bool quiet = false;
  RepairChoice repair;
};

nlohmann::json report_json(const AtlasCommandOptions& o, const FlatAtlasResult& r, double read_seconds) {
  const FlatMetricResult& m = r.metric;
  nlohmann::json j;
  j["mesh"] = o.mesh;
  j["genus"] = m.genus;
  j["boundary_loops"] = m.boundary_loops;
  j["euler_characteristic"] = m.euler_characteristic;
  j["converged"] = m.ok;
  j["max_curvature_error"] = m.max_curvature_error;
  j["ok"] = r.ok;
  j["message"] = r.message;
  j["flips"] = m.flow.n_flips;
  j["vertices"] = m.mesh.n_vertices();
  j["faces"] = m.mesh.n_faces();
  j["singular_vertex"] = r.atlas.singular_vertex >= 0 ? nlohmann::json(r.atlas.singular_vertex) : nlohmann::json();
  j["base_vertex"] = r.base_vertex;
  if (!m.ok) return j;
  const IntrinsicTriangulation& tri = m.flow.triangulation;
  j["cut_loops"] = cut_loops_json(tri, r.cut);
  j["boundary_word"] = r.cut.check.boundary_word;
  j["layout_max_edge_error"] = r.layout.max_relative_edge_error;
  j["flipped_triangles"] = r.layout.flipped_triangles;
  j["deck_transformations"] = nlohmann::json::array();
  for (const DeckTransformation& d : r.deck.loops)
    j["deck_transformations"].push_back({{"loop", d.loop},
                                         {"applicable", d.applicable},
                                         {"matrix", matrix_json(d.matrix)},
                                         {"angle", d.angle},
                                         {"is_translation", d.is_translation},
                                         {"residual", d.residual}});
  j["canonical_generators"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.canonical_a.size(); ++i)
    j["canonical_generators"].push_back({{"a", r.canonical.a[i]},
                                         {"b", r.canonical.b[i]},
                                         {"a_matrix", matrix_json(r.canonical_a[i])},
                                         {"b_matrix", matrix_json(r.canonical_b[i])}});
  j["canonical_relation_residual"] = r.canonical_relation_residual;
  j["holonomy_consistency_residual"] = r.holonomies.consistency_residual;
  j["relation_checked"] = r.deck.relation_checked;
  j["relation_residual"] = r.deck.relation_residual;
  add_atlas_json(j, r.atlas, r.verification);
  const FlatAtlasTimings& t = r.timings;
  j["timings_s"] = {{"read", read_seconds}, {"metric", t.metric},  {"cut_graph", t.cut},
                    {"layout", t.layout},   {"deck", t.deck},      {"charts", t.charts},
                    {"verify", t.verify},   {"atlas_total", t.atlas_total}};
  return j;
}

int run_atlas(const AtlasCommandOptions& o) {
  check_output_names(o.output, o.picture);
  Progress progress = Progress::for_stderr(o.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const LoadedSurface loaded = load_surface(o.mesh, o.repair, &progress, "atlas");
  const TriangleMesh& mesh = loaded.mesh;
  if (loaded.repair) std::printf("%s", repair_summary_text(*loaded.repair).c_str());
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  FlatAtlasOptions ao;
  ao.metric = to_flat_metric_options(o.flow, &progress);
  if (!o.cut.empty()) {
    CutFile cut = read_cut_file(o.cut);
    ao.cut_loops = std::move(cut.loops);
    ao.cut_kinds = std::move(cut.kinds);
  }
  const FlatAtlasResult r = compute_flat_atlas(mesh, ao);

  std::printf("%s: genus %d, %d boundary loop%s: %s\n", o.mesh.c_str(), r.metric.genus, r.metric.boundary_loops,
              r.metric.boundary_loops == 1 ? "" : "s", r.ok ? "atlas verified" : r.message.c_str());
  if (r.metric.ok)
    std::printf("  %zu charts, %zu transitions (%s), max residual %.3g, cocycle %.3g, layout edge error %.3g, %d "
                "flipped; atlas %.3f s after a %.3f s flow\n",
                r.atlas.charts.size(), r.atlas.transitions.size(), r.verification.transition_group.c_str(),
                r.verification.max_transition_residual, r.verification.max_cocycle_residual,
                r.layout.max_relative_edge_error, r.layout.flipped_triangles, r.timings.atlas_total, r.timings.metric);
  if (!o.json.empty()) write_file_atomically(o.json, with_repairs(report_json(o, r, read_seconds), loaded.repair).dump(2) + "\n");
  if (!r.metric.ok) {
    std::fprintf(stderr, "msp atlas: %s: the flat metric did not converge: %s\n", o.mesh.c_str(),
                 r.metric.message.c_str());
    return exit_code::solver_failed;
  }
  AtlasPictureOptions pictures = o.picture_options;
  if (r.deck.all_translations && pictures.tile_depth < 2) pictures.tile_depth = 2;  // the 8 lattice neighbours
  if (!o.output.empty()) write_gltf(o.output, atlas_gltf_scene(r, r.metric.mesh, pictures));
  if (!o.picture.empty()) {
    SvgOptions so;
    so.background = SvgColour(1, 1, 1);
    write_svg_picture(o.picture, atlas_svg_picture(r, pictures), so);
  }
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
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl)")->required();
  add_flow_options(sub, o->flow);
  sub->add_option("--cut", o->cut, "Use this cut graph: loops as vertex lists, one per line, or an msp atlas report's "
                                   "cut_loops (JSON)");
  sub->add_option("-o,--output", o->output, "Write the surface with atlas coordinates and a checkerboard as glTF (.glb, .gltf)");
  sub->add_option("--picture", o->picture, "Write an SVG of the fundamental domain and its neighbouring copies");
  sub->add_option("--checker", o->picture_options.checker_squares, "Checkerboard squares across the domain")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tiles", o->picture_options.tile_depth, "Copies in the picture: deck words up to this length")
      ->check(CLI::Range(0, 4));
  add_repair_options(sub, o->repair, "largest");
  sub->add_option("--json", o->json, "Write the report as JSON to this file");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display on stderr");
  sub->footer("Exit status: 0 atlas verified; 5 metric not converged or a check failed (the report is still written); 3 "
              "file errors; 4 unusable mesh or options; 2 bad command line.");
  return {sub, [o] { return run_atlas(*o); }};
}

}  // namespace msp::cli
