// Degenerate faces (core/face_shape.h) removed by flips and collapses that keep the surface.
#include "msp/core/degenerate_repair.h"
#include "msp/core/face_shape.h"
#include "msp/core/topology.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace msp {
namespace {

double area(const TriangleMesh& m) {
  double a = 0;
  for (const Triangle& t : m.triangles)
    a += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  return a;
}

std::size_t degenerate_faces(const TriangleMesh& m) {
  std::size_t n = 0;
  for (const Triangle& t : m.triangles) n += face_is_degenerate(m.points[t[0]], m.points[t[1]], m.points[t[2]]);
  return n;
}

TEST(FaceShape, DegeneracyIsShapeNotSize) {
  const double s = std::sqrt(3.0) / 2;
  EXPECT_NEAR(face_altitude_ratio({0, 0, 0}, {1, 0, 0}, {0.5, s, 0}), s, 1e-15);
  // An equilateral triangle 1e-9 across, 1e6 away from the origin, is well shaped.
  const Vec3 o(1e6, 1e6, 1e6);
  EXPECT_FALSE(face_is_degenerate(o, o + Vec3(1e-9, 0, 0), o + Vec3(0.5e-9, s * 1e-9, 0)));
  EXPECT_TRUE(face_is_degenerate({0, 0, 0}, {2, 0, 0}, {1, 0, 0})) << "collinear corners: a cap";
  EXPECT_TRUE(face_is_degenerate({0, 0, 0}, {1, 0, 0}, {0, 0, 0})) << "coincident corners: a needle";
  EXPECT_TRUE(face_is_degenerate({1, 1, 1}, {1, 1, 1}, {1, 1, 1}));
  EXPECT_FALSE(face_is_degenerate({0, 0, 0}, {1, 0, 0}, {0.5, 1e-6, 0})) << "thin, but above the tolerance";
}

// A disk: a = (0,0), b = (2,0), c = (1,0) on a-b, d below, e above; the cap (a, b, c) lies
// between g = (b, a, d) and the two faces (c, b, e), (a, c, e).
TriangleMesh cap_mesh() {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, -1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {2, 1, 4}, {0, 2, 4}};
  return m;
}

TEST(DegenerateRepair, CapWithCollinearCornersIsFlippedAndNothingMoves) {
  TriangleMesh m = cap_mesh();
  const TriangleMesh before = m;
  ASSERT_EQ(degenerate_faces(m), 1u);
  const DegenerateRepairResult r = remove_degenerate_faces(m);
  EXPECT_EQ(r.flips, 1u);
  EXPECT_EQ(r.collapses, 0u);
  EXPECT_EQ(r.faces_removed, 0u);
  EXPECT_EQ(r.remaining, 0u);
  EXPECT_EQ(r.max_displacement, 0.0) << "c is on a-b: the flip moves no point of the surface";
  EXPECT_EQ(r.removed_area, 0.0);
  EXPECT_EQ(m.points, before.points);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_EQ(degenerate_faces(m), 0u);
  EXPECT_EQ(area(m), area(before)) << "the two new faces tile the old neighbour exactly";
  EXPECT_EQ(m.triangles[0], (Triangle{0, 3, 2}));
  EXPECT_EQ(m.triangles[1], (Triangle{3, 1, 2}));
  const Topology t = compute_topology(m);
  EXPECT_TRUE(t.manifold);
  EXPECT_TRUE(t.inconsistent_edges.empty());
  EXPECT_EQ(t.euler_characteristic, 1);
}

TEST(DegenerateRepair, CapOnTheBoundaryIsRemoved) {
  TriangleMesh m = cap_mesh();
  m.triangles.erase(m.triangles.begin() + 1);  // no face across a-b
  const DegenerateRepairResult r = remove_degenerate_faces(m);
  EXPECT_EQ(r.faces_removed, 1u);
  EXPECT_EQ(r.max_displacement, 0.0);
  EXPECT_EQ(m.n_faces(), 2u);
  EXPECT_EQ(degenerate_faces(m), 0u);
}

TEST(DegenerateRepair, NeedleIsCollapsed) {
  // Insert a vertex m a hair from p on an interior edge p-q of a disk and split the edge's
  // two faces: the two faces at p-m are needles.
  TriangleMesh mesh = test::make_disk(2, 8);
  const TriangleMesh original = mesh;
  const Topology t0 = compute_topology(mesh);
  int p = -1, q = -1;
  std::vector<int> on_edge;
  for (std::size_t f = 0; f < mesh.n_faces() && p < 0; ++f)
    for (std::size_t k = 0; k < 3 && p < 0; ++k) {
      const int a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
      std::vector<int> faces;
      for (std::size_t g = 0; g < mesh.n_faces(); ++g) {
        const Triangle& t = mesh.triangles[g];
        if ((t[0] == a || t[1] == a || t[2] == a) && (t[0] == b || t[1] == b || t[2] == b)) faces.push_back(static_cast<int>(g));
      }
      if (faces.size() == 2) p = a, q = b, on_edge = faces;
    }
  ASSERT_GE(p, 0);
  const Vec3 hair = 1e-12 * (mesh.points[q] - mesh.points[p]);
  const int mid = static_cast<int>(mesh.points.size());
  mesh.points.push_back(mesh.points[p] + hair);
  for (int f : on_edge) {
    Triangle t = mesh.triangles[f];
    Triangle u = t;
    for (int& v : t) if (v == q) v = mid;  // (p, mid, x)
    for (int& v : u) if (v == p) v = mid;  // (mid, q, x)
    mesh.triangles[f] = t;
    mesh.triangles.push_back(u);
  }
  ASSERT_EQ(degenerate_faces(mesh), 2u);
  const DegenerateRepairResult r = remove_degenerate_faces(mesh);
  EXPECT_EQ(r.collapses, 1u);
  EXPECT_EQ(r.flips, 0u);
  EXPECT_EQ(r.faces_removed, 2u);
  EXPECT_EQ(r.remaining, 0u);
  EXPECT_DOUBLE_EQ(r.max_displacement, hair.norm()) << "the collapsed vertex moves the length of the short edge";
  EXPECT_EQ(mesh.n_faces(), original.n_faces());
  EXPECT_EQ(degenerate_faces(mesh), 0u);
  const Topology t1 = compute_topology(mesh);
  EXPECT_EQ(t1.euler_characteristic, t0.euler_characteristic);
  EXPECT_TRUE(t1.manifold);
  EXPECT_NEAR(area(mesh), area(original), 1e-12);
}

TEST(DegenerateRepair, TinyWellShapedTrianglesStay) {
  // Every face 1e-8 across: small, not degenerate; the repair leaves them as they are.
  TriangleMesh m = test::make_sphere(12, 8, 1e-8);
  for (Vec3& p : m.points) p += Vec3(1e6, 0, 0);
  // and one tiny equilateral triangle on its own
  const double s = std::sqrt(3.0) / 2;
  const int b = static_cast<int>(m.points.size());
  m.points.push_back({5, 5, 5});
  m.points.push_back({5 + 1e-9, 5, 5});
  m.points.push_back({5 + 0.5e-9, 5 + s * 1e-9, 5});
  m.triangles.push_back({b, b + 1, b + 2});
  const TriangleMesh before = m;
  const DegenerateRepairResult r = remove_degenerate_faces(m);
  EXPECT_EQ(r.flips + r.collapses + r.faces_removed + r.remaining, 0u);
  EXPECT_EQ(m.triangles, before.triangles);
}

TEST(DegenerateRepair, RepeatedVertexIndicesAreDropped) {
  TriangleMesh m = cap_mesh();
  m.triangles.push_back({0, 0, 4});
  const DegenerateRepairResult r = remove_degenerate_faces(m);
  EXPECT_EQ(r.faces_removed, 1u);
  EXPECT_EQ(r.flips, 1u);
  EXPECT_EQ(m.n_faces(), 4u);
}

}  // namespace
}  // namespace msp
