// Tests of atlas/metric/vertex_scaling_flow: Newton's method for the vertex-scaling (discrete Yamabe) flow with
// intrinsic Delaunay flips, on generated meshes with analytic answers.
#include "msp/atlas/metric/vertex_scaling_flow.h"
#include "atlas_test_meshes.h"
#include "msp/core/errors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

// Quadratic convergence: once e_k is small, e_{k+1} ≤ C e_k² (ignoring steps into round-off).
void expect_quadratic(const RicciFlowResult& r, double C) {
  int checked = 0;
  for (std::size_t k = 0; k + 1 < r.error_history.size(); ++k) {
    const double e = r.error_history[k], e1 = r.error_history[k + 1];
    if (e < 1e-2 && e1 > 1e-13) {
      EXPECT_LT(e1 / (e * e), C) << "iteration " << k;
      ++checked;
    }
  }
  EXPECT_GE(checked, 1) << "no iteration in the quadratic regime was observed";
}

void expect_curvatures(const RicciFlowResult& r, const std::vector<double>& target, double tol) {
  const std::vector<double> K = r.triangulation.curvatures();
  double worst = 0;
  for (std::size_t v = 0; v < K.size(); ++v) worst = std::max(worst, std::abs(K[v] - target[v]));
  EXPECT_LT(worst, tol);
  for (double l : r.edge_lengths) ASSERT_TRUE(std::isfinite(l) && l > 0);
  for (double u : r.u) ASSERT_TRUE(std::isfinite(u));
  EXPECT_EQ(r.triangulation.n_degenerate_faces(), 0);
}

TEST(RicciFlow, TorusFlatMetricNewton) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 40, 20));
  const std::vector<double> target(T.n_vertices(), 0.0);
  const RicciFlowResult r = vertex_scaling_flow(T, target);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.iterations, 10);
  expect_quadratic(r, 10.0);
  expect_curvatures(r, target, 1e-10);
  const double area = r.triangulation.total_area();
  EXPECT_TRUE(std::isfinite(area) && area > 0) << area;
  EXPECT_TRUE(r.triangulation.is_delaunay_triangulation());
  // The same without flips (the torus stays valid along the Newton path).
  RicciFlowOptions no_flips;
  no_flips.use_delaunay_flips = false;
  const RicciFlowResult q = vertex_scaling_flow(T, target, no_flips);
  ASSERT_TRUE(q.ok) << q.message;
  EXPECT_EQ(q.n_flips, 0u);
  EXPECT_EQ(q.n_analyses, 1);
  expect_curvatures(q, target, 1e-10);
}

TEST(RicciFlow, GradientFlowAlsoConverges) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 12, 6));
  const std::vector<double> target(T.n_vertices(), 0.0);
  RicciFlowOptions opt;
  opt.method = RicciFlowMethod::gradient;
  opt.gradient_step = 0.2;
  opt.max_iterations = 20000;
  opt.tolerance = 1e-9;
  const RicciFlowResult r = vertex_scaling_flow(T, target, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.n_factorizations, 0);
  expect_curvatures(r, target, 1e-9);
}

TEST(RicciFlow, InputMetricIsReproducedAtUZero) {
  // Targets = the input's own curvatures, flips off: converged before any step, lengths exact.
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 10, 7, 0.1, 4));
  RicciFlowOptions opt;
  opt.use_delaunay_flips = false;
  std::vector<double> target = T.curvatures();
  const RicciFlowResult r = vertex_scaling_flow(T, target, opt);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.iterations, 0);
  const std::vector<double> l0 = T.edge_lengths();
  for (int e = 0; e < T.n_edges(); ++e) EXPECT_EQ(r.edge_lengths[e], l0[e]);
  for (double u : r.u) EXPECT_EQ(u, 0.0);
}

TEST(RicciFlow, GenusTwoSingleConeWithFlips) {
  const TriangleMesh mesh = test::voxel_plate(5, 3, {{1, 1}, {3, 1}}, 3);
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(mesh);
  ASSERT_EQ(T.euler_characteristic(), -2);
  // The cone: the vertex of highest valence (ties: the first).
  int cone = 0;
  for (int v = 0; v < T.n_vertices(); ++v) {
    if (T.degree(v) > T.degree(cone)) cone = v;
  }
  std::vector<double> target(T.n_vertices(), 0.0);
  target[cone] = 2 * pi * T.euler_characteristic();  // −4π: cone angle 6π
  const RicciFlowResult r = vertex_scaling_flow(T, target);
  ASSERT_TRUE(r.ok) << r.message;
  expect_curvatures(r, target, 1e-10);
  EXPECT_NEAR(r.triangulation.angle_sums()[cone], 6 * pi, 1e-10);
  EXPECT_GT(r.n_flips, 0u);
  EXPECT_TRUE(r.triangulation.is_delaunay_triangulation());
  EXPECT_EQ(r.triangulation.check_invariants(), "");
}

TEST(RicciFlow, GluedOctagonIsAlreadyTheSolution) {
  const IntrinsicTriangulation T = test::glued_octagon();
  const std::vector<double> target = {0.0, -4 * pi};
  const RicciFlowResult r = vertex_scaling_flow(T, target);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.iterations, 0);
  EXPECT_NEAR(r.u[1] - r.u[0], 0.0, 1e-9);
  EXPECT_EQ(r.n_flips, 0u);
  // Subdivided twice (the metric is still the flat octagon) and started from random u: the
  // flow must come back to a constant u (the flat cone metric is unique up to scale).
  const IntrinsicTriangulation S = test::midpoint_subdivision(test::midpoint_subdivision(T));
  std::vector<double> t2(S.n_vertices(), 0.0);
  t2[1] = -4 * pi;
  RicciFlowOptions opt;
  opt.initial_u = test::random_vector(S.n_vertices(), 1.0, 3);
  opt.gauge_vertex = 5;
  const RicciFlowResult q = vertex_scaling_flow(S, t2, opt);
  ASSERT_TRUE(q.ok) << q.message;
  EXPECT_GT(q.n_flips, 0u);
  for (double u : q.u) EXPECT_NEAR(u, q.u[5], 1e-9);
  expect_curvatures(q, t2, 1e-10);
}

TEST(RicciFlow, FixedBoundaryCurvatureOnADisk) {
  // A planar (sheared) grid: interior flat, boundary curvature as the input's own, from a
  // random start: the solution is the input metric up to scale (u constant). The input is made
  // intrinsic Delaunay by metric-preserving (Euclidean) flips first: with Ptolemy flips the
  // base point u = 0 of a non-Delaunay input is the Delaunay metric of its hyperbolic
  // structure, which has other angles (GSC 2021, §2.4), so u = const would not be the answer.
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::grid_disk(12));
  T.flip_to_delaunay(FlipKind::euclidean);
  const std::vector<double> target = T.curvatures();
  RicciFlowOptions opt;
  opt.initial_u = test::random_vector(T.n_vertices(), 0.5, 5);
  const RicciFlowResult r = vertex_scaling_flow(T, target, opt);
  ASSERT_TRUE(r.ok) << r.message;
  for (double u : r.u) EXPECT_NEAR(u, r.u[0], 1e-9);
  expect_curvatures(r, target, 1e-10);
  // Uniform boundary curvature 2π/n_b (a circle-like boundary): converges too.
  std::vector<double> circle(T.n_vertices(), 0.0);
  int nb = 0;
  for (int v = 0; v < T.n_vertices(); ++v) nb += T.is_boundary_vertex(v);
  for (int v = 0; v < T.n_vertices(); ++v) circle[v] = T.is_boundary_vertex(v) ? 2 * pi / nb : 0.0;
  const RicciFlowResult c = vertex_scaling_flow(T, circle);
  ASSERT_TRUE(c.ok) << c.message;
  expect_curvatures(c, circle, 1e-10);
}

TEST(RicciFlow, RejectsBadInput) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 8, 6));
  std::vector<double> target(T.n_vertices(), 0.0);
  target[0] = 1e-6;  // Σ K̄ = 1e-6 ≠ 2πχ = 0
  try {
    vertex_scaling_flow(T, target);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("Gauss-Bonnet"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("residual"), std::string::npos) << e.what();
  }
  target[0] = 0.0;
  EXPECT_NO_THROW(vertex_scaling_flow(T, target));
  EXPECT_THROW(vertex_scaling_flow(T, std::vector<double>(3, 0.0)), InvalidInput);
  RicciFlowOptions bad;
  bad.tolerance = -1;
  std::string why;
  EXPECT_FALSE(bad.is_valid(&why));
  EXPECT_NE(why.find("tolerance"), std::string::npos);
  EXPECT_THROW(vertex_scaling_flow(T, target, bad), InvalidInput);
  RicciFlowOptions nan_start;
  nan_start.initial_u.assign(T.n_vertices(), std::nan(""));
  EXPECT_THROW(vertex_scaling_flow(T, target, nan_start), InvalidInput);
}

// Regression (1000x500 torus stalled at 4.5e-10 with line_search_failed, 316x158 at 4.5e-8):
// near the solution the predicted decrease of a Newton step is far below the rounding of E
// (~1e6 at 1e5 faces), and the energy was summed naively, with an error (1e-6 here) that its
// own rounding estimate (3e-9) did not cover, so every step looked like an increase.
TEST(RicciFlow, TorusWith100kFacesConvergesBelowTheEnergyRounding) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 316, 158));
  const std::vector<double> target(T.n_vertices(), 0.0);
  const RicciFlowResult r = vertex_scaling_flow(T, target);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.iterations, 3);
  EXPECT_EQ(r.n_step_halvings, 0);
  expect_curvatures(r, target, 1e-10);
}

TEST(RicciFlow, LineSearchAcceptanceRule) {
  const double c = 1e-4;
  // Far from the solution: plain Armijo.
  EXPECT_TRUE(accept_line_search_step({10.0, 1e-12, 1.0}, {9.0, 1e-12, 2.0}, 1.0, -1.0, c));
  EXPECT_FALSE(accept_line_search_step({10.0, 1e-12, 1.0}, {10.0, 1e-12, 0.1}, 1.0, -1.0, c));
  // The 10⁶-face torus one step before convergence: E ~ 1.5e7 with rounding ~4e-8, predicted
  // decrease 1e-10; the computed energy even rose (by less than its rounding) while the
  // gradient fell by three orders: a full Newton step must be accepted.
  const LineSearchPoint now{15088220.626443615, 3.8e-8, 1e-7};
  EXPECT_TRUE(accept_line_search_step(now, {now.energy + 2e-8, 3.8e-8, 1e-10}, 1.0, -1e-10, c));
  // ... but not if the gradient did not decrease, or E rose beyond its rounding.
  EXPECT_FALSE(accept_line_search_step(now, {now.energy + 2e-8, 3.8e-8, 2e-7}, 1.0, -1e-10, c));
  EXPECT_FALSE(accept_line_search_step(now, {now.energy + 1e-6, 3.8e-8, 1e-10}, 1.0, -1e-10, c));
  // A predicted decrease the energy can resolve is judged by Armijo alone.
  EXPECT_FALSE(accept_line_search_step(now, {now.energy + 2e-8, 3.8e-8, 1e-10}, 1.0, -1e-3, c));
  // Never non-finite values.
  EXPECT_FALSE(accept_line_search_step(now, {std::nan(""), 3.8e-8, 1e-10}, 1.0, -1e-10, c));
  EXPECT_FALSE(accept_line_search_step(now, {now.energy, 3.8e-8, std::nan("")}, 1.0, -1e-10, c));
}

TEST(RicciFlow, GaussBonnetResidualOfTheTargetIsProjectedOut) {
  // The glued octagon has 2 vertices: the admitted residual 9e-10 (≤ 1e-9) left in the target
  // would make the error at least 4.5e-10 > 1e-10 forever.
  const IntrinsicTriangulation T = test::glued_octagon();
  const std::vector<double> target = {0.0, -4 * pi + 9e-10};
  const RicciFlowResult r = vertex_scaling_flow(T, target);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.gauss_bonnet_residual, 9e-10, 1e-15);
  ASSERT_EQ(r.target_curvature.size(), 2u);
  EXPECT_NEAR(r.target_curvature[0] + r.target_curvature[1], -4 * pi, 1e-14);
  EXPECT_NEAR(r.target_curvature[0], -4.5e-10, 1e-15);
  expect_curvatures(r, r.target_curvature, 1e-10);
}

// ---- Dirichlet (fixed) vertices ----

std::vector<char> boundary_mask(const IntrinsicTriangulation& T) {
  std::vector<char> b(T.n_vertices(), 0);
  for (int v = 0; v < T.n_vertices(); ++v) b[v] = T.is_boundary_vertex(v) ? 1 : 0;
  return b;
}

// max |K_i − K̄_i| over the free vertices, and checks that the fixed u did not move.
void expect_free_boundary_solution(const RicciFlowResult& r, const RicciFlowOptions& opt, const std::vector<double>& target) {
  ASSERT_TRUE(r.ok) << r.message;
  const std::vector<double> K = r.triangulation.curvatures();
  double worst = 0.0, total = 0.0;
  for (std::size_t v = 0; v < K.size(); ++v) {
    total += K[v];
    if (opt.fixed_vertices[v]) {
      EXPECT_EQ(r.u[v], opt.initial_u.empty() ? 0.0 : opt.initial_u[v]) << "fixed vertex " << v << " moved";
    } else {
      worst = std::max(worst, std::abs(K[v] - target[v]));
    }
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_NEAR(total, 2 * pi * r.triangulation.euler_characteristic(), 1e-9);  // Gauss-Bonnet of the result
  for (double l : r.edge_lengths) ASSERT_TRUE(std::isfinite(l) && l > 0);
  EXPECT_EQ(r.triangulation.n_degenerate_faces(), 0);
}

TEST(RicciFlow, FlatDiskWithFixedBoundaryIsItsOwnSolution) {
  // Planar disk, u = 0 on the boundary, K̄ = 0 inside: u ≡ 0 is the solution (exactly: the
  // input is flat, so the flow must not move at all). Made Delaunay by metric-preserving flips.
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::grid_disk(12));
  T.flip_to_delaunay(FlipKind::euclidean);
  std::vector<double> target(T.n_vertices(), 0.0);
  RicciFlowOptions opt;
  opt.fixed_vertices = boundary_mask(T);
  for (int v = 0; v < T.n_vertices(); ++v) {
    if (opt.fixed_vertices[v]) target[v] = std::nan("");  // ignored at fixed vertices
  }
  const RicciFlowResult r = vertex_scaling_flow(T, target, opt);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.iterations, 0);
  for (double u : r.u) EXPECT_EQ(u, 0.0);
  EXPECT_EQ(r.gauss_bonnet_residual, 0.0);
  const std::vector<double> l0 = T.edge_lengths();
  for (int e = 0; e < T.n_edges(); ++e) EXPECT_EQ(r.edge_lengths[e], l0[e]);
  // From a random interior start the flow comes back to u = 0.
  RicciFlowOptions from_random = opt;
  from_random.initial_u = test::random_vector(T.n_vertices(), 0.5, 11);
  for (int v = 0; v < T.n_vertices(); ++v) {
    if (opt.fixed_vertices[v]) from_random.initial_u[v] = 0.0;
  }
  const RicciFlowResult q = vertex_scaling_flow(T, target, from_random);
  std::vector<double> zero(T.n_vertices(), 0.0);
  expect_free_boundary_solution(q, from_random, zero);
  for (double u : q.u) EXPECT_NEAR(u, 0.0, 1e-9);
  expect_quadratic(q, 10.0);
}

TEST(RicciFlow, FreeBoundaryOnACurvedDisk) {
  // A paraboloid cap over the grid: curved inside; u = 0 on the boundary, K̄ = 0 inside.
  TriangleMesh mesh = test::grid_disk(30);
  for (Vec3& p : mesh.points) p.z() = 0.8 * ((p.x() - 0.5) * (p.x() - 0.5) + (p.y() - 0.5) * (p.y() - 0.5));
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(mesh);
  const std::vector<double> target(T.n_vertices(), 0.0);
  RicciFlowOptions opt;
  opt.fixed_vertices = boundary_mask(T);
  const RicciFlowResult r = vertex_scaling_flow(T, target, opt);
  expect_free_boundary_solution(r, opt, target);
  EXPECT_LE(r.iterations, 8);
}

// Open tube with a waist, n around, m rings along z (both ends are boundary loops).
TriangleMesh vase_mesh(int n, int m) {
  TriangleMesh mesh;
  for (int j = 0; j <= m; ++j) {
    const double z = 3.0 * j / m, r = 1.0 + 0.4 * std::sin(2 * pi * z / 3.0);
    for (int i = 0; i < n; ++i) {
      const double phi = 2 * pi * i / n;
      mesh.points.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
  }
  auto id = [&](int i, int j) { return j * n + (i % n); };
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return mesh;
}

TEST(RicciFlow, FreeBoundaryOnACylinder) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(vase_mesh(40, 30));
  ASSERT_EQ(T.euler_characteristic(), 0);
  const std::vector<double> target(T.n_vertices(), 0.0);
  RicciFlowOptions opt;
  opt.fixed_vertices = boundary_mask(T);
  const RicciFlowResult r = vertex_scaling_flow(T, target, opt);
  expect_free_boundary_solution(r, opt, target);
  // One loop fixed (z = 0), the other free with geodesic curvature 0 (a straight boundary).
  RicciFlowOptions one_loop;
  one_loop.fixed_vertices.assign(T.n_vertices(), 0);
  for (int v = 0; v < 40; ++v) one_loop.fixed_vertices[v] = 1;
  one_loop.initial_u = test::random_vector(T.n_vertices(), 0.2, 12);
  const RicciFlowResult q = vertex_scaling_flow(T, target, one_loop);
  expect_free_boundary_solution(q, one_loop, target);
}

TEST(RicciFlow, RejectsBadFixedVertices) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::grid_disk(4));
  const std::vector<double> target(T.n_vertices(), 0.0);
  RicciFlowOptions opt;
  opt.fixed_vertices.assign(T.n_vertices() + 1, 0);
  EXPECT_THROW(vertex_scaling_flow(T, target, opt), InvalidInput);
  opt.fixed_vertices.assign(T.n_vertices(), 2);
  std::string why;
  EXPECT_FALSE(opt.is_valid(&why));
  EXPECT_NE(why.find("fixed_vertices"), std::string::npos);
  // A free vertex's target must still be finite.
  opt.fixed_vertices = boundary_mask(T);
  std::vector<double> bad = target;
  for (int v = 0; v < T.n_vertices(); ++v) {
    if (!opt.fixed_vertices[v]) {
      bad[v] = std::nan("");
      break;
    }
  }
  EXPECT_THROW(vertex_scaling_flow(T, bad, opt), InvalidInput);
}

TEST(RicciFlow, ReportsNonConvergenceHonestly) {
  // Two iterations are not enough from a far start: converged must be false, values finite.
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 20, 10));
  RicciFlowOptions opt;
  opt.max_iterations = 1;
  const RicciFlowResult r = vertex_scaling_flow(T, std::vector<double>(T.n_vertices(), 0.0), opt);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stop, RicciFlowStop::max_iterations);
  EXPECT_GE(r.max_curvature_error, opt.tolerance);
  for (double u : r.u) EXPECT_TRUE(std::isfinite(u));
}

}  // namespace
}  // namespace msp
