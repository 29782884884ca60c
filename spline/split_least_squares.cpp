#include "msp/spline/split_least_squares.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "msp/core/errors.h"
#include "msp/core/parallel_slices.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

using Matrix3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // n × 3: one column per coordinate

void check_block(int n, const std::vector<int>& points, Eigen::Index cols, Eigen::Index rows, Eigen::Index rhs_rows,
                 const char* kind, std::size_t index) {
  auto fail = [&](const std::string& what) {
    throw InvalidInput("solve_split_least_squares: " + std::string(kind) + " block " + std::to_string(index) + ": " + what);
  };
  if (cols != static_cast<Eigen::Index>(points.size())) fail("columns and points disagree");
  if (rows != rhs_rows) fail("rows and right-hand side disagree");
  for (int p : points)
    if (p < 0 || p >= n) fail("point " + std::to_string(p) + " outside [0, " + std::to_string(n) + ")");
}

//! x_g of a coupled block: x, y, z of each of its points in turn.
Eigen::VectorXd gather(const Matrix3& x, const std::vector<int>& points) {
  Eigen::VectorXd v(3 * static_cast<Eigen::Index>(points.size()));
  for (std::size_t j = 0; j < points.size(); ++j) v.segment<3>(3 * static_cast<Eigen::Index>(j)) = x.row(points[j]).transpose();
  return v;
}

void scatter_add(Matrix3& y, const std::vector<int>& points, const Eigen::VectorXd& v) {
  for (std::size_t j = 0; j < points.size(); ++j) y.row(points[j]) += v.segment<3>(3 * static_cast<Eigen::Index>(j)).transpose();
}

//! Σ Aᵀ A x over the coupled blocks (N x), in parallel slices summed in slice order.
Matrix3 coupled_product(const std::vector<const CoupledBlock*>& coupled, const Matrix3& x, int threads) {
  const int slices = slice_count(coupled.size(), threads, 256);
  std::vector<Matrix3> part(static_cast<std::size_t>(slices), Matrix3::Zero(x.rows(), 3));
  parallel_slices(coupled.size(), threads, 256, [&](int s, std::size_t begin, std::size_t end) {
    for (std::size_t g = begin; g < end; ++g) {
      const CoupledBlock& b = *coupled[g];
      scatter_add(part[static_cast<std::size_t>(s)], b.points, b.a.transpose() * (b.a * gather(x, b.points)));
    }
  });
  for (std::size_t s = 1; s < part.size(); ++s) part[0] += part[s];
  return part[0];
}

double dot(const Matrix3& a, const Matrix3& b) { return (a.array() * b.array()).sum(); }

//! K = Σ Aᵀ A over the scalar blocks (lower triangle, into k) and their right-hand side Σ Aᵀ rhs
//! (returned), assembled in slices.
Matrix3 scalar_normal_equations(int n, const std::vector<const ScalarBlock*>& scalar, int threads,
                                Eigen::SparseMatrix<double>& k) {
  const int slices = slice_count(scalar.size(), threads, 256);
  std::vector<std::vector<Eigen::Triplet<double>>> triplets(static_cast<std::size_t>(slices));
  std::vector<Matrix3> rhs_part(static_cast<std::size_t>(slices), Matrix3::Zero(n, 3));
  parallel_slices(scalar.size(), threads, 256, [&](int s, std::size_t begin, std::size_t end) {
    auto& out = triplets[static_cast<std::size_t>(s)];
    for (std::size_t g = begin; g < end; ++g) {
      const ScalarBlock& b = *scalar[g];
      const Eigen::MatrixXd gram = b.a.transpose() * b.a;
      const Eigen::MatrixXd atb = b.a.transpose() * b.rhs;
      for (Eigen::Index j = 0; j < gram.cols(); ++j) {
        rhs_part[static_cast<std::size_t>(s)].row(b.points[static_cast<std::size_t>(j)]) += atb.row(j);
        for (Eigen::Index i = 0; i < gram.rows(); ++i) {
          const int r = b.points[static_cast<std::size_t>(i)], c = b.points[static_cast<std::size_t>(j)];
          if (r >= c && gram(i, j) != 0) out.emplace_back(r, c, gram(i, j));
        }
      }
    }
  });
  {
    std::vector<Eigen::Triplet<double>> all;
    std::size_t total = 0;
    for (const auto& v : triplets) total += v.size();
    all.reserve(total);
    for (auto& v : triplets) all.insert(all.end(), v.begin(), v.end()), v = {};
    k.setFromTriplets(all.begin(), all.end());
  }
  Matrix3 rhs = rhs_part[0];
  for (std::size_t s = 1; s < rhs_part.size(); ++s) rhs += rhs_part[s];
  return rhs;
}

}  // namespace

bool SplitLeastSquaresOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(relative_energy_gap > 0 && relative_energy_gap < 1)) return fail("relative_energy_gap must be in (0, 1)");
  if (!(absolute_energy_gap >= 0) || !std::isfinite(absolute_energy_gap)) return fail("absolute_energy_gap must be finite and >= 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

SplitLeastSquaresResult solve_split_least_squares(int n, const std::vector<const ScalarBlock*>& scalar,
                                                  const std::vector<const CoupledBlock*>& coupled,
                                                  const std::vector<Vec3>& start,
                                                  const SplitLeastSquaresOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("solve_split_least_squares: " + why);
  if (n < 1 || static_cast<int>(start.size()) != n)
    throw InvalidInput("solve_split_least_squares: " + std::to_string(start.size()) + " start points for n = " + std::to_string(n));
  for (std::size_t i = 0; i < scalar.size(); ++i)
    check_block(n, scalar[i]->points, scalar[i]->a.cols(), scalar[i]->a.rows(), scalar[i]->rhs.rows(), "scalar", i);
  for (std::size_t i = 0; i < coupled.size(); ++i) {
    check_block(n, coupled[i]->points, coupled[i]->a.cols() / 3, coupled[i]->a.rows(), coupled[i]->rhs.rows(), "coupled", i);
    if (coupled[i]->a.cols() % 3 != 0) throw InvalidInput("solve_split_least_squares: coupled block " + std::to_string(i) + ": columns not a multiple of 3");
  }
  SplitLeastSquaresResult result;
  auto t = Clock::now();

  // K = Σ Aᵀ A (lower triangle) and the right-hand side B = Σ Aᵀ rhs (+ the coupled Aᵀ b).
  Eigen::SparseMatrix<double> k(n, n);
  Matrix3 rhs = scalar_normal_equations(n, scalar, options.threads, k);
  for (const CoupledBlock* b : coupled) scatter_add(rhs, b->points, b->a.transpose() * b->rhs);
  result.assembly_seconds = seconds_since(t);

  t = Clock::now();
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> chol;
  chol.compute(k);
  if (chol.info() != Eigen::Success) {  // ok = false, the start returned unchanged
    result.solution = start;
    result.factor_seconds = seconds_since(t);
    result.message = "solve_split_least_squares: the decoupled normal matrix (" + std::to_string(n) +
                     " points) is not positive definite: a point that no point-distance, fairing or ridge row determines";
    return result;
  }
  result.factor_seconds = seconds_since(t);

  t = Clock::now();
  Matrix3 x(n, 3);
  for (int i = 0; i < n; ++i) x.row(i) = start[static_cast<std::size_t>(i)].transpose();
  auto apply_h = [&](const Matrix3& v) -> Matrix3 {
    Matrix3 y = k.selfadjointView<Eigen::Lower>() * v;
    if (!coupled.empty()) y += coupled_product(coupled, v, options.threads);
    return y;
  };
  auto energy_of = [&](const Matrix3& v) {
    double e = 0;
    for (const ScalarBlock* b : scalar) {
      Eigen::MatrixXd xb(b->points.size(), 3);
      for (std::size_t j = 0; j < b->points.size(); ++j) xb.row(static_cast<Eigen::Index>(j)) = v.row(b->points[j]);
      e += (b->a * xb - b->rhs).squaredNorm();
    }
    for (const CoupledBlock* b : coupled) e += (b->a * gather(v, b->points) - b->rhs).squaredNorm();
    return e;
  };
  // The stopping test of the options: rᵀM⁻¹r bounds E(X) − E* (H ≥ M = K ⊗ I₃).
  auto small_enough = [&](double gap, double energy) {
    return gap <= std::max(options.relative_energy_gap * std::max(energy, 0.0), options.absolute_energy_gap);
  };
  const double rhs_norm = rhs.norm();
  if (coupled.empty()) {
    x = chol.solve(rhs);
  } else if (rhs_norm > 0) {
    // Preconditioned conjugate gradients (Saad, Alg. 9.1) with M = K ⊗ I₃, warm-started. E(X) is
    // evaluated from the rows (E(X₀) − Σ α rᵀz would cancel catastrophically far from the origin).
    // The recursively updated r drifts from B − HX by rounding: when it passes the test, the true
    // residual replaces it and CG restarts from X unless that passes too (at most 3 times).
    double energy = energy_of(x);
    for (int restart = 0; restart < 4 && result.iterations < options.max_iterations; ++restart) {
      Matrix3 r = rhs - apply_h(x);
      Matrix3 z = chol.solve(r);
      Matrix3 p = z;
      double rz = dot(r, z);
      if (small_enough(rz, energy)) break;
      while (result.iterations < options.max_iterations && !small_enough(rz, energy)) {
        const Matrix3 hp = apply_h(p);
        const double alpha = rz / dot(p, hp);
        x += alpha * p;
        r -= alpha * hp;
        z = chol.solve(r);
        const double rz_next = dot(r, z);
        p = z + (rz_next / rz) * p;
        rz = rz_next;
        energy = energy_of(x);
        ++result.iterations;
      }
    }
  }
  const Matrix3 residual = rhs - apply_h(x);
  result.relative_residual = rhs_norm > 0 ? residual.norm() / rhs_norm : residual.norm();
  result.energy_gap_bound = coupled.empty() ? 0.0 : std::max(dot(residual, chol.solve(residual)), 0.0);
  result.iteration_seconds = seconds_since(t);
  result.energy = energy_of(x);
  result.ok = std::isfinite(result.relative_residual) && std::isfinite(result.energy) &&
              small_enough(result.energy_gap_bound, result.energy);
  result.solution.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) result.solution[static_cast<std::size_t>(i)] = x.row(i).transpose();
  char line[384];
  std::snprintf(line, sizeof line,
                "split least squares: %d points, %zu scalar and %zu coupled blocks, %d CG iterations, relative residual "
                "%.2e, energy gap bound %.2e of energy %.2e (assembly %.2f s, factor %.2f s, iterations %.2f s)",
                n, scalar.size(), coupled.size(), result.iterations, result.relative_residual, result.energy_gap_bound,
                result.energy, result.assembly_seconds,
                result.factor_seconds, result.iteration_seconds);
  result.message = line;
  return result;
}

}  // namespace msp
