// Tests of atlas/hyperbolic/hyperbolic_delaunay_flow: the hyperbolic vertex-scaling flow with
// Ptolemy flips of the λ-lengths sinh(l/2) inside Newton. Checked against mathematics: the
// λ-length Delaunay test agrees with the hyperbolic empty-circle test on angles (GGLSW 2018 II),
// the flow's result has K = 0 recomputed from its lengths, area −2πχ (Gauss–Bonnet), and its
// atlas verifies — on generated genus-2 and genus-3 surfaces with slivers, where the flow on the
// fixed triangulation stalls at a triangle inequality.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/atlas/hyperbolic/hyperbolic_delaunay_flow.h"
#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"
#include "msp/core/errors.h"
#include "tests/test_support.h"

namespace msp {
namespace {

//! Every edge split at its midpoint: the same polyhedral surface with 4× the faces.
TriangleMesh refined(const TriangleMesh& m) {
  TriangleMesh out;
  out.points = m.points;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
    auto [it, inserted] = mid.try_emplace(key, static_cast<int>(out.points.size()));
    if (inserted) out.points.push_back(0.5 * (m.points[a] + m.points[b]));
    return it->second;
  };
  for (const Triangle& t : m.triangles) {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

//! The voxel plate of genus g refined twice, with `slivers` vertices that lie inside a flat square
//! (all neighbours in its plane) moved to 2% of the way from the midpoint of an opposite side of
//! their star: the same embedded surface shape, with triangles of an angle near π.
TriangleMesh slivered_plate(int genus, int slivers, unsigned seed) {
  TriangleMesh m = refined(refined(test::make_genus_surface(genus)));
  std::vector<std::vector<int>> faces_at(m.points.size());
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) faces_at[static_cast<std::size_t>(m.triangles[f][c])].push_back(static_cast<int>(f));
  std::vector<int> inside;  // vertices with all neighbours in one axis plane
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    for (int axis = 0; axis < 3; ++axis) {
      bool flat = true;
      for (int f : faces_at[v])
        for (int c = 0; c < 3; ++c) flat = flat && m.points[m.triangles[f][c]][axis] == m.points[v][axis];
      if (flat) {
        inside.push_back(static_cast<int>(v));
        break;
      }
    }
  }
  std::mt19937 rng(seed);
  std::shuffle(inside.begin(), inside.end(), rng);
  std::vector<char> touched(m.points.size(), 0);
  int moved = 0;
  for (int v : inside) {
    if (moved == slivers) break;
    if (touched[v]) continue;
    const Triangle& t = m.triangles[faces_at[v][rng() % faces_at[v].size()]];
    int k = 0;
    while (t[k] != v) ++k;
    const int j = t[(k + 1) % 3], l = t[(k + 2) % 3];
    const Vec3 mid = 0.5 * (m.points[j] + m.points[l]);
    m.points[v] = mid + 0.02 * (m.points[v] - mid);
    for (int f : faces_at[v])
      for (int c = 0; c < 3; ++c) touched[m.triangles[f][c]] = 1;  // keep the moved stars apart
    ++moved;
  }
  return m;
}

TEST(HyperbolicDelaunayFlow, LambdaLengthTestIsTheHyperbolicEmptyCircleTest) {
  // Random conformal factors on a fixed triangulation: wherever both triangles of an edge are
  // hyperbolic, cos α + cos β of the λ-triangles and GGLSW's angle condition have the same sign.
  const IntrinsicTriangulation mesh = IntrinsicTriangulation::from_mesh(refined(test::make_genus_surface(2)));
  const double scale = uniformization_length_scale(mesh);
  const HyperbolicMetric metric = make_hyperbolic_metric(mesh, HyperbolicScheme::vertex_scaling, scale);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  int compared = 0, delaunay = 0, not_delaunay = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> u(static_cast<std::size_t>(mesh.n_vertices()));
    for (double& x : u) x = U(rng);
    const std::vector<double> l = hyperbolic_edge_lengths(mesh, metric, u);
    std::vector<Triangle> fv, fe;  // the same connectivity with λ = sinh(l/2) as its lengths
    for (int f = 0; f < mesh.n_faces(); ++f) {
      const auto h = mesh.face_halfedges(f);
      fv.push_back({mesh.tail(h[0]), mesh.tail(h[1]), mesh.tail(h[2])});
      fe.push_back({mesh.edge(h[0]), mesh.edge(h[1]), mesh.edge(h[2])});
    }
    std::vector<double> lam(l.size());
    for (std::size_t e = 0; e < l.size(); ++e) lam[e] = std::sinh(l[e] / 2);
    const IntrinsicTriangulation lambda = IntrinsicTriangulation::from_gluing(mesh.n_vertices(), fv, fe, lam);
    for (int e = 0; e < mesh.n_edges(); ++e) {
      const int h = mesh.edge_halfedge(e), t = mesh.twin(h);
      bool valid = true;
      for (int s : {h, t})
        valid = valid && hyperbolic_triangle_inequality(l[mesh.edge(s)], l[mesh.edge(mesh.next(s))],
                                                        l[mesh.edge(mesh.prev(s))]);
      if (!valid) continue;
      const double by_angles = hyperbolic_delaunay_angle_margin(mesh, l, e), by_lambda = lambda.delaunay_margin(e);
      if (std::abs(by_angles) < 1e-9 || std::abs(by_lambda) < 1e-9) continue;  // ties
      ++compared;
      (by_lambda > 0 ? delaunay : not_delaunay) += 1;
      EXPECT_EQ(by_angles > 0, by_lambda > 0) << "edge " << e << ": " << by_angles << " vs " << by_lambda;
    }
  }
  EXPECT_GT(delaunay, 100);
  EXPECT_GT(not_delaunay, 100);  // both cases are exercised
  EXPECT_GT(compared, 1000);
}

TEST(HyperbolicDelaunayFlow, ConvergesWhereTheFixedTriangulationStalls) {
  for (int genus : {2, 3}) {
    SCOPED_TRACE(genus);
    const IntrinsicTriangulation mesh = IntrinsicTriangulation::from_mesh(slivered_plate(genus, 12, 7));
    const double scale = uniformization_length_scale(mesh);
    const std::vector<double> zero(static_cast<std::size_t>(mesh.n_vertices()), 0.0);
    HyperbolicFlowOptions opt;
    opt.tolerance = 1e-12;
    opt.stall_window = 8;
    const HyperbolicFlowResult fixed =
        hyperbolic_flow(mesh, make_hyperbolic_metric(mesh, HyperbolicScheme::vertex_scaling, scale), zero, opt);
    EXPECT_FALSE(fixed.ok);  // the sliver's triangle inequality blocks every step
    EXPECT_GT(fixed.max_curvature_error, 0.1);
    const HyperbolicDelaunayFlowResult r = hyperbolic_delaunay_flow(mesh, scale, zero, opt);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_GT(r.n_flips, 0u);
    EXPECT_LE(r.iterations, 10);
    EXPECT_EQ(r.triangulation.check_invariants(), "");
    // Independent of the flow's own evaluation: the angles of the returned lengths on the returned
    // triangulation sum to 2π at every vertex, and the faces' areas to −2πχ.
    const IntrinsicTriangulation& T = r.triangulation;
    std::vector<double> sum(static_cast<std::size_t>(T.n_vertices()), 0.0);
    double area = 0;
    for (int f = 0; f < T.n_faces(); ++f) {
      const auto h = T.face_halfedges(f);
      const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(
          r.edge_lengths[T.edge(h[1])], r.edge_lengths[T.edge(h[2])], r.edge_lengths[T.edge(h[0])]);
      ASSERT_TRUE(a.valid) << f;
      for (int c = 0; c < 3; ++c) sum[T.tail(h[c])] += a.angle[c];
      area += hyperbolic_triangle_area(a);
    }
    double max_k = 0;
    for (double s : sum) max_k = std::max(max_k, std::abs(2 * std::numbers::pi - s));
    EXPECT_LE(max_k, 1e-10);
    const double chi_area = -2 * std::numbers::pi * mesh.euler_characteristic();
    EXPECT_NEAR(area, chi_area, 1e-8 * chi_area);
    EXPECT_NEAR(r.hyperbolic_area, chi_area, 1e-8 * chi_area);
    // The result is λ-Delaunay, hence Delaunay by the hyperbolic empty-circle test.
    for (int e = 0; e < T.n_edges(); ++e) EXPECT_GE(hyperbolic_delaunay_angle_margin(T, r.edge_lengths, e), -1e-9) << e;
  }
}

TEST(HyperbolicDelaunayFlow, AtlasOnTheMeshStartVerifies) {
  const TriangleMesh mesh = slivered_plate(2, 12, 7);
  HyperbolicAtlasOptions o;
  o.start = HyperbolicStart::mesh;
  const HyperbolicAtlasResult r = compute_hyperbolic_atlas(mesh, o);
  ASSERT_TRUE(r.flow.ok) << r.flow.message;
  EXPECT_EQ(r.start_triangulation, HyperbolicStart::mesh);
  EXPECT_GT(r.flow_flips, 0u);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.verification.max_transition_residual, 1e-9);
  EXPECT_LE(r.group.relation_residual, 1e-8);
  o.delaunay_flips = false;  // the fixed-triangulation flow on the same start
  const HyperbolicAtlasResult fixed = compute_hyperbolic_atlas(mesh, o);
  EXPECT_FALSE(fixed.flow.ok);
  EXPECT_FALSE(fixed.ok);
}

TEST(HyperbolicDelaunayFlow, RejectsBadInput) {
  const IntrinsicTriangulation mesh = IntrinsicTriangulation::from_mesh(test::make_genus_surface(2));
  const std::vector<double> zero(static_cast<std::size_t>(mesh.n_vertices()), 0.0);
  EXPECT_THROW(hyperbolic_delaunay_flow(mesh, 0.0, zero), InvalidInput);
  EXPECT_THROW(hyperbolic_delaunay_flow(mesh, 1.0, std::vector<double>(3, 0.0)), InvalidInput);
  std::vector<double> too_negative = zero;
  too_negative[0] = 2 * std::numbers::pi * mesh.euler_characteristic();  // Σ K̄ = 2πχ: no area left
  EXPECT_THROW(hyperbolic_delaunay_flow(mesh, 1.0, too_negative), InvalidInput);
}

}  // namespace
}  // namespace msp
