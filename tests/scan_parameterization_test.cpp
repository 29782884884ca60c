// Tests of spline/scan_parameterization: a fine torus projects onto a coarse torus and onto its own
// decimation with every vertex placed, close, and on the truly nearest face; on a thin plate whose
// scan noise exceeds half the thickness, plain closest point puts points on the opposite sheet and
// the normal test does not; the consistency pass moves an injected outlier back to its
// neighbours' sheet; far points and points facing the wrong way are unplaced with the reason;
// excluded faces are flagged, zero-area faces never chosen; bad input is refused.
#include "msp/spline/scan_parameterization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "msp/core/errors.h"
#include "msp/spline/spline_domain.h"
#include "msp/spline/triangle_bvh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

//! Closed box [0, lx] x [0, ly] x [0, t]: an nx x ny grid on the top (z = t) and the bottom
//! (z = 0) sheets, side walls one quad high; outward oriented; genus 0.
TriangleMesh make_thin_box(int nx, int ny, double lx, double ly, double t) {
  TriangleMesh m;
  auto id = [&](int i, int j, int top) { return top * (nx + 1) * (ny + 1) + j * (nx + 1) + i; };
  for (int top = 0; top < 2; ++top)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.points.emplace_back(lx * i / nx, ly * j / ny, top * t);
  auto quad = [&](int a, int b, int c, int d) {  // counter-clockwise seen from outside
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      quad(id(i, j, 1), id(i + 1, j, 1), id(i + 1, j + 1, 1), id(i, j + 1, 1));
      quad(id(i, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0), id(i + 1, j, 0));
    }
  std::vector<std::pair<int, int>> rim;  // the grid's boundary, counter-clockwise seen from +z
  for (int i = 0; i < nx; ++i) rim.emplace_back(i, 0);
  for (int j = 0; j < ny; ++j) rim.emplace_back(nx, j);
  for (int i = nx; i > 0; --i) rim.emplace_back(i, ny);
  for (int j = ny; j > 0; --j) rim.emplace_back(0, j);
  for (std::size_t k = 0; k < rim.size(); ++k) {
    const auto [i0, j0] = rim[k];
    const auto [i1, j1] = rim[(k + 1) % rim.size()];
    quad(id(i0, j0, 0), id(i1, j1, 0), id(i1, j1, 1), id(i0, j0, 1));
  }
  return m;
}

Vec3 face_normal(const TriangleMesh& m, int f) {
  const Triangle& t = m.triangles[static_cast<std::size_t>(f)];
  return (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).normalized();
}

//! Every placed point: barycentrics valid, and its distance that of the domain point they name.
void expect_valid_points(const TriangleMesh& scan, const TriangleMesh& domain, const ScanParameterization& r) {
  ASSERT_EQ(r.points.size(), scan.n_vertices());
  EXPECT_EQ(r.placed + r.unplaced, scan.n_vertices());
  for (std::size_t v = 0; v < scan.n_vertices(); ++v) {
    const ScanPoint& p = r.points[v];
    if (!p.is_placed()) {
      EXPECT_TRUE(std::isinf(p.distance));
      continue;
    }
    EXPECT_GE(p.barycentric.minCoeff(), 0.0);
    EXPECT_NEAR(p.barycentric.sum(), 1.0, 1e-15);
    const Triangle& t = domain.triangles[static_cast<std::size_t>(p.face)];
    const Vec3 q = p.barycentric[0] * domain.points[t[0]] + p.barycentric[1] * domain.points[t[1]] +
                   p.barycentric[2] * domain.points[t[2]];
    EXPECT_NEAR((q - scan.points[v]).norm(), p.distance, 1e-12);
  }
}

TEST(ScanParameterization, FineTorusOntoCoarseTorus) {
  const TriangleMesh scan = test::make_torus(120, 60), domain = test::make_torus(40, 20);
  const ScanParameterization r = project_scan_onto_domain(scan, domain);
  expect_valid_points(scan, domain, r);
  EXPECT_EQ(r.placed, scan.n_vertices());
  EXPECT_EQ(r.flagged, 0u);
  EXPECT_EQ(r.without_normal, 0u);
  // The scan lies on the smooth torus, the domain's vertices too: a point is at most the sum of
  // the two chord sagittas (around the tube and, at the outer equator, around the axis) away.
  const double pi = std::acos(-1.0);
  const double sagittas = 0.7 * (1 - std::cos(pi / 20)) + 2.7 * (1 - std::cos(pi / 40));
  EXPECT_LT(r.max_relative_distance, sagittas / bounding_box_diagonal(domain));
  EXPECT_LT(r.rms_relative_distance, 0.0011);
  // On a smooth surface the tests change nothing: every point is on its nearest face.
  const TriangleBvh bvh(domain);
  for (std::size_t v = 0; v < scan.n_vertices(); ++v)
    EXPECT_NEAR(r.points[v].distance, bvh.closest_point(scan.points[v]).distance, 1e-15);
}

TEST(ScanParameterization, FineTorusOntoItsDecimation) {
  const TriangleMesh scan = test::make_torus(120, 60);
  const SplineDomain d = decimate_to_domain(scan, {.target_vertices = 500});
  const ScanParameterization r = project_scan_onto_domain(scan, d.mesh);
  expect_valid_points(scan, d.mesh, r);
  EXPECT_EQ(r.placed, scan.n_vertices());
  EXPECT_LT(r.max_relative_distance, 0.006);
  // Domain vertices are scan vertices: those project at distance 0.
  for (int v : d.scan_vertex) EXPECT_EQ(r.points[static_cast<std::size_t>(v)].distance, 0.0);
}

//! On the thin box: scan = a finer box whose top and bottom interior vertices are moved in z by up
//! to 0.8 of the thickness; counts vertices put on the opposite sheet.
struct SheetCount {
  int noisy = 0, wrong = 0;
};
SheetCount wrong_sheets(const TriangleMesh& scan, const std::vector<int>& sheet, const TriangleMesh& domain,
                        const ScanParameterization& r) {
  SheetCount c;
  for (std::size_t v = 0; v < scan.n_vertices(); ++v) {
    if (sheet[v] == 0) continue;
    ++c.noisy;
    EXPECT_TRUE(r.points[v].is_placed());
    if (r.points[v].is_placed() && face_normal(domain, r.points[v].face).z() * sheet[v] < 0) ++c.wrong;
  }
  return c;
}

constexpr double thickness = 0.01;

TriangleMesh noisy_plate(std::vector<int>& sheet) {
  TriangleMesh scan = make_thin_box(32, 96, 1, 3, thickness);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.8 * thickness, 0.8 * thickness);
  sheet.assign(scan.n_vertices(), 0);
  for (std::size_t v = 0; v < scan.n_vertices(); ++v) {
    Vec3& p = scan.points[v];
    if (p.x() <= 0 || p.x() >= 1 || p.y() <= 0 || p.y() >= 3) continue;  // keep the rim
    sheet[v] = p.z() > 0 ? 1 : -1;
    p.z() += noise(rng);
  }
  return scan;
}

TEST(ScanParameterization, NormalTestKeepsThinSheetsApart) {
  std::vector<int> sheet;
  const TriangleMesh scan = noisy_plate(sheet), domain = make_thin_box(8, 24, 1, 3, thickness);
  ScanProjectionOptions plain;
  plain.max_normal_angle_deg = 180;  // off
  plain.consistency_pass = false;
  const ScanParameterization a = project_scan_onto_domain(scan, domain, plain);
  ScanProjectionOptions normals;
  normals.consistency_pass = false;
  const ScanParameterization b = project_scan_onto_domain(scan, domain, normals);
  ScanProjectionOptions consistency = plain;
  consistency.consistency_pass = true;
  const ScanParameterization c = project_scan_onto_domain(scan, domain, consistency);
  const ScanParameterization both = project_scan_onto_domain(scan, domain);
  const SheetCount wa = wrong_sheets(scan, sheet, domain, a), wb = wrong_sheets(scan, sheet, domain, b),
                   wc = wrong_sheets(scan, sheet, domain, c), wd = wrong_sheets(scan, sheet, domain, both);
  for (const auto* r : {&a, &b, &c, &both}) expect_valid_points(scan, domain, *r);
  // Noise beyond the mid-plane, (0.8 - 0.5) / 1.6 = 18.75 % of the noisy vertices, puts them nearer
  // the other sheet.
  EXPECT_GT(wa.wrong, wa.noisy / 10);
  EXPECT_EQ(wb.wrong, 0);
  EXPECT_EQ(wd.wrong, 0);
  // The consistency pass alone fixes isolated ones away from the rim; within 3 rings of the rim
  // both sheets count as near.
  EXPECT_LT(wc.wrong, wa.wrong / 2);
}

TEST(ScanParameterization, ConsistencyPassReprojectsAnOutlier) {
  // A clean plate (every scan vertex on a domain sheet) with one top vertex pushed down to 0.1 of
  // the thickness, near the bottom sheet. The normal test is off, so only the consistency pass can
  // tell: its neighbours are all on the top sheet, more than 3 rings away through the side walls.
  const TriangleMesh domain = make_thin_box(8, 24, 1, 3, thickness);
  TriangleMesh scan = make_thin_box(32, 96, 1, 3, thickness);
  std::size_t outlier = 0;
  for (std::size_t v = 0; v < scan.n_vertices(); ++v)
    if ((scan.points[v] - Vec3(0.5, 1.5, thickness)).norm() < 1e-12) outlier = v;
  ASSERT_GT(outlier, 0u);
  scan.points[outlier].z() = 0.1 * thickness;
  ScanProjectionOptions o;
  o.max_normal_angle_deg = 180;
  o.consistency_pass = false;
  const ScanParameterization first = project_scan_onto_domain(scan, domain, o);
  EXPECT_LT(face_normal(domain, first.points[outlier].face).z(), 0);  // the bottom sheet
  EXPECT_NEAR(first.points[outlier].distance, 0.1 * thickness, 1e-15);
  o.consistency_pass = true;
  const ScanParameterization r = project_scan_onto_domain(scan, domain, o);
  expect_valid_points(scan, domain, r);
  EXPECT_EQ(r.flagged, 1u);
  EXPECT_EQ(r.reprojected, 1u);
  EXPECT_EQ(r.points[outlier].status, ScanPointStatus::reprojected);
  EXPECT_GT(face_normal(domain, r.points[outlier].face).z(), 0);  // back on the top sheet
  EXPECT_NEAR(r.points[outlier].distance, 0.9 * thickness, 1e-15);
  EXPECT_EQ(r.placed, scan.n_vertices());
}

TEST(ScanParameterization, UnplacedPointsSayWhy) {
  const TriangleMesh domain = test::make_torus(40, 20);
  TriangleMesh scan = test::make_torus(80, 40);
  const int n = static_cast<int>(scan.n_vertices());
  // A small triangle far away, and one on the torus's outer equator facing inwards.
  scan.points.insert(scan.points.end(), {{100, 0, 0}, {100.1, 0, 0}, {100, 0.1, 0}});
  scan.triangles.push_back({n, n + 1, n + 2});
  scan.points.insert(scan.points.end(), {{2.7, 0, 0.01}, {2.7, 0.01, 0}, {2.7, -0.01, 0}});
  scan.triangles.push_back({n + 3, n + 4, n + 5});  // normal -x; the domain's there is +x
  const ScanParameterization r = project_scan_onto_domain(scan, domain);
  expect_valid_points(scan, domain, r);
  EXPECT_EQ(r.unplaced, 6u);
  EXPECT_EQ(r.too_far, 3u);
  EXPECT_EQ(r.normal_test_failed, 3u);
  for (int v = n; v < n + 3; ++v) EXPECT_EQ(r.points[static_cast<std::size_t>(v)].status, ScanPointStatus::too_far);
  for (int v = n + 3; v < n + 6; ++v) {
    EXPECT_EQ(r.points[static_cast<std::size_t>(v)].status, ScanPointStatus::normal_test_failed);
    EXPECT_EQ(r.points[static_cast<std::size_t>(v)].face, -1);
  }
  EXPECT_EQ(r.placed, static_cast<std::size_t>(n));
}

TEST(ScanParameterization, ExcludedAndZeroAreaFaces) {
  TriangleMesh domain = test::make_torus(40, 20);
  const TriangleMesh scan = test::make_torus(80, 40);
  ScanProjectionOptions o;
  o.excluded_face.assign(domain.n_faces(), 0);
  for (std::size_t f = 0; f < domain.n_faces(); f += 3) o.excluded_face[f] = 1;
  const ScanParameterization plain = project_scan_onto_domain(scan, domain);
  const ScanParameterization r = project_scan_onto_domain(scan, domain, o);
  std::size_t expected = 0;
  for (std::size_t v = 0; v < scan.n_vertices(); ++v) {
    EXPECT_EQ(r.points[v].face, plain.points[v].face);  // the mask does not change the placement
    EXPECT_EQ(r.points[v].in_excluded_face, r.points[v].face % 3 == 0);
    expected += r.points[v].face % 3 == 0;
  }
  EXPECT_GT(expected, 0u);
  EXPECT_EQ(r.in_excluded, expected);
  // A zero-area face through the outer equator (collinear corners) and one with a repeated
  // vertex: the nearest to many scan points, never chosen.
  const int n = static_cast<int>(domain.n_vertices());
  domain.points.insert(domain.points.end(), {{2.7, -1, 0}, {2.7, 1, 0}, {2.7, 0, 0}});
  domain.triangles.push_back({n, n + 1, n + 2});
  domain.triangles.push_back({n, n, n + 1});
  const ScanParameterization z = project_scan_onto_domain(scan, domain);
  EXPECT_EQ(z.skipped_domain_faces, 2u);
  EXPECT_EQ(z.placed, scan.n_vertices());
  for (const ScanPoint& p : z.points) EXPECT_LT(p.face, static_cast<int>(domain.n_faces()) - 2);
}

TEST(ScanParameterization, RefusesBadInput) {
  const TriangleMesh domain = test::make_torus(10, 5), scan = test::make_torus(20, 10);
  ScanProjectionOptions o;
  o.excluded_face.assign(3, 0);
  EXPECT_THROW(project_scan_onto_domain(scan, domain, o), InvalidInput);
  ScanProjectionOptions angle;
  angle.max_normal_angle_deg = 0;
  EXPECT_THROW(project_scan_onto_domain(scan, domain, angle), InvalidInput);
  ScanProjectionOptions rings;
  rings.max_ring_distance = -1;
  EXPECT_THROW(project_scan_onto_domain(scan, domain, rings), InvalidInput);
  TriangleMesh bad = domain;
  bad.triangles[4][2] = 1000;
  try {
    project_scan_onto_domain(scan, bad);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("domain face 4"), std::string::npos) << e.what();
  }
  TriangleMesh flat;
  flat.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(project_scan_onto_domain(scan, flat), InvalidInput);
}

}  // namespace
}  // namespace msp
