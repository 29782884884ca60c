#pragma once
//! Wall-clock timing and short number formatting used by the algorithms' Result structs and
//! messages (one definition instead of one per file).
#include <chrono>
#include <cstdio>
#include <string>

namespace msp {

using Clock = std::chrono::steady_clock;

//! Seconds from t to now.
inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

//! v with 3 significant digits (printf %.3g), for messages.
inline std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace msp
