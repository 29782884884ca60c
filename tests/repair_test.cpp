// The repair pipeline: every step on hand-built cases, the component choice, the report, and
// the corpus's defect rows.
#include "msp/core/errors.h"
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <stdexcept>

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

//! Clean but for coincident vertices, which after a repair are the fan split's copies.
bool clean_after_repair(const TriangleMesh& m) {
  const ValidationReport v = validate_mesh(m, compute_topology(m));
  return !v.has_errors() && v.isolated_vertices.empty() && v.inconsistent_edges.empty();
}

double area(const TriangleMesh& m) {
  double a = 0;
  for (const Triangle& t : m.triangles)
    a += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  return a;
}

const RepairStep& step(const RepairResult& r, const std::string& name) {
  for (const RepairStep& s : r.steps)
    if (s.name == name) return s;
  throw std::runtime_error("no step " + name);
}

TEST(Repair, CleanMeshIsLeftExactlyAsItIs) {
  const TriangleMesh m = test::make_torus(10, 6);
  RepairOptions o;
  o.components = ComponentChoice::largest;
  o.fill_holes = 10;
  const RepairResult r = repair_mesh(m, o);
  EXPECT_FALSE(r.changed());
  EXPECT_EQ(r.mesh.points, m.points);
  EXPECT_EQ(r.mesh.triangles, m.triangles);
  EXPECT_EQ(r.removed_area_fraction, 0.0);
  EXPECT_EQ(r.max_displacement, 0.0);
}

TEST(Repair, BowTieAndBookBecomeCleanSurfaces) {
  TriangleMesh bow;
  bow.points = {{0, 0, 0}, {1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}};
  bow.triangles = {{0, 1, 2}, {0, 3, 4}};
  RepairResult r = repair_mesh(bow);
  EXPECT_EQ(r.non_manifold_vertices_split, 1u);
  EXPECT_EQ(step(r, "non_manifold_vertices").vertices_added, 1u);
  EXPECT_EQ(r.mesh.n_vertices(), 6u);
  EXPECT_FALSE(validate_mesh(r.mesh, compute_topology(r.mesh)).has_errors());

  TriangleMesh book;
  book.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  book.triangles = {{0, 1, 2}, {1, 0, 3}, {1, 0, 4}};
  r = repair_mesh(book);
  EXPECT_EQ(r.non_manifold_edges_resolved, 1u);
  EXPECT_EQ(r.faces_detached, 1u);
  EXPECT_EQ(r.removed_area_fraction, 0.0) << "detaching removes nothing";
  EXPECT_EQ(r.mesh.n_faces(), 3u);
  EXPECT_TRUE(clean_after_repair(r.mesh));
  EXPECT_EQ(compute_topology(r.mesh).components.size(), 2u) << "the fin is on its own";
  RepairOptions largest;
  largest.components = ComponentChoice::largest;
  r = repair_mesh(book, largest);
  EXPECT_EQ(r.mesh.n_faces(), 2u) << "the flat pair (area 1) is larger than the fin (area 0.5)";
  EXPECT_DOUBLE_EQ(r.removed_area_fraction, 0.5 / 1.5);
}

TEST(Repair, LargestComponentByAreaIsKeptAllKeepsBoth) {
  TriangleMesh m = test::make_sphere(12, 8, 2.0);
  const double big = area(m);
  TriangleMesh small = test::make_sphere(24, 16, 0.5);  // more faces, less area
  const double little = area(small);
  const int offset = static_cast<int>(m.points.size());
  for (const Vec3& p : small.points) m.points.push_back(p + Vec3(10, 0, 0));
  for (Triangle t : small.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  RepairOptions o;
  RepairResult all = repair_mesh(m, o);
  EXPECT_EQ(compute_topology(all.mesh).components.size(), 2u);
  EXPECT_EQ(all.mesh.n_faces(), m.n_faces());
  o.components = ComponentChoice::largest;
  const RepairResult r = repair_mesh(m, o);
  EXPECT_EQ(r.components_removed, 1u);
  EXPECT_EQ(compute_topology(r.mesh).components.size(), 1u);
  EXPECT_EQ(r.mesh.n_faces(), m.n_faces() - small.n_faces()) << "the big sphere has fewer faces but more area";
  EXPECT_NEAR(r.removed_area_fraction, little / (big + little), 1e-12);
  EXPECT_EQ(step(r, "components").vertices_removed, small.n_vertices());
  EXPECT_EQ(r.vertex_map[static_cast<std::size_t>(offset)], -1);
  EXPECT_TRUE(validate_mesh(r.mesh, compute_topology(r.mesh)).clean());
}

TEST(Repair, CapIsFlippedInsideThePipeline) {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, -1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {2, 1, 4}, {0, 2, 4}};
  const RepairResult r = repair_mesh(m);
  EXPECT_EQ(r.degenerate_flips, 1u);
  EXPECT_EQ(r.max_displacement, 0.0);
  EXPECT_EQ(step(r, "degenerate_faces").count, 1u);
}

TEST(Repair, SmallHolesAreFilledOnlyWhenAsked) {
  TriangleMesh m = test::make_sphere(12, 8);
  m.triangles.erase(m.triangles.begin() + 40);  // a triangular hole
  EXPECT_EQ(compute_topology(repair_mesh(m).mesh).boundary_loops.size(), 1u) << "nothing is filled by default";
  RepairOptions o;
  o.fill_holes = 3;
  const RepairResult r = repair_mesh(m, o);
  EXPECT_EQ(r.holes_filled, 1u);
  EXPECT_EQ(step(r, "holes").faces_added, 1u);
  EXPECT_GT(r.added_area_fraction, 0.0);
  EXPECT_EQ(compute_topology(r.mesh).genus, 0);
  EXPECT_EQ(compute_topology(r.mesh).boundary_loops.size(), 0u);
}

// The shared corpus's defect rows (MANIFEST.md): each becomes one clean surface.
TEST(RepairCorpus, BeetleBecomesOneCleanSurfaceLosingAtMostOnePercent) {
  const TriangleMesh beetle = read_mesh(test::corpus_mesh("beetle.obj").string()).mesh;
  ASSERT_EQ(compute_topology(beetle).non_manifold_edges.count, 47u);
  RepairOptions o;
  o.components = ComponentChoice::largest;
  const RepairResult r = repair_mesh(beetle, o);
  EXPECT_EQ(r.non_manifold_edges_resolved, 47u);
  const Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(clean_after_repair(r.mesh));
  EXPECT_EQ(t.components.size(), 1u);
  std::printf("beetle: %zu non-manifold edges resolved, %zu faces detached, %zu vertices split, %zu faces flipped, "
              "%zu components removed (%zu faces), removed area %.4g%%, %zu -> %zu faces\n",
              r.non_manifold_edges_resolved, r.faces_detached, r.non_manifold_vertices_split, r.flipped_faces,
              r.components_removed, step(r, "components").faces_removed, 100 * r.removed_area_fraction, beetle.n_faces(),
              r.mesh.n_faces());
  EXPECT_LE(r.removed_area_fraction, 0.01);
  EXPECT_EQ(r.max_displacement, 0.0) << "no degenerate face: nothing moves";
  EXPECT_NEAR(area(r.mesh), (1 - r.removed_area_fraction) * r.input_area, 1e-9 * r.input_area);
}

TEST(RepairCorpus, OtherDefectRowsAreRepairedWithoutLoss) {
  for (const char* name : {"stanford-bunny.obj", "lionstatue.obj"}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = read_mesh(test::corpus_mesh(name).string()).mesh;
    RepairOptions o;
    o.components = ComponentChoice::largest;
    const RepairResult r = repair_mesh(m, o);
    EXPECT_TRUE(validate_mesh(r.mesh, compute_topology(r.mesh)).clean());
    EXPECT_EQ(r.removed_area_fraction, 0.0);
    EXPECT_EQ(r.max_displacement, 0.0);
    EXPECT_EQ(r.mesh.n_faces(), m.n_faces());
  }
}

TEST(RepairCorpus, BunnyScanHolesAreClosed) {
  const TriangleMesh m = read_mesh(test::corpus_mesh("stanford-bunny.obj").string()).mesh;
  RepairOptions o;
  o.fill_holes = 80;  // its 5 holes have 22 to 80 edges
  const RepairResult r = repair_mesh(m, o);
  EXPECT_EQ(r.holes_filled, 5u);
  const Topology t = compute_topology(r.mesh);
  EXPECT_EQ(t.boundary_loops.size(), 0u);
  EXPECT_EQ(t.genus, 0);
  EXPECT_TRUE(validate_mesh(r.mesh, t).clean());
  EXPECT_LT(r.added_area_fraction, 0.05);
  EXPECT_EQ(r.removed_area_fraction, 0.0);
}

}  // namespace
}  // namespace msp
