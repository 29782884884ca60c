// Tests of atlas/flat/conformal_signature (and circle_domain, fundamental_polygon) against analytic
// conformal invariants: the modulus i·sqrt(R² − r²)/r of a torus of revolution, the radius ratio
// e^{−h/ρ} of a cylinder and r/R of a planar annulus, the circles of a planar circle domain; the
// SL(2, Z) reduction on bases of known lattices; the paired sides of the genus-2 polygon.
#include "msp/atlas/flat/conformal_signature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <random>

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

using Complex = std::complex<double>;
constexpr double pi = std::numbers::pi;

ConformalSignature signature(const TriangleMesh& mesh, const char* what,
                             const ConformalSignatureOptions& options = {}) {
  ConformalSignature s = compute_conformal_signature(mesh, options);
  EXPECT_TRUE(s.metric.ok) << what << ": " << s.message;
  EXPECT_TRUE(s.ok) << what << ": " << s.message;
  return s;
}

// ---- lattice reduction ----

TEST(LatticeReduction, KnownModulus) {
  const LatticeModulus m = reduce_lattice(1.0, Complex(2, 0.5));  // 2 + i/2 ~ i/2 ~ −1/(i/2) = 2i
  EXPECT_NEAR(m.tau.real(), 0.0, 1e-14);
  EXPECT_NEAR(m.tau.imag(), 2.0, 1e-14);
}

TEST(LatticeReduction, EveryBasisOfALatticeGivesItsReducedModulus) {
  const std::vector<Complex> reduced{{0.3, 1.1}, {-0.45, 0.95}, {0.0, 2.5}, {0.2, 1.02}};
  const std::vector<std::array<long long, 4>> sl2z{{1, 0, 0, 1},  {2, 1, 1, 1}, {1, 3, 0, 1},
                                                   {0, -1, 1, 0}, {5, 2, 7, 3}, {-3, 8, 1, -3}};
  const Complex lambda = std::polar(1.7, 0.9);  // rotation and scale of the whole lattice
  for (const Complex tau0 : reduced)
    for (const auto& [a, b, c, d] : sl2z) {
      ASSERT_EQ(a * d - b * c, 1);
      const Complex w2 = lambda * (double(a) * tau0 + double(b)), w1 = lambda * (double(c) * tau0 + double(d));
      for (const bool swapped : {false, true}) {  // a swapped basis is negatively oriented
        const LatticeModulus m = swapped ? reduce_lattice(w2, w1) : reduce_lattice(w1, w2);
        SCOPED_TRACE("tau0 " + std::to_string(tau0.real()) + "+" + std::to_string(tau0.imag()) + "i, matrix " +
                     std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + " " + std::to_string(d) +
                     (swapped ? ", swapped" : ""));
        EXPECT_NEAR(std::abs(m.tau - tau0), 0.0, 1e-12);
        EXPECT_GT(m.tau.imag(), 0);
        EXPECT_LE(std::abs(m.tau.real()), 0.5);
        EXPECT_GE(std::abs(m.tau), 1.0);
        const auto& [ra, rb, rc, rd] = m.integer_matrix;
        EXPECT_EQ(std::abs(ra * rd - rb * rc), 1);
        EXPECT_NEAR(std::abs(m.reduced2 - (double(ra) * m.omega2 + double(rb) * m.omega1)), 0.0, 1e-12);
        EXPECT_NEAR(std::abs(m.reduced1 - (double(rc) * m.omega2 + double(rd) * m.omega1)), 0.0, 1e-12);
      }
    }
  EXPECT_THROW(reduce_lattice(1.0, 2.0), InvalidInput);
  EXPECT_THROW(reduce_lattice(0.0, Complex(0, 1)), InvalidInput);
}

// ---- circle fitting and normalisation ----

TEST(CircleDomain, FitRecoversACircleFromAnArc) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-1e-6, 1e-6);
  std::vector<Complex> points;
  for (int i = 0; i < 40; ++i) points.push_back(Complex(3, -2) + std::polar(0.7 + noise(rng), 0.1 + 2.0 * i / 40));
  const CircleFit f = fit_circle(points);
  EXPECT_NEAR(std::abs(f.circle.center - Complex(3, -2)), 0.0, 1e-5);
  EXPECT_NEAR(f.circle.radius, 0.7, 1e-5);
  EXPECT_LT(f.max_residual, 2e-6);
  EXPECT_THROW(fit_circle({0.0, 1.0, 2.0}), InvalidInput);
}

TEST(CircleDomain, NormalisationIsInvariantUnderSimilaritiesAndDiskAutomorphisms) {
  const std::vector<Circle> domain{
      {0.0, 1.0}, {Complex(0.4, 0.1), 0.2}, {Complex(-0.3, 0.3), 0.15}, {Complex(0.1, -0.6), 0.1}};
  const NormalizedCircleDomain n0 = normalize_circle_domain(domain);
  EXPECT_NEAR(std::abs(n0.circles[1].center), 0.0, 1e-14) << "first inner circle concentric";
  EXPECT_NEAR(n0.circles[2].center.imag(), 0.0, 1e-14);
  EXPECT_GT(n0.circles[2].center.real(), 0.0) << "second inner centre on the positive real axis";
  const DiskAutomorphism f{Complex(-0.35, 0.2), 1.1};
  const Complex shift(5, -3);
  const double scale = 2.5;
  std::vector<Circle> moved;
  for (const Circle& c : domain) {
    const Circle m = map_circle(f, c);
    moved.push_back({shift + scale * m.center, scale * m.radius});
  }
  const NormalizedCircleDomain n1 = normalize_circle_domain(moved);
  for (std::size_t k = 0; k < domain.size(); ++k) {
    EXPECT_NEAR(std::abs(n1.circles[k].center - n0.circles[k].center), 0.0, 1e-12) << k;
    EXPECT_NEAR(n1.circles[k].radius, n0.circles[k].radius, 1e-12) << k;
  }
  EXPECT_THROW(normalize_circle_domain({{0.0, 1.0}, {0.9, 0.2}}), InvalidInput);
}

// ---- surfaces with analytic invariants ----

TEST(ConformalSignature, TorusOfRevolutionHasModulusSqrtRSquaredMinusRSquaredOverR) {
  struct Case {
    double R, r;
    int n, m;
    unsigned seed;
  };
  for (const Case& c : {Case{3, 1, 200, 64, 11}, Case{5, 2, 180, 72, 12}}) {
    const TriangleMesh mesh = test::make_irregular_torus(c.R, c.r, c.n, c.m, 0.3, c.seed);
    ASSERT_GE(mesh.n_faces(), 20000u);
    const std::string what = "torus R=" + std::to_string(c.R) + " r=" + std::to_string(c.r);
    const ConformalSignature s = signature(mesh, what.c_str());
    ASSERT_EQ(s.type, SignatureType::torus);
    ASSERT_TRUE(s.ok);
    const double exact = std::sqrt(c.R * c.R - c.r * c.r) / c.r;
    EXPECT_TRUE(s.translations);
    EXPECT_LT(s.deck.max_residual, 1e-9);
    EXPECT_NEAR(s.lattice.tau.imag() / exact, 1.0, 0.005);
    EXPECT_LT(std::abs(s.lattice.tau.real()), 0.005);
  }
}

TEST(ConformalSignature, CylinderIsTheAnnulusOfRadiusRatioExpMinusHOverRho) {
  const double rho = 1.0, h = 1.5;
  const ConformalSignature s = signature(test::make_cylinder(120, 30, rho, h), "cylinder");
  ASSERT_EQ(s.type, SignatureType::circle_domain);
  ASSERT_TRUE(s.annulus_radius_ratio.has_value());
  const double exact = std::exp(-h / rho);
  EXPECT_NEAR(*s.annulus_radius_ratio / exact, 1.0, 0.005);
  EXPECT_LT(s.max_copy_mismatch, 1e-8);
  EXPECT_LT(s.max_circle_fit_residual, 1e-3);
}

TEST(ConformalSignature, PlanarAnnulusKeepsItsRadiusRatio) {
  const double inner = 0.4, outer = 1.0;
  const ConformalSignature s = signature(test::make_planar_annulus(inner, outer, 200, 29, 0.3, 7), "planar annulus");
  ASSERT_EQ(s.type, SignatureType::circle_domain);
  ASSERT_EQ(s.circles.size(), 2u);
  ASSERT_TRUE(s.annulus_radius_ratio.has_value());
  EXPECT_NEAR(*s.annulus_radius_ratio / (inner / outer), 1.0, 0.005);
  EXPECT_EQ(s.circles[0].multiplicity, 1);
  EXPECT_EQ(s.circles[1].multiplicity, -1);
}

//! Compares the signature of `mesh` with normalize_circle_domain of the known circles, taken in
//! the order of the result's circles (each recognised by the position `original` had for the
//! first vertex of its loop).
void expect_normalised_circles(const ConformalSignature& s, const TriangleMesh& original,
                               const std::vector<Circle>& known) {
  ASSERT_EQ(s.type, SignatureType::circle_domain);
  ASSERT_EQ(s.circles.size(), known.size());
  auto distance = [](const Vec3& p, const Circle& c) {
    return std::abs(std::abs(Complex(p.x(), p.y()) - c.center) - c.radius);
  };
  std::vector<Circle> ordered;
  for (const SignatureCircle& c : s.circles) {
    const Vec3& p = original.points[static_cast<std::size_t>(c.vertices.at(0))];
    std::size_t best = 0;
    for (std::size_t k = 1; k < known.size(); ++k)
      if (distance(p, known[k]) < distance(p, known[best])) best = k;
    ordered.push_back(known[best]);
  }
  EXPECT_EQ(ordered[0].radius, 1.0) << "the outer circle comes first";
  const NormalizedCircleDomain expected = normalize_circle_domain(ordered);
  for (std::size_t k = 0; k < s.circles.size(); ++k) {
    const Circle& got = s.circles[k].circle;
    const Circle& want = expected.circles[k];
    EXPECT_LT(std::abs(got.center - want.center), 0.01) << k;
    EXPECT_NEAR(got.radius, want.radius, 0.01) << k;
  }
}

TEST(ConformalSignature, PlanarCircleDomainReproducesItsNormalisedCircles) {
  const std::vector<test::Disk2> holes{{0.4, 0.0, 0.2}, {-0.3, 0.3, 0.15}};
  const TriangleMesh mesh = test::make_circle_domain(holes, 0.025, 3);
  const std::vector<Circle> known{{0.0, 1.0},
                                  {Complex(holes[0].x, holes[0].y), holes[0].radius},
                                  {Complex(holes[1].x, holes[1].y), holes[1].radius}};
  const ConformalSignature s = signature(mesh, "circle domain");
  ASSERT_EQ(s.boundary_loops, 3);
  expect_normalised_circles(s, mesh, known);
  EXPECT_LT(s.max_copy_mismatch, 1e-8);
}

TEST(ConformalSignature, ConformalImageOfACircleDomainHasTheSameCircles) {
  // w = z + 0.1 z² is conformal and one-to-one on the unit disk (|0.1 (z₁ + z₂)| < 1): its image
  // is bounded by non-circles, and the uniform flat metric must find the circle domain again.
  const std::vector<test::Disk2> holes{{0.4, 0.0, 0.2}, {-0.3, 0.3, 0.15}};
  const TriangleMesh mesh = test::make_circle_domain(holes, 0.025, 3);
  TriangleMesh warped = mesh;
  for (Vec3& p : warped.points) {
    const Complex z(p.x(), p.y()), w = z + 0.1 * z * z;
    p = Vec3(w.real(), w.imag(), 0.0);
  }
  // The circle condition's Newton solver stalls near 2e-6 here (the smooth problem has a
  // two-parameter family of solutions, the disk automorphisms, so its Jacobian is nearly
  // singular); the normalised circles do not depend on that family, so a looser tolerance is enough.
  ConformalSignatureOptions options;
  options.flow.tolerance = 1e-5;
  const ConformalSignature s = signature(warped, "circle domain, conformal image", options);
  expect_normalised_circles(s, mesh,
                            {{0.0, 1.0},
                             {Complex(holes[0].x, holes[0].y), holes[0].radius},
                             {Complex(holes[1].x, holes[1].y), holes[1].radius}});
}

TEST(ConformalSignature, GenusTwoPolygonHasPairedCongruentSides) {
  const ConformalSignature s = signature(read_mesh(test::data_path("eight.off")).mesh, "eight.off");
  ASSERT_EQ(s.type, SignatureType::polygon);
  const FundamentalPolygon& p = s.polygon;
  ASSERT_EQ(p.sides.size(), 8u);
  ASSERT_EQ(p.corner_angles.size(), 8u);
  std::map<int, std::vector<double>> lengths;
  for (const PolygonSide& side : p.sides) {
    lengths[std::abs(side.letter)].push_back(side.length);
  }
  ASSERT_EQ(lengths.size(), 4u) << "4 loops";
  for (const auto& [letter, l] : lengths) {
    ASSERT_EQ(l.size(), 2u) << "letter " << letter << " once each way";
    EXPECT_GT(l[0], 0.0);
    EXPECT_NEAR(l[0] / l[1], 1.0, 1e-9) << "letter " << letter;
  }
  EXPECT_LT(p.closure_residual, 1e-9);
  EXPECT_LT(p.pair_length_mismatch, 1e-9);
}

}  // namespace
}  // namespace msp
