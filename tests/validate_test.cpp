// The malformed-mesh corpus: each defect is counted, named and classified.
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "tests/graded_torus.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace msp {
namespace {

ValidationReport check(const TriangleMesh& mesh) { return validate_mesh(mesh, compute_topology(mesh)); }

bool mentions(const std::vector<std::string>& lines, const std::string& fragment) {
  for (const auto& l : lines)
    if (l.find(fragment) != std::string::npos) return true;
  return false;
}

TEST(Validate, CleanMeshesHaveNoDefects) {
  for (const TriangleMesh& m : {test::make_torus(10, 6), test::make_sphere(8, 5), test::make_disk(3, 9),
                                test::make_genus_surface(2)}) {
    const ValidationReport r = check(m);
    EXPECT_TRUE(r.clean()) << ::testing::PrintToString(r.messages("mesh"));
    EXPECT_TRUE(r.messages("mesh").empty());
  }
}

TEST(Validate, NonFiniteCoordinatesAreErrors) {
  TriangleMesh m = test::make_torus(10, 6);
  m.points[7].y() = std::numeric_limits<double>::quiet_NaN();
  m.points[9].z() = std::numeric_limits<double>::infinity();
  const ValidationReport r = check(m);
  EXPECT_EQ(r.non_finite_vertices.count, 2u);
  EXPECT_EQ(r.non_finite_vertices.examples[0], std::vector<int>{7});
  EXPECT_TRUE(r.has_errors());
  EXPECT_TRUE(mentions(r.messages("nan.obj"), "nan.obj: error: 2 vertices with NaN or infinite coordinates (vertices 7, 9)"))
      << ::testing::PrintToString(r.messages("nan.obj"));
}

TEST(Validate, NanInATextFileIsAnErrorNamingTheVertex) {
  // OpenMesh's text readers cannot parse "nan" (they drop or misread the line), so the
  // pre-check names it before they run.
  test::ScratchDir dir;
  test::write_text(dir / "nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n");
  test::write_text(dir / "inf.off", "OFF\n3 1 0\n0 0 0\n1 0 1e999\n0 1 0\n3 0 1 2\n");
  for (const char* name : {"nan.obj", "inf.off"}) {
    try {
      read_mesh((dir / name).string());
      ADD_FAILURE() << name;
    } catch (const IOError& e) {
      EXPECT_NE(std::string(e.what()).find("vertex 1 (line "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a finite number"), std::string::npos) << e.what();
    }
  }
}

TEST(Validate, NanInABinaryFileIsReadAndThenRefused) {
  test::ScratchDir dir;
  TriangleMesh m = test::make_torus(6, 4);
  m.points[2].x() = std::numeric_limits<double>::quiet_NaN();
  test::write_ply(m, dir / "nan.ply", true);
  const MeshFile f = read_mesh((dir / "nan.ply").string());
  const ValidationReport r = check(f.mesh);
  EXPECT_EQ(r.non_finite_vertices.count, 1u);
  EXPECT_TRUE(r.has_errors());
}

TEST(Validate, DegenerateFacesByShapeAndByRepeatedVertex) {
  TriangleMesh m = test::make_disk(2, 8);
  const int a = 0, b = 1;
  m.points.push_back(0.5 * (m.points[a] + m.points[b]));  // collinear with a and b
  m.triangles.push_back({a, b, static_cast<int>(m.points.size()) - 1});
  m.triangles.push_back({a, a, b});
  const ValidationReport r = check(m);
  EXPECT_EQ(r.degenerate_faces.count, 2u);
  EXPECT_TRUE(r.has_errors());
  EXPECT_TRUE(mentions(r.messages("d.obj"), "2 degenerate faces (coincident or collinear corners)"));
}

// The rule (core/validate.h, docs/method/input.md): altitude onto the longest edge ≤ 1e-12 × that
// edge, never a size. Triangles built with a known altitude ratio h / L on both sides of 1e-12.
TEST(Validate, DegeneracyIsAShapeTestAtEveryScaleAndOffset) {
  for (double scale : {1e-150, 1e-9, 1.0, 1e9, 1e150})
    for (double offset : {0.0, 4e6}) {
      SCOPED_TRACE(std::to_string(scale) + " offset " + std::to_string(offset));
      const Vec3 o(offset, -offset, 0.5 * offset);
      const Vec3 a = o, b = o + Vec3(scale, 0, 0);
      if (offset > 0 && scale < 1e-6) continue;  // below the offset's resolution: not representable
      // Equilateral: well shaped at any size.
      EXPECT_FALSE(is_degenerate_triangle(a, b, o + scale * Vec3(0.5, std::sqrt(0.75), 0)));
      // A needle with altitude 1e-9 of its longest edge: thin, but not degenerate.
      EXPECT_FALSE(is_degenerate_triangle(a, b, o + scale * Vec3(0.3, 1e-9, 0)));
      // A cap whose third corner is on the longest edge (exactly representable there).
      EXPECT_TRUE(is_degenerate_triangle(a, b, o + Vec3(0.5 * scale, 0, 0)));
      // Coincident corners (different vertices at the same point).
      EXPECT_TRUE(is_degenerate_triangle(a, b, a));
      EXPECT_TRUE(is_degenerate_triangle(a, a, a));
    }
  // Either side of the tolerance, in the unit cell.
  const Vec3 a(0, 0, 0), b(1, 0, 0);
  EXPECT_TRUE(is_degenerate_triangle(a, b, Vec3(0.4, 0.5e-12, 0)));
  EXPECT_FALSE(is_degenerate_triangle(a, b, Vec3(0.4, 2e-12, 0)));
  // Non-finite corners are reported as such, not as degenerate faces.
  EXPECT_FALSE(is_degenerate_triangle(a, b, Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0)));
  EXPECT_FALSE(is_degenerate_triangle(a, b, Vec3(std::numeric_limits<double>::infinity(), 0, 0)));
}

TEST(Validate, TinyEquilateralTriangleIsValidCapAndNeedleAreNot) {
  TriangleMesh m = test::make_torus(10, 6);
  const double diag = bounding_box_diagonal(m);
  const double e = 1e-6 * diag;  // area √3/4 · e² ≈ 4.3e-13 · diag²: "zero" by any area threshold
  const int n = static_cast<int>(m.points.size());
  const Vec3 o(0.1, 0.2, 0.3);
  m.points.insert(m.points.end(), {o, o + Vec3(e, 0, 0), o + Vec3(0.5 * e, std::sqrt(0.75) * e, 0)});
  m.triangles.push_back({n, n + 1, n + 2});
  ValidationReport r = check(m);
  EXPECT_EQ(r.degenerate_faces.count, 0u) << ::testing::PrintToString(r.messages("tiny.obj"));
  EXPECT_FALSE(r.has_errors());

  // A cap: three distinct vertices, the third on the segment of the first two.
  TriangleMesh cap = m;
  cap.points.push_back(o + Vec3(0.25 * e, 0, 0));
  cap.triangles.push_back({n, n + 1, n + 3});
  r = check(cap);
  EXPECT_EQ(r.degenerate_faces.count, 1u);
  EXPECT_EQ(r.degenerate_faces.examples[0], std::vector<int>{static_cast<int>(cap.n_faces()) - 1});
  // A needle: two distinct vertices at the same point.
  TriangleMesh needle = m;
  needle.points.push_back(o + Vec3(e, 0, 0));
  needle.triangles.push_back({n, n + 1, n + 3});
  r = check(needle);
  EXPECT_EQ(r.degenerate_faces.count, 1u);
  EXPECT_EQ(r.duplicate_vertices.count, 1u);
}

TEST(Validate, GradedMeshWithTinyWellShapedTrianglesIsClean) {
  const TriangleMesh m = test::make_graded_torus(12, 8, 18);
  const double diag = bounding_box_diagonal(m);
  double smallest = HUGE_VAL;
  for (const Triangle& t : m.triangles)
    smallest = std::min(smallest, (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm() / 2);
  EXPECT_LT(smallest, 1e-12 * diag * diag) << "tiny: below the old area threshold";
  const ValidationReport r = check(m);
  EXPECT_TRUE(r.clean()) << ::testing::PrintToString(r.messages("graded.obj"));
  EXPECT_EQ(compute_topology(m).genus, 1);
}

TEST(Validate, NonManifoldEdgeIsCountedNotDropped) {
  // Three triangles on the edge 0-1 (a "book" with three pages).
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const ValidationReport r = check(m);
  ASSERT_EQ(r.non_manifold_edges.count, 1u);
  EXPECT_EQ(r.non_manifold_edges.examples[0], (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(r.non_manifold_vertices.count, 0u) << "a non-manifold edge is not also a non-manifold vertex";
  EXPECT_TRUE(r.has_errors());
  EXPECT_TRUE(mentions(r.messages("book.off"), "edges 0-1"));
  EXPECT_EQ(compute_topology(m).faces, 3u) << "all three faces are kept";
}

TEST(Validate, BowTieVertexIsNonManifold) {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  const ValidationReport r = check(m);
  ASSERT_EQ(r.non_manifold_vertices.count, 1u);
  EXPECT_EQ(r.non_manifold_vertices.examples[0], (std::vector<int>{0, 2}));
  EXPECT_TRUE(r.has_errors());
}

TEST(Validate, FlippedFaceIsRepairable) {
  TriangleMesh m = test::make_torus(10, 6);
  std::swap(m.triangles[5][1], m.triangles[5][2]);
  const ValidationReport r = check(m);
  EXPECT_EQ(r.inconsistent_edges.count, 3u);
  EXPECT_FALSE(r.has_errors());
  EXPECT_TRUE(r.has_repairable());
  EXPECT_EQ(compute_topology(m).genus, 1) << "an orientable surface stored with a flipped face still has a genus";
}

TEST(Validate, MoebiusStripIsNonOrientable) {
  // A strip of n quads whose ends are glued with a half twist.
  const int n = 12;
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    for (int s = -1; s <= 1; s += 2) {
      const double w = 0.3 * s;
      m.points.emplace_back((1 + w * std::cos(t / 2)) * std::cos(t), (1 + w * std::cos(t / 2)) * std::sin(t),
                            w * std::sin(t / 2));
    }
  }
  for (int i = 0; i < n; ++i) {
    int a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    m.triangles.push_back({a, c, d});
    m.triangles.push_back({a, d, b});
  }
  const Topology t = compute_topology(m);
  EXPECT_FALSE(t.orientable);
  EXPECT_FALSE(t.genus.has_value());
  EXPECT_EQ(t.boundary_loops.size(), 1u) << "a Moebius strip has one boundary circle";
  const ValidationReport r = check(m);
  EXPECT_EQ(r.non_orientable_components.count, 1u);
  EXPECT_TRUE(r.has_errors());
  EXPECT_FALSE(r.has_repairable()) << "orientation cannot be repaired on a non-orientable surface";
}

TEST(Validate, DuplicateAndIsolatedVertices) {
  TriangleMesh m = test::make_torus(10, 6);
  m.points.push_back(m.points[3]);  // unused duplicate of vertex 3
  m.points.emplace_back(9, 9, 9);   // unused
  const ValidationReport r = check(m);
  ASSERT_EQ(r.duplicate_vertices.count, 1u);
  EXPECT_EQ(r.duplicate_vertices.examples[0], (std::vector<int>{60, 3}));
  EXPECT_EQ(r.isolated_vertices.count, 2u);
  EXPECT_FALSE(r.has_errors());
  EXPECT_TRUE(r.has_repairable());
}

TEST(Validate, SeveralComponentsAreAWarningOnly) {
  TriangleMesh m = test::make_sphere(8, 5);
  const TriangleMesh b = test::make_torus(8, 5);
  const int off = static_cast<int>(m.points.size());
  for (const Vec3& p : b.points) m.points.push_back(p + Vec3(10, 0, 0));
  for (const Triangle& t : b.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  const ValidationReport r = check(m);
  EXPECT_EQ(r.components, 2u);
  EXPECT_TRUE(r.clean());
  EXPECT_TRUE(mentions(r.messages("two.obj"), "2 connected components"));
}

TEST(Validate, MessagesNameTheFileFaceEvenAfterTriangulation) {
  test::ScratchDir dir;
  // face 1 (a quad) is degenerate: all four corners on a line.
  test::write_text(dir / "q.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 1 2 4 5\n");
  const MeshFile f = read_mesh((dir / "q.obj").string());
  const auto lines = check(f.mesh).messages(f.path, f.source_face);
  EXPECT_TRUE(mentions(lines, "faces 1, 1")) << ::testing::PrintToString(lines);
}

}  // namespace
}  // namespace msp
