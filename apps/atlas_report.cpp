#include "apps/atlas_report.h"

#include "msp/core/precision.h"

#include <cctype>
#include <filesystem>

#include "msp/core/errors.h"

namespace msp::cli {

nlohmann::json matrix_json(const Eigen::Matrix2d& m) {
  return nlohmann::json::array({{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}});
}

nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return rows;
}

nlohmann::json cut_loops_json(const IntrinsicTriangulation& tri, const CutGraph& cut) {
  nlohmann::json loops = nlohmann::json::array();
  for (std::size_t k = 0; k < cut.loops.size(); ++k) {
    nlohmann::json vertices = nlohmann::json::array();
    for (int s : cut.loops[k]) vertices.push_back(side_tail(tri, s));
    vertices.push_back(cut.base_vertex);
    loops.push_back({{"kind", cut.loop_kind[k] == CutLoopKind::handle ? "handle" : "boundary"},
                     {"length", cut.loop_length[k]},
                     {"vertices", vertices}});
  }
  return loops;
}

void add_atlas_json(nlohmann::json& j, const ChartAtlas& atlas, const AtlasVerification& v) {
  j["charts"] = nlohmann::json::array();
  for (const AtlasChart& c : atlas.charts)
    j["charts"].push_back({{"kind", to_string(c.kind)},
                           {"faces", c.faces.size()},
                           {"centre_vertices", c.centre_vertices.size()},
                           {"loop", c.loop},
                           {"diameter", c.diameter}});
  j["transitions"] = nlohmann::json::array();
  for (std::size_t t = 0; t < atlas.transitions.size(); ++t) {
    const AtlasTransition& a = atlas.transitions[t];
    const TransitionCheck& c = v.transitions[t];
    j["transitions"].push_back({{"charts", {a.chart_a, a.chart_b}},
                                {"faces", a.faces.size()},
                                {"kind", to_string(a.kind)},
                                {"matrix", matrix_json(a.matrix)},
                                {"fit_determined", c.fit_determined},
                                {"fit_residual", c.fit_residual},
                                {"matrix_residual", c.matrix_residual},
                                {"affine_fit_residual", c.affine_fit_residual},
                                {"orthogonality_residual", c.orthogonality_residual}});
  }
  j["transition_group"] = v.transition_group;
  j["max_transition_residual"] = v.max_transition_residual;
  j["max_orthogonality_residual"] = v.max_orthogonality_residual;
  j["max_affine_fit_residual"] = v.max_affine_fit_residual;
  j["underdetermined_fits"] = v.underdetermined_fits;
  j["max_cocycle_residual"] = v.max_cocycle_residual;
  j["triple_overlap_faces"] = v.triple_overlap_faces;
  j["max_chart_seam"] = v.max_chart_seam;
  j["precision_floor"] = v.precision_floor;
  j["uncovered_vertices"] = v.uncovered_vertices;
  j["uncovered_edges"] = v.uncovered_edges;
}

nlohmann::json flat_atlas_report_json(const std::string& mesh, const FlatAtlasResult& r, double read_seconds) {
  const FlatMetricResult& m = r.metric;
  nlohmann::json j;
  j["mesh"] = mesh;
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
  j["precision"] = to_string(r.precision);
  j["precision_reason"] = r.precision.reason;
  j["layout_dynamic_range"] = r.layout.dynamic_range;
  j["layout_glue_edge_error"] = r.layout.glue_max_relative_edge_error;
  j["layout_polish_accepted"] = r.layout.polish_accepted;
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

namespace {
std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}
}  // namespace

bool output_is_obj(const std::string& path) { return extension(path) == ".obj"; }

void check_output_names(const std::string& gltf, const std::string& svg, bool obj_allowed) {
  if (!gltf.empty() && extension(gltf) != ".glb" && extension(gltf) != ".gltf" && !(obj_allowed && output_is_obj(gltf)))
    throw IOError(gltf + (obj_allowed ? ": unknown output format (expected .glb, .gltf or .obj)"
                                      : ": unknown output format (expected .glb or .gltf)"));
  if (!svg.empty() && extension(svg) != ".svg") throw IOError(svg + ": unknown picture format (expected .svg)");
}

}  // namespace msp::cli
