// Repairs that keep the geometry: welding, isolated vertices, orientation.
#include "msp/core/errors.h"
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <random>

namespace msp {
namespace {

//! Every triangle with its own three corners, as an STL-like soup.
TriangleMesh explode(const TriangleMesh& m) {
  TriangleMesh s;
  for (const Triangle& t : m.triangles) {
    const int b = static_cast<int>(s.points.size());
    for (int v : t) s.points.push_back(m.points[v]);
    s.triangles.push_back({b, b + 1, b + 2});
  }
  return s;
}

TEST(Repair, ExactWeldRestoresTheSurface) {
  const TriangleMesh torus = test::make_torus(10, 6);
  const TriangleMesh soup = explode(torus);
  EXPECT_EQ(compute_topology(soup).components.size(), torus.n_faces());
  const RepairResult r = repair_mesh(soup);
  EXPECT_EQ(r.mesh.n_vertices(), torus.n_vertices());
  EXPECT_EQ(r.welded_vertices, soup.n_vertices() - torus.n_vertices());
  EXPECT_EQ(r.collapsed_faces_removed, 0u);
  EXPECT_EQ(compute_topology(r.mesh).genus, 1);
  for (std::size_t v = 0; v < soup.n_vertices(); ++v)
    EXPECT_EQ(r.mesh.points[static_cast<std::size_t>(r.vertex_map[v])], soup.points[v]) << "welding moves nothing";
}

TEST(Repair, WeldToleranceIsOptInAndMeasuredInModelUnits) {
  const TriangleMesh torus = test::make_torus(10, 6);
  TriangleMesh soup = explode(torus);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1e-7, 1e-7);
  for (Vec3& p : soup.points) p += Vec3(jitter(rng), jitter(rng), jitter(rng));
  EXPECT_EQ(repair_mesh(soup).welded_vertices, 0u) << "exact welding ignores near misses";
  RepairOptions wide;
  wide.weld_tolerance = 1e-5;
  const RepairResult r = repair_mesh(soup, wide);
  EXPECT_EQ(r.mesh.n_vertices(), torus.n_vertices());
  EXPECT_EQ(compute_topology(r.mesh).genus, 1);
}

TEST(Repair, WeldingThatCollapsesFacesSaysSo) {
  TriangleMesh m = test::make_disk(2, 8);
  m.points[1] = m.points[0] + Vec3(1e-9, 0, 0);  // an edge shorter than the tolerance
  RepairOptions o;
  o.weld_tolerance = 1e-6;
  const RepairResult r = repair_mesh(m, o);
  EXPECT_EQ(r.collapsed_faces_removed, 2u) << "the two faces on the collapsed edge";
  EXPECT_EQ(r.mesh.n_faces(), m.n_faces() - 2);
}

TEST(Repair, IsolatedVerticesAreRemovedAndMapped) {
  TriangleMesh m = test::make_sphere(6, 4);
  m.points.insert(m.points.begin(), Vec3(7, 7, 7));
  for (Triangle& t : m.triangles)
    for (int& v : t) ++v;
  const RepairResult r = repair_mesh(m);
  EXPECT_EQ(r.removed_isolated_vertices, 1u);
  EXPECT_EQ(r.vertex_map[0], -1);
  EXPECT_EQ(r.vertex_map[1], 0);
  EXPECT_TRUE(validate_mesh(r.mesh, compute_topology(r.mesh)).clean());
}

TEST(Repair, OrientationIsMadeConsistent) {
  TriangleMesh m = test::make_genus_surface(2);
  std::mt19937 rng(5);
  std::size_t flipped = 0;
  for (Triangle& t : m.triangles)
    if (rng() % 5 == 0) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
  ASSERT_GT(flipped, 0u);
  const RepairResult r = repair_mesh(m);
  EXPECT_EQ(r.flipped_faces, std::min(flipped, m.n_faces() - flipped));
  const Topology t = compute_topology(r.mesh);
  EXPECT_EQ(t.inconsistent_edges.count, 0u);
  EXPECT_EQ(t.genus, 2);
  // The majority orientation (outward) is kept: the enclosed volume is positive.
  double volume = 0;
  for (const Triangle& f : r.mesh.triangles)
    volume += r.mesh.points[f[0]].dot(r.mesh.points[f[1]].cross(r.mesh.points[f[2]])) / 6;
  EXPECT_NEAR(volume, 5 * 3 - 2, 1e-12) << "a 5x3 plate with two unit holes";
}

TEST(Repair, NegativeToleranceIsRejected) {
  RepairOptions o;
  o.weld_tolerance = -1;
  EXPECT_THROW(repair_mesh(test::make_disk(1, 5), o), InvalidInput);
}

}  // namespace
}  // namespace msp
