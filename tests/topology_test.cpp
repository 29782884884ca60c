// Topology of generated meshes with known answers.
#include "msp/core/topology.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace msp {
namespace {

TEST(Topology, Torus) {
  const Topology t = compute_topology(test::make_torus(16, 9));
  EXPECT_EQ(t.stored_vertices, 144u);
  EXPECT_EQ(t.faces, 288u);
  EXPECT_EQ(t.edges, 432u);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 1);
  EXPECT_TRUE(t.manifold);
  EXPECT_TRUE(t.orientable);
  EXPECT_TRUE(t.boundary_loops.empty());
}

TEST(Topology, Sphere) {
  const Topology t = compute_topology(test::make_sphere(12, 7));
  EXPECT_EQ(t.euler_characteristic, 2);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.components.size(), 1u);
}

TEST(Topology, DiskBoundaryLoopHasItsVerticesAndLength) {
  const int segments = 20;
  const Topology t = compute_topology(test::make_disk(4, segments, 2.0));
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.genus, 0);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0].vertices.size(), static_cast<std::size_t>(segments));
  EXPECT_NEAR(t.boundary_loops[0].length, segments * 2 * 2.0 * std::sin(M_PI / segments), 1e-12)
      << "perimeter of the regular polygon";
}

TEST(Topology, CylinderHasTwoBoundaryLoops) {
  const Topology t = compute_topology(test::make_cylinder(10, 4));
  EXPECT_EQ(t.boundary_loops.size(), 2u);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, HigherGenusSurfaces) {
  for (int g = 2; g <= 5; ++g) {
    const Topology t = compute_topology(test::make_genus_surface(g));
    EXPECT_EQ(t.euler_characteristic, 2 - 2 * g) << "genus " << g;
    EXPECT_EQ(t.genus, g);
    EXPECT_TRUE(t.manifold);
    EXPECT_TRUE(t.orientable);
  }
}

TEST(Topology, SeveralComponentsHaveNoOverallGenus) {
  TriangleMesh m = test::make_genus_surface(2);
  const TriangleMesh b = test::make_disk(2, 6);
  const int off = static_cast<int>(m.points.size());
  for (const Vec3& p : b.points) m.points.push_back(p + Vec3(0, 0, 5));
  for (const Triangle& t : b.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  const Topology t = compute_topology(m);
  ASSERT_EQ(t.components.size(), 2u);
  EXPECT_FALSE(t.genus.has_value());
  EXPECT_EQ(t.components[0].genus, 2);
  EXPECT_EQ(t.components[1].genus, 0);
  EXPECT_EQ(t.components[1].boundary_loops, 1u);
  EXPECT_EQ(t.components[0].faces + t.components[1].faces, t.faces);
  EXPECT_EQ(t.euler_characteristic, t.components[0].euler_characteristic + t.components[1].euler_characteristic);
}

TEST(Topology, UnreferencedVerticesBelongToNoComponent) {
  TriangleMesh m = test::make_sphere(6, 4);
  m.points.emplace_back(5, 5, 5);
  const Topology t = compute_topology(m);
  EXPECT_EQ(t.stored_vertices, t.used_vertices + 1);
  EXPECT_EQ(t.vertex_component.back(), -1);
  EXPECT_EQ(t.euler_characteristic, 2) << "chi counts used vertices only";
}

TEST(Topology, FlippedFacesGetAConsistentOrientationWithFewestFlips) {
  TriangleMesh m = test::make_torus(8, 6);
  for (int f : {1, 4, 17}) std::swap(m.triangles[f][1], m.triangles[f][2]);
  const Topology t = compute_topology(m);
  int flips = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) flips += t.face_orientation[f] < 0;
  EXPECT_EQ(flips, 3);
  EXPECT_LT(t.face_orientation[1], 0);
  EXPECT_LT(t.face_orientation[17], 0);
}

}  // namespace
}  // namespace msp
