// Holes closed by Liepa's triangulate-refine-fair patch (core/hole_filling.h).
#include "msp/core/hole_filling.h"
#include "msp/core/errors.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace msp {
namespace {

//! An n x n grid of unit squares in the plane z = 0, two triangles each, consistently oriented.
TriangleMesh grid(int n) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.points.emplace_back(i, j, 0);
  auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

//! Remove the faces whose centroid lies in the box [x0, x1] x [y0, y1].
void cut(TriangleMesh& m, double x0, double x1, double y0, double y1) {
  std::erase_if(m.triangles, [&](const Triangle& t) {
    const Vec3 c = (m.points[t[0]] + m.points[t[1]] + m.points[t[2]]) / 3.0;
    return c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1;
  });
}

//! Manifold, consistently oriented, no degenerate face (the vertices the cut left unused aside).
bool sound(const TriangleMesh& m) {
  const ValidationReport v = validate_mesh(m, compute_topology(m));
  for (const std::string& line : v.messages("patched")) std::printf("%s\n", line.c_str());
  return !v.has_errors() && v.inconsistent_edges.empty() && v.duplicate_vertices.empty();
}

double area(const TriangleMesh& m) {
  double a = 0;
  for (const Triangle& t : m.triangles)
    a += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  return a;
}

TEST(HoleFilling, SquareHoleOfFourEdgesIsClosedFlat) {
  TriangleMesh m = grid(4);
  cut(m, 1, 2, 1, 2);  // one square: a hole of 4 edges
  ASSERT_EQ(compute_topology(m).boundary_loops.size(), 2u);
  HoleFillingOptions o;
  o.max_edges = 4;
  const HoleFillingResult r = fill_holes(m, o);
  EXPECT_EQ(r.holes_filled, 1u);
  EXPECT_EQ(r.holes_left, 1u) << "the outer boundary has 16 edges";
  EXPECT_EQ(r.faces_added, 2u);
  EXPECT_DOUBLE_EQ(r.added_area, 1.0);
  const Topology t = compute_topology(m);
  EXPECT_EQ(t.boundary_loops.size(), 1u) << "one boundary fewer";
  EXPECT_TRUE(validate_mesh(m, t).clean()) << "manifold and consistently oriented";
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_DOUBLE_EQ(area(m), 16.0);
  for (const Vec3& p : m.points) EXPECT_EQ(p.z(), 0.0) << "a planar hole gets a planar patch";
}

TEST(HoleFilling, LargerPlanarHoleIsRefinedAndStaysPlanar) {
  TriangleMesh m = grid(8);
  cut(m, 1, 7, 1, 7);  // 6 x 6 squares: a hole of 24 edges
  const std::size_t before = m.n_vertices();
  HoleFillingOptions o;
  o.max_edges = 24;
  const HoleFillingResult r = fill_holes(m, o);
  EXPECT_EQ(r.holes_filled, 1u);
  EXPECT_GT(r.vertices_added, 0u) << "Liepa's density rule inserts vertices in a large hole";
  EXPECT_EQ(m.n_vertices(), before + r.vertices_added);
  EXPECT_NEAR(r.added_area, 36.0, 1e-9);
  const Topology t = compute_topology(m);
  EXPECT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_TRUE(sound(m));
  for (std::size_t v = before; v < m.n_vertices(); ++v) {
    EXPECT_NEAR(m.points[v].z(), 0.0, 1e-12);
    EXPECT_GT(m.points[v].x(), 1.0);  // inside the hole
    EXPECT_LT(m.points[v].x(), 7.0);
  }
}

TEST(HoleFilling, SphereWithARemovedStarIsClosedAgain) {
  TriangleMesh m = test::make_sphere(16, 10);
  // Remove the faces of the vertex nearest (1, 0, 0) and its neighbours' faces.
  int v = 0;
  for (std::size_t i = 0; i < m.n_vertices(); ++i)
    if ((m.points[i] - Vec3(1, 0, 0)).norm() < (m.points[static_cast<std::size_t>(v)] - Vec3(1, 0, 0)).norm()) v = static_cast<int>(i);
  std::erase_if(m.triangles, [&](const Triangle& t) { return (m.points[t[0]] - m.points[v]).norm() < 0.5 &&
                                                             (m.points[t[1]] - m.points[v]).norm() < 0.5 &&
                                                             (m.points[t[2]] - m.points[v]).norm() < 0.5; });
  const Topology open = compute_topology(m);
  ASSERT_EQ(open.boundary_loops.size(), 1u);
  HoleFillingOptions o;
  o.max_edges = 100;
  const HoleFillingResult r = fill_holes(m, o);
  EXPECT_EQ(r.holes_filled, 1u);
  const Topology t = compute_topology(m);
  EXPECT_EQ(t.boundary_loops.size(), 0u);
  EXPECT_EQ(t.genus, 0);
  EXPECT_TRUE(sound(m));
  for (std::size_t i = 0; i < m.n_vertices(); ++i) EXPECT_LE(m.points[i].norm(), 1.0 + 1e-12) << "the patch stays inside the hull";
}

TEST(HoleFilling, HolesAboveTheLimitAreLeftAndCounted) {
  TriangleMesh m = grid(4);
  cut(m, 1, 3, 1, 3);  // 8 edges
  const TriangleMesh before = m;
  HoleFillingOptions o;
  o.max_edges = 7;
  const HoleFillingResult r = fill_holes(m, o);
  EXPECT_EQ(r.holes_filled, 0u);
  EXPECT_EQ(r.holes_left, 2u);
  EXPECT_EQ(m.triangles, before.triangles);
  o.max_edges = -1;
  EXPECT_THROW(fill_holes(m, o), InvalidInput);
}

}  // namespace
}  // namespace msp
