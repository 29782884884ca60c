#include "apps/hyperbolic_report.h"

#include <cmath>

#include "apps/atlas_report.h"

namespace msp::cli {

nlohmann::json length_coordinates_json(const TeichmullerCoordinates& t) {
  nlohmann::json out = nlohmann::json::array();
  for (const LengthCoordinate& c : t.coordinates)
    out.push_back({{"name", c.word.name},
                   {"role", c.word.role},
                   {"word", c.word.word},
                   {"loop_word", c.loop_word},
                   {"length", c.length},
                   {"error_estimate", std::isfinite(c.error_estimate) ? nlohmann::json(c.error_estimate) : nlohmann::json()}});
  return out;
}

nlohmann::json teichmuller_json(const HyperbolicAtlasResult& r) {
  nlohmann::json j;
  j["genus"] = r.genus;
  j["coordinates_computed"] = r.teichmuller_ok;
  j["spectrum_computed"] = r.spectrum_ok;
  j["message"] = r.teichmuller_message;
  j["length_coordinates"] = r.teichmuller_ok ? length_coordinates_json(r.coordinates) : nlohmann::json::array();
  if (r.teichmuller_ok) {
    j["coordinates_relation_residual"] = r.coordinates.relation_residual;
    j["coordinates_max_error_estimate"] = std::isfinite(r.coordinates.max_error_estimate)
                                              ? nlohmann::json(r.coordinates.max_error_estimate)
                                              : nlohmann::json();
  }
  if (!r.spectrum_ok) return j;
  const LengthSpectrum& s = r.spectrum;
  j["length_spectrum"] = s.lengths;
  j["geodesics"] = nlohmann::json::array();
  for (const ClosedGeodesic& g : s.geodesics)
    j["geodesics"].push_back({{"length", g.length},
                              {"multiplicity", g.multiplicity},
                              {"multiplicity_certified", g.multiplicity_certified},
                              {"word", word_to_string(g.word)}});
  j["systole"] = s.systole;
  j["systole_word"] = word_to_string(s.systole_word);
  j["systole_multiplicity"] = s.systole_multiplicity;
  j["spectrum_complete"] = s.ok;
  j["certified_bound"] = s.certified_bound;
  j["spectrum_message"] = s.message;
  return j;
}

nlohmann::json fuchsian_element_json(const FuchsianElement& e) {
  return {{"sl2r", matrix_json(e.sl2r)},
          {"trace", e.trace},
          {"hyperbolic", e.hyperbolic},
          {"translation_length", e.translation_length},
          {"lorentz", matrix_json(e.lorentz)}};
}

nlohmann::json hyperbolic_report_json(const std::string& mesh, const HyperbolicAtlasResult& r, double read_seconds) {
  nlohmann::json j;
  j["mesh"] = mesh;
  j["genus"] = r.genus;
  j["boundary_loops"] = r.boundary_loops;
  j["euler_characteristic"] = r.euler_characteristic;
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  j["scheme"] = to_string(r.metric.scheme);
  j["ok"] = r.ok;
  j["message"] = r.message;
  // The hyperbolic pipeline has no precision policy of its own yet (docs/method/hyperbolic.md).
  j["precision"] = "double";
  j["precision_reason"] = "the metric, the Poincare-disk layout and the Klein charts compute in double; the Fuchsian group's holonomies and side pairings are composed chart to chart in double-double (libqd)";
  j["converged"] = r.flow.ok;
  j["start_triangulation"] = to_string(r.start_triangulation);
  j["delaunay_flips"] = r.delaunay_flips;
  j["flips"] = r.flow_flips;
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
    nlohmann::json e = fuchsian_element_json(s.element);
    e["loop"] = s.loop;
    e["side_residual"] = s.side_residual;
    j["generators"].push_back(e);
  }
  j["max_side_residual"] = g.max_side_residual;
  j["canonical_generators"] = nlohmann::json::array();
  for (std::size_t i = 0; i < g.alpha.size(); ++i)
    j["canonical_generators"].push_back({{"a_word", g.canonical.a[i]},
                                         {"b_word", g.canonical.b[i]},
                                         {"a", fuchsian_element_json(g.alpha[i])},
                                         {"b", fuchsian_element_json(g.beta[i])}});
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

HyperbolicAtlasOptions hyperbolic_atlas_options(const std::string& scheme, const std::string& start, double tolerance,
                                                int max_iterations, Progress* progress) {
  HyperbolicAtlasOptions ho;
  ho.scheme = scheme == "circle-packing" ? HyperbolicScheme::circle_packing : HyperbolicScheme::vertex_scaling;
  ho.start = start == "mesh"       ? HyperbolicStart::mesh
             : start == "delaunay" ? HyperbolicStart::intrinsic_delaunay
                                   : HyperbolicStart::automatic;
  ho.flow.tolerance = tolerance;
  ho.flow.max_iterations = max_iterations;
  ho.flow.progress = progress;
  return ho;
}

}  // namespace msp::cli
