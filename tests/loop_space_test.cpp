// Tests of spline/loop_space.h: the Loop limit surface through OpenSubdiv's patch table,
// checked against OpenSubdiv's independent limit masks (Far::PrimvarRefiner::Limit), finite
// differences, affine reproduction and smoothness across edges.
#include "msp/spline/loop_space.h"

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace msp {
namespace {

Eigen::Vector3d random_barycentric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  double a = u(rng), b = u(rng);
  if (a + b > 1) {
    a = 1 - a;
    b = 1 - b;
  }
  return {1 - a - b, a, b};
}

TriangleMesh eight() { return read_mesh(test::data_path("eight.off")).mesh; }

int valence(const TriangleMesh& mesh, int v) {
  int n = 0;
  for (const Triangle& t : mesh.triangles)
    for (int c : t) n += c == v;
  return n;  // faces at v (= edges at v for a closed mesh)
}

// Σ N = 1, Σ ∂N = 0, Σ ∂²N = 0 at random points.
void check_partition_of_unity(const TriangleMesh& mesh, const char* name) {
  const LoopSpace space(mesh);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> face(0, space.n_faces() - 1);
  BasisRow row;
  std::vector<double> uu, uv, vv;
  double err_value = 0, err_grad = 0, err_second = 0;
  for (int k = 0; k < 3000; ++k) {
    const int f = face(rng);
    space.basis_second(f, random_barycentric(rng), row, uu, uv, vv);
    double s = 0, su = 0, sv = 0, s2 = 0, s3 = 0, s4 = 0;
    for (std::size_t m = 0; m < row.size(); ++m) {
      s += row.value[m];
      su += row.du[m];
      sv += row.dv[m];
      s2 += uu[m];
      s3 += uv[m];
      s4 += vv[m];
    }
    err_value = std::max(err_value, std::abs(s - 1));
    err_grad = std::max({err_grad, std::abs(su), std::abs(sv)});
    err_second = std::max({err_second, std::abs(s2), std::abs(s3), std::abs(s4)});
  }
  EXPECT_LT(err_value, 1e-12) << name;
  EXPECT_LT(err_grad, 1e-12 * 1e2) << name;  // derivative weights scale with 1/edge length
  EXPECT_LT(err_second, 1e-8) << name;
}

TEST(LoopSpace, InterfaceBasics) {
  const TriangleMesh mesh = test::make_sphere(10, 7);
  const LoopSpace space(mesh);
  EXPECT_EQ(space.scheme(), "loop");
  EXPECT_EQ(space.degree(), 4);
  EXPECT_EQ(space.n_control_points(), static_cast<int>(mesh.n_vertices()));
  EXPECT_EQ(space.n_faces(), static_cast<int>(mesh.n_faces()));
  EXPECT_EQ(space.initial_controls(mesh.points), mesh.points);
  for (int f = 0; f < space.n_faces(); ++f) {
    EXPECT_TRUE(space.in_domain(f));
    const auto h = space.triangulation().face_halfedges(f);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(space.triangulation().tail(h[c]), mesh.triangles[f][c]);
    // uv frame: the face's own edge lengths.
    const auto q = space.uv_corners(f);
    const Triangle& t = mesh.triangles[f];
    EXPECT_EQ(q[0], Eigen::Vector2d::Zero());
    EXPECT_EQ(q[1].y(), 0.0);
    EXPECT_GT(q[2].y(), 0.0);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR((q[(c + 1) % 3] - q[c]).norm(), (mesh.points[t[(c + 1) % 3]] - mesh.points[t[c]]).norm(), 1e-14);
  }
}

TEST(LoopSpace, PartitionOfUnitySphere) { check_partition_of_unity(test::make_sphere(12, 8), "sphere"); }
TEST(LoopSpace, PartitionOfUnityGenus2) { check_partition_of_unity(eight(), "eight"); }
TEST(LoopSpace, PartitionOfUnityDiskWithBoundary) { check_partition_of_unity(test::make_disk(4, 10), "disk"); }

// Loop subdivision is affine invariant and reproduces planes: controls on z = ax + by + c give
// a limit surface in that plane, with tangents in it and vanishing second derivatives normal to it.
TEST(LoopSpace, ReproducesPlanes) {
  for (const TriangleMesh& mesh : {eight(), test::make_disk(3, 9)}) {
    const LoopSpace space(mesh);
    const double a = 0.3, b = -0.7, c = 0.2;
    std::vector<Vec3> control = mesh.points;
    for (Vec3& p : control) p.z() = a * p.x() + b * p.y() + c;
    const Vec3 n = Vec3(a, b, -1).normalized();
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> face(0, space.n_faces() - 1);
    BasisRow row;
    std::vector<double> uu, uv, vv;
    double off_plane = 0, off_tangent = 0, off_second = 0;
    for (int k = 0; k < 2000; ++k) {
      const int f = face(rng);
      space.basis_second(f, random_barycentric(rng), row, uu, uv, vv);
      const SplinePoint p = combine(row, control);
      Vec3 suu = Vec3::Zero();
      for (std::size_t m = 0; m < row.size(); ++m) suu += (uu[m] + uv[m] + vv[m]) * control[row.control[m]];
      off_plane = std::max(off_plane, std::abs(p.position.dot(n) + c / Vec3(a, b, -1).norm()));
      off_tangent = std::max({off_tangent, std::abs(p.du.dot(n)) / p.du.norm(), std::abs(p.dv.dot(n)) / p.dv.norm()});
      off_second = std::max(off_second, std::abs(suu.dot(n)));
    }
    EXPECT_LT(off_plane, 1e-12);
    EXPECT_LT(off_tangent, 1e-12);
    EXPECT_LT(off_second, 1e-8);
  }
}

// The patch table at a corner of a face equals OpenSubdiv's limit mask of that vertex
// (PrimvarRefiner::Limit on the unrefined mesh, an independent code path). This also pins the
// ptex parameterisation: barycentric e_c ↔ corner c of triangles[f].
TEST(LoopSpace, CornersAreVertexLimitPoints) {
  for (const TriangleMesh& mesh : {eight(), test::make_sphere(9, 6), test::make_disk(3, 7)}) {
    const LoopSpace space(mesh);
    std::mt19937 rng(11);
    std::normal_distribution<double> g(0, 0.05);
    std::vector<Vec3> control = mesh.points;
    for (Vec3& p : control) p += Vec3(g(rng), g(rng), g(rng));
    const std::vector<Vec3> limit = space.limit_points(control);
    double err_regular = 0, err_extraordinary = 0;
    int n_regular = 0, n_extraordinary = 0;
    for (int f = 0; f < space.n_faces(); ++f) {
      for (int c = 0; c < 3; ++c) {
        Eigen::Vector3d bary = Eigen::Vector3d::Zero();
        bary[c] = 1;
        const int v = mesh.triangles[f][c];
        const double err = (space.evaluate(control, f, bary).position - limit[v]).norm();
        const bool boundary = space.triangulation().is_boundary_vertex(v);
        const bool regular = valence(mesh, v) == (boundary ? 3 : 6);
        (regular ? err_regular : err_extraordinary) = std::max(regular ? err_regular : err_extraordinary, err);
        ++(regular ? n_regular : n_extraordinary);
      }
    }
    EXPECT_GT(n_extraordinary, 0);
    EXPECT_GT(n_regular, 0);
    EXPECT_LT(err_regular, 1e-12);
    EXPECT_LT(err_extraordinary, 1e-12);
  }
}

// A valence-6 vertex: Loop's limit mask is (1 − 6 χ) v + χ Σ neighbours, χ = 1/(6 + 3/(8 β)),
// β = 1/16 for n = 6, i.e. χ = 1/12 (Loop 1987; Hoppe et al. 1994 "Piecewise smooth surface
// reconstruction", Table 1).
TEST(LoopSpace, RegularVertexLimitMask) {
  const TriangleMesh mesh = eight();
  const LoopSpace space(mesh);
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> control(mesh.n_vertices());
  for (Vec3& p : control) p = Vec3(g(rng), g(rng), g(rng));
  int checked = 0;
  for (int f = 0; f < space.n_faces() && checked < 20; ++f) {
    const int v = mesh.triangles[f][0];
    if (valence(mesh, v) != 6) continue;
    std::vector<int> nb;
    for (const Triangle& t : mesh.triangles)
      for (int c = 0; c < 3; ++c)
        if (t[c] == v) nb.push_back(t[(c + 1) % 3]);
    Vec3 expected = 0.5 * control[v];
    for (int w : nb) expected += control[w] / 12;
    EXPECT_LT((space.evaluate(control, f, Eigen::Vector3d(1, 0, 0)).position - expected).norm(), 1e-12);
    ++checked;
  }
  EXPECT_EQ(checked, 20);
}

// First derivatives against central differences of evaluate() in the uv frame, second
// derivatives against central differences of the first.
TEST(LoopSpace, DerivativesMatchFiniteDifferences) {
  for (const TriangleMesh& mesh : {eight(), test::make_irregular_torus(2, 0.7, 14, 8, 0.2, 5)}) {
  const LoopSpace space(mesh);
  const std::vector<Vec3>& control = mesh.points;
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> face(0, space.n_faces() - 1);
  double err1 = 0, err2 = 0;
  BasisRow row;
  std::vector<double> uu, uv, vv;
  for (int k = 0; k < 500; ++k) {
    const int f = face(rng);
    // Keep away from the face's sides, so that the stencil stays in the face.
    Eigen::Vector3d bary = random_barycentric(rng);
    bary = 0.8 * bary + Eigen::Vector3d::Constant(0.2 / 3);
    const auto q = space.uv_corners(f);
    const Eigen::Vector2d p = bary[0] * q[0] + bary[1] * q[1] + bary[2] * q[2];
    Eigen::Matrix2d J;
    J << q[1] - q[0], q[2] - q[0];
    auto bary_of = [&](const Eigen::Vector2d& x) {
      const Eigen::Vector2d st = J.inverse() * (x - q[0]);
      return Eigen::Vector3d(1 - st.x() - st.y(), st.x(), st.y());
    };
    // h small: near extraordinary vertices the second derivative jumps across the borders of
    // the Gregory end caps (the surface is C¹ there, not C²), which a larger step straddles.
    const double h = 1e-5 * (q[1] - q[0]).norm();
    space.basis_second(f, bary, row, uu, uv, vv);
    const SplinePoint s = combine(row, control);
    Vec3 s_uu = Vec3::Zero(), s_uv = Vec3::Zero(), s_vv = Vec3::Zero();
    for (std::size_t m = 0; m < row.size(); ++m) {
      s_uu += uu[m] * control[row.control[m]];
      s_uv += uv[m] * control[row.control[m]];
      s_vv += vv[m] * control[row.control[m]];
    }
    const Eigen::Vector2d eu(h, 0), ev(0, h);
    const SplinePoint pu = space.evaluate(control, f, bary_of(p + eu)), mu = space.evaluate(control, f, bary_of(p - eu));
    const SplinePoint pv = space.evaluate(control, f, bary_of(p + ev)), mv = space.evaluate(control, f, bary_of(p - ev));
    const Vec3 fd_u = (pu.position - mu.position) / (2 * h), fd_v = (pv.position - mv.position) / (2 * h);
    const double scale1 = std::max(s.du.norm(), s.dv.norm());
    err1 = std::max({err1, (fd_u - s.du).norm() / scale1, (fd_v - s.dv).norm() / scale1});
    const Vec3 fd_uu = (pu.du - mu.du) / (2 * h), fd_uv = (pv.du - mv.du) / (2 * h), fd_vv = (pv.dv - mv.dv) / (2 * h);
    const double scale2 = std::max({s_uu.norm(), s_uv.norm(), s_vv.norm(), 1.0});
    err2 = std::max({err2, (fd_uu - s_uu).norm() / scale2, (fd_uv - s_uv).norm() / scale2,
                     (fd_vv - s_vv).norm() / scale2});
  }
  EXPECT_LT(err1, 1e-6);
  EXPECT_LT(err2, 1e-4);
  }
}

// Smoothness across every interior edge: the same point seen from both faces has the same
// position and tangent plane.
TEST(LoopSpace, C1AcrossEdges) {
  // The irregular torus has random diagonals, hence many extraordinary vertices; samples at
  // λ = 0.003 and 0.997 lie in the Gregory end caps (parameter size 2^-4) at the edge's ends.
  for (const TriangleMesh& mesh : {eight(), test::make_disk(3, 8), test::make_irregular_torus(2, 0.7, 14, 8, 0.2, 5)}) {
    const LoopSpace space(mesh);
    const IntrinsicTriangulation& T = space.triangulation();
    std::mt19937 rng(23);
    std::normal_distribution<double> g(0, 0.03);
    std::vector<Vec3> control = mesh.points;
    for (Vec3& p : control) p += Vec3(g(rng), g(rng), g(rng));
    std::uniform_real_distribution<double> u(0, 1);
    auto corner_of = [&](int f, int v) {
      for (int c = 0; c < 3; ++c)
        if (mesh.triangles[f][c] == v) return c;
      return -1;
    };
    double jump_position = 0, jump_angle = 0;
    for (int e = 0; e < T.n_edges(); ++e) {
      if (T.is_boundary_edge(e)) continue;
      const int h = T.edge_halfedge(e), a = T.tail(h), b = T.head(h);
      const int f = T.face(h), g2 = T.face(T.twin(h));
      for (int k = 0; k < 5; ++k) {
        const double lambda = k == 0 ? 0.5 : k == 1 ? 0.003 : k == 2 ? 0.997 : u(rng);
        Eigen::Vector3d bf = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
        bf[corner_of(f, a)] = 1 - lambda;
        bf[corner_of(f, b)] = lambda;
        bg[corner_of(g2, a)] = 1 - lambda;
        bg[corner_of(g2, b)] = lambda;
        const SplinePoint pf = space.evaluate(control, f, bf), pg = space.evaluate(control, g2, bg);
        jump_position = std::max(jump_position, (pf.position - pg.position).norm());
        jump_angle = std::max(jump_angle, std::atan2(pf.normal.cross(pg.normal).norm(), pf.normal.dot(pg.normal)));
      }
    }
    EXPECT_LT(jump_position, 1e-12);
    EXPECT_LT(jump_angle, 1e-8);
  }
}

// Other isolation levels, and a mesh with no extraordinary vertex at all (a valence-6 torus:
// no adaptive refinement, no end caps, every patch a box spline on base vertices).
TEST(LoopSpace, IsolationLevelsAndAllRegularMesh) {
  struct Case {
    TriangleMesh mesh;
    int level;
  };
  for (const Case& c : {Case{eight(), 1}, Case{eight(), 8}, Case{test::make_torus(12, 8), 4}}) {
    LoopOptions options;
    options.isolation_level = c.level;
    const LoopSpace space(c.mesh, options);
    const std::vector<Vec3> limit = space.limit_points(c.mesh.points);
    std::mt19937 rng(2);
    std::uniform_int_distribution<int> face(0, space.n_faces() - 1);
    BasisRow row;
    double err_unity = 0, err_corner = 0;
    for (int k = 0; k < 500; ++k) {
      const int f = face(rng);
      space.basis(f, random_barycentric(rng), row);
      double sum = 0;
      for (double w : row.value) sum += w;
      err_unity = std::max(err_unity, std::abs(sum - 1));
      const int corner = k % 3;
      Eigen::Vector3d bary = Eigen::Vector3d::Zero();
      bary[corner] = 1;
      err_corner = std::max(err_corner, (space.evaluate(c.mesh.points, f, bary).position - limit[c.mesh.triangles[f][corner]]).norm());
    }
    EXPECT_LT(err_unity, 1e-12);
    EXPECT_LT(err_corner, 1e-12);
  }
}

TEST(LoopSpace, FairingNodesAreAQuadrature) {
  const TriangleMesh mesh = test::make_sphere(8, 6);
  const LoopSpace space(mesh);
  for (int f = 0; f < space.n_faces(); ++f) {
    const std::vector<FairingNode> nodes = space.fairing_nodes(f);
    ASSERT_EQ(nodes.size(), 9u);
    const auto q = space.uv_corners(f);
    double w = 0;
    for (const FairingNode& n : nodes) {
      w += n.weight;
      ASSERT_EQ(n.uu.size(), n.control.size());
      double s = 0;
      for (double x : n.uu) s += x;
      EXPECT_NEAR(s, 0, 1e-8);
    }
    EXPECT_NEAR(w, 0.5 * q[1].x() * q[2].y(), 1e-14);
  }
}

TEST(LoopSpace, RejectsBadMeshes) {
  TriangleMesh mesh = test::make_sphere(6, 4);
  mesh.triangles[3] = {mesh.triangles[3][0], mesh.triangles[3][0], mesh.triangles[3][2]};
  try {
    const LoopSpace space(mesh);
    FAIL() << "accepted a face with a repeated vertex";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("face 3"), std::string::npos) << e.what();
  }
  TriangleMesh fin = test::make_disk(2, 6);
  fin.points.emplace_back(0, 0, 1);
  fin.triangles.push_back({0, 1, static_cast<int>(fin.points.size()) - 1});  // third face on edge (0, 1)
  EXPECT_THROW(LoopSpace{fin}, InvalidInput);
  LoopOptions bad;
  bad.isolation_level = 0;
  EXPECT_THROW(LoopSpace(test::make_sphere(6, 4), bad), InvalidInput);
}

// Many basis rows at random points stay finite (their cost per point is msp_bench_spline_eval's
// Loop row).
TEST(LoopSpace, ManyBasisEvaluationsAreFinite) {
  const TriangleMesh mesh = eight();
  const LoopSpace space(mesh);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> face(0, space.n_faces() - 1);
  const int n = 100000;
  std::vector<std::pair<int, Eigen::Vector3d>> points(n);
  for (auto& p : points) p = {face(rng), random_barycentric(rng)};
  BasisRow row;
  double sum = 0;
  for (const auto& [f, b] : points) {
    space.basis(f, b, row);
    sum += row.value[0];
  }
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace msp
