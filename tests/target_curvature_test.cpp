// Target curvatures: Gauss-Bonnet as assembled, the uniform flat metric's boundary rule,
// admissibility errors; boundary loops of an intrinsic triangulation.
#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/metric/target_curvature.h"
#include "msp/core/errors.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;
double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

//! Planar annulus: inner radius a, outer radius b.
TriangleMesh annulus(int n, int m, double a, double b) {
  TriangleMesh mesh;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double r = a + (b - a) * j / m, t = 2 * pi * i / n;
      mesh.points.emplace_back(r * std::cos(t), r * std::sin(t), 0);
    }
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int p = j * n + i, q = j * n + (i + 1) % n;
      mesh.triangles.push_back({p, q, q + n});
      mesh.triangles.push_back({p, q + n, p + n});
    }
  return mesh;
}

TEST(BoundaryLoops, DiskAndAnnulus) {
  const auto disk = IntrinsicTriangulation::from_mesh(test::make_disk(3, 10));
  const auto loops = boundary_loops(disk);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].vertices.size(), 10u);
  for (std::size_t k = 0; k < loops[0].halfedges.size(); ++k)
    EXPECT_EQ(disk.head(loops[0].halfedges[k]), disk.tail(loops[0].halfedges[(k + 1) % 10]));
  EXPECT_NEAR(loop_length(disk, loops[0]), 10 * 2 * std::sin(pi / 10), 1e-12);
  EXPECT_EQ(boundary_loops(IntrinsicTriangulation::from_mesh(annulus(12, 3, 1, 2))).size(), 2u);
}

TEST(TargetCurvature, GaussBonnetHoldsAsAssembled) {
  const auto g2 = IntrinsicTriangulation::from_mesh(test::make_genus_surface(2));
  EXPECT_NEAR(sum(single_cone_targets(g2, 3)), -4 * pi, 1e-14);
  const auto disk = IntrinsicTriangulation::from_mesh(test::make_disk(3, 10));
  EXPECT_NEAR(sum(uniform_boundary_targets(disk)), 2 * pi, 1e-13);
  EXPECT_NO_THROW(check_targets(disk, uniform_boundary_targets(disk), "test"));
}

TEST(TargetCurvature, CircleTargetsShareEachLoopsCurvatureByLength) {
  const auto tri = IntrinsicTriangulation::from_mesh(annulus(16, 4, 1, 3));
  const auto loops = boundary_loops(tri);
  const auto m = default_circle_multiplicities(tri, loops);
  // The outer (longer) loop takes chi + (b - 1) = 1, the inner one -1.
  for (std::size_t k = 0; k < loops.size(); ++k)
    EXPECT_EQ(m[k], loop_length(tri, loops[k]) > 10 ? 1 : -1);
  const auto target = circle_boundary_targets(tri, loops, m);
  EXPECT_NEAR(sum(target), 0.0, 1e-13);
  // A regular polygon's vertices all get 2π m / n.
  for (std::size_t k = 0; k < loops.size(); ++k)
    for (int v : loops[k].vertices) EXPECT_NEAR(target[static_cast<std::size_t>(v)], 2 * pi * m[k] / 16, 1e-13);
  // And for the planar annulus these are exactly its turning angles: K = target already.
  const auto k = tri.curvatures();
  for (int v = 0; v < tri.n_vertices(); ++v) EXPECT_NEAR(k[static_cast<std::size_t>(v)], target[static_cast<std::size_t>(v)], 1e-12);
}

TEST(TargetCurvature, InadmissibleTargetsNameTheProblem) {
  const auto tri = IntrinsicTriangulation::from_mesh(test::make_torus(8, 6));
  std::vector<double> k(static_cast<std::size_t>(tri.n_vertices()), 0.0);
  k[4] = 0.5;
  try {
    check_targets(tri, k, "cones.txt");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cones.txt: the target curvatures sum to 0.5"), std::string::npos) << e.what();
  }
  k[4] = 2 * pi;
  k[5] = -2 * pi;
  try {
    check_targets(tri, k, "cones.txt");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not positive"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cone_targets(tri, {{1000, 1.0}}), InvalidInput);
}

}  // namespace
}  // namespace msp
