// Tests of spline/triangle_bvh: closest points agree with an independent brute force (projection
// onto the face's plane, else the nearest side) on a sphere and a torus to 1e-12; zero-area faces
// give the closest point on their sides without NaN; the face filter and the distance limit are
// honoured; bad input is refused. Query throughput on a 100k-face torus is printed, not asserted.
#include "msp/spline/triangle_bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "msp/core/errors.h"
#include "tests/test_support.h"

namespace msp {
namespace {

//! Independent reference: nearest point of segment [a, b].
Vec3 nearest_on_segment(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  if (d.squaredNorm() == 0) return a;
  const double t = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return a + t * d;
}

//! Independent reference: if the projection of q onto the plane lies inside the face (signed
//! sub-areas of one sign), it; else the nearest point of the three sides.
double brute_distance_to_face(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  if (n.squaredNorm() > 0) {
    const Vec3 p = q - (q - a).dot(n) / n.squaredNorm() * n;
    const double u = (b - p).cross(c - p).dot(n), v = (c - p).cross(a - p).dot(n), w = (a - p).cross(b - p).dot(n);
    if (u >= 0 && v >= 0 && w >= 0) return (q - p).norm();
  }
  return std::min({(q - nearest_on_segment(q, a, b)).norm(), (q - nearest_on_segment(q, b, c)).norm(),
                   (q - nearest_on_segment(q, c, a)).norm()});
}

template <class Keep>
double brute_distance(const TriangleMesh& m, const Vec3& q, Keep keep) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    if (!keep(static_cast<int>(f))) continue;
    const Triangle& t = m.triangles[f];
    best = std::min(best, brute_distance_to_face(q, m.points[t[0]], m.points[t[1]], m.points[t[2]]));
  }
  return best;
}

//! Random points in the mesh's bounding box grown by 20 % on each side.
std::vector<Vec3> random_points(const TriangleMesh& m, int n, unsigned seed) {
  Vec3 lo = m.points[0], hi = m.points[0];
  for (const Vec3& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 pad = 0.2 * (hi - lo);
  std::mt19937 rng(seed);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(lo[k] - pad[k], hi[k] + pad[k])(rng);
    out.push_back(p);
  }
  return out;
}

void expect_consistent(const TriangleMesh& m, const Vec3& q, const ClosestPoint& r) {
  ASSERT_TRUE(r.found());
  const Triangle& t = m.triangles[static_cast<std::size_t>(r.face)];
  EXPECT_GE(r.barycentric.minCoeff(), 0.0);
  EXPECT_NEAR(r.barycentric.sum(), 1.0, 1e-15);
  const Vec3 p =
      r.barycentric[0] * m.points[t[0]] + r.barycentric[1] * m.points[t[1]] + r.barycentric[2] * m.points[t[2]];
  EXPECT_LT((p - r.point).norm(), 1e-12);
  EXPECT_NEAR((q - r.point).norm(), r.distance, 1e-12);
}

void check_against_brute_force(const TriangleMesh& m, unsigned seed) {
  const TriangleBvh bvh(m);
  EXPECT_EQ(bvh.stats().degenerate_faces, 0);
  int n = 0;
  for (const Vec3& q : random_points(m, 3000, seed)) {
    const ClosestPoint r = bvh.closest_point(q);
    expect_consistent(m, q, r);
    EXPECT_NEAR(r.distance, brute_distance(m, q, [](int) { return true; }), 1e-12) << "query " << n;
    // Also the face it names: the reported distance is that face's distance.
    const Triangle& t = m.triangles[static_cast<std::size_t>(r.face)];
    EXPECT_NEAR(r.distance, brute_distance_to_face(q, m.points[t[0]], m.points[t[1]], m.points[t[2]]), 1e-12);
    ++n;
  }
  // Points on the surface (the corners and face centroids) are at distance 0.
  for (std::size_t f = 0; f < m.n_faces(); f += 7) {
    const Triangle& t = m.triangles[f];
    const Vec3 c = (m.points[t[0]] + m.points[t[1]] + m.points[t[2]]) / 3.0;
    EXPECT_LT(bvh.closest_point(c).distance, 1e-14);
    EXPECT_EQ(bvh.closest_point(m.points[t[1]]).distance, 0.0);
  }
}

TEST(TriangleBvh, MatchesBruteForceOnSphere) { check_against_brute_force(test::make_sphere(40, 20), 1); }

TEST(TriangleBvh, MatchesBruteForceOnTorus) { check_against_brute_force(test::make_torus(60, 30), 2); }

TEST(TriangleBvh, ZeroAreaFacesUseTheirSides) {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {5, 0, 0}, {5, 1, 0}};
  m.triangles = {{0, 1, 2},   // collinear, c between a and b: the segment [0, 2] x {0}
                 {3, 3, 4}};  // repeated vertex: the segment from (5,0,0) to (5,1,0)
  const TriangleBvh bvh(m, {.leaf_size = 1});
  EXPECT_EQ(bvh.stats().degenerate_faces, 2);
  struct Case {
    Vec3 q;
    double distance;
    int face;
  };
  for (const Case& c : {Case{{1.5, 1, 0}, 1.0, 0}, Case{{-3, 0, 4}, 5.0, 0}, Case{{2.5, 0, 0}, 0.5, 0},
                        Case{{6, 0.5, 0}, 1.0, 1}, Case{{5, 2, 0}, 1.0, 1}}) {
    const ClosestPoint r = bvh.closest_point(c.q);
    EXPECT_EQ(r.face, c.face);
    EXPECT_NEAR(r.distance, c.distance, 1e-15) << c.q.transpose();
    EXPECT_TRUE(r.barycentric.allFinite() && r.point.allFinite());
    expect_consistent(m, c.q, r);
  }
  // The free function gives the same on a face with three equal corners.
  const ClosestPoint p = closest_point_on_triangle(Vec3(0, 3, 4), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  EXPECT_EQ(p.distance, 5.0);
  EXPECT_NEAR(p.barycentric.sum(), 1.0, 1e-15);
}

TEST(TriangleBvh, ThinFaceTakesTheNearerCandidate) {
  // A sliver 1e-9 high: the region test's barycentrics are unreliable, the sides are not.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.5, 1e-9, 0);
  for (const Vec3& q : {Vec3(0.3, 0, 1), Vec3(0.5, 5e-10, -2), Vec3(1.5, 0, 0)}) {
    const ClosestPoint r = closest_point_on_triangle(q, a, b, c);
    EXPECT_NEAR(r.distance, brute_distance_to_face(q, a, b, c), 1e-12) << q.transpose();
    EXPECT_GE(r.barycentric.minCoeff(), 0.0);
  }
}

TEST(TriangleBvh, FilterSkipsFaces) {
  const TriangleMesh m = test::make_torus(30, 15);
  const TriangleBvh bvh(m);
  auto odd = [](int f) { return f % 2 == 1; };
  for (const Vec3& q : random_points(m, 500, 3)) {
    const ClosestPoint r = bvh.closest_point(q, odd);
    ASSERT_TRUE(r.found());
    EXPECT_EQ(r.face % 2, 1);
    EXPECT_NEAR(r.distance, brute_distance(m, q, odd), 1e-12);
  }
  // A filter that keeps nothing gives none; so does an empty mesh.
  EXPECT_FALSE(bvh.closest_point(Vec3::Zero(), [](int) { return false; }).found());
  EXPECT_FALSE(TriangleBvh(TriangleMesh{}).closest_point(Vec3::Zero()).found());
}

TEST(TriangleBvh, MaxDistanceGivesNone) {
  const TriangleMesh m = test::make_sphere(24, 12);
  const TriangleBvh bvh(m);
  const Vec3 q(0.3, -2.0, 0.7);
  const ClosestPoint r = bvh.closest_point(q);
  ASSERT_TRUE(r.found());
  const ClosestPoint inside = bvh.closest_point_within(q, r.distance * (1 + 1e-9));
  EXPECT_EQ(inside.face, r.face);
  EXPECT_EQ(inside.distance, r.distance);
  const ClosestPoint none = bvh.closest_point_within(q, r.distance * (1 - 1e-9));
  EXPECT_FALSE(none.found());
  EXPECT_EQ(none.face, -1);
  EXPECT_TRUE(std::isinf(none.distance));
  EXPECT_FALSE(bvh.closest_point_within(Vec3(100, 0, 0), 10.0).found());
}

TEST(TriangleBvh, RefusesBadInput) {
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 3}};
  EXPECT_THROW(TriangleBvh{m}, InvalidInput);
  m.triangles = {{0, 1, 2}};
  m.points[2].x() = std::nan("");
  EXPECT_THROW(TriangleBvh{m}, InvalidInput);
  EXPECT_THROW(TriangleBvh(test::make_sphere(8, 4), {.leaf_size = 0}), InvalidInput);
}

// A 100k-face tree against brute force on a sample of noisy queries (the build and query cost is
// measured by msp_bench_fit's "project" column, the scan projection through this tree).
TEST(TriangleBvh, LargeMeshAgreesWithBruteForce) {
  const TriangleMesh m = test::make_torus(250, 200);  // 100,000 faces
  const TriangleBvh bvh(m);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 20; ++i) {
    const Vec3 p = m.points[static_cast<std::size_t>(i * 7919) % m.n_vertices()];
    const Vec3 q = p + Vec3(noise(rng), noise(rng), noise(rng));
    EXPECT_NEAR(bvh.closest_point(q).distance, brute_distance(m, q, [](int) { return true; }), 1e-12);
  }
}

}  // namespace
}  // namespace msp
