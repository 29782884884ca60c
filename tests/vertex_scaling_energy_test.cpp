// Tests of atlas/metric/vertex_scaling_energy: the SSP 2008 energy, its gradient K − K̄ and its
// Hessian (cotan Laplacian) against finite differences, on a simplicial mesh and a Δ-complex.
#include "msp/atlas/metric/vertex_scaling_energy.h"
#include "atlas_test_meshes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

double energy_at(IntrinsicTriangulation& T, const std::vector<double>& theta, const std::vector<double>& u) {
  T.set_conformal_factors(u);
  return vertex_scaling_energy(T, theta);
}
std::vector<double> gradient_at(IntrinsicTriangulation& T, const std::vector<double>& theta,
                                const std::vector<double>& u) {
  T.set_conformal_factors(u);
  return vertex_scaling_gradient(T, theta);
}

// Checks gradient and Hessian against central differences at u, and the Hessian's spectrum.
void check_derivatives(IntrinsicTriangulation T, const std::vector<double>& u, const char* name) {
  const int n = T.n_vertices();
  // Θ_i = 2π − 0.1 sin(i): arbitrary targets (Gauss-Bonnet is irrelevant for derivatives).
  std::vector<double> theta(n);
  for (int i = 0; i < n; ++i) theta[i] = 2 * pi - 0.1 * std::sin(i);
  T.set_conformal_factors(u);
  ASSERT_EQ(T.n_degenerate_faces(), 0) << name;
  const std::vector<double> g = vertex_scaling_gradient(T, theta);
  // Gradient = K − K̄ with K̄ = 2π − Θ (sign check, SSP 2008 §4).
  const std::vector<double> K = T.curvatures();
  for (int i = 0; i < n; ++i) EXPECT_NEAR(g[i], K[i] - (2 * pi - theta[i]), 1e-13);
  const Eigen::MatrixXd H = Eigen::MatrixXd(vertex_scaling_hessian(T));
  const double h = 1e-5;
  Eigen::VectorXd g_fd(n), g_an(n);
  Eigen::MatrixXd H_fd(n, n);
  for (int j = 0; j < n; ++j) {
    std::vector<double> up = u, um = u;
    up[j] += h;
    um[j] -= h;
    g_fd[j] = (energy_at(T, theta, up) - energy_at(T, theta, um)) / (2 * h);
    g_an[j] = g[j];
    const std::vector<double> gp = gradient_at(T, theta, up), gm = gradient_at(T, theta, um);
    for (int i = 0; i < n; ++i) H_fd(i, j) = (gp[i] - gm[i]) / (2 * h);
  }
  const double grad_err = (g_fd - g_an).norm() / g_an.norm();
  const double hess_err = (H_fd - H).norm() / H.norm();
  EXPECT_LT(grad_err, 1e-6) << name;
  EXPECT_LT(hess_err, 1e-6) << name;
  EXPECT_LT((H - H.transpose()).norm(), 1e-14 * H.norm()) << name;
  // Closed surface: positive semidefinite with the constants as its only kernel.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const Eigen::VectorXd ev = eig.eigenvalues();
  EXPECT_LT(std::abs(ev[0]), 1e-12 * ev[n - 1]) << name;
  EXPECT_GT(ev[1], 1e-6 * ev[n - 1]) << name;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  EXPECT_LT((H * ones).norm(), 1e-13 * H.norm()) << name;
}

TEST(VertexScalingEnergy, DerivativesOnAJitteredTorus) {
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 9, 7, 0.1, 9));
  check_derivatives(T, test::random_vector(T.n_vertices(), 0.1, 4), "jittered torus");
}

TEST(VertexScalingEnergy, DerivativesOnTheGluedOctagonWithLoops) {
  // The fan of the glued octagon has loops (the sides) and 8 parallel spokes between two
  // vertices; subdivided once it still has multi-edges at the cone.
  check_derivatives(test::glued_octagon(), {0.0, 0.05}, "glued octagon");
  IntrinsicTriangulation S = test::midpoint_subdivision(test::glued_octagon());
  check_derivatives(S, test::random_vector(S.n_vertices(), 0.05, 6), "subdivided octagon");
}

TEST(VertexScalingEnergy, ConvexAlongALine) {
  // E restricted to a line is convex: second differences are non-negative.
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 8, 6, 0.1, 2));
  std::vector<double> theta(T.n_vertices(), 2 * pi);
  const std::vector<double> d = test::random_vector(T.n_vertices(), 1.0, 8);
  auto at = [&](double t) {
    std::vector<double> u(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) u[i] = t * d[i];
    return energy_at(T, theta, u);
  };
  for (double t = -0.2; t <= 0.2; t += 0.05) EXPECT_GE(at(t + 0.01) - 2 * at(t) + at(t - 0.01), -1e-12) << t;
}

TEST(VertexScalingEnergy, EnergyDifferencesAreAccurateToTheReportedRounding) {
  // On a regular mesh every face rounds alike, so a plain sum of E's 3F terms drifts by up to
  // F eps |E|; the line search needs E(u+δ) − E(u) to within the reported energy_rounding.
  // Against the second-order model g·δ + ½ δᵀHδ (third-order remainder ~1e-17 here).
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 160, 80));
  const int n = T.n_vertices();
  const std::vector<double> theta(n, 2 * pi);
  std::vector<double> g0, g1;
  T.set_conformal_factors(std::vector<double>(n, 0.0));
  const VertexScalingEvaluation e0 = evaluate_vertex_scaling(T, theta, true, g0);
  const Eigen::SparseMatrix<double> H = vertex_scaling_hessian(T);
  const std::vector<double> d = test::random_vector(n, 1e-6, 21);
  T.set_conformal_factors(d);
  const VertexScalingEvaluation e1 = evaluate_vertex_scaling(T, theta, true, g1);
  Eigen::VectorXd dv(n);
  for (int i = 0; i < n; ++i) dv[i] = d[i];
  NeumaierSum model;
  for (int i = 0; i < n; ++i) model.add(g0[i] * d[i]);
  model.add(0.5 * dv.dot(H * dv));
  const double bound = e0.energy_rounding + e1.energy_rounding;
  EXPECT_LT(std::abs(e1.energy - e0.energy - model.value()), bound);
  EXPECT_LT(bound, 1e-9 * std::abs(e0.energy));  // and the bound is not vacuous
}

TEST(VertexScalingEnergy, NeumaierSumIsCompensated) {
  NeumaierSum s;
  s.add(1.0);
  for (int i = 0; i < 1000; ++i) s.add(1e-17);
  s.add(-1.0);
  EXPECT_NEAR(s.value(), 1e-14, 1e-26);  // a plain loop gives 0
}

}  // namespace
}  // namespace msp
