// Tests of atlas/hyperbolic/hyperbolic_triangle: angles against closed forms (equilateral, right-angled)
// and the plain cosine law, the area from angles against L'Huilier's formula, derivatives
// against central finite differences, the Euclidean limit and the degenerate extension.
#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

TEST(HyperbolicTriangle, EquilateralAgainstClosedForm) {
  for (double l : {1e-6, 1e-3, 0.1, 1.0, 3.0, 10.0, 40.0}) {
    const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(l, l, l);
    ASSERT_TRUE(a.valid) << l;
    // cos θ = cosh l / (1 + cosh l) (cosine law with a = b = c), evaluated directly where stable.
    const double closed = l < 20 ? std::acos(std::cosh(l) / (1.0 + std::cosh(l))) : equilateral_hyperbolic_angle(l);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a.angle[k], equilateral_hyperbolic_angle(l), 1e-15 * pi) << l;
      EXPECT_NEAR(a.angle[k], closed, 1e-12) << l;
    }
    EXPECT_NEAR(hyperbolic_triangle_area(a), pi - 3.0 * closed, 1e-12) << l;
  }
  // Tiny: Euclidean limit π/3; huge: ideal triangle, angles → 0 and area → π.
  EXPECT_NEAR(hyperbolic_triangle_angles(1e-8, 1e-8, 1e-8).angle[0], pi / 3, 1e-15);
  const HyperbolicTriangleAngles ideal = hyperbolic_triangle_angles(60.0, 60.0, 60.0);
  EXPECT_LT(ideal.angle[0], 1e-12);
  EXPECT_NEAR(hyperbolic_triangle_area(ideal), pi, 1e-12);
}

TEST(HyperbolicTriangle, RightTriangleAgainstHyperbolicTrigonometry) {
  // Legs a, b at a right angle: cosh c = cosh a cosh b, and the angle opposite a has
  // tan A = tanh a / sinh b (Ratcliffe, §3.5).
  for (double a : {0.01, 0.3, 1.0, 2.5}) {
    for (double b : {0.02, 0.7, 1.5, 4.0}) {
      const double c = std::acosh(std::cosh(a) * std::cosh(b));
      const HyperbolicTriangleAngles t = hyperbolic_triangle_angles(a, b, c);
      ASSERT_TRUE(t.valid);
      EXPECT_NEAR(t.angle[2], pi / 2, 1e-12) << a << " " << b;
      EXPECT_NEAR(t.angle[0], std::atan(std::tanh(a) / std::sinh(b)), 1e-12) << a << " " << b;
      EXPECT_NEAR(t.angle[1], std::atan(std::tanh(b) / std::sinh(a)), 1e-12) << a << " " << b;
    }
  }
}

TEST(HyperbolicTriangle, RandomAgainstCosineLawAndLHuilier) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.05, 3.0);
  int n = 0;
  while (n < 2000) {
    const double l[3] = {U(rng), U(rng), U(rng)};
    if (!hyperbolic_triangle_inequality(l[0], l[1], l[2])) {
      EXPECT_FALSE(hyperbolic_triangle_angles(l[0], l[1], l[2]).valid);
      continue;
    }
    const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(l[0], l[1], l[2]);
    ASSERT_TRUE(a.valid);
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double c = (std::cosh(l[i]) * std::cosh(l[j]) - std::cosh(l[k])) / (std::sinh(l[i]) * std::sinh(l[j]));
      // acos is ill-conditioned near 0 and π: compare in cosines there.
      EXPECT_NEAR(std::cos(a.angle[k]), c, 1e-12);
    }
    const double area = hyperbolic_triangle_area(a);
    EXPECT_GT(area, 0.0);
    EXPECT_NEAR(area, hyperbolic_triangle_area_from_lengths(l[0], l[1], l[2]), 1e-12 * std::max(1.0, area));
    ++n;
  }
}

TEST(HyperbolicTriangle, EuclideanLimit) {
  // Sides ε(3, 4, 5): angles → the Euclidean ones, area → 6ε² with a relative O(ε²) excess.
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(3 * eps, 4 * eps, 5 * eps);
    ASSERT_TRUE(a.valid);
    EXPECT_NEAR(a.angle[2], pi / 2, 10 * eps * eps);
    EXPECT_NEAR(a.angle[0], std::atan2(3.0, 4.0), 10 * eps * eps);
    const double A = hyperbolic_triangle_area_from_lengths(3 * eps, 4 * eps, 5 * eps);
    EXPECT_NEAR(A / (6 * eps * eps), 1.0, 10 * eps * eps + 1e-12);
  }
}

TEST(HyperbolicTriangle, DerivativesAgainstFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.05, 2.5);
  int n = 0;
  while (n < 200) {
    double l[3] = {U(rng), U(rng), U(rng)};
    const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(l[0], l[1], l[2]);
    // Keep away from degeneracy, where the finite difference itself loses accuracy.
    if (!a.valid || std::min({a.angle[0], a.angle[1], a.angle[2]}) < 0.05) continue;
    const HyperbolicAngleDerivatives D = hyperbolic_angle_derivatives(l[0], l[1], l[2], a);
    for (int m = 0; m < 3; ++m) {
      const double h = 1e-6;
      double lp[3] = {l[0], l[1], l[2]}, lm[3] = {l[0], l[1], l[2]};
      lp[m] += h;
      lm[m] -= h;
      const HyperbolicTriangleAngles ap = hyperbolic_triangle_angles(lp[0], lp[1], lp[2]);
      const HyperbolicTriangleAngles am = hyperbolic_triangle_angles(lm[0], lm[1], lm[2]);
      for (int k = 0; k < 3; ++k) {
        const double fd = (ap.angle[k] - am.angle[k]) / (2 * h);
        EXPECT_NEAR(D.d[k][m], fd, 1e-7 * std::max(1.0, std::abs(fd))) << "dtheta_" << k << "/dl_" << m;
      }
    }
    ++n;
  }
}

TEST(HyperbolicTriangle, DegenerateExtension) {
  const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(1.0, 3.0, 1.5);
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.angle[0], 0.0);
  EXPECT_EQ(a.angle[1], pi);
  EXPECT_EQ(a.angle[2], 0.0);
  EXPECT_EQ(hyperbolic_triangle_area(a), 0.0);
  EXPECT_EQ(hyperbolic_triangle_area_from_lengths(1.0, 3.0, 1.5), 0.0);
  EXPECT_FALSE(hyperbolic_triangle_inequality(1.0, 2.0, 1.0));  // equality: degenerate
  EXPECT_FALSE(hyperbolic_triangle_inequality(1.0, -2.0, 1.0));
  EXPECT_TRUE(hyperbolic_triangle_inequality(1.0, 1.999, 1.0));
  // Nearly degenerate (needle): the large angle tends to π continuously.
  const HyperbolicTriangleAngles n = hyperbolic_triangle_angles(1.0, 2.0 - 1e-12, 1.0);
  EXPECT_TRUE(n.valid);
  EXPECT_NEAR(n.angle[1], pi, 1e-5);
  for (const auto& d : hyperbolic_angle_derivatives(1.0, 3.0, 1.5, a).d)
    for (double x : d) EXPECT_EQ(x, 0.0);
}

}  // namespace
}  // namespace msp
