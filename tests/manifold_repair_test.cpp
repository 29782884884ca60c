// Non-manifold vertices split into fans, non-manifold edges resolved by the pair rule.
#include "msp/core/manifold_repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"

#include <gtest/gtest.h>

namespace msp {
namespace {

bool manifold(const TriangleMesh& m) {
  const Topology t = compute_topology(m);
  return t.non_manifold_edges.empty() && t.non_manifold_vertices.empty();
}

//! Do faces f and g still share the edge a-b (by vertex index)?
bool share_edge(const TriangleMesh& m, int f, int g) {
  int common = 0;
  for (int v : m.triangles[static_cast<std::size_t>(f)])
    for (int w : m.triangles[static_cast<std::size_t>(g)]) common += v == w;
  return common == 2;
}

TEST(ManifoldRepair, BowTieVertexIsSplitIntoOneVertexPerFan) {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};  // two fans meeting at vertex 0
  ASSERT_EQ(compute_topology(m).non_manifold_vertices.count, 1u);
  const FanSplitResult r = split_non_manifold_vertices(m);
  EXPECT_EQ(r.vertices_split, 1u);
  EXPECT_EQ(r.vertices_added, 1u);
  ASSERT_EQ(m.n_vertices(), 6u);
  EXPECT_EQ(m.points[5], m.points[0]) << "the new vertex is a copy: nothing moves";
  EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 2})) << "the first fan in file order keeps the index";
  EXPECT_EQ(m.triangles[1], (Triangle{5, 3, 4}));
  EXPECT_TRUE(manifold(m));
  EXPECT_EQ(compute_topology(m).components.size(), 2u);
}

TEST(ManifoldRepair, ManifoldMeshIsLeftAlone) {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {2, 1, 3}};
  const TriangleMesh before = m;
  EXPECT_EQ(split_non_manifold_vertices(m).vertices_added, 0u);
  const EdgeDetachResult r = detach_non_manifold_edges(m);
  EXPECT_EQ(r.edges_resolved, 0u);
  EXPECT_EQ(m.triangles, before.triangles);
  EXPECT_EQ(m.points, before.points);
}

// A book of three pages on the edge a-b: page 1 (a, b, c1) up in the plane, page 2 the flat
// continuation below, page 3 a fin at 90°; all three consistently oriented against page 1.
TriangleMesh book(bool page2_consistent) {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  m.triangles = {{0, 1, 2}, page2_consistent ? Triangle{1, 0, 3} : Triangle{0, 1, 3}, {1, 0, 4}};
  return m;
}

TEST(ManifoldRepair, ThreeFacesOnAnEdgeKeepTheFlatConsistentPair) {
  TriangleMesh m = book(true);
  const EdgeDetachResult r = detach_non_manifold_edges(m);
  EXPECT_EQ(r.edges_resolved, 1u);
  EXPECT_EQ(r.faces_detached, 1u);
  EXPECT_EQ(r.faces_isolated, 0u);
  EXPECT_EQ(r.vertices_added, 2u) << "the fin gets its own copy of a and of b";
  EXPECT_TRUE(share_edge(m, 0, 1)) << "the flat pair stays joined";
  EXPECT_FALSE(share_edge(m, 0, 2));
  EXPECT_FALSE(share_edge(m, 1, 2));
  EXPECT_EQ(m.n_faces(), 3u) << "no face is removed";
  EXPECT_EQ(m.triangles[2], (Triangle{6, 5, 4})) << "new vertices appended: b -> 6, a -> 5";
  EXPECT_EQ(m.points[5], m.points[0]);
  EXPECT_EQ(m.points[6], m.points[1]);
  EXPECT_TRUE(manifold(m));
}

TEST(ManifoldRepair, ConsistentOrientationComesBeforeTheFlattestTurn) {
  // Page 2 is the flat continuation but traverses a-b the same way as page 1: the rule keeps
  // a consistently oriented pair instead, page 1 and the fin (the lowest indices of the two
  // 90° consistent pairs), and detaches page 2.
  TriangleMesh m = book(false);
  const EdgeDetachResult r = detach_non_manifold_edges(m);
  EXPECT_EQ(r.faces_detached, 1u);
  EXPECT_TRUE(share_edge(m, 0, 2));
  EXPECT_FALSE(share_edge(m, 0, 1));
  EXPECT_TRUE(manifold(m));
}

TEST(ManifoldRepair, FourFacesOnAnEdgeBecomeManifoldWithoutLosingAFace) {
  // Two sheets crossing along a-b.
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}, {0.5, 0, -1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {1, 0, 5}};
  ASSERT_EQ(compute_topology(m).non_manifold_edges.count, 1u);
  const EdgeDetachResult r = detach_non_manifold_edges(m);
  EXPECT_EQ(r.faces_detached, 2u);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_TRUE(manifold(m));
}

}  // namespace
}  // namespace msp
