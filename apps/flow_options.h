#pragma once
//! The flat-metric options every metric-based subcommand accepts (`msp flow`, `msp atlas`, ...):
//! one definition of the flags, their checks and their mapping onto FlatMetricOptions.
#include <CLI/CLI.hpp>
#include <string>

#include "msp/atlas/metric/flat_metric.h"

namespace msp {
class Progress;
namespace cli {

struct FlowCliOptions {
  std::string scheme = "vertex-scaling";  //!< canonical (scheme_names): vertex-scaling, circle-packing, inversive-distance
  std::string boundary = "free";
  std::string cones = "auto";
  int singular_vertex = -1;
  double tolerance = 1e-10;
  std::string method = "newton";
  int max_iterations = 200;
};

//! The canonical name of a flow scheme (vertex-scaling, circle-packing, inversive-distance) for
//! it or one of its old names (yamabe, thurston, inversive; any case); empty if it is neither.
std::string canonical_scheme(const std::string& name, bool with_inversive);

//! Adds --scheme, --boundary, --cones, --singular-vertex, --tol, --method, --max-iterations.
void add_flow_options(CLI::App* sub, FlowCliOptions& o);

class RunContext;
//! Warns about the flow options given on the command line that have no effect here.
void warn_ignored_flow_options(const CLI::App& sub, int boundary_loops, RunContext& ctx);

//! \throw InvalidInput for invalid values; IOError if the cone file cannot be read.
FlatMetricOptions to_flat_metric_options(const FlowCliOptions& o, Progress* progress);

}  // namespace cli
}  // namespace msp
