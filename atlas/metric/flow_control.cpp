#include "msp/atlas/metric/flow_control.h"

#include <cmath>

namespace msp {

bool FlowControl::is_valid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return fail("tolerance must be positive and finite");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(gradient_step > 0.0) || !std::isfinite(gradient_step)) return fail("gradient_step must be positive");
  if (max_line_search_steps < 1) return fail("max_line_search_steps must be >= 1");
  if (!(armijo > 0.0 && armijo < 0.5)) return fail("armijo must be in (0, 0.5)");
  if (gauge_vertex < -1) return fail("gauge_vertex must be -1 or a vertex index");
  if (stall_window < 0) return fail("stall_window must be >= 0");
  for (double x : initial_u)
    if (!std::isfinite(x)) return fail("initial_u contains a non-finite value");
  return true;
}

}  // namespace msp
