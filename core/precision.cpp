#include "msp/core/precision.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "msp/core/errors.h"

namespace msp {

namespace {

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

bool PrecisionPolicy::is_valid(std::string* why) const {
  if (mpfr_bits != 0 && (mpfr_bits < 64 || mpfr_bits > 4096)) {
    if (why) *why = "mpfr_bits must be 0 or in 64..4096, not " + std::to_string(mpfr_bits);
    return false;
  }
  return true;
}

const char* to_string(Precision precision) {
  switch (precision) {
    case Precision::double_: return "double";
    case Precision::double_double: return "double-double";
    case Precision::mpfr: return "mpfr";
  }
  return "?";
}

std::string to_string(const PrecisionChoice& choice) {
  if (choice.precision == Precision::mpfr) return "mpfr-" + std::to_string(choice.bits);
  return to_string(choice.precision);
}

PrecisionPolicy parse_precision_policy(const std::string& text) {
  PrecisionPolicy p;
  if (text == "auto") return p;
  p.automatic = false;
  if (text == "double") {
    p.forced = Precision::double_;
  } else if (text == "double-double") {
    p.forced = Precision::double_double;
  } else if (text == "mpfr") {
    p.forced = Precision::mpfr;
  } else if (text.rfind("mpfr-", 0) == 0 && text.size() > 5 && text.size() < 10 &&
             text.find_first_not_of("0123456789", 5) == std::string::npos) {
    p.forced = Precision::mpfr;
    p.mpfr_bits = std::stoi(text.substr(5));
  } else {
    throw InvalidInput("precision '" + text + "': expected auto, double, double-double, mpfr or mpfr-<bits>");
  }
  std::string why;
  if (!p.is_valid(&why)) throw InvalidInput("precision '" + text + "': " + why);
  return p;
}

int required_bits(double dynamic_range, double target, double amplification) {
  const double r = std::max(dynamic_range, 1.0) * std::max(amplification, 1.0) / target;
  if (!std::isfinite(r)) return 4096;
  return std::max(1 + static_cast<int>(std::ceil(std::log2(r))), 2);
}

PrecisionChoice choose_precision(double dynamic_range, double target, double amplification, const std::string& what,
                                 const PrecisionPolicy& policy) {
  std::string why;
  if (!policy.is_valid(&why)) throw InvalidInput("choose_precision: " + why);
  if (!(target > 0)) throw InvalidInput("choose_precision: target must be > 0");
  const int need = required_bits(dynamic_range, target, amplification);
  const std::string estimate =
      what + " " + g(dynamic_range) + ", " + g(target) + " wanted: " + std::to_string(need) + " bits needed";
  PrecisionChoice c;
  if (!policy.automatic) {
    c.precision = policy.forced;
    c.bits = policy.forced == Precision::double_ ? 53 : policy.forced == Precision::double_double ? 106
             : policy.mpfr_bits > 0                 ? policy.mpfr_bits
                                                    : std::max(128, (need + 63) / 32 * 32);
    c.reason = "forced by the caller (" + estimate + ")";
    return c;
  }
  if (need <= 53) {
    c.reason = estimate + ", double suffices";
  } else if (need <= 106) {
    c.precision = Precision::double_double;
    c.bits = 106;
    c.reason = estimate + ", more than double's 53";
  } else {
    c.precision = Precision::mpfr;
    c.bits = std::min(4096, (need + 63) / 32 * 32);
    c.reason = estimate + ", more than double-double's 106";
  }
  return c;
}

}  // namespace msp
