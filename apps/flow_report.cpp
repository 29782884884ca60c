#include "apps/flow_report.h"

#include <cmath>
#include <numbers>

namespace msp::cli {

nlohmann::json flow_report_json(const std::string& mesh, const FlowCliOptions& flow, const FlatMetricResult& r,
                                double read_seconds) {
  const RicciFlowResult& f = r.flow;
  nlohmann::json j;
  j["mesh"] = mesh;
  j["scheme"] = flow.scheme;
  j["method"] = flow.method;
  j["boundary_mode"] = r.boundary_loops > 0 ? flow.boundary : "none";
  j["cones"] = flow.cones;
  j["genus"] = r.genus;
  j["euler_characteristic"] = r.euler_characteristic;
  j["boundary_loops"] = r.boundary_loops;
  j["converged"] = r.ok;
  j["stop_reason"] = r.stop_reason;
  j["message"] = r.message;
  j["tolerance"] = flow.tolerance;
  j["iterations"] = r.total_iterations;
  j["circle_iterations"] = r.circle_iterations;
  j["max_curvature_error"] = r.max_curvature_error;
  j["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
  j["error_history"] = f.error_history;
  j["flips"] = f.n_flips;
  j["vertices"] = r.mesh.n_vertices();
  j["faces"] = r.mesh.n_faces();
  j["connectivity_changed"] = r.connectivity_changed;
  j["singular_vertices"] = nlohmann::json::array();
  for (const SingularVertexReport& s : r.singular_vertices)
    j["singular_vertices"].push_back({{"vertex", s.vertex},
                                      {"target_curvature", s.target_curvature},
                                      {"cone_angle", 2 * std::numbers::pi - s.target_curvature},
                                      {"star_removed", s.star_removed},
                                      {"valence_before", s.valence_before},
                                      {"valence_after", s.valence_after}});
  j["area_distortion"] = {{"log_scale_min", r.log_scale_min},
                          {"log_scale_max", r.log_scale_max},
                          {"orders_of_magnitude", (r.log_scale_max - r.log_scale_min) / std::log(10.0)}};
  const RicciFlowTimings& t = f.timings;
  j["timings_s"] = {{"read", read_seconds},
                    {"validate", r.timings.validate},
                    {"select_singular_vertex", r.timings.select},
                    {"modify_connectivity", r.timings.modify},
                    {"flow", r.timings.flow},
                    {"total", r.timings.total + read_seconds},
                    {"last_flow",
                     {{"setup", t.setup},
                      {"delaunay", t.delaunay},
                      {"evaluate", t.evaluate},
                      {"assemble", t.assemble},
                      {"analyse", t.analyse},
                      {"factorize", t.factorize},
                      {"solve", t.solve},
                      {"total", t.total}}}};
  return j;
}

}  // namespace msp::cli
