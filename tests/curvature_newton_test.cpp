// Tests of atlas/metric/curvature_newton: the fixed-pattern Newton driver shared by circle_packing_flow
// and hyperbolic_flow, on synthetic problems with known solutions (no mesh): a convex path-graph
// problem g(u) = L u + e^u − c (Hessian L + diag e^u, SPD), a Laplacian with its constant kernel
// (pinned vertex), and a linear symmetric indefinite system (LU fallback). The schemes themselves
// are tested in circle_packing_flow_test and hyperbolic_metric_test.
#include "msp/atlas/metric/curvature_newton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace msp {
namespace {

// g_i = Σ_j L_ij u_j + s_i e^{u_i} − c_i on the path 0 − 1 − ... − n−1 (L the path Laplacian),
// c chosen so that u* is the solution. s_i = 1: convex; s = 0: the Laplacian alone (kernel =
// constants). jacobian_data = s_i e^{u_i} per vertex.
struct PathProblem {
  int n = 40;
  double s = 1.0;
  std::vector<double> u_star, c;
  int pinned = -1;
  std::vector<int> diag, off_lo, off_hi;  // slots of (i,i), (i+1,i), (i,i+1)

  explicit PathProblem(int size, double exp_weight = 1.0, unsigned seed = 3) : n(size), s(exp_weight) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    u_star.resize(n);
    for (double& x : u_star) x = U(rng);
    if (s == 0.0) {  // the Laplacian's solution is defined up to a constant: fix u*_0 = 0
      const double u0 = u_star[0];
      for (double& x : u_star) x -= u0;
    }
    std::vector<double> g(n), jac;
    c.assign(n, 0.0);
    residual(u_star, g, jac, false);
    c = g;
  }

  void residual(const std::vector<double>& u, std::vector<double>& g, std::vector<double>& jac, bool with_j) const {
    for (int i = 0; i < n; ++i) {
      double Lu = 0.0;
      if (i > 0) Lu += u[i] - u[i - 1];
      if (i + 1 < n) Lu += u[i] - u[i + 1];
      g[i] = Lu + s * std::exp(u[i]) - c[i];
    }
    jac.clear();
    if (with_j)
      for (int i = 0; i < n; ++i) jac.push_back(s * std::exp(u[i]));
  }

  CurvatureNewtonProblem problem() {
    CurvatureNewtonProblem P;
    P.n = n;
    P.pinned = pinned;
    P.evaluate = [this](const std::vector<double>& u, bool with_j, std::vector<double>& g, std::vector<double>& jac) {
      residual(u, g, jac, with_j);
      return 0;
    };
    P.build_pattern = [this] {
      std::vector<std::pair<int, int>> pairs;
      for (int i = 0; i + 1 < n; ++i)
        if (i != pinned && i + 1 != pinned) pairs.emplace_back(i, i + 1);
      FixedSparsePattern pattern(n, pairs);
      diag.assign(n, -1);
      off_lo.assign(n, -1);
      off_hi.assign(n, -1);
      for (int i = 0; i < n; ++i) diag[i] = pattern.slot(i, i);
      for (int i = 0; i + 1 < n; ++i) {
        off_lo[i] = pattern.slot(i + 1, i);
        off_hi[i] = pattern.slot(i, i + 1);
      }
      return pattern;
    };
    P.assemble = [this](const std::vector<double>& jac, double* val) {
      for (int i = 0; i < n; ++i) val[diag[i]] += jac[i];
      for (int i = 0; i + 1 < n; ++i) {
        val[diag[i]] += 1.0;
        val[diag[i + 1]] += 1.0;
        if (off_lo[i] >= 0) {
          val[off_lo[i]] -= 1.0;
          val[off_hi[i]] -= 1.0;
        }
      }
      if (pinned >= 0) val[diag[pinned]] = 1.0;
    };
    P.label = "path";
    P.invalid_start = "are invalid";
    return P;
  }
};

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

FlowControl tight() {
  FlowControl o;
  o.tolerance = 1e-12;
  return o;
}

TEST(CurvatureNewton, FixedSparsePatternIsSymmetricWithDiagonal) {
  const FixedSparsePattern P(4, {{0, 2}, {2, 0}, {1, 3}, {1, 1}});
  EXPECT_EQ(P.matrix().nonZeros(), 4 + 4);  // diagonal + (0,2),(2,0),(1,3),(3,1); duplicates merged
  for (int v = 0; v < 4; ++v) EXPECT_GE(P.slot(v, v), 0);
  EXPECT_GE(P.slot(2, 0), 0);
  EXPECT_GE(P.slot(0, 2), 0);
  EXPECT_GE(P.slot(3, 1), 0);
  EXPECT_EQ(P.slot(0, 1), -1);
  EXPECT_EQ(P.slot(3, 2), -1);
}

TEST(CurvatureNewton, ConvergesQuadraticallyToTheKnownSolution) {
  PathProblem pb(40);
  const CurvatureNewtonReport r = curvature_newton(pb.problem(), std::vector<double>(pb.n, 0.0), tight());
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.stop, CurvatureFlowStop::converged);
  EXPECT_LT(r.max_curvature_error, 1e-12);
  EXPECT_LT(max_diff(r.u, pb.u_star), 1e-11);
  EXPECT_EQ(r.n_factorizations, r.iterations);
  EXPECT_EQ(static_cast<int>(r.error_history.size()), r.iterations + 1);
  EXPECT_EQ(static_cast<int>(r.step_history.size()), r.iterations);
  EXPECT_EQ(r.n_lu_fallbacks, 0);
  EXPECT_LE(r.iterations, 10);
  const ConvergenceRate q = quadratic_convergence(r.error_history);
  EXPECT_GE(q.steps, 1);
  EXPECT_LT(q.constant, 10.0);
  EXPECT_GT(r.timings.factorize, 0.0);
}

TEST(CurvatureNewton, NotAdmissibleTrialsAreHalvedAndCounted) {
  PathProblem pb(20);
  CurvatureNewtonProblem P = pb.problem();
  int refusals = 3;  // refuse the first three trials: the first step taken is 1/8
  P.admissible = [&refusals](const std::vector<double>&) { return refusals-- <= 0; };
  const CurvatureNewtonReport r = curvature_newton(P, std::vector<double>(pb.n, 0.0), tight());
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.n_invalid_trials, 3);
  EXPECT_GE(r.n_step_halvings, 3);
  EXPECT_DOUBLE_EQ(r.step_history.at(0), 0.125);
}

TEST(CurvatureNewton, InvalidStartIsReported) {
  PathProblem pb(10);
  CurvatureNewtonProblem P = pb.problem();
  P.evaluate = [&pb](const std::vector<double>& u, bool wj, std::vector<double>& g, std::vector<double>& jac) {
    pb.residual(u, g, jac, wj);
    return 3;
  };
  const CurvatureNewtonReport r = curvature_newton(P, std::vector<double>(pb.n, 0.0), tight());
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.stop, CurvatureFlowStop::invalid_triangles);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.n_degenerate_faces, 3);
  EXPECT_EQ(r.message, "3 faces of the start metric are invalid");
}

TEST(CurvatureNewton, BudgetAndLineSearchFailure) {
  PathProblem pb(10);
  FlowControl o = tight();
  o.max_iterations = 1;
  CurvatureNewtonReport r = curvature_newton(pb.problem(), std::vector<double>(pb.n, 0.0), o);
  EXPECT_EQ(r.stop, CurvatureFlowStop::max_iterations);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_FALSE(r.ok);
  CurvatureNewtonProblem P = pb.problem();
  P.admissible = [](const std::vector<double>&) { return false; };
  o.max_line_search_steps = 5;
  r = curvature_newton(P, std::vector<double>(pb.n, 0.0), o);
  EXPECT_EQ(r.stop, CurvatureFlowStop::line_search_failed);
  EXPECT_EQ(r.n_invalid_trials, 5);
  EXPECT_EQ(r.u, std::vector<double>(pb.n, 0.0));  // the last accepted iterate
}

TEST(CurvatureNewton, PinnedVertexRemovesTheKernel) {
  PathProblem pb(30, 0.0);  // Laplacian only: singular without the pin
  pb.pinned = 0;
  const CurvatureNewtonReport r = curvature_newton(pb.problem(), std::vector<double>(pb.n, 0.0), tight());
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.u[0], 0.0);
  EXPECT_LT(max_diff(r.u, pb.u_star), 1e-10);
  EXPECT_LE(r.iterations, 2);  // linear: one Newton step
}

TEST(CurvatureNewton, IndefiniteSystemNeedsTheLuFallback) {
  // g(u) = A u − b with A = path Laplacian − 2.5 I (symmetric, indefinite, nonsingular: the
  // eigenvalues are 2 − 2 cos(kπ/12)): Newton
  // solves it in one step if the solver can; CHOLMOD cannot.
  PathProblem pb(12, 0.0);
  CurvatureNewtonProblem P = pb.problem();
  P.evaluate = [&pb](const std::vector<double>& u, bool wj, std::vector<double>& g, std::vector<double>& jac) {
    pb.residual(u, g, jac, false);
    for (int i = 0; i < pb.n; ++i) g[i] -= 2.5 * u[i];
    jac.assign(wj ? pb.n : 0, -2.5);
    return 0;
  };
  const CurvatureNewtonReport no = curvature_newton(P, std::vector<double>(pb.n, 0.0), tight());
  EXPECT_EQ(no.stop, CurvatureFlowStop::solver_failed);
  EXPECT_NE(no.message.find("CHOLMOD"), std::string::npos) << no.message;
  P.lu_fallback = true;
  const CurvatureNewtonReport yes = curvature_newton(P, std::vector<double>(pb.n, 0.0), tight());
  ASSERT_TRUE(yes.ok) << yes.message;
  EXPECT_EQ(yes.iterations, 1);
  EXPECT_EQ(yes.n_lu_fallbacks, 1);
}

TEST(CurvatureNewton, GradientFlowNeedsNoFactorization) {
  PathProblem pb(8);
  FlowControl o;
  o.method = FlowMethod::gradient;
  o.gradient_step = 0.2;
  o.tolerance = 1e-9;
  o.max_iterations = 5000;
  const CurvatureNewtonReport r = curvature_newton(pb.problem(), std::vector<double>(pb.n, 0.0), o);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.n_factorizations, 0);
  EXPECT_LT(max_diff(r.u, pb.u_star), 1e-8);
}

TEST(CurvatureNewton, QuadraticConvergenceMeasure) {
  const ConvergenceRate q = quadratic_convergence({1.0, 0.05, 0.005, 1e-4, 2e-8, 1e-15});
  // Steps from e < 0.1 to e > 1e-13: 0.05→0.005 (C = 2), 0.005→1e-4 (4), 1e-4→2e-8 (2).
  EXPECT_EQ(q.steps, 3);
  EXPECT_DOUBLE_EQ(q.constant, 4.0);
  EXPECT_EQ(quadratic_convergence({1.0}).steps, 0);
}

// A wall the iterates cannot cross (admissible only below it) while the solution lies beyond:
// every step is cut short and the error stays. With stall_window the driver says so early;
// without it, it spends the whole budget.
TEST(CurvatureNewton, StallDetection) {
  PathProblem pb(20);
  const double wall = 0.5 * *std::max_element(pb.u_star.begin(), pb.u_star.end());
  CurvatureNewtonProblem P = pb.problem();
  P.admissible = [wall](const std::vector<double>& u) { return *std::max_element(u.begin(), u.end()) <= wall; };
  FlowControl o = tight();
  o.max_iterations = 100;
  o.stall_window = 4;
  const CurvatureNewtonReport r = curvature_newton(P, std::vector<double>(pb.n, 0.0), o);
  EXPECT_EQ(r.stop, CurvatureFlowStop::stalled) << r.message;
  EXPECT_FALSE(r.ok);
  EXPECT_LT(r.iterations, 30);
  ASSERT_GE(r.step_history.size(), 4u);
  for (std::size_t k = r.step_history.size() - 4; k < r.step_history.size(); ++k) EXPECT_LE(r.step_history[k], 1.0 / 16);
  o.stall_window = 0;
  const CurvatureNewtonReport full = curvature_newton(P, std::vector<double>(pb.n, 0.0), o);
  EXPECT_NE(full.stop, CurvatureFlowStop::stalled);
  EXPECT_FALSE(full.ok);
  // A converging run is never called stalled (full steps from the start).
  FlowControl healthy = tight();
  healthy.stall_window = 1;
  EXPECT_TRUE(curvature_newton(pb.problem(), std::vector<double>(pb.n, 0.0), healthy).ok);
  FlowControl bad;
  bad.stall_window = -1;
  EXPECT_FALSE(bad.is_valid());
}

}  // namespace
}  // namespace msp
