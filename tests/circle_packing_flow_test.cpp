// Tests of atlas/metric/circle_packing_flow: Newton's method (and the papers' gradient flow) for the
// Thurston and inversive-distance circle-packing metrics on a fixed triangulation. The genus-2
// single-cone runs (which scheme reaches a cone angle of 6π) check that the report is honest
// whatever the outcome.
#include "msp/atlas/metric/circle_packing_flow.h"
#include "msp/atlas/metric/vertex_scaling_flow.h"
#include "atlas_test_meshes.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

// Whatever the outcome: finite values, a converged flag only with a verified error.
void expect_honest(const IntrinsicTriangulation& T, const UnifiedMetric& m, const std::vector<double>& target,
                   const CirclePackingFlowResult& r, double tol) {
  for (double u : r.u) ASSERT_TRUE(std::isfinite(u));
  ASSERT_EQ(static_cast<int>(r.edge_lengths.size()), T.n_edges());
  for (double l : r.edge_lengths) ASSERT_TRUE(std::isfinite(l) && l > 0);
  for (double e : r.error_history) ASSERT_TRUE(std::isfinite(e));
  const UnifiedEvaluation ev = evaluate_unified(T, m, r.u, false);
  EXPECT_EQ(ev.n_degenerate_faces, 0);
  double worst = 0;
  for (int v = 0; v < T.n_vertices(); ++v) worst = std::max(worst, std::abs(ev.curvature[v] - target[v]));
  EXPECT_DOUBLE_EQ(worst, r.max_curvature_error);
  EXPECT_EQ(r.ok, worst < tol);
}

// e_{k+1} ≤ C e_k² once e_k < 0.1 (steps into round-off ignored).
void expect_quadratic(const CirclePackingFlowResult& r, double C) {
  const ConvergenceRate q = quadratic_convergence(r.error_history);
  EXPECT_LT(q.constant, C);
  EXPECT_GE(q.steps, 1) << "no iteration in the quadratic regime was observed";
}

TEST(CirclePackingFlow, TorusFlatThurston) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 40, 20));
  const std::vector<double> target(T.n_vertices(), 0.0);
  for (RadiusInit init : {RadiusInit::face_mean, RadiusInit::face_minimum, RadiusInit::least_squares}) {
    const UnifiedMetric m = make_unified_metric(T, ConformalScheme::thurston, init);
    const CirclePackingFlowResult r = circle_packing_flow(T, m, target);
    expect_honest(T, m, target, r, 1e-10);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LE(r.iterations, 15);
    EXPECT_EQ(r.n_lu_fallbacks, 0);
    expect_quadratic(r, 10.0);
  }
}

TEST(CirclePackingFlow, TorusFlatInversiveDistance) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 40, 20));
  const std::vector<double> target(T.n_vertices(), 0.0);
  for (RadiusInit init : {RadiusInit::face_minimum, RadiusInit::face_mean}) {
    const UnifiedMetric m = make_unified_metric(T, ConformalScheme::inversive_distance, init);
    const CirclePackingFlowResult r = circle_packing_flow(T, m, target);
    expect_honest(T, m, target, r, 1e-10);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LE(r.iterations, 15);
    expect_quadratic(r, 10.0);
  }
}

TEST(CirclePackingFlow, VertexScalingAgreesWithTheFlipFreeYamabeSolver) {
  // The unified code with ε = 0 against the independent vertex_scaling_flow (no flips).
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 20, 10, 0.05, 2));
  const std::vector<double> target(T.n_vertices(), 0.0);
  const UnifiedMetric m = make_unified_metric(T, ConformalScheme::vertex_scaling);
  const CirclePackingFlowResult r = circle_packing_flow(T, m, target);
  ASSERT_TRUE(r.ok) << r.message;
  RicciFlowOptions o;
  o.use_delaunay_flips = false;
  const RicciFlowResult q = vertex_scaling_flow(T, target, o);
  ASSERT_TRUE(q.ok) << q.message;
  // Both fix u at vertex 0 to 0.
  double diff = 0;
  for (int v = 0; v < T.n_vertices(); ++v) diff = std::max(diff, std::abs((r.u[v] - r.u[0]) - (q.u[v] - q.u[0])));
  EXPECT_LT(diff, 1e-8);
}

TEST(CirclePackingFlow, GradientFlowOfThePapers) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 12, 6));
  const std::vector<double> target(T.n_vertices(), 0.0);
  const UnifiedMetric m = make_unified_metric(T, ConformalScheme::thurston);
  CirclePackingFlowOptions opt;
  opt.method = CirclePackingMethod::gradient;
  opt.gradient_step = 0.2;
  opt.max_iterations = 20000;
  opt.tolerance = 1e-9;
  const CirclePackingFlowResult r = circle_packing_flow(T, m, target, opt);
  expect_honest(T, m, target, r, 1e-9);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.n_factorizations, 0);
}

// Genus 2, all curvature −4π at the vertex of highest valence (cone angle 6π). Measurement.
void run_single_cone(const IntrinsicTriangulation& T) {
  ASSERT_EQ(T.euler_characteristic(), -2);
  int cone = 0;
  for (int v = 0; v < T.n_vertices(); ++v) {
    if (T.degree(v) > T.degree(cone)) cone = v;
  }
  std::vector<double> target(T.n_vertices(), 0.0);
  target[cone] = 2 * pi * T.euler_characteristic();
  for (ConformalScheme s : {ConformalScheme::thurston, ConformalScheme::inversive_distance}) {
    for (RadiusInit init : {RadiusInit::face_mean, RadiusInit::face_minimum, RadiusInit::least_squares}) {
      const UnifiedMetric m = make_unified_metric(T, s, init);
      CirclePackingFlowOptions opt;
      opt.max_iterations = 100;
      const CirclePackingFlowResult r = circle_packing_flow(T, m, target, opt);
      expect_honest(T, m, target, r, opt.tolerance);
    }
  }
}

TEST(CirclePackingFlow, GenusTwoSingleConeVoxelPlateMeasurement) {
  run_single_cone(IntrinsicTriangulation::from_mesh(test::voxel_plate(5, 3, {{1, 1}, {3, 1}}, 3)));
}

TEST(CirclePackingFlow, RealMeshesMeasurement) {
  for (const char* name : {"torus.obj", "kitten.nf20k.off"}) {
    SCOPED_TRACE(name);
    const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(read_mesh(test::data_path(name)).mesh);
    const std::vector<double> target(T.n_vertices(), 0.0);
    for (ConformalScheme s : {ConformalScheme::thurston, ConformalScheme::inversive_distance}) {
      const UnifiedMetric m = make_unified_metric(T, s);  // the per-scheme default radii
      const CirclePackingFlowResult r = circle_packing_flow(T, m, target);
      expect_honest(T, m, target, r, 1e-10);
    }
  }
  run_single_cone(IntrinsicTriangulation::from_mesh(read_mesh(test::data_path("eight.off")).mesh));
}

TEST(CirclePackingFlow, RejectsBadInput) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 8, 5));
  const UnifiedMetric m = make_unified_metric(T, ConformalScheme::thurston);
  std::vector<double> target(T.n_vertices(), 0.0);
  target[3] = 1e-6;  // Σ K̄ = 1e-6 ≠ 2πχ = 0
  EXPECT_THROW(circle_packing_flow(T, m, target), InvalidInput);
  target[3] = 0.5e-9;  // within the admitted residual
  EXPECT_NO_THROW(circle_packing_flow(T, m, target));
  EXPECT_THROW(circle_packing_flow(T, m, std::vector<double>(T.n_vertices() + 1, 0.0)), InvalidInput);
  target.assign(T.n_vertices(), 0.0);
  target[0] = std::nan("");
  EXPECT_THROW(circle_packing_flow(T, m, target), InvalidInput);
  target[0] = 0.0;
  CirclePackingFlowOptions bad;
  bad.tolerance = -1;
  EXPECT_THROW(circle_packing_flow(T, m, target, bad), InvalidInput);
  UnifiedMetric wrong = m;
  wrong.eta.pop_back();
  EXPECT_THROW(circle_packing_flow(T, wrong, target), InvalidInput);
}

TEST(CirclePackingFlow, ReportsNonConvergenceHonestly) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 20, 10));
  const std::vector<double> target(T.n_vertices(), 0.0);
  const UnifiedMetric m = make_unified_metric(T, ConformalScheme::thurston);
  CirclePackingFlowOptions opt;
  opt.max_iterations = 1;
  const CirclePackingFlowResult r = circle_packing_flow(T, m, target, opt);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stop, CirclePackingStop::max_iterations);
  EXPECT_EQ(r.iterations, 1);
  expect_honest(T, m, target, r, opt.tolerance);
}

}  // namespace
}  // namespace msp
