#pragma once
//! Linear least squares over n points of R³ whose normal matrix splits as H = K ⊗ I₃ + N: most
//! residual blocks act on the x, y and z coordinates alike (the point distance, the thin-plate
//! fairing, a ridge: K), a few couple them (the normal rows of the tangent distance: N ≥ 0).
//! Used by spline/spline_fit.h for the DMS scheme, whose stars make one dense block each in the
//! normal equations: one sparse Cholesky of the n × n matrix K (CHOLMOD) costs a 27th of the
//! flops and a ninth of the fill of the 3n × 3n system, and preconditions conjugate gradients on
//! H. With N ≤ c K ⊗ I₃ (the tangent form: c = (1 − α)/α) the spectrum of (K ⊗ I₃)⁻¹ H lies in
//! [1, 1 + c], so CG converges at a rate independent of n (Saad, "Iterative methods for sparse
//! linear systems", 2nd ed., Alg. 9.1 and §6.11.3).
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "msp/core/triangle_mesh.h"

namespace msp {

//! Rows acting on each coordinate alike: the residual A X_c − B for X_c = the rows of X at
//! `points` (A: rows × |points|, B: rows × 3, column k for coordinate k).
struct ScalarBlock {
  std::vector<int> points;
  Eigen::MatrixXd a, rhs;
};

//! Rows coupling the coordinates: A x − b with x = (x, y, z of points[0], x, y, z of points[1],
//! …) (A: rows × 3|points|).
struct CoupledBlock {
  std::vector<int> points;
  Eigen::MatrixXd a;
  Eigen::VectorXd rhs;
};

struct SplitLeastSquaresOptions {
  //! Stopping rule, from the accuracy the fit needs rather than from the residual's size: with
  //! the preconditioner M = K ⊗ I₃ ≤ H, the iterate's excess energy is E(X) − E* = ‖X − X*‖²_H =
  //! rᵀH⁻¹r ≤ rᵀM⁻¹r = rᵀz, a bound CG has for free (Saad §6.11.3: H ≥ M). The data rows of the
  //! fit are scaled by 1/(√n · diagonal), so √(rᵀz) bounds the rms displacement of the fitted
  //! surface at the sample points (relative to the diagonal) that more iterations could still
  //! make. CG stops when rᵀz ≤ relative_energy_gap · E(X) (the sum of squares within that
  //! relative gap of its minimum: rms within half of it) or rᵀz ≤ absolute_energy_gap (an
  //! exact-data fit: surface displacement ≤ its square root, 1e-12 of the diagonal).
  double relative_energy_gap = 1e-8;
  double absolute_energy_gap = 1e-24;
  int max_iterations = 1000;
  int threads = 2;  //!< for the assembly and the coupled products
  bool is_valid(std::string* why = nullptr) const;
};

struct SplitLeastSquaresResult {
  std::vector<Vec3> solution;
  int iterations = 0;              //!< conjugate-gradient iterations (0 without coupled blocks)
  double relative_residual = 0;    //!< ‖H X − B‖ / ‖B‖ at the solution, recomputed (diagnostic)
  //! rᵀM⁻¹r for the recomputed residual r = B − H X: an upper bound on E(X) − E* (see the options).
  double energy_gap_bound = 0;
  double energy = 0;               //!< the minimised sum of squares at the solution
  //! energy_gap_bound ≤ max(relative_energy_gap · energy, absolute_energy_gap), recomputed from the
  //! true residual after the iteration (not the recursively updated one).
  bool ok = false;
  double assembly_seconds = 0, factor_seconds = 0, iteration_seconds = 0;
  std::string message;  //!< a one-line report
};

//! Minimises Σ_scalar ‖A X_c − B‖² + Σ_coupled ‖A x − b‖², starting from `start`.
//! \throw InvalidInput on a block whose sizes disagree or that names a point outside [0, n).
//! ok = false with `message` (and solution = start) when K is not positive definite (a point no
//! scalar block determines) or the iteration does not reach its tolerance.
SplitLeastSquaresResult solve_split_least_squares(int n, const std::vector<const ScalarBlock*>& scalar,
                                                  const std::vector<const CoupledBlock*>& coupled,
                                                  const std::vector<Vec3>& start,
                                                  const SplitLeastSquaresOptions& options = {});

}  // namespace msp
