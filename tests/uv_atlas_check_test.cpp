// Tests of check_uv_atlas on layouts whose transitions are known exactly: a grid torus cut along
// its two generators (translations), the same with one half of it moved by a rotation by π/2, a
// similarity and a shear (the zigzag seam between the halves then is a rotation, a similarity
// and a determined affine map), a layout with one seam vertex moved by 1e-4 (caught, the seam
// named), a folded vertex (flipped and overlapping triangles) and a strip wound more than once
// around a circle (overlaps without any flip).
#include "msp/atlas/charts/uv_atlas_check.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <numbers>

#include "msp/core/errors.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double pi = std::numbers::pi;

struct GridLayout {
  TriangleMesh mesh;
  std::vector<Vec2> uv;  //!< 3 per face
};

//! An n × m grid on a torus of revolution; quad (i, j) is split into (00, 10, 11), (00, 11, 01)
//! and its corners get uv(i, j, unwrapped corner (i + di, j + dj)) — indices not reduced mod n, m.
GridLayout grid_torus(int n, int m, const std::function<Vec2(int, int, const Vec2&)>& uv) {
  GridLayout g;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * pi * i / n, b = 2 * pi * j / m;
      g.mesh.points.emplace_back((2 + 0.7 * std::cos(b)) * std::cos(a), (2 + 0.7 * std::cos(b)) * std::sin(a),
                                 0.7 * std::sin(b));
    }
  auto id = [&](int i, int j) { return (j % m) * n + (i % n); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const std::array<std::array<int, 2>, 6> corners{{{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}};
      for (int t = 0; t < 2; ++t) {
        Triangle tri;
        for (int k = 0; k < 3; ++k) {
          const auto [di, dj] = corners[static_cast<std::size_t>(3 * t + k)];
          tri[static_cast<std::size_t>(k)] = id(i + di, j + dj);
          g.uv.push_back(uv(i, j, Vec2(i + di, j + dj)));
        }
        g.mesh.triangles.push_back(tri);
      }
    }
  return g;
}

Eigen::Matrix3d affine(const Eigen::Matrix2d& a, const Vec2& c) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = a;
  m.topRightCorner<2, 1>() = c;
  return m;
}

TEST(UvAtlasCheck, GridTorusSeamsAreTheTwoTranslations) {
  const int n = 12, m = 8;
  const GridLayout g = grid_torus(n, m, [](int, int, const Vec2& p) { return Vec2(0.25 * p.x(), 0.5 * p.y()); });
  const UvAtlasCheck r = check_uv_atlas(g.mesh, g.uv);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.charts, 1);
  ASSERT_EQ(r.seams.size(), 2u);
  EXPECT_EQ(r.seam_edges, n + m);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.class_counts[0], 2);
  EXPECT_EQ(r.transition_group, "translation");
  for (const UvSeam& s : r.seams) {
    EXPECT_EQ(s.kind, SeamClass::translation);
    const Vec2 b = s.fits[0].matrix.topRightCorner<2, 1>();
    // The generators: (n/4, 0) across the seam along the tube, (0, m/2) across the other.
    const Vec2 expected = s.edges.size() == static_cast<std::size_t>(m) ? Vec2(n * 0.25, 0) : Vec2(0, m * 0.5);
    EXPECT_LT((b.cwiseAbs() - expected).norm(), 1e-14) << b.transpose();
    EXPECT_FALSE(s.fits[static_cast<int>(SeamClass::affine)].determined);  // straight seams
  }
  EXPECT_EQ(r.interior_vertices, n * m);
  EXPECT_TRUE(r.singular_vertices.empty());
  EXPECT_LT(r.max_cocycle_residual, 1e-15);
  EXPECT_EQ(r.flipped_triangles, 0);
  EXPECT_EQ(r.overlapping_pairs, 0);
}

//! The grid torus with the quads i ≥ n/2 + (j mod 2) moved by x ↦ A x + c: two charts and a
//! zigzag seam between them whose transition is exactly [A c] (or its inverse).
GridLayout two_chart_torus(int n, int m, const Eigen::Matrix2d& a, const Vec2& c) {
  return grid_torus(n, m, [=](int i, int j, const Vec2& p) { return i >= n / 2 + j % 2 ? Vec2(a * p + c) : p; });
}

void expect_zigzag(const UvAtlasCheck& r, const Eigen::Matrix2d& a, const Vec2& c, SeamClass expected) {
  const UvSeam* zigzag = nullptr;
  for (const UvSeam& s : r.seams)
    if (s.chart_a != s.chart_b) {
      if (s.fits[static_cast<int>(SeamClass::affine)].determined) zigzag = &s;
    }
  ASSERT_NE(zigzag, nullptr);
  EXPECT_EQ(zigzag->kind, expected);
  const Eigen::Matrix3d truth = zigzag->chart_a == 0 ? affine(a, c) : Eigen::Matrix3d(affine(a, c).inverse());
  const int used = static_cast<int>(expected);
  EXPECT_LT((zigzag->fits[static_cast<std::size_t>(used)].matrix - truth).cwiseAbs().maxCoeff(), 1e-12);
  for (int k = 0; k < used; ++k) EXPECT_GT(zigzag->fits[static_cast<std::size_t>(k)].residual, 1e-3) << k;
}

TEST(UvAtlasCheck, QuarterTurnSimilarityAndShearSeams) {
  // m odd: rows m − 1 and 0 have the same offset, so the zigzag meets the seam across the tube
  // in a vertical edge (with m even it would leave a one-edge seam there, whose two points fit
  // a translation as well as the shear: see "Not guaranteed" in uv_atlas_check.h).
  const int n = 10, m = 7;
  Eigen::Matrix2d quarter, similarity, shear;
  quarter << 0, -1, 1, 0;
  similarity << 1.5, -0.8, 0.8, 1.5;
  shear << 1, 0.5, 0, 1;
  const Vec2 c(30, -7);
  const std::array<std::pair<Eigen::Matrix2d, SeamClass>, 3> cases{
      {{quarter, SeamClass::rotation}, {similarity, SeamClass::similarity}, {shear, SeamClass::affine}}};
  for (const auto& [a, expected] : cases) {
    const GridLayout g = two_chart_torus(n, m, a, c);
    const UvAtlasCheck r = check_uv_atlas(g.mesh, g.uv);
    EXPECT_EQ(r.charts, 2);
    expect_zigzag(r, a, c, expected);
    EXPECT_TRUE(r.cocycle_failures.empty());
    EXPECT_TRUE(r.singular_vertices.empty()) << r.singular_vertices.size();
    EXPECT_LT(r.max_cocycle_residual, 1e-13);
    EXPECT_EQ(r.flipped_triangles, 0);
    EXPECT_EQ(r.overlapping_pairs, 0);
    EXPECT_EQ(r.ok, expected != SeamClass::projective) << r.message;
    // Requiring a more special class than the zigzag's fails and names a seam.
    UvAtlasCheckOptions strict;
    strict.required = SeamClass::translation;
    const UvAtlasCheck s = check_uv_atlas(g.mesh, g.uv, strict);
    EXPECT_FALSE(s.ok);
    EXPECT_NE(s.message.find("seam "), std::string::npos) << s.message;
  }
  // The quarter turn is k = 1 one way and k = 3 the other.
  const UvAtlasCheck r = check_uv_atlas(two_chart_torus(n, m, quarter, c).mesh, two_chart_torus(n, m, quarter, c).uv);
  int rotations = 0;
  for (const UvSeam& s : r.seams) {
    if (s.kind != SeamClass::rotation) continue;
    ++rotations;
    EXPECT_EQ(s.quarter_turns, s.chart_a == 0 ? 1 : 3);
  }
  EXPECT_EQ(rotations, 2);  // the zigzag and the seam where the moved half meets u = 0
}

TEST(UvAtlasCheck, PerturbedSeamVertexIsCaughtAndNamed) {
  const int n = 12, m = 8;
  // Vertex (0, 3) on the seam along the tube, its copy at u = 0 moved along the seam by 1e-4.
  const GridLayout g =
      grid_torus(n, m, [&](int, int, const Vec2& p) { return p == Vec2(0, 3) ? Vec2(0, 3 + 1e-4) : p; });
  const UvAtlasCheck r = check_uv_atlas(g.mesh, g.uv);
  EXPECT_FALSE(r.ok);
  int broken = -1;
  for (std::size_t i = 0; i < r.seams.size(); ++i)
    if (r.seams[i].kind == SeamClass::none) broken = static_cast<int>(i);
  ASSERT_GE(broken, 0);
  const UvSeam& s = r.seams[static_cast<std::size_t>(broken)];
  EXPECT_EQ(s.edges.size(), static_cast<std::size_t>(m));
  // Every class misses by about the perturbation (relative to the diagonal √(12² + 8²)).
  for (const SeamFit& f : s.fits) EXPECT_GT(f.residual, 1e-6);
  EXPECT_LT(s.fits[0].residual, 1e-4 / std::hypot(12.0, 8.0) + 1e-12);
  EXPECT_NE(r.message.find("seam " + std::to_string(broken) + " "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("is none"), std::string::npos) << r.message;
  // The other seam is untouched.
  EXPECT_EQ(r.seams[static_cast<std::size_t>(1 - broken)].kind, SeamClass::translation);
}

TEST(UvAtlasCheck, FoldedVertexGivesFlippedAndOverlappingTriangles) {
  const int n = 12, m = 8;
  const GridLayout g = grid_torus(n, m, [&](int, int, const Vec2& p) {
    return p == Vec2(5, 4) ? Vec2(6.6, 4.2) : p;  // past its neighbour (6, 4)
  });
  const UvAtlasCheck r = check_uv_atlas(g.mesh, g.uv);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.flipped_triangles, 0);
  EXPECT_GT(r.overlapping_pairs, 0);
  for (int f : r.flipped) {
    const Triangle& t = g.mesh.triangles[static_cast<std::size_t>(f)];
    EXPECT_TRUE(t[0] == 4 * n + 5 || t[1] == 4 * n + 5 || t[2] == 4 * n + 5) << f;
  }
  EXPECT_NE(r.message.find("flipped"), std::string::npos);
  EXPECT_NE(r.message.find("overlapping"), std::string::npos);
}

TEST(UvAtlasCheck, StripWoundPastACircleOverlapsWithoutFlips) {
  // A flat strip [0, 40] × [0, 1] mapped conformally-ish onto 1.2 turns of an annulus: one chart,
  // no seam, no flip, and the last 0.2 turn lies over the first.
  const int n = 80, m = 2;
  GridLayout g;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) g.mesh.points.emplace_back(40.0 * i / n, 1.0 * j / m, 0);
  auto uv = [&](int i, int j) {
    const double t = 2 * pi * 1.2 * i / n, radius = 7.0 - 1.0 * j / m;  // counter-clockwise
    return Vec2(radius * std::cos(t), radius * std::sin(t));
  };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      g.mesh.triangles.push_back({a, b, c});
      g.mesh.triangles.push_back({a, c, d});
      for (const auto& [x, y] : {std::pair{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j}, {i + 1, j + 1}, {i, j + 1}})
        g.uv.push_back(uv(x, y));
    }
  const UvAtlasCheck r = check_uv_atlas(g.mesh, g.uv);
  EXPECT_EQ(r.charts, 1);
  EXPECT_TRUE(r.seams.empty());
  EXPECT_EQ(r.boundary_edges, 2 * (n + m));
  EXPECT_EQ(r.flipped_triangles, 0);
  // 0.2 turn of 80 · 1/1.2 columns per turn lies over the start: 13.3 columns of 2 × 2 faces.
  EXPECT_GT(r.overlapping_pairs, 2 * 13);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.min_area_ratio, 0.5);
}

TEST(UvAtlasCheck, BadInputIsRefused) {
  GridLayout g = grid_torus(4, 4, [](int, int, const Vec2& p) { return p; });
  std::vector<Vec2> short_uv(g.uv.begin(), g.uv.end() - 1);
  EXPECT_THROW(check_uv_atlas(g.mesh, short_uv), InvalidInput);
  std::vector<Vec2> nan_uv = g.uv;
  nan_uv[5].x() = std::nan("");
  EXPECT_THROW(check_uv_atlas(g.mesh, nan_uv), InvalidInput);
  TriangleMesh bad = g.mesh;
  std::swap(bad.triangles[0][1], bad.triangles[0][2]);  // one face against its neighbours
  EXPECT_THROW(check_uv_atlas(bad, g.uv), InvalidInput);
  UvAtlasCheckOptions o;
  o.tolerance = -1;
  EXPECT_THROW(check_uv_atlas(g.mesh, g.uv, o), InvalidInput);
  EXPECT_EQ(seam_class_from_string("similarity"), SeamClass::similarity);
  EXPECT_THROW(seam_class_from_string("conformal"), InvalidInput);
}

}  // namespace
}  // namespace msp
