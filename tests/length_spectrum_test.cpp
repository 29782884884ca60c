// Tests of atlas/hyperbolic/length_spectrum: lengths from traces (stable near |tr| = 2), canonical cyclic
// words, and the certified enumeration on surfaces with known answers — the Bolza surface
// (regular octagon with angles π/4, opposite sides paired: systole 2 acosh(1+√2), 12 systoles;
// Schmutz, GAFA 3 (1993)), two one-holed tori glued along their boundary (the pants curves come
// out as built), invariance under conjugation and change of marking, and invalid input.
#include "msp/atlas/hyperbolic/length_spectrum.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "msp/core/errors.h"
#include "tests/glued_tori.h"

namespace msp {
namespace {

using Mat2 = Eigen::Matrix2d;
using C = std::complex<double>;
using CMat2 = Eigen::Matrix<C, 2, 2>;

const double kPi = std::numbers::pi;

CMat2 rotation(double theta) {  // z ↦ e^{iθ} z on the disk
  CMat2 m;
  m << std::polar(1.0, theta / 2), 0, 0, std::polar(1.0, -theta / 2);
  return m;
}
CMat2 translation(double l) {  // along the real diameter by l
  CMat2 m;
  m << std::cosh(l / 2), std::sinh(l / 2), std::sinh(l / 2), std::cosh(l / 2);
  return m;
}
// SU(1,1) on the disk → SL(2,R) on the upper half plane, conjugating by the Cayley map
// z ↦ (z − i)/(z + i).
Mat2 to_sl2r(const CMat2& u) {
  const C i(0, 1);
  CMat2 c;
  c << 1, -i, 1, i;
  const CMat2 m = c.inverse() * u * c;
  EXPECT_LT(m.imag().cwiseAbs().maxCoeff(), 1e-12 * (1 + m.real().norm()));
  return m.real();
}

Mat2 inv(const Mat2& m) { return m.inverse(); }
double relation(const std::vector<Mat2>& g) {
  Mat2 p = Mat2::Identity();
  for (std::size_t i = 0; i + 1 < g.size(); i += 2) p = p * g[i] * g[i + 1] * inv(g[i]) * inv(g[i + 1]);
  return std::min((p - Mat2::Identity()).cwiseAbs().maxCoeff(), (p + Mat2::Identity()).cwiseAbs().maxCoeff());
}

// The Bolza group: g_k = R_{kπ/4} T R_{−kπ/4}, T the translation by 2 acosh(cot(π/8)) pairing
// opposite sides of the regular octagon; g0 g1⁻¹ g2 g3⁻¹ g0⁻¹ g1 g2⁻¹ g3 = 1 (checked), brought
// to canonical generators by atlas/topology/canonical_generators.
std::vector<Mat2> bolza_canonical() {
  const double l = 2 * std::acosh(1 + std::sqrt(2.0));
  std::vector<Mat2> x;
  for (int k = 0; k < 4; ++k) x.push_back(to_sl2r(rotation(k * kPi / 4) * translation(l) * rotation(-k * kPi / 4)));
  const GroupWord w{1, -2, 3, -4, -1, 2, -3, 4};
  EXPECT_LT((evaluate_word(x, w) - Mat2::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  const CanonicalGenerators cg = canonical_generators(w);
  EXPECT_TRUE(cg.ok) << cg.message;
  std::vector<Mat2> g;
  for (std::size_t i = 0; i < cg.a.size(); ++i) {
    g.push_back(evaluate_word(x, cg.a[i]));
    g.push_back(evaluate_word(x, cg.b[i]));
  }
  return g;
}

// The regular 4g-gon with angles 2π/(4g) and the canonical side pattern a1 b1 a1⁻¹ b1⁻¹ ⋯:
// the pairing of the side at angle t2 with the side at angle t1 is R_{t1} T R_{π−t2}.
std::vector<Mat2> regular_canonical(int genus) {
  const int n = 4 * genus;
  const double l = 2 * std::acosh(1 / std::tan(kPi / n));
  auto pairing = [&](int s1, int s2) {
    return to_sl2r(rotation(2 * kPi * s1 / n) * translation(l) * rotation(kPi - 2 * kPi * s2 / n));
  };
  std::vector<Mat2> g;
  for (int i = 0; i < genus; ++i) {
    g.push_back(pairing(4 * i, 4 * i + 2));
    g.push_back(pairing(4 * i + 3, 4 * i + 1));
  }
  return g;
}

std::vector<Mat2> glued_tori(double x1, double y1, double z1, double x2, double y2, double tau) {
  return test::glued_tori(x1, y1, z1, x2, y2, tau).g;
}

Mat2 random_sl2(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  Mat2 m;
  do {
    m << u(rng), u(rng), u(rng), u(rng);
  } while (std::abs(m.determinant()) < 0.3);
  if (m.determinant() < 0) m.col(0) *= -1;
  return m / std::sqrt(m.determinant());
}

void expect_same_spectrum(const LengthSpectrum& a, const LengthSpectrum& b, double tol) {
  ASSERT_TRUE(a.ok && b.ok);
  ASSERT_EQ(a.lengths.size(), b.lengths.size());
  for (std::size_t i = 0; i < a.lengths.size(); ++i) EXPECT_NEAR(a.lengths[i], b.lengths[i], tol * a.lengths[i]) << i;
  EXPECT_NEAR(a.systole, b.systole, tol * a.systole);
  EXPECT_EQ(a.systole_multiplicity, b.systole_multiplicity);
}

TEST(LengthSpectrum, LengthFromTraceIsStableNearTwo) {
  for (double l : {1e-3, 0.5, 3.0, 20.0}) {
    const double t = 2 * std::cosh(l / 2);  // rounding of t limits the relative accuracy to ~eps/l²
    EXPECT_NEAR(translation_length_from_trace(t), l, 1e-9 * l) << l;
    EXPECT_NEAR(translation_length_from_trace(-t), l, 1e-9 * l) << l;
  }
  // |tr| = 2 + 2e with e = 2^-40 exact: l = 2 acosh(1 + e) = 2√(2e)(1 − e/12 + 3e²/160 − …) to
  // full precision (the naive log(x + √(x² − 1)) loses half the digits here).
  const double e = std::ldexp(1.0, -40);
  EXPECT_NEAR(translation_length_from_trace(2 + 2 * e), 2 * std::sqrt(2 * e) * (1 - e / 12), 4e-16 * std::sqrt(e));
  EXPECT_THROW(geodesic_length(Mat2::Identity()), InvalidInput);  // |tr| = 2
  EXPECT_THROW(geodesic_length((Mat2() << 1, 1, -1, 0).finished()), InvalidInput);  // |tr| = 1
  EXPECT_THROW(geodesic_length(Mat2::Constant(std::nan(""))), InvalidInput);
}

TEST(LengthSpectrum, CanonicalCyclicWordsIdentifyConjugatesAndInverses) {
  const GroupWord w{1, 2, -1, 3};
  const GroupWord c = canonical_cyclic_word(w);
  EXPECT_EQ(canonical_cyclic_word({2, -1, 3, 1}), c);                 // rotation
  EXPECT_EQ(canonical_cyclic_word(inverse_word(w)), c);               // inversion
  EXPECT_EQ(canonical_cyclic_word({-4, 1, 2, -1, 3, 4}), c);          // conjugate
  EXPECT_EQ(canonical_cyclic_word({4, 1, 2, -2, 2, -1, 3, -4}), c);   // free + cyclic reduction
  EXPECT_NE(canonical_cyclic_word({1, 2, 3, -1}), c);
  EXPECT_TRUE(canonical_cyclic_word({1, 2, -2, -1}).empty());
  EXPECT_EQ(word_to_string({1, -2, 3, 4}), "a1 b1^-1 a2 b2");
}

TEST(LengthSpectrum, BolzaSurface) {
  const std::vector<Mat2> g = bolza_canonical();
  ASSERT_EQ(g.size(), 4u);
  // The octagon relation holds to 1e-12 (in bolza_canonical); the canonical words are longer
  // products (entries up to ~1e3), whose relation holds to 1e-10.
  EXPECT_LT(relation(g), 1e-10);
  const LengthSpectrum s = length_spectrum(g);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_EQ(s.genus, 2);
  EXPECT_LT(s.domain_area_error, 1e-8 * 4 * kPi);
  EXPECT_NEAR(s.systole, 2 * std::acosh(1 + std::sqrt(2.0)), 1e-10);
  EXPECT_EQ(s.systole_multiplicity, 12);
  EXPECT_TRUE(s.multiplicities_certified);
  EXPECT_EQ(s.lengths.size(), 20u);
  // The word of each entry evaluates to its length, and the Bolza group is arithmetic: every
  // trace lies in 2 Z[√2]... checked as |tr|/2 = m + n√2 with integers m, n.
  for (const ClosedGeodesic& c : s.geodesics) {
    EXPECT_NEAR(translation_length_from_trace(c.abs_trace), c.length, 1e-9 * c.length);
    const double h = c.abs_trace / 2;
    bool integral = false;
    for (int n = 0; n <= static_cast<int>(h) + 1 && !integral; ++n) {
      const double m = h - n * std::sqrt(2.0);
      integral = std::abs(m - std::round(m)) < 1e-8;
    }
    EXPECT_TRUE(integral) << "|tr|/2 = " << h;
  }
}

TEST(LengthSpectrum, GluedToriHaveThePantsCurvesAsBuilt) {
  const double x1 = 3.2, y1 = 3.3, z1 = 3.4, x2 = 3.1, y2 = 3.6;
  const std::vector<Mat2> g = glued_tori(x1, y1, z1, x2, y2, 0.3);
  EXPECT_LT(relation(g), 1e-12);
  LengthSpectrumOptions opt;
  opt.length_bound = 6.0;
  const LengthSpectrum s = length_spectrum(g, opt);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_GE(s.certified_bound, 6.0);
  const double kappa = x1 * x1 + y1 * y1 + z1 * z1 - x1 * y1 * z1 - 2;
  // The pants curves a1, a2, c = [a1, b1] (and b1, b2) are closed geodesics of the built lengths.
  for (double l : {2 * std::acosh(x1 / 2), 2 * std::acosh(x2 / 2), 2 * std::acosh(std::abs(kappa) / 2),
                   2 * std::acosh(y1 / 2), 2 * std::acosh(y2 / 2)}) {
    ASSERT_LE(l, s.certified_bound);
    bool found = false;
    for (const ClosedGeodesic& c : s.geodesics) found = found || std::abs(c.length - l) < 1e-9 * l;
    EXPECT_TRUE(found) << l;
    EXPECT_LE(s.systole, l + 1e-12);
  }
  // A full Dehn twist along c is a change of marking: the same surface.
  const double lc = 2 * std::acosh(std::abs(kappa) / 2);
  expect_same_spectrum(s, length_spectrum(glued_tori(x1, y1, z1, x2, y2, 0.3 + lc), opt), 1e-9);
  // So is a half twist: the elliptic involution of a one-holed torus rotates its boundary by
  // half a turn.
  expect_same_spectrum(s, length_spectrum(glued_tori(x1, y1, z1, x2, y2, 0.3 + lc / 2), opt), 1e-9);
  // Any other twist is another surface.
  EXPECT_GT(length_spectrum_distance(s, length_spectrum(glued_tori(x1, y1, z1, x2, y2, 0.3 + lc / 5), opt)), 1e-3);
}

TEST(LengthSpectrum, InvariantUnderConjugationAndMarking) {
  const std::vector<Mat2> g = glued_tori(3.2, 3.3, 3.4, 3.1, 3.6, 0.7);
  const LengthSpectrum s = length_spectrum(g);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Mat2 h = random_sl2(rng);
    std::vector<Mat2> gh;
    for (const Mat2& m : g) gh.push_back(h * m * inv(h));
    expect_same_spectrum(s, length_spectrum(gh), 1e-9);
  }
  // a1 → a1 b1 keeps the relation ([a1 b1, b1] = [a1, b1]) and the group.
  std::vector<Mat2> g2 = g;
  g2[0] = g[0] * g[1];
  EXPECT_LT(relation(g2), 1e-12);
  expect_same_spectrum(s, length_spectrum(g2), 1e-9);
  // b2 → b2 a2, and handles swapped: [a2,b2][a1,b1] = c⁻¹ (c⁻¹)⁻¹… is still the relation.
  std::vector<Mat2> g3{g[2], g[3] * g[2], g[0], g[1]};
  EXPECT_LT(relation(g3), 1e-11);
  expect_same_spectrum(s, length_spectrum(g3), 1e-9);
  EXPECT_LT(length_spectrum_distance(s, length_spectrum(g3)), 1e-9);
  const std::vector<Mat2> bolza = bolza_canonical();
  expect_same_spectrum(length_spectrum(bolza), length_spectrum(std::vector<Mat2>{bolza[0] * bolza[1], bolza[1], bolza[2], bolza[3]}), 1e-9);
}

TEST(LengthSpectrum, RegularSurfacesOfGenusThreeAndFive) {
  for (int genus : {3, 5}) {
    const std::vector<Mat2> g = regular_canonical(genus);
    EXPECT_LT(relation(g), 1e-9);
    const LengthSpectrum s = length_spectrum(g);
    ASSERT_TRUE(s.ok) << s.message;
    EXPECT_TRUE(s.multiplicities_certified);
    EXPECT_LT(s.domain_area_error, 1e-8 * 4 * kPi * (genus - 1));
    double gen_min = 1e300;
    for (const Mat2& m : g) gen_min = std::min(gen_min, geodesic_length(m));
    EXPECT_LE(s.systole, gen_min + 1e-12);
    // Symmetry: the rotation by 2π/(4g) permutes the generators, so every generator length is
    // in the spectrum with a multiplicity that is a multiple of … at least 2g/… — just present.
    bool found = false;
    for (const ClosedGeodesic& c : s.geodesics) found = found || std::abs(c.length - gen_min) < 1e-9 * gen_min;
    EXPECT_TRUE(found || gen_min > s.certified_bound);
  }
}

TEST(LengthSpectrum, DistanceIsARelativeL2Distance) {
  LengthSpectrum a, b;
  a.lengths = {1, 2, 3};
  b.lengths = {1, 2, 3.3};
  EXPECT_DOUBLE_EQ(length_spectrum_distance(a, a, 3), 0.0);
  EXPECT_DOUBLE_EQ(length_spectrum_distance(a, b, 3), length_spectrum_distance(b, a, 3));
  EXPECT_NEAR(length_spectrum_distance(a, b, 3), 2 * 0.3 / (std::sqrt(14.0) + std::sqrt(1 + 4 + 3.3 * 3.3)), 1e-15);
  EXPECT_THROW(length_spectrum_distance(a, b, 4), InvalidInput);
  EXPECT_THROW(length_spectrum_distance(a, b, 0), InvalidInput);
}

TEST(LengthSpectrum, RejectsInvalidInput) {
  const std::vector<Mat2> g = bolza_canonical();
  auto expect_invalid = [](const std::vector<Mat2>& m, const std::string& needle) {
    try {
      length_spectrum(m);
      ADD_FAILURE() << "no throw for " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_invalid({g[0], g[1], g[2]}, "3 generators");
  expect_invalid({g[0], g[1]}, "2 generators");
  std::vector<Mat2> bad = g;
  bad[1] *= 1.01;
  expect_invalid(bad, "generator b1 has det");
  bad = g;
  bad[2](0, 1) = std::nan("");
  expect_invalid(bad, "generator a2 has a non-finite entry");
  bad = g;
  bad[3] << 1, 1, 0, 1;
  expect_invalid(bad, "generator b2 has |tr| = 2 (parabolic)");
  bad = g;
  bad[0] << 0, -1, 1, 0;
  expect_invalid(bad, "generator a1 has |tr| = 0 (elliptic)");
  bad = g;
  std::swap(bad[0], bad[1]);
  expect_invalid(bad, "relation");
  LengthSpectrumOptions opt;
  opt.count = 0;
  EXPECT_THROW(length_spectrum(g, opt), InvalidInput);
}

}  // namespace
}  // namespace msp
