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
  double tolerance = 1e-11;  //!< stop at ‖H X − B‖ ≤ tolerance ‖B‖ (Frobenius)
  int max_iterations = 1000;
  int threads = 2;  //!< for the assembly and the coupled products
  bool is_valid(std::string* why = nullptr) const;
};

struct SplitLeastSquaresResult {
  std::vector<Vec3> solution;
  int iterations = 0;              //!< conjugate-gradient iterations (0 without coupled blocks)
  double relative_residual = 0;    //!< ‖H X − B‖ / ‖B‖ at the solution, recomputed
  double energy = 0;               //!< the minimised sum of squares at the solution
  bool ok = false;  //!< the relative residual reached the tolerance (within a factor 10)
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
