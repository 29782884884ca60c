#include "apps/flow_options.h"

#include "msp/io/cone_file.h"
#include "msp/core/errors.h"

namespace msp::cli {

void add_flow_options(CLI::App* sub, FlowCliOptions& o) {
  sub->add_option("--scheme", o.scheme,
                  "Discrete conformal metric: yamabe (vertex scaling with intrinsic Delaunay flips, default), thurston "
                  "(circle packing), inversive (inversive-distance circle packing)")
      ->check(CLI::IsMember({"yamabe", "thurston", "inversive"}));
  sub->add_option("--boundary", o.boundary,
                  "Open surfaces: free (natural), fixed (uniform), circle (uniform flat metric), straight (chi = 0)")
      ->check(CLI::IsMember({"free", "fixed", "circle", "straight"}));
  sub->add_option("--cones", o.cones, "auto (one singular vertex where needed), none, or a cone file 'VERTEX CURVATURE' per line");
  sub->add_option("--singular-vertex", o.singular_vertex, "Vertex to carry the singularity (default: chosen automatically)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--tol", o.tolerance, "Stop when max |K - K_target| is below this (radians)")->check(CLI::PositiveNumber);
  sub->add_option("--method", o.method, "newton, or the papers' gradient flow")->check(CLI::IsMember({"newton", "gradient"}));
  sub->add_option("--max-iterations", o.max_iterations, "Iteration budget per flow")->check(CLI::PositiveNumber);
}

FlatMetricOptions to_flat_metric_options(const FlowCliOptions& o, Progress* progress) {
  FlatMetricOptions fo;
  fo.scheme = o.scheme == "thurston"    ? ConformalScheme::thurston
              : o.scheme == "inversive" ? ConformalScheme::inversive_distance
                                        : ConformalScheme::vertex_scaling;
  fo.boundary = o.boundary == "fixed"      ? BoundaryMode::fixed
                : o.boundary == "circle"   ? BoundaryMode::circle
                : o.boundary == "straight" ? BoundaryMode::straight
                                           : BoundaryMode::free;
  if (o.cones == "auto")
    fo.cones = ConeMode::automatic;
  else if (o.cones == "none")
    fo.cones = ConeMode::none;
  else {
    fo.cones = ConeMode::user;
    for (const ConeLine& c : read_cone_file(o.cones)) fo.user_cones.push_back({c.vertex, c.curvature});
  }
  if (o.singular_vertex >= 0) fo.singular_vertex = o.singular_vertex;
  fo.flow.tolerance = o.tolerance;
  fo.flow.max_iterations = o.max_iterations;
  fo.flow.method = o.method == "gradient" ? RicciFlowMethod::gradient : RicciFlowMethod::newton;
  fo.flow.progress = progress;
  std::string why;
  if (!fo.flow.is_valid(&why)) throw InvalidInput(why);
  return fo;
}

}  // namespace msp::cli
