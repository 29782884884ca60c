// Bivariate simplex splines (spline/simplex_spline.h): the base case, the 1D analogue, the
// derivative rule against finite differences, the DMS normalisation ∫M = n!/(n+2)!, and the
// independence of the recurrence from the knot order and the choice of W.
#include "msp/spline/simplex_spline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "msp/core/errors.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

//! Random knots in [−1, 1]², in general position: every knot triple spans an area ≥ 0.02 (a
//! nearly collinear triple makes M a thin tall ridge that the quadrature below cannot resolve).
std::vector<Vec2> random_knots(std::mt19937& rng, int m) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    std::vector<Vec2> k;
    for (int i = 0; i < m; ++i) k.emplace_back(u(rng), u(rng));
    bool ok = true;
    for (int a = 0; a < m; ++a)
      for (int b = a + 1; b < m; ++b)
        for (int c = b + 1; c < m; ++c) ok = ok && std::abs(cross(k[b] - k[a], k[c] - k[a])) > 0.04;
    if (ok) return k;
  }
}

TEST(SimplexSpline, DegreeZeroIsTheScaledIndicatorOfTheHalfOpenTriangle) {
  const std::vector<Vec2> t{{0, 0}, {2, 0}, {0, 1}};
  EXPECT_DOUBLE_EQ(simplex_spline(t, Vec2(0.3, 0.3)).value, 0.5);
  EXPECT_DOUBLE_EQ(simplex_spline(t, Vec2(1.5, 0.5)).value, 0.0);
  EXPECT_DOUBLE_EQ(simplex_spline(t, Vec2(-0.1, 0.2)).value, 0.0);
  // A square split along its diagonal: the two degree-0 splines (times their |det|) sum to one
  // everywhere in the open square, on the diagonal and at the shared vertices included.
  const std::vector<Vec2> a{{0, 0}, {1, 0}, {1, 1}}, b{{0, 0}, {1, 1}, {0, 1}};
  for (const Vec2& x : {Vec2(0.5, 0.5), Vec2(0.25, 0.25), Vec2(0.3, 0.1), Vec2(0.1, 0.3)})
    EXPECT_DOUBLE_EQ(simplex_spline(a, x).value + simplex_spline(b, x).value, 1.0) << x.transpose();
}

// Knots on two parallel lines x = 0 and x = 1 with y-spread: integrating M over y gives the
// univariate B-spline on {0, 0, 1}-type knots — checked here as: M restricted to a vertical
// line depends on x only through the univariate shadow, so ∫M dy is piecewise polynomial in x
// of degree n; for V = {(0,0),(0,1),(1,0),(1,1)} (n = 1) it is the hat function x(1−x)·c with
// ∫∫ = 1/6.
TEST(SimplexSpline, OneDimensionalShadowOfASquare) {
  const std::vector<Vec2> v{{0, 0}, {0, 1}, {1, 0}, {1, 1}};
  const int steps = 400;
  std::vector<double> shadow(steps);
  for (int i = 0; i < steps; ++i) {
    const double x = (i + 0.5) / steps;
    double s = 0;
    for (int j = 0; j < steps; ++j) s += simplex_spline(v, Vec2(x, (j + 0.5) / steps)).value / steps;
    shadow[i] = s;
  }
  // The projection of a 3-simplex with vertices projecting to x ∈ {0, 0, 1, 1}: the univariate
  // B-spline of degree 2 on knots {0,0,1,1} ∝ x(1−x), here with integral 1/6 → 1·x(1−x).
  for (int i = 0; i < steps; i += 37) {
    const double x = (i + 0.5) / steps;
    EXPECT_NEAR(shadow[i], x * (1 - x), 2e-3) << x;
  }
}

TEST(SimplexSpline, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  double worst_g = 0, worst_h = 0;
  for (int m = 5; m <= 8; ++m)  // n = 2..5 (C¹ at least)
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<Vec2> k = random_knots(rng, m);
      const Vec2 x(u(rng), u(rng));
      const SimplexSplineValue s = simplex_spline(k, x, 2);
      const double h = 1e-5;
      Vec2 g;
      Eigen::Matrix2d hess;
      for (int d = 0; d < 2; ++d) {
        const Vec2 e = h * Vec2::Unit(d);
        const SimplexSplineValue p = simplex_spline(k, x + e, 1), q = simplex_spline(k, x - e, 1);
        g[d] = (p.value - q.value) / (2 * h);
        hess.col(d) = (p.gradient - q.gradient) / (2 * h);
      }
      const double scale = 1 + s.gradient.norm();
      worst_g = std::max(worst_g, (g - s.gradient).norm() / scale);
      if (m >= 6) worst_h = std::max(worst_h, (hess - s.hessian).norm() / (1 + s.hessian.norm()));  // C² for n ≥ 3
    }
  EXPECT_LT(worst_g, 1e-6);
  EXPECT_LT(worst_h, 1e-5);
}

TEST(SimplexSpline, IntegralIsTheDmsNormalisation) {
  std::mt19937 rng(9);
  for (int m = 3; m <= 8; ++m) {
    const std::vector<Vec2> k = random_knots(rng, m);
    Vec2 lo = k[0], hi = k[0];
    for (const Vec2& p : k) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const int steps = 300;
    const Vec2 d = (hi - lo) / steps;
    double sum = 0;
    for (int i = 0; i < steps; ++i)
      for (int j = 0; j < steps; ++j) sum += simplex_spline(k, lo + Vec2((i + 0.5) * d.x(), (j + 0.5) * d.y())).value;
    sum *= d.x() * d.y();
    const int n = m - 3;
    const double expected = 1.0 / ((n + 1) * (n + 2));  // n!/(n+2)!
    EXPECT_NEAR(sum / expected, 1.0, m == 3 ? 2e-2 : 5e-3) << "n = " << n;
  }
}

TEST(SimplexSpline, IndependentOfKnotOrderAndOfW) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  double worst = 0;
  for (int m = 4; m <= 8; ++m)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<Vec2> k = random_knots(rng, m);
      const Vec2 x(u(rng), u(rng));
      const SimplexSplineValue a = simplex_spline(k, x, 2);
      std::array<int, 3> w{0, 1, 2};
      const SimplexSplineValue b = simplex_spline(k, x, 2, w);
      std::shuffle(k.begin(), k.end(), rng);
      const SimplexSplineValue c = simplex_spline(k, x, 2);
      const double scale = 1 + std::abs(a.value) + a.gradient.norm() + a.hessian.norm();
      for (const SimplexSplineValue* o : {&b, &c})
        worst = std::max({worst, std::abs(o->value - a.value) / scale, (o->gradient - a.gradient).norm() / scale,
                          (o->hessian - a.hessian).norm() / scale});
    }
  EXPECT_LT(worst, 1e-11);
}

TEST(SimplexSpline, RejectsBadArguments) {
  const std::vector<Vec2> k{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  EXPECT_THROW(simplex_spline({{0, 0}, {1, 0}}, Vec2(0, 0)), InvalidInput);
  EXPECT_THROW(simplex_spline(k, Vec2(0, 0), 3), InvalidInput);
  EXPECT_THROW(simplex_spline(k, Vec2(0, 0), 0, {0, 1, 9}), InvalidInput);
  const std::vector<Vec2> line{{0, 0}, {1, 0}, {2, 0}, {0, 1}};
  EXPECT_THROW(simplex_spline(line, Vec2(0, 0), 0, {0, 1, 2}), InvalidInput);
}

}  // namespace
}  // namespace msp
