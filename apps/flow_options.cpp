#include "apps/flow_options.h"

#include <cctype>

#include "apps/cli_common.h"

#include "msp/io/cone_file.h"
#include "msp/core/errors.h"

namespace msp::cli {

std::string canonical_scheme(const std::string& name, bool with_inversive) {
  std::string s = name;
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s == "vertex-scaling" || s == "yamabe") return "vertex-scaling";
  if (s == "circle-packing" || s == "thurston") return "circle-packing";
  if (with_inversive && (s == "inversive-distance" || s == "inversive")) return "inversive-distance";
  return "";
}

void add_flow_options(CLI::App* sub, FlowCliOptions& o) {
  sub->add_option("--scheme", o.scheme,
                  "Discrete conformal metric: vertex-scaling (with intrinsic Delaunay flips; old name yamabe), "
                  "circle-packing (Thurston's; old name thurston), inversive-distance (old name inversive)")
      ->transform(scheme_names(true));
  sub->add_option("--boundary", o.boundary,
                  "Open surfaces: free (natural), fixed (uniform), circle (uniform flat metric), straight (chi = 0)")
      ->check(CLI::IsMember({"free", "fixed", "circle", "straight"}));
  sub->add_option("--cones", o.cones, "auto (one singular vertex where needed), none, or a cone file 'VERTEX CURVATURE' per line");
  sub->add_option("--singular-vertex", o.singular_vertex, "Vertex to carry the singularity (default: chosen automatically)")
      ->check(integer_range(0, 2147483647));
  sub->add_option("--tol", o.tolerance, "Stop when max |K - K_target| is below this (radians)")->check(positive_number());
  sub->add_option("--method", o.method, "newton, or the papers' gradient flow")->check(CLI::IsMember({"newton", "gradient"}));
  sub->add_option("--max-iterations", o.max_iterations, "Iteration budget per flow")->check(integer_range(1, 100000000));
}

FlatMetricOptions to_flat_metric_options(const FlowCliOptions& o, Progress* progress) {
  FlatMetricOptions fo;
  fo.scheme = o.scheme == "circle-packing"       ? ConformalScheme::thurston
              : o.scheme == "inversive-distance" ? ConformalScheme::inversive_distance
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

void warn_ignored_flow_options(const CLI::App& sub, int boundary_loops, RunContext& ctx) {
  // --singular-vertex with --cones none or a file is refused by compute_flat_metric (exit 4).
  if (boundary_loops == 0) ctx.warn_ignored(sub, "--boundary", "the surface is closed");
}

}  // namespace msp::cli
