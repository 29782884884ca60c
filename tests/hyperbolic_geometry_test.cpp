// Tests of atlas/hyperbolic/hyperbolic_geometry: model conversions, the SU(1,1) / SO⁺(2,1) / SL(2,R)
// forms of the isometry group and the two-point alignment. Ground truth from closed forms:
// distances of points given in polar form (d(o, p_r) = r; sinh(d/2) = sinh r sin(φ/2) for two
// points at radius r and angle φ), boosts of known translation length, the homomorphism
// property, the Cayley conjugation w ↦ (w − i)/(w + i) and tr Λ = (tr A)² − 1.
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace msp {
namespace {

using cd = std::complex<double>;
constexpr double eps = std::numeric_limits<double>::epsilon();
constexpr double pi = std::numbers::pi;

Eigen::Vector3d polar_point(double r, double angle) {
  return {std::sinh(r) * std::cos(angle), std::sinh(r) * std::sin(angle), std::cosh(r)};
}

//! A random SU(1,1) element: a = cosh s e^{iα}, b = sinh s e^{iβ}, s ∈ [0, smax].
Su11 random_su11(std::mt19937& rng, double smax) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double s = smax * u(rng), alpha = 2 * pi * u(rng), beta = 2 * pi * u(rng);
  return {std::polar(std::cosh(s), alpha), std::polar(std::sinh(s), beta)};
}

double rel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() / b.norm(); }

TEST(HyperbolicGeometry, ModelRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 2 * pi);
  for (double r : {0.0, 1e-8, 0.3, 2.0, 8.0, 20.0}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d p = polar_point(r, u(rng));
      EXPECT_NEAR(minkowski_dot(p, p), -1.0, 4 * eps * p.z() * p.z());
      // The disks hold a point at distance r with relative accuracy ε e^r (Poincaré: 1 − |z| ≈ 2e^{−r})
      // and ε e^{2r} (Klein: 1 − |k| ≈ 2e^{−2r}); the round trips may lose that much, not more.
      const double tol_p = 16 * eps * std::exp(r), tol_k = 16 * eps * std::exp(2 * r);
      EXPECT_LT(rel(poincare_to_hyperboloid(hyperboloid_to_poincare(p)), p), tol_p) << "r " << r;
      // The Klein disk saturates (|k| rounds to 1) once e^{−2r} < ε, r ≈ 18: not tested beyond.
      if (r <= 12) {
        EXPECT_LT(rel(klein_to_hyperboloid(hyperboloid_to_klein(p)), p), tol_k) << "r " << r;
      }
      const Eigen::Vector2d z = hyperboloid_to_poincare(p);
      EXPECT_NEAR(z.norm(), std::tanh(r / 2), 4 * eps) << "r " << r;
      // β(z) = 2z/(1 + |z|²) is the Klein point (Jin, Luo, Gu 2006).
      const Eigen::Vector2d beta = 2 * z / (1 + z.squaredNorm());
      EXPECT_LT((beta - hyperboloid_to_klein(p)).norm(), 8 * eps);
      EXPECT_NEAR(poincare_one_minus_r2(p), 1 - z.squaredNorm(), 8 * eps);
    }
  }
  // From the disk side, at a point well inside.
  const Eigen::Vector2d z(0.3, -0.55);
  EXPECT_LT((hyperboloid_to_poincare(poincare_to_hyperboloid(z)) - z).norm(), 4 * eps);
  EXPECT_LT((hyperboloid_to_klein(klein_to_hyperboloid(z)) - z).norm(), 4 * eps);
}

TEST(HyperbolicGeometry, DistanceClosedForms) {
  for (double r : {1e-9, 1e-3, 0.7, 5.0, 30.0})
    EXPECT_NEAR(hyperbolic_distance(Eigen::Vector3d(0, 0, 1), polar_point(r, 0.4)), r, 4 * eps * r) << "r " << r;
  // Two points on the circle of radius R: sinh(d/2) = sinh R sin(φ/2). At R = 10 the coordinates
  // are ~1e4 and the chord ~1: acosh(−⟨p, q⟩) loses ε cosh²R/d ~ 1e-8 here, the chord form
  // keeps the ε e^R of the points (~2e-12).
  for (double R : {0.5, 3.0, 10.0}) {
    for (double phi : {1e-4, 1e-2, 1.0, 3.0}) {
      const Eigen::Vector3d p = polar_point(R, 0.3), q = polar_point(R, 0.3 + phi);
      const double exact = 2 * std::asinh(std::sinh(R) * std::sin(phi / 2));
      const double d = hyperbolic_distance(p, q);
      EXPECT_LT(std::abs(d / exact - 1), 64 * eps * std::exp(R) / std::min(1.0, exact)) << R << " " << phi;
      const Vector3ld pl = p.cast<long double>(), ql = q.cast<long double>();
      EXPECT_NEAR(static_cast<double>(hyperbolic_distance_ld(pl, ql)), d, 64 * eps * std::exp(R));
    }
  }
  // Symmetric, zero on the diagonal.
  const Eigen::Vector3d p = polar_point(4.0, 1.0), q = polar_point(2.5, -2.0);
  EXPECT_EQ(hyperbolic_distance(p, p), 0.0);
  EXPECT_NEAR(hyperbolic_distance(p, q), hyperbolic_distance(q, p), 4 * eps * 6.5);
}

TEST(HyperbolicGeometry, LorentzMatrixIsAHomomorphismAndActsLikeTheMobiusMap) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int k = 0; k < 200; ++k) {
    const Su11 A = random_su11(rng, 2.0), B = random_su11(rng, 2.0);
    const Eigen::Matrix3d LA = lorentz_matrix(A), LB = lorentz_matrix(B), LAB = lorentz_matrix(compose(A, B));
    const double scale = LA.norm() * LB.norm();
    EXPECT_LT((LAB - LA * LB).cwiseAbs().maxCoeff(), 16 * eps * scale);
    EXPECT_LT(lorentz_defect(LA), 16 * eps * LA.squaredNorm());
    EXPECT_NEAR(LA.determinant(), 1.0, 64 * eps * std::pow(LA.norm(), 3));
    EXPECT_GT(LA(2, 2), 0.0);
    EXPECT_LT((lorentz_inverse(LA) * LA - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 16 * eps * LA.squaredNorm());
    EXPECT_LT((lorentz_matrix(inverse(A)) - lorentz_inverse(LA)).cwiseAbs().maxCoeff(), 16 * eps * LA.norm());
    // Same action: Möbius on the disk = linear map on the hyperboloid.
    const cd z(u(rng), u(rng) * std::sqrt(1 - 0.81));
    const Eigen::Vector2d zz(z.real(), z.imag());
    const Eigen::Vector2d image = hyperboloid_to_poincare(LA * poincare_to_hyperboloid(zz));
    const cd mz = apply(A, z);
    EXPECT_LT(std::abs(cd(image.x(), image.y()) - mz), 1e-12) << "z " << z;
    // Back to SU(1,1) up to sign.
    const Su11 back = su11_from_lorentz(LA);
    const double err = std::min(std::abs(back.a - A.a) + std::abs(back.b - A.b), std::abs(back.a + A.a) + std::abs(back.b + A.b));
    EXPECT_LT(err, 64 * eps * LA.norm()) << k;
    EXPECT_GE(back.a.real(), 0.0);
    // tr Λ = (tr M)² − 1, tr M = 2 Re a.
    const double tr = 2 * A.a.real();
    EXPECT_NEAR(LA.trace(), tr * tr - 1, 16 * eps * LA.norm());
  }
}

TEST(HyperbolicGeometry, CayleyMapConjugatesAndPreservesTrace) {
  std::mt19937 rng(3);
  auto C = [](cd w) { return (w - cd(0, 1)) / (w + cd(0, 1)); };  // upper half plane → disk
  for (int k = 0; k < 100; ++k) {
    const Su11 M = random_su11(rng, 1.5), N = random_su11(rng, 1.5);
    const Eigen::Matrix2d A = sl2r_from_su11(M);
    EXPECT_NEAR(A.determinant(), 1.0, 32 * eps * A.squaredNorm());
    EXPECT_NEAR(A.trace(), 2 * M.a.real(), 8 * eps * A.norm());
    EXPECT_NEAR(lorentz_matrix(M).trace(), A.trace() * A.trace() - 1, 32 * eps * A.squaredNorm());
    // M ∘ C = C ∘ A on points of the upper half plane.
    const cd w(0.3 * k - 10.0, 0.1 + 0.05 * k);
    EXPECT_LT(std::abs(apply(M, C(w)) - C(apply(A, w))), 1e-12) << w;
    EXPECT_GT(apply(A, w).imag(), 0.0);
    // A homomorphism, inverted by su11_from_sl2r.
    EXPECT_LT((sl2r_from_su11(compose(M, N)) - A * sl2r_from_su11(N)).cwiseAbs().maxCoeff(), 16 * eps * A.squaredNorm() * 4);
    const Su11 back = su11_from_sl2r(A);
    EXPECT_LT(std::abs(back.a - M.a) + std::abs(back.b - M.b), 16 * eps * A.norm());
  }
}

TEST(HyperbolicGeometry, TwoPointFitIsExactAndDistancesAreInvariant) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Su11 G = random_su11(rng, 3.0);
    const Eigen::Matrix3d L = lorentz_matrix(G);
    const Eigen::Vector3d a = polar_point(4 * u(rng), 2 * pi * u(rng)), b = polar_point(4 * u(rng), 2 * pi * u(rng));
    const Eigen::Vector3d a2 = L * a, b2 = L * b;
    // Invariance of the distance under a random isometry.
    const double d = hyperbolic_distance(a, b);
    // Points at distance ≤ r from the origin carry ε e^r each (and L's rounding adds as much).
    const double r = std::acosh(std::max({a.z(), b.z(), a2.z(), b2.z()}));
    const double bound = 64 * eps * std::exp(r) * std::max(1.0, d);
    EXPECT_NEAR(hyperbolic_distance(a2, b2), d, bound);
    // The fit recovers the isometry: exact on a and b.
    const Eigen::Matrix3d F = isometry_from_two_points(a, b, a2, b2);
    EXPECT_LT(hyperbolic_distance(F * a, a2), 16 * bound) << k;
    EXPECT_LT(hyperbolic_distance(F * b, b2), 16 * bound) << k;
    EXPECT_LT((F - L).cwiseAbs().maxCoeff(), 16 * bound * L.cwiseAbs().maxCoeff()) << k;
    // A third point follows.
    const Eigen::Vector3d c = polar_point(2 * u(rng), 2 * pi * u(rng));
    EXPECT_LT(hyperbolic_distance(F * c, L * c), 16 * bound * std::exp(2.0));
  }
  // Unequal distances: Λ b lies on the ray from a2 through b2 at distance d(a, b) from a2.
  const Eigen::Vector3d a = polar_point(1.0, 0.2), b = polar_point(2.0, 1.3);
  const Eigen::Vector3d a2 = polar_point(3.0, -2.0), b2 = polar_point(0.5, 2.5);
  const Eigen::Matrix3d F = isometry_from_two_points(a, b, a2, b2);
  const double dab = hyperbolic_distance(a, b), d2 = hyperbolic_distance(a2, b2);
  ASSERT_LT(dab, d2);
  EXPECT_LT(hyperbolic_distance(F * a, a2), 1e-12);
  EXPECT_NEAR(hyperbolic_distance(a2, F * b), dab, 1e-12);
  EXPECT_NEAR(hyperbolic_distance(F * b, b2), d2 - dab, 1e-12);
  EXPECT_NEAR(F.determinant(), 1.0, 1e-10);
}

TEST(HyperbolicGeometry, BoostTranslationLength) {
  for (double L : {1e-3, 0.5, 3.0, 20.0}) {
    const Su11 boost{cd(std::cosh(L / 2), 0), cd(std::sinh(L / 2), 0)};  // along the real axis
    const double tr = std::abs(sl2r_from_su11(boost).trace());
    EXPECT_NEAR(translation_length_from_trace(tr), L, 1e-9 * L) << L;
    // Points on the axis move by L.
    const Eigen::Vector3d p = polar_point(0.7, 0.0);
    EXPECT_NEAR(hyperbolic_distance(p, lorentz_matrix(boost) * p), L, 1e-12 * std::max(1.0, L)) << L;
  }
  EXPECT_EQ(translation_length_from_trace(2.0), 0.0);
  EXPECT_EQ(translation_length_from_trace(1.2), 0.0);
}

}  // namespace
}  // namespace msp
