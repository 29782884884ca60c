// The triangle → tensor Bézier conversion (spline/bezier_conversion.h): random patches of degree
// 1..5 agree with their tensor patches at random points to 1e-13 relative to the net's size, the
// collapsed edge is one point, and the boundary curves are the triangle's edges.
#include "msp/spline/bezier_conversion.h"

#include <gtest/gtest.h>

#include <random>

#include "msp/core/errors.h"

namespace msp {
namespace {

std::vector<Vec3> random_net(int d, std::mt19937& rng) {
  std::uniform_real_distribution<double> x(-1, 1);
  std::vector<Vec3> b(static_cast<std::size_t>((d + 1) * (d + 2) / 2));
  for (Vec3& p : b) p = Vec3(x(rng), x(rng), x(rng));
  return b;
}

TEST(BezierConversion, TensorPatchEqualsTrianglePatch) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int d = 1; d <= 5; ++d) {
    double worst = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<Vec3> b = random_net(d, rng);
      const TensorBezierPatch t = triangle_to_tensor_bezier(d, b);
      ASSERT_EQ(t.degree_u, d);
      ASSERT_EQ(t.degree_v, d);
      ASSERT_EQ(static_cast<int>(t.points.size()), (d + 1) * (d + 1));
      for (int s = 0; s < 500; ++s) {
        const double u = unit(rng), v = unit(rng);
        const Vec3 tri = evaluate_triangle_bezier(d, b, Eigen::Vector3d(1 - u, u * (1 - v), u * v));
        worst = std::max(worst, (t.evaluate(u, v) - tri).norm());
      }
      // u = 0 collapses to the corner b_{d00}: every control point of row 0 is that corner.
      for (int j = 0; j <= d; ++j) EXPECT_EQ(t.at(0, j), b[0]);
      // Corners: (1,0) = b_{0d0}, (1,1) = b_{00d}.
      EXPECT_LT((t.at(d, 0) - b[static_cast<std::size_t>(triangle_ordinate_index(d, 0, d, 0))]).norm(), 1e-15);
      EXPECT_LT((t.at(d, d) - b[static_cast<std::size_t>(triangle_ordinate_index(d, 0, 0, d))]).norm(), 1e-15);
    }
    EXPECT_LT(worst, 1e-13) << "degree " << d;  // the nets span [-1,1]^3 (diagonal 2√3)
  }
}

TEST(BezierConversion, QuadraticNetOrder) {
  // A planar quadratic: the net of the linear map λ ↦ λ1 e_x + λ2 e_y (midpoints exact).
  const Vec3 p0(0, 0, 0), p1(1, 0, 0), p2(0, 1, 0);
  const std::vector<Vec3> b = quadratic_net_ordinates({p0, p1, p2, (p0 + p1) / 2, (p1 + p2) / 2, (p2 + p0) / 2});
  const TensorBezierPatch t = triangle_to_tensor_bezier(2, b);
  for (double u : {0.1, 0.5, 0.9})
    for (double v : {0.0, 0.3, 1.0}) EXPECT_LT((t.evaluate(u, v) - Vec3(u * (1 - v), u * v, 0)).norm(), 1e-15);
}

TEST(BezierConversion, RejectsWrongSizes) {
  EXPECT_THROW(triangle_to_tensor_bezier(2, std::vector<Vec3>(5)), InvalidInput);
  EXPECT_THROW(triangle_to_tensor_bezier(0, std::vector<Vec3>(1)), InvalidInput);
  EXPECT_THROW(evaluate_triangle_bezier(3, std::vector<Vec3>(6), Eigen::Vector3d(1, 0, 0)), InvalidInput);
}

}  // namespace
}  // namespace msp
