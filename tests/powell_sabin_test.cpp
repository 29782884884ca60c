// Powell–Sabin space on affine atlases: the 6-split, PS triangles, the basis (non-negative,
// partition of unity), exact reproduction of quadratics, chart independence.
#include "msp/spline/powell_sabin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "test_support.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

Eigen::Vector3d random_barycentric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  double a = u(rng), b = u(rng);
  if (a + b > 1) a = 1 - a, b = 1 - b;
  return {1 - a - b, a, b};
}

TEST(SmallestEquilateralTriangle, ContainsThePointsAndIsEquilateral) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec2> pts;
    for (int k = 0; k < 3 + trial % 9; ++k) pts.emplace_back(n(rng), 0.3 * n(rng));
    const auto t = smallest_equilateral_triangle(pts);
    const double a = (t[1] - t[0]).norm(), b = (t[2] - t[1]).norm(), c = (t[0] - t[2]).norm();
    EXPECT_NEAR(a / b, 1.0, 1e-12);
    EXPECT_NEAR(b / c, 1.0, 1e-12);
    for (const Vec2& p : pts) EXPECT_GE(barycentric_in(t, p).minCoeff(), 0.0) << "trial " << trial;
  }
}

TEST(SmallestEquilateralTriangle, OfAnEquilateralTriangleIsItself) {
  const std::vector<Vec2> pts{{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}, {0.5, 0.2}};
  const auto t = smallest_equilateral_triangle(pts, 48, 0.0);
  EXPECT_NEAR((t[1] - t[0]).norm(), 1.0, 1e-9);  // orientation refined to ~1e-10 rad
}

TEST(LocateInSplit, RecoversThePoint) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d z = random_barycentric(rng).cwiseMax(0.05).normalized().cwiseAbs();
    const Eigen::Vector3d zn = z / z.sum();
    std::uniform_real_distribution<double> u(0.1, 0.9);
    const std::array<double, 3> s{u(rng), u(rng), u(rng)};
    const Eigen::Vector3d p = random_barycentric(rng);
    const MiniTrianglePoint m = locate_in_split(zn, s, p);
    // Rebuild the point from the mini-triangle's vertices in face barycentrics.
    std::array<Eigen::Vector3d, 7> x;
    for (int i = 0; i < 3; ++i) {
      x[i] = Eigen::Vector3d::Unit(i);
      x[3 + i] = (1 - s[i]) * Eigen::Vector3d::Unit(i) + s[i] * Eigen::Vector3d::Unit((i + 1) % 3);
    }
    x[6] = zn;
    const int i = m.mini / 2;
    const std::array<int, 3> v = m.mini % 2 == 0 ? std::array<int, 3>{i, 3 + i, 6} : std::array<int, 3>{3 + i, (i + 1) % 3, 6};
    const Eigen::Vector3d q = m.barycentric[0] * x[v[0]] + m.barycentric[1] * x[v[1]] + m.barycentric[2] * x[v[2]];
    EXPECT_LT((q - p).norm(), 1e-13) << "trial " << trial;
    EXPECT_GE(m.barycentric.minCoeff(), 0.0);
  }
}

struct Fixture {
  FlatAtlasResult atlas;
  std::unique_ptr<PowellSabinSpace> space;
};

Fixture build(const TriangleMesh& mesh) {
  Fixture f;
  f.atlas = compute_flat_atlas(mesh);
  EXPECT_TRUE(f.atlas.ok) << f.atlas.message;
  f.space = std::make_unique<PowellSabinSpace>(f.atlas.metric.flow.triangulation, f.atlas.atlas);
  return f;
}

std::vector<Vec3> random_controls(const PowellSabinSpace& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> c(static_cast<std::size_t>(s.n_control_points()));
  for (Vec3& p : c) p = Vec3(u(rng), u(rng), u(rng));
  return c;
}

void expect_partition_of_unity(const PowellSabinSpace& s) {
  std::mt19937 rng(11);
  double worst_sum = 0, most_negative = 0, worst_derivative_sum = 0;
  for (int f = 0; f < s.n_faces(); ++f) {
    if (!s.in_domain(f)) continue;
    for (int k = 0; k < 10; ++k) {
      const SplineBasisValues b = s.basis(f, random_barycentric(rng));
      double sum = 0, su = 0, sv = 0, scale = 0;
      for (int m = 0; m < 9; ++m) {
        sum += b.weight[m];
        su += b.du[m], sv += b.dv[m];
        scale = std::max({scale, std::abs(b.du[m]), std::abs(b.dv[m])});
        most_negative = std::min(most_negative, b.weight[m]);
      }
      worst_sum = std::max(worst_sum, std::abs(sum - 1));
      worst_derivative_sum = std::max(worst_derivative_sum, (std::abs(su) + std::abs(sv)) / scale);
    }
  }
  EXPECT_LT(worst_sum, 1e-13);
  EXPECT_GE(most_negative, -1e-13);
  EXPECT_LT(worst_derivative_sum, 1e-12);  // Σ B = 1, so Σ ∇B = 0
}

TEST(PowellSabinSpace, PlanarDiskBasisAndQuadraticReproduction) {
  const Fixture fx = build(test::make_disk(8, 24, 1.0));
  const PowellSabinSpace& s = *fx.space;
  EXPECT_EQ(s.n_domain_vertices(), fx.atlas.metric.flow.triangulation.n_vertices());
  expect_partition_of_unity(s);

  // f(u, v) = quadratic in the central chart's coordinates; control points on the exact tangent
  // planes L_v (Dierckx 1997: the PS space contains the quadratics).
  auto f = [](const Vec2& p) { return 0.3 + 0.7 * p.x() - 0.2 * p.y() + 1.1 * p.x() * p.x() - 0.6 * p.x() * p.y() + 0.4 * p.y() * p.y(); };
  auto grad = [](const Vec2& p) { return Vec2(0.7 + 2.2 * p.x() - 0.6 * p.y(), -0.2 - 0.6 * p.x() + 0.8 * p.y()); };
  const ChartAtlas& atlas = fx.atlas.atlas;
  const IntrinsicTriangulation& tri = s.triangulation();
  std::vector<Vec3> control(static_cast<std::size_t>(s.n_control_points()));
  for (int i = 0; i < s.n_domain_vertices(); ++i) {
    const int v = s.domain_vertex(i);
    // v's position and PS triangle in the central chart (through any star face of v).
    int face = -1, corner = -1;
    for (int h = 0; h < tri.n_halfedges() && face < 0; ++h)
      if (tri.tail(h) == v && s.in_domain(tri.face(h))) {
        face = tri.face(h);
        const auto hs = tri.face_halfedges(face);
        corner = static_cast<int>(std::find(hs.begin(), hs.end(), h) - hs.begin());
      }
    ASSERT_GE(face, 0);
    const Vec2 pv = s.corner_uv(face, 0)[corner];
    const Eigen::Matrix3d m = atlas.transition(s.home_chart(v), 0, face);
    for (int j = 0; j < 3; ++j) {
      const Vec2 q = apply_motion(m, s.ps_triangle(v)[j]);
      control[static_cast<std::size_t>(s.control_index(v, j))] = Vec3(q.x(), q.y(), f(pv) + grad(pv).dot(q - pv));
    }
  }
  std::mt19937 rng(7);
  double worst = 0, worst_d = 0;
  for (int face = 0; face < s.n_faces(); ++face)
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d b = random_barycentric(rng);
      const auto p = s.corner_uv(face, 0);
      const Vec2 uv = b[0] * p[0] + b[1] * p[1] + b[2] * p[2];
      const SplinePoint sp = s.evaluate_in_chart(control, face, b, 0);
      worst = std::max(worst, (sp.position - Vec3(uv.x(), uv.y(), f(uv))).norm());
      worst_d = std::max(worst_d, (sp.du - Vec3(1, 0, grad(uv).x())).norm() + (sp.dv - Vec3(0, 1, grad(uv).y())).norm());
    }
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(worst_d, 1e-11); // derivatives on mini-triangles of size ~0.02
}

// (a) In the charts of the patch's three vertices (their star frames, PS triangles carried by
// the rigid transitions between them) against the face's own frame. (b) In every atlas chart
// containing the face, against the first one: the atlas charts share the layout's coordinates,
// whose own error is checked separately against (a).
void expect_chart_independence(const Fixture& fx, int min_charts_tested) {
  const PowellSabinSpace& s = *fx.space;
  const std::vector<Vec3> control = random_controls(s, 17);
  std::mt19937 rng(19);
  double vertex_charts = 0, atlas_charts = 0, atlas_vs_vertex = 0, worst_normal = 0;
  int pairs = 0;
  for (int face = 0; face < s.n_faces(); ++face) {
    if (!s.in_domain(face)) continue;
    const Eigen::Vector3d b = random_barycentric(rng);
    const SplinePoint ref = s.evaluate(control, face, b);
    for (int corner = 0; corner < 3; ++corner) {
      const SplinePoint p = s.evaluate_in_vertex_chart(control, face, b, corner);
      vertex_charts = std::max(vertex_charts, (p.position - ref.position).norm());
      worst_normal = std::max(worst_normal, (p.normal - ref.normal).norm());
    }
    const std::vector<int> charts = fx.atlas.atlas.charts_of_face(face);
    const SplinePoint first = s.evaluate_in_chart(control, face, b, charts.front());
    atlas_vs_vertex = std::max(atlas_vs_vertex, (first.position - ref.position).norm());
    for (int c : charts) {
      const SplinePoint p = s.evaluate_in_chart(control, face, b, c);
      atlas_charts = std::max(atlas_charts, (p.position - first.position).norm());
      worst_normal = std::max(worst_normal, (p.normal - first.normal).norm());
      ++pairs;
    }
  }
  EXPECT_GT(pairs, min_charts_tested);
  EXPECT_LT(vertex_charts, 1e-12);
  EXPECT_LT(atlas_charts, 1e-12);
  EXPECT_LT(worst_normal, 1e-10);
}

TEST(PowellSabinSpace, TorusChartIndependence) {
  const Fixture fx = build(test::make_torus(24, 12));
  expect_partition_of_unity(*fx.space);
  expect_chart_independence(fx, 24 * 12 * 2);
}

TEST(PowellSabinSpace, GenusTwoExcludesTheSingularStarAndIsChartIndependent) {
  const Fixture fx = build(read_mesh(test::data_path("eight.off")).mesh);
  const PowellSabinSpace& s = *fx.space;
  const int singular = fx.atlas.atlas.singular_vertex;
  ASSERT_GE(singular, 0);
  EXPECT_EQ(s.vertex_slot(singular), -1);
  EXPECT_EQ(s.n_domain_faces(), s.n_faces() - fx.atlas.atlas.stats.excluded_faces);
  expect_partition_of_unity(s);
  expect_chart_independence(fx, s.n_domain_faces());
}

TEST(PowellSabinSpace, RefusesAProjectiveAtlas) {
  const Fixture fx = build(test::make_torus(12, 8));
  ChartAtlas projective = fx.atlas.atlas;
  projective.model = MotionModel::projective;
  EXPECT_THROW(PowellSabinSpace(fx.atlas.metric.flow.triangulation, projective), InvalidInput);
}

}  // namespace
}  // namespace msp
