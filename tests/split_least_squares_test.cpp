// The split least-squares solver (K ⊗ I₃ by CHOLMOD, conjugate gradients for the coupling) against
// a dense solve of the normal equations assembled here from the blocks' definition.
#include "msp/spline/split_least_squares.h"

#include <gtest/gtest.h>

#include <random>

#include "msp/core/errors.h"

namespace msp {
namespace {

struct Problem {
  int n = 0;
  std::vector<ScalarBlock> scalar;
  std::vector<CoupledBlock> coupled;
  std::vector<const ScalarBlock*> scalar_ptr() const {
    std::vector<const ScalarBlock*> p;
    for (const ScalarBlock& b : scalar) p.push_back(&b);
    return p;
  }
  std::vector<const CoupledBlock*> coupled_ptr() const {
    std::vector<const CoupledBlock*> p;
    for (const CoupledBlock& b : coupled) p.push_back(&b);
    return p;
  }
};

std::vector<int> random_points(std::mt19937& rng, int n, int count) {
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(static_cast<std::size_t>(count));
  return all;
}

//! Every point in a scalar block of a chain (so K is positive definite), plus random blocks; the
//! coupled blocks are weighted by `coupling`.
Problem random_problem(int n, int n_coupled, double coupling, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  auto random_matrix = [&](Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXd m(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) m(i, j) = g(rng);
    return m;
  };
  Problem p;
  p.n = n;
  for (int i = 0; i + 1 < n; ++i) p.scalar.push_back({{i, i + 1}, random_matrix(3, 2), random_matrix(3, 3)});
  for (int k = 0; k < n / 2; ++k) p.scalar.push_back({random_points(rng, n, 4), random_matrix(2, 4), random_matrix(2, 3)});
  for (int k = 0; k < n_coupled; ++k)
    p.coupled.push_back({random_points(rng, n, 3), coupling * random_matrix(2, 9), coupling * random_matrix(2, 1).col(0)});
  return p;
}

//! The 3n × 3n normal equations, unknowns ordered (x, y, z) per point, solved densely.
std::vector<Vec3> dense_solution(const Problem& p) {
  const Eigen::Index m = 3 * p.n;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  for (const ScalarBlock& s : p.scalar)
    for (int xyz = 0; xyz < 3; ++xyz) {
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(s.a.rows(), m);
      for (std::size_t j = 0; j < s.points.size(); ++j) a.col(3 * s.points[j] + xyz) = s.a.col(static_cast<Eigen::Index>(j));
      h += a.transpose() * a;
      b += a.transpose() * s.rhs.col(xyz);
    }
  for (const CoupledBlock& c : p.coupled) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(c.a.rows(), m);
    for (std::size_t j = 0; j < c.points.size(); ++j)
      a.middleCols(3 * c.points[j], 3) = c.a.middleCols(3 * static_cast<Eigen::Index>(j), 3);
    h += a.transpose() * a;
    b += a.transpose() * c.rhs;
  }
  const Eigen::VectorXd x = h.ldlt().solve(b);
  std::vector<Vec3> out(static_cast<std::size_t>(p.n));
  for (int i = 0; i < p.n; ++i) out[static_cast<std::size_t>(i)] = x.segment<3>(3 * i);
  return out;
}

double max_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double worst = 0, size = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm()), size = std::max(size, b[i].norm());
  return worst / size;
}

//! The sum of squares of the problem at x (the blocks' definition, independent of the solver).
double energy_at(const Problem& p, const std::vector<Vec3>& x) {
  double e = 0;
  for (const ScalarBlock& s : p.scalar)
    for (int xyz = 0; xyz < 3; ++xyz) {
      Eigen::VectorXd v = -s.rhs.col(xyz);
      for (std::size_t j = 0; j < s.points.size(); ++j) v += s.a.col(static_cast<Eigen::Index>(j)) * x[static_cast<std::size_t>(s.points[j])][xyz];
      e += v.squaredNorm();
    }
  for (const CoupledBlock& c : p.coupled) {
    Eigen::VectorXd v = -c.rhs;
    for (std::size_t j = 0; j < c.points.size(); ++j) v += c.a.middleCols(3 * static_cast<Eigen::Index>(j), 3) * x[static_cast<std::size_t>(c.points[j])];
    e += v.squaredNorm();
  }
  return e;
}

TEST(SplitLeastSquares, DecoupledProblemIsOneCholesky) {
  const Problem p = random_problem(60, 0, 0, 1);
  const SplitLeastSquaresResult r = solve_split_least_squares(p.n, p.scalar_ptr(), {}, std::vector<Vec3>(60, Vec3::Zero()));
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT(max_difference(r.solution, dense_solution(p)), 1e-12);
}

TEST(SplitLeastSquares, CoupledProblemMatchesTheDenseSolve) {
  for (double coupling : {0.3, 1.0, 3.0}) {
    const Problem p = random_problem(80, 60, coupling, 2);
    const SplitLeastSquaresResult r =
        solve_split_least_squares(p.n, p.scalar_ptr(), p.coupled_ptr(), std::vector<Vec3>(80, Vec3::Ones()));
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_GT(r.iterations, 0);
    // The stopping rule bounds the sum of squares' excess over its minimum (relative 1e-8).
    const std::vector<Vec3> x = dense_solution(p);
    EXPECT_LE(r.energy - energy_at(p, x), 1e-8 * r.energy);
    EXPECT_LT(max_difference(r.solution, x), 1e-3);
  }
}

TEST(SplitLeastSquares, EnergyIsTheSumOfSquares) {
  const Problem p = random_problem(20, 10, 1.0, 3);
  const SplitLeastSquaresResult r = solve_split_least_squares(p.n, p.scalar_ptr(), p.coupled_ptr(), std::vector<Vec3>(20, Vec3::Zero()));
  double e = 0;
  for (const ScalarBlock& s : p.scalar)
    for (int xyz = 0; xyz < 3; ++xyz) {
      Eigen::VectorXd v = -s.rhs.col(xyz);
      for (std::size_t j = 0; j < s.points.size(); ++j) v += s.a.col(static_cast<Eigen::Index>(j)) * r.solution[static_cast<std::size_t>(s.points[j])][xyz];
      e += v.squaredNorm();
    }
  for (const CoupledBlock& c : p.coupled) {
    Eigen::VectorXd v = -c.rhs;
    for (std::size_t j = 0; j < c.points.size(); ++j) v += c.a.middleCols(3 * static_cast<Eigen::Index>(j), 3) * r.solution[static_cast<std::size_t>(c.points[j])];
    e += v.squaredNorm();
  }
  EXPECT_NEAR(r.energy, e, 1e-12 * e);
}

TEST(SplitLeastSquares, EnergyGapBoundHoldsAndDecidesConvergence) {
  const Problem p = random_problem(80, 60, 1.0, 5);
  const double optimum = energy_at(p, dense_solution(p));
  for (int iterations : {1, 3, 6, 1000}) {
    SplitLeastSquaresOptions o;
    o.max_iterations = iterations;
    const SplitLeastSquaresResult r = solve_split_least_squares(p.n, p.scalar_ptr(), p.coupled_ptr(), std::vector<Vec3>(80, Vec3::Ones()), o);
    const double gap = energy_at(p, r.solution) - optimum;
    EXPECT_LE(gap, r.energy_gap_bound * (1 + 1e-9) + 1e-12 * optimum) << iterations << " iterations";
    // ok exactly when the bound is below the rule's threshold.
    EXPECT_EQ(r.ok, r.energy_gap_bound <= o.relative_energy_gap * r.energy) << r.message;
    if (iterations <= 3) {
      EXPECT_FALSE(r.ok) << "an unconverged solve is reported converged: " << r.message;
    }
  }
}

//! A least-squares fit whose normal matrix is ill-conditioned (a stiff chain, weak data, a
//! solution far from the origin, like a fairing-dominated fit of a scan away from the origin):
//! the relative residual ‖HX − B‖/‖B‖ stalls at rounding level far above 1e-11 although the
//! solution is as accurate as double precision allows. Judged by the energy gap it converged.
TEST(SplitLeastSquares, AccurateFitWithAStalledResidualIsNotReportedFailed) {
  std::mt19937 rng(6);
  std::normal_distribution<double> g(0, 1);
  Problem p;
  p.n = 200;
  const Eigen::Vector3d offset(3e2, -2e2, 1e2);
  for (int i = 0; i + 1 < p.n; ++i) {  // stiff differences: weight 1e2
    Eigen::MatrixXd a(1, 2);
    a << -1e2, 1e2;
    p.scalar.push_back({{i, i + 1}, a, Eigen::MatrixXd::Zero(1, 3)});
  }
  for (int i = 0; i < p.n; ++i) {  // weak, noisy data near the offset
    Eigen::MatrixXd a(1, 1);
    a << 1e-2;
    Eigen::MatrixXd b(1, 3);
    for (int c = 0; c < 3; ++c) b(0, c) = 1e-2 * (offset[c] + g(rng));
    p.scalar.push_back({{i}, a, b});
  }
  for (int k = 0; k < 150; ++k) {  // tangent-like coupling rows
    Eigen::MatrixXd a(1, 9);
    for (int j = 0; j < 9; ++j) a(0, j) = 1e-2 * g(rng);
    const std::vector<int> pts = random_points(rng, p.n, 3);
    double b = 0;
    for (int j = 0; j < 3; ++j) b += (a.block(0, 3 * j, 1, 3) * offset)(0, 0) + 1e-2 * g(rng);
    p.coupled.push_back({pts, a, Eigen::VectorXd::Constant(1, b)});
  }
  const SplitLeastSquaresResult r =
      solve_split_least_squares(p.n, p.scalar_ptr(), p.coupled_ptr(), std::vector<Vec3>(p.n, Vec3::Zero()));
  const double optimum = energy_at(p, dense_solution(p));
  EXPECT_GT(r.relative_residual, 1e-10) << "the old residual rule would have passed: no stall to test " << r.message;
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LE(energy_at(p, r.solution) - optimum, 1e-8 * optimum) << r.message;
}

TEST(SplitLeastSquares, RejectsBadInput) {
  Problem p = random_problem(10, 2, 1.0, 4);
  const std::vector<Vec3> start(10, Vec3::Zero());
  EXPECT_THROW(solve_split_least_squares(10, p.scalar_ptr(), p.coupled_ptr(), std::vector<Vec3>(9, Vec3::Zero())), InvalidInput);
  Problem out_of_range = p;
  out_of_range.scalar[0].points[0] = 10;
  EXPECT_THROW(solve_split_least_squares(10, out_of_range.scalar_ptr(), p.coupled_ptr(), start), InvalidInput);
  Problem wrong_rows = p;
  wrong_rows.coupled[0].rhs.resize(5);
  EXPECT_THROW(solve_split_least_squares(10, p.scalar_ptr(), wrong_rows.coupled_ptr(), start), InvalidInput);
  // Point 10 is in no scalar block: K is singular, reported as such with the start unchanged.
  const std::vector<Vec3> start11(11, Vec3(1, 2, 3));
  const SplitLeastSquaresResult singular = solve_split_least_squares(11, p.scalar_ptr(), p.coupled_ptr(), start11);
  EXPECT_FALSE(singular.ok);
  EXPECT_NE(singular.message.find("not positive definite"), std::string::npos) << singular.message;
  EXPECT_EQ(singular.solution, start11);
  SplitLeastSquaresOptions bad;
  bad.relative_energy_gap = 0;
  EXPECT_THROW(solve_split_least_squares(10, p.scalar_ptr(), p.coupled_ptr(), start, bad), InvalidInput);
}

}  // namespace
}  // namespace msp
