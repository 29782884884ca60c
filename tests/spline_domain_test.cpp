// Tests of spline/spline_domain: decimation keeps the Euler characteristic, the boundary loops and
// one component (fine torus, 'eight' double torus, disk, cylinder, voxel genus-2 surface); the
// domain stays close to the scan (one-sided distance from the scan's vertices, measured with the
// BVH) and well shaped (min angle, aspect ratio); its vertices are the scan vertices it names; the
// boundary constraint keeps a disk's rim; small input comes back unchanged; bad input and
// unreachable targets are refused with the reason.
#include "msp/spline/spline_domain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/core/topology.h"
#include "msp/spline/triangle_bvh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

//! Largest distance from a scan vertex to the domain, relative to the scan's bounding-box diagonal.
double max_scan_distance(const TriangleMesh& scan, const TriangleMesh& domain) {
  const TriangleBvh bvh(domain);
  double d = 0;
  for (const Vec3& p : scan.points) d = std::max(d, bvh.closest_point(p).distance);
  return d / bounding_box_diagonal(scan);
}

//! Signed volume (divergence theorem); positive for outward-oriented closed surfaces.
double volume(const TriangleMesh& m) {
  double v = 0;
  for (const Triangle& t : m.triangles) v += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
  return v;
}

//! The invariants every domain has: topology as the scan's, vertices are the named scan vertices.
void expect_domain_of(const TriangleMesh& scan, const SplineDomain& d) {
  const Topology before = compute_topology(scan), after = compute_topology(d.mesh);
  EXPECT_EQ(after.euler_characteristic, before.euler_characteristic);
  EXPECT_EQ(after.boundary_loops.size(), before.boundary_loops.size());
  EXPECT_EQ(after.components.size(), 1u);
  EXPECT_TRUE(after.manifold);
  EXPECT_TRUE(after.inconsistent_edges.empty());
  EXPECT_EQ(after.used_vertices, d.mesh.n_vertices());
  EXPECT_EQ(d.euler_characteristic, before.euler_characteristic);
  ASSERT_EQ(d.scan_vertex.size(), d.mesh.n_vertices());
  for (std::size_t v = 0; v < d.mesh.n_vertices(); ++v) {
    ASSERT_GE(d.scan_vertex[v], 0);
    EXPECT_EQ(d.mesh.points[v], scan.points[static_cast<std::size_t>(d.scan_vertex[v])]);
  }
  EXPECT_EQ(d.stats.vertices_after, d.mesh.n_vertices());
  EXPECT_EQ(d.stats.faces_after, d.mesh.n_faces());
}

TEST(SplineDomain, FineTorusTo500Vertices) {
  const TriangleMesh scan = test::make_torus(120, 60);
  const SplineDomain d = decimate_to_domain(scan, {.target_vertices = 500});
  expect_domain_of(scan, d);
  EXPECT_TRUE(d.ok) << d.message;
  EXPECT_FALSE(d.unchanged);
  EXPECT_EQ(d.mesh.n_vertices(), 500u);
  EXPECT_EQ(d.mesh.n_faces(), 1000u);  // chi = 0: F = 2 V
  EXPECT_EQ(d.boundary_loops, 0u);
  const double dist = max_scan_distance(scan, d.mesh);
  const double ratio = volume(d.mesh) / volume(scan);
  EXPECT_LT(dist, 0.006);
  EXPECT_GT(d.stats.min_angle_deg, 12.0);
  EXPECT_LT(d.stats.max_aspect_ratio, 5.0);  // the option's bound is 5
  // Oriented like the scan: the enclosed volume keeps its sign, shrinking by the chords.
  EXPECT_GT(ratio, 0.97);
  EXPECT_LT(ratio, 1.0);
}

TEST(SplineDomain, EightKeepsGenusTwo) {
  const TriangleMesh scan = read_mesh(test::data_path("eight.off")).mesh;
  const SplineDomain d = decimate_to_domain(scan, {.target_vertices = 400});
  expect_domain_of(scan, d);
  EXPECT_TRUE(d.ok) << d.message;
  EXPECT_EQ(d.mesh.n_vertices(), 400u);
  EXPECT_EQ(compute_topology(d.mesh).genus, 2);
  const double dist = max_scan_distance(scan, d.mesh);
  EXPECT_LT(dist, 0.009);
  EXPECT_GT(d.stats.min_angle_deg, 12.0);
}

TEST(SplineDomain, VoxelGenusTwoSurface) {
  const TriangleMesh scan = test::make_genus_surface(2);
  const int target = static_cast<int>(scan.n_vertices()) / 2;
  const SplineDomain d = decimate_to_domain(scan, {.target_vertices = target});
  expect_domain_of(scan, d);
  EXPECT_TRUE(d.ok) << d.message;
  EXPECT_EQ(compute_topology(d.mesh).genus, 2);
}

TEST(SplineDomain, DiskKeepsItsRim) {
  // A flat disk: every quadric error is 0, so only the length tie-break orders the collapses and
  // only the boundary constraint keeps the rim (64 segments).
  const TriangleMesh scan = test::make_disk(20, 64);
  const SplineDomain d = decimate_to_domain(scan, {.target_vertices = 100});
  expect_domain_of(scan, d);
  EXPECT_TRUE(d.ok) << d.message;
  EXPECT_EQ(d.boundary_loops, 1u);
  const double dist = max_scan_distance(scan, d.mesh);
  // The bound holds by construction (a 32-gon's sagitta over the diagonal): the scan's interior
  // vertices lie inside the domain.
  EXPECT_LE(dist, DomainOptions{}.max_boundary_deviation);
  EXPECT_GT(d.stats.min_angle_deg, 15.0);
  // Without the boundary constraint the rim is cut more.
  DomainOptions free;
  free.target_vertices = 100;
  free.max_boundary_deviation = HUGE_VAL;
  const SplineDomain f = decimate_to_domain(scan, free);
  expect_domain_of(scan, f);
  const double free_dist = max_scan_distance(scan, f.mesh);
  EXPECT_GT(free_dist, 2 * DomainOptions{}.max_boundary_deviation);
}

TEST(SplineDomain, SplitBoundaryEdgesDoublesTheBoundary) {
  // eight.hole.off: genus 2, one boundary loop of 6 vertices (= −2χ, too few for DMS).
  const TriangleMesh scan = read_mesh(test::data_path("eight.hole.off")).mesh;
  SplineDomain d = decimate_to_domain(scan, {.target_vertices = 300});
  const Topology before = compute_topology(d.mesh);
  ASSERT_EQ(before.boundary_loops.size(), 1u);
  const std::size_t nb = before.boundary_loops[0].vertices.size(), nv = d.mesh.n_vertices(), nf = d.mesh.n_faces();
  double area = 0;
  for (const Triangle& t : d.mesh.triangles)
    area += (d.mesh.points[t[1]] - d.mesh.points[t[0]]).cross(d.mesh.points[t[2]] - d.mesh.points[t[0]]).norm();
  EXPECT_EQ(split_boundary_edges(d), static_cast<int>(nb));
  const Topology after = compute_topology(d.mesh);
  EXPECT_EQ(after.euler_characteristic, before.euler_characteristic);
  ASSERT_EQ(after.boundary_loops.size(), 1u);
  EXPECT_EQ(after.boundary_loops[0].vertices.size(), 2 * nb);
  EXPECT_TRUE(after.manifold);
  EXPECT_TRUE(after.inconsistent_edges.empty());
  EXPECT_EQ(d.mesh.n_vertices(), nv + nb);
  EXPECT_EQ(d.mesh.n_faces(), nf + nb);
  EXPECT_EQ(d.stats.vertices_after, d.mesh.n_vertices());
  EXPECT_EQ(d.scan_vertex.size(), d.mesh.n_vertices());
  EXPECT_EQ(d.scan_vertex.back(), -1);
  double area_after = 0;  // the same surface, triangulated finer
  for (const Triangle& t : d.mesh.triangles)
    area_after += (d.mesh.points[t[1]] - d.mesh.points[t[0]]).cross(d.mesh.points[t[2]] - d.mesh.points[t[0]]).norm();
  EXPECT_NEAR(area_after, area, 1e-12 * area);
}

TEST(SplineDomain, CylinderKeepsTwoBoundaryLoops) {
  const TriangleMesh scan = test::make_cylinder(64, 32);
  const SplineDomain d = decimate_to_domain(scan, {.target_vertices = 200});
  expect_domain_of(scan, d);
  EXPECT_TRUE(d.ok) << d.message;
  EXPECT_EQ(d.boundary_loops, 2u);
  const double dist = max_scan_distance(scan, d.mesh);
  EXPECT_LT(dist, 0.006);
}

TEST(SplineDomain, SmallInputComesBackUnchanged) {
  const TriangleMesh scan = test::make_torus(12, 6);
  const SplineDomain d = decimate_to_domain(scan);  // target 2000 > 72 vertices
  EXPECT_TRUE(d.unchanged);
  EXPECT_TRUE(d.ok);
  EXPECT_EQ(d.mesh.points, scan.points);
  EXPECT_EQ(d.mesh.triangles, scan.triangles);
  EXPECT_EQ(d.stats.collapses, 0u);
  expect_domain_of(scan, d);
}

TEST(SplineDomain, UnreachableTargetIsReported) {
  // 7 vertices is the minimum for a torus (Heawood), far below what local collapses can reach
  // under the shape constraints: the result says where it stopped, with the topology intact.
  const TriangleMesh scan = test::make_torus(40, 20);
  const SplineDomain d = decimate_to_domain(scan, {.target_vertices = 7});
  expect_domain_of(scan, d);
  EXPECT_FALSE(d.ok);
  EXPECT_GT(d.mesh.n_vertices(), 7u);
  EXPECT_NE(d.message.find("stopped at " + std::to_string(d.mesh.n_vertices())), std::string::npos) << d.message;
}

TEST(SplineDomain, MinimumVertexCounts) {
  EXPECT_EQ(minimum_domain_vertices(2, 0), 4);    // tetrahedron
  EXPECT_EQ(minimum_domain_vertices(0, 0), 7);    // Moebius–Császár torus
  EXPECT_EQ(minimum_domain_vertices(-2, 0), 10);  // genus 2 (Jungerman & Ringel)
  EXPECT_EQ(minimum_domain_vertices(-4, 0), 10);  // genus 3: ceil((7 + sqrt(145)) / 2)
  EXPECT_EQ(minimum_domain_vertices(1, 1), 3);    // a triangle
  EXPECT_EQ(minimum_domain_vertices(0, 2), 6);
}

TEST(SplineDomain, RefusesBadInput) {
  const TriangleMesh torus = test::make_torus(20, 10);
  auto message = [](const TriangleMesh& m, const DomainOptions& o) {
    try {
      decimate_to_domain(m, o);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(torus, {.target_vertices = 6}).find("below the 7 vertices"), std::string::npos);
  EXPECT_NE(message(torus, {.target_vertices = 2}).find("target_vertices must be at least 3"), std::string::npos);
  EXPECT_NE(message(torus, {.target_vertices = 50, .max_aspect_ratio = 1.0}).find("max_aspect_ratio"),
            std::string::npos);
  // Two components.
  TriangleMesh two = torus;
  for (const Triangle& t : torus.triangles)
    two.triangles.push_back({t[0] + static_cast<int>(torus.n_vertices()), t[1] + static_cast<int>(torus.n_vertices()),
                             t[2] + static_cast<int>(torus.n_vertices())});
  for (const Vec3& p : torus.points) two.points.push_back(p + Vec3(10, 0, 0));
  EXPECT_NE(message(two, {.target_vertices = 50}).find("2 connected components"), std::string::npos);
  // One face flipped: inconsistent orientation.
  TriangleMesh flipped = torus;
  std::swap(flipped.triangles[5][0], flipped.triangles[5][1]);
  EXPECT_NE(message(flipped, {.target_vertices = 50}).find("inconsistently oriented"), std::string::npos);
  // A non-manifold edge: a third face on edge (0, 1).
  TriangleMesh fin = torus;
  fin.points.emplace_back(0, 0, 5);
  fin.triangles.push_back({0, 1, static_cast<int>(fin.n_vertices()) - 1});
  EXPECT_NE(message(fin, {.target_vertices = 50}).find("non-manifold"), std::string::npos);
  // An unused vertex.
  TriangleMesh isolated = torus;
  isolated.points.emplace_back(0, 0, 5);
  EXPECT_NE(message(isolated, {.target_vertices = 50}).find("isolated"), std::string::npos);
}

}  // namespace
}  // namespace msp
