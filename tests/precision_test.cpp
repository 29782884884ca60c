// Tests of core/precision: the names, the parser, the bits an estimate needs (against the
// forward-error bound it states) and the choice double → double-double → MPFR.
#include "msp/core/precision.h"

#include <gtest/gtest.h>

#include <cmath>

#include "msp/core/errors.h"

namespace msp {
namespace {

TEST(Precision, NamesOfTheChoices) {
  PrecisionChoice c;
  EXPECT_EQ(to_string(c), "double");
  c.precision = Precision::double_double;
  EXPECT_EQ(to_string(c), "double-double");
  c.precision = Precision::mpfr;
  c.bits = 192;
  EXPECT_EQ(to_string(c), "mpfr-192");
}

TEST(Precision, ParsesThePolicies) {
  EXPECT_TRUE(parse_precision_policy("auto").automatic);
  const PrecisionPolicy d = parse_precision_policy("double");
  EXPECT_FALSE(d.automatic);
  EXPECT_EQ(d.forced, Precision::double_);
  EXPECT_EQ(parse_precision_policy("double-double").forced, Precision::double_double);
  const PrecisionPolicy m = parse_precision_policy("mpfr-256");
  EXPECT_EQ(m.forced, Precision::mpfr);
  EXPECT_EQ(m.mpfr_bits, 256);
  EXPECT_EQ(parse_precision_policy("mpfr").mpfr_bits, 0);
  for (const char* bad : {"", "single", "mpfr-", "mpfr-12", "mpfr-99999", "mpfr-1x", "Double"})
    EXPECT_THROW(parse_precision_policy(bad), InvalidInput) << bad;
}

TEST(Precision, RequiredBitsMeetTheBoundTheyState) {
  for (double range : {1.0, 1e3, 1e8, 1e12, 1e20, 1e40}) {
    const int b = required_bits(range, 1e-10, 64.0);
    // 2^(1−b)·64·range ≤ 1e-10, and one bit fewer would not do.
    EXPECT_LE(std::ldexp(1.0, 1 - b) * 64.0 * range, 1e-10) << range;
    EXPECT_GT(std::ldexp(1.0, 2 - b) * 64.0 * range, 1e-10) << range;
  }
}

TEST(Precision, EscalatesOnlyWhereDoubleIsShort) {
  const PrecisionChoice small = choose_precision(10.0, 1e-10, 64.0, "range");
  EXPECT_EQ(small.precision, Precision::double_);
  EXPECT_NE(small.reason.find("double suffices"), std::string::npos);
  const PrecisionChoice mid = choose_precision(1e9, 1e-10, 64.0, "range");
  EXPECT_EQ(mid.precision, Precision::double_double);
  EXPECT_EQ(mid.bits, 106);
  const PrecisionChoice big = choose_precision(1e25, 1e-10, 64.0, "range");
  EXPECT_EQ(big.precision, Precision::mpfr);
  EXPECT_GE(big.bits, required_bits(1e25, 1e-10, 64.0));
  EXPECT_EQ(big.bits % 32, 0);
  EXPECT_NE(big.reason.find("range 1e+25"), std::string::npos) << big.reason;
}

TEST(Precision, ForcedPoliciesAreKeptWithTheEstimateInTheReason) {
  const PrecisionChoice d = choose_precision(1e25, 1e-10, 64.0, "range", parse_precision_policy("double"));
  EXPECT_EQ(d.precision, Precision::double_);
  EXPECT_NE(d.reason.find("forced"), std::string::npos);
  const PrecisionChoice m = choose_precision(1e25, 1e-10, 64.0, "range", parse_precision_policy("mpfr"));
  EXPECT_EQ(m.precision, Precision::mpfr);
  EXPECT_GE(m.bits, 128);
  EXPECT_EQ(choose_precision(1.0, 1e-10, 1.0, "range", parse_precision_policy("mpfr-512")).bits, 512);
  EXPECT_THROW(choose_precision(1.0, 0.0, 1.0, "range"), InvalidInput);
}

}  // namespace
}  // namespace msp
