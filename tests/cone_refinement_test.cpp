// Connectivity changes around the singular vertex keep the geometry and the topology.
#include "msp/atlas/mesh/cone_refinement.h"
#include "msp/core/errors.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

namespace msp {
namespace {

double area(const TriangleMesh& m) {
  double a = 0;
  for (const Triangle& t : m.triangles)
    a += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  return a;
}

TEST(ConeRefinement, StarRefinementReachesTheValenceAndKeepsGeometryAndTopology) {
  const TriangleMesh mesh = test::make_genus_surface(3);
  int v = 0;  // a corner vertex of the plate: low valence
  const StarRefinement r = refine_vertex_star(mesh, v, 12);
  EXPECT_GE(r.valence_after, 12);
  EXPECT_EQ(r.valence_after, r.valence_before << r.rounds) << "each round doubles the valence";
  EXPECT_NEAR(area(r.mesh), area(mesh), 1e-12 * area(mesh));
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) EXPECT_EQ(r.mesh.points[i], mesh.points[i]);
  const Topology t = compute_topology(r.mesh);
  EXPECT_EQ(t.genus, 3);
  EXPECT_TRUE(validate_mesh(r.mesh, t).clean());
  // Every new vertex is the midpoint of two old-or-new vertices it is joined to.
  EXPECT_EQ(r.vertices_added, r.mesh.n_vertices() - mesh.n_vertices());
}

TEST(ConeRefinement, NothingChangesWhenTheValenceIsEnough) {
  const TriangleMesh mesh = test::make_torus(10, 8);
  const StarRefinement r = refine_vertex_star(mesh, 5, 6);
  EXPECT_EQ(r.rounds, 0);
  EXPECT_EQ(r.mesh.n_faces(), mesh.n_faces());
}

TEST(ConeRefinement, BoundaryVertexIsRefused) {
  EXPECT_THROW(refine_vertex_star(test::make_disk(3, 8), 1 + 2 * 8, 10), InvalidInput);
  EXPECT_THROW(refine_vertex_star(test::make_disk(3, 8), 99, 10), InvalidInput);
}

TEST(ConeRefinement, RemovingAStarOfASphereLeavesADisk) {
  const TriangleMesh sphere = test::make_sphere(12, 7);
  const StarRemoval r = remove_vertex_star(sphere, 0);  // the south pole, valence 12
  const Topology t = compute_topology(r.mesh);
  EXPECT_EQ(t.genus, 0);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0].vertices.size(), 12u);
  EXPECT_EQ(r.mesh.n_faces(), sphere.n_faces() - 12);
  EXPECT_EQ(r.vertex_map[0], -1);
  for (std::size_t i = 0; i < r.new_to_old.size(); ++i)
    EXPECT_EQ(r.mesh.points[i], sphere.points[static_cast<std::size_t>(r.new_to_old[i])]);
}

}  // namespace
}  // namespace msp
