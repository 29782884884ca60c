#pragma once
//! The JSON report of `msp flow` (also the `report` of the Python module's flow()): one builder,
//! so the two never disagree on a key (docs/cli.md lists them).
#include <nlohmann/json.hpp>

#include <string>

#include "apps/flow_options.h"
#include "msp/atlas/metric/flat_metric.h"

namespace msp::cli {

//! mesh: the name reported under "mesh"; flow: the options as given (scheme, boundary, cones, ...).
nlohmann::json flow_report_json(const std::string& mesh, const FlowCliOptions& flow, const FlatMetricResult& r,
                                double read_seconds);

}  // namespace msp::cli
