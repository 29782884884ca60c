// msp check-atlas MESH [--json FILE] [--tolerance T] [--require CLASS]: check a UV layout msp did
// not build (atlas/charts/uv_atlas_check.h) — seams, transition classes, cocycles, flips, overlaps.
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/atlas_report.h"
#include "apps/commands.h"
#include "apps/cli_common.h"
#include "apps/exit_codes.h"
#include "msp/atlas/charts/uv_atlas_check.h"
#include "msp/core/errors.h"
#include "msp/io/atomic_file.h"
#include "msp/io/uv_mesh_file.h"

namespace msp::cli {

namespace {

struct CheckAtlasOptions {
  std::string mesh, json, require = "affine";
  UvAtlasCheckOptions check;
  UvMeshReadOptions read;
  CommonOptions common;
};

nlohmann::json seam_json(const UvSeam& s, std::size_t index) {
  const int used = std::min(static_cast<int>(s.kind), static_cast<int>(SeamClass::projective));
  const SeamFit& fit = s.fits[static_cast<std::size_t>(used)];
  nlohmann::json residuals, determined, edges = nlohmann::json::array();
  for (int c = 0; c < 6; ++c) {
    residuals[to_string(static_cast<SeamClass>(c))] = s.fits[static_cast<std::size_t>(c)].residual;
    determined[to_string(static_cast<SeamClass>(c))] = s.fits[static_cast<std::size_t>(c)].determined;
  }
  for (const auto& e : s.edges) edges.push_back({e[0], e[1]});
  return {{"seam", index},
          {"charts", {s.chart_a, s.chart_b}},
          {"edges", edges},
          {"points", s.points},
          {"kind", to_string(s.kind)},
          {"quarter_turns", s.quarter_turns},
          {"matrix", matrix_json(fit.matrix)},
          {"fit_determined", fit.determined},
          {"fit_residual", fit.residual},
          {"affine_fit_residual", s.fits[static_cast<std::size_t>(SeamClass::affine)].residual},
          {"orthogonality_residual", s.orthogonality_residual},
          {"residuals", residuals},
          {"determined", determined}};
}

nlohmann::json vertices_json(const std::vector<VertexCocycle>& list) {
  nlohmann::json a = nlohmann::json::array();
  for (const VertexCocycle& v : list) a.push_back({{"vertex", v.vertex}, {"angle", v.angle}, {"residual", v.residual}});
  return a;
}

nlohmann::json report_json(const CheckAtlasOptions& o, const UvMeshFile& file, const UvAtlasCheck& r, double read_s) {
  nlohmann::json j;
  j["mesh"] = o.mesh;
  j["vertices"] = file.mesh.n_vertices();
  j["faces"] = file.mesh.n_faces();
  j["polygons_triangulated"] = file.polygons_triangulated;
  j["welded_vertices"] = file.welded_vertices;
  j["boundary_edges"] = r.boundary_edges;
  j["tolerance"] = o.check.tolerance;
  j["required"] = o.require;
  j["ok"] = r.ok;
  j["message"] = r.message;
  j["charts"] = r.charts;
  j["seam_edges"] = r.seam_edges;
  j["transitions"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.seams.size(); ++i) j["transitions"].push_back(seam_json(r.seams[i], i));
  nlohmann::json counts;
  for (int c = 0; c < seam_class_count; ++c)
    counts[to_string(static_cast<SeamClass>(c))] = r.class_counts[static_cast<std::size_t>(c)];
  j["class_counts"] = counts;
  j["transition_class"] = to_string(r.transition_class);
  j["transition_group"] = r.transition_group;
  j["max_transition_residual"] = r.max_transition_residual;
  j["max_orthogonality_residual"] = r.max_orthogonality_residual;
  j["max_affine_fit_residual"] = r.max_affine_fit_residual;
  j["underdetermined_fits"] = r.underdetermined_fits;
  j["interior_vertices"] = r.interior_vertices;
  j["max_cocycle_residual"] = r.max_cocycle_residual;
  j["cocycle_failures"] = vertices_json(r.cocycle_failures);
  j["singular_vertices"] = vertices_json(r.singular_vertices);
  j["flipped_triangles"] = r.flipped_triangles;
  j["flipped_faces"] = r.flipped;
  j["overlapping_pairs"] = r.overlapping_pairs;
  j["overlapping_faces"] = nlohmann::json::array();
  for (const auto& p : r.overlaps) j["overlapping_faces"].push_back({p[0], p[1]});
  j["layout_diagonal"] = r.layout_diagonal;
  j["distortion"] = {{"max_conformal", r.max_conformal_distortion},
                     {"mean_conformal", r.mean_conformal_distortion},
                     {"min_area_ratio", r.min_area_ratio},
                     {"max_area_ratio", r.max_area_ratio}};
  j["timings_s"] = {{"read", read_s}, {"check", r.seconds}};
  return j;
}

int run_check_atlas(CheckAtlasOptions o) {
  RunContext ctx("check-atlas", o.common, o.json);
  o.check.required = seam_class_from_string(o.require);  // CLI11 has checked the name already
  const auto t0 = std::chrono::steady_clock::now();
  const UvMeshFile file = read_uv_mesh(o.mesh, o.read);
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<Eigen::Vector2d> corner_uv;
  corner_uv.reserve(file.corner_uv.size());
  for (int i : file.corner_uv) corner_uv.push_back(file.uvs[static_cast<std::size_t>(i)]);
  const UvAtlasCheck r = check_uv_atlas(file.mesh, corner_uv, o.check);
  std::printf("%s: %d charts, %zu seams (%d edges), %d boundary edges: %s\n", o.mesh.c_str(), r.charts, r.seams.size(),
              r.seam_edges, r.boundary_edges, r.ok ? "atlas checked" : r.message.c_str());
  std::printf("  transitions %s (", to_string(r.transition_class));
  for (int c = 0, shown = 0; c < seam_class_count; ++c)
    if (r.class_counts[static_cast<std::size_t>(c)])
      std::printf("%s%d %s", shown++ ? ", " : "", r.class_counts[static_cast<std::size_t>(c)],
                  to_string(static_cast<SeamClass>(c)));
  std::printf("), max residual %.3g, cocycle %.3g, %zu singular vertices, %d flipped, %d overlapping pairs\n",
              r.max_transition_residual, r.max_cocycle_residual, r.singular_vertices.size(), r.flipped_triangles,
              r.overlapping_pairs);
  ctx.write_report(report_json(o, file, r, read_s));
  if (!r.ok) {
    std::fprintf(stderr, "msp check-atlas: %s: %s\n", o.mesh.c_str(), r.message.c_str());
    return exit_code::solver_failed;
  }
  return exit_code::success;
}

}  // namespace

Command add_check_atlas_command(CLI::App& app) {
  auto o = std::make_shared<CheckAtlasOptions>();
  CLI::App* sub = app.add_subcommand("check-atlas",
                                     "Check a UV layout (OBJ vt, glTF TEXCOORD_0): seams, the class of every "
                                     "transition map, cocycles, flipped and overlapping triangles, distortion");
  sub->add_option("mesh", o->mesh, "Mesh with texture coordinates (.obj, .gltf, .glb)")->required();
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  sub->add_flag("--weld", o->read.weld,
                "OBJ: merge vertices with bit-identical positions first (files with one v per vt)");
  sub->add_option("--tolerance", o->check.tolerance, "Residuals accepted, relative to the layout's diagonal")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--angle-tolerance", o->check.angle_tolerance,
                  "Radians: developed angles this close to 2π are regular")
      ->check(positive_number())
      ->capture_default_str();
  sub->add_option("--require", o->require, "Least special transition class accepted")
      ->check(CLI::IsMember({"translation", "rotation", "rigid", "similarity", "affine", "projective"}))
      ->capture_default_str();
  sub->footer(
      "Exit status: 0 every seam of the required class or better and no cocycle failure, flipped or overlapping "
      "triangle; 5 a check failed (the report is still written); 3 file errors; 4 unusable mesh; 2 bad "
      "command line.");
  add_common_options(sub, o->common);
  return {sub, [o] { return run_check_atlas(*o); }};
}

}  // namespace msp::cli
