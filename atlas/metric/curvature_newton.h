#pragma once
//! The Newton driver shared by the fixed-triangulation curvature flows of msp:
//! circle_packing_flow (atlas/metric/circle_packing_flow.h, the Euclidean unified metric) and
//! hyperbolic_flow (atlas/hyperbolic/hyperbolic_metric.h). It solves g(u) = K(u) − K̄ = 0 where g is the
//! gradient of a convex energy whose Hessian ∂K/∂u lives on a sparse pattern that never changes
//! (no edge flips): assemble into that pattern, one CHOLMOD supernodal LLT symbolic analysis,
//! a numeric factorisation per iteration, Newton direction (or the papers' gradient step), and
//! the line search described at curvature_newton(). The scheme is given by callbacks (evaluate,
//! admissible, assemble); the driver knows nothing about lengths or angles.
//!
//! Not shared: vertex_scaling_flow (atlas/metric/vertex_scaling_flow.h) flips edges during the line search, so
//! its pattern changes and it re-analyses (reusing a fill-reducing permutation), and it accepts
//! steps by Armijo on its closed-form energy with a rounding bound: a different loop.
#include "msp/atlas/metric/flow_control.h"

#include <Eigen/Sparse>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace msp {

//! Why a curvature Newton solve stopped (circle_packing_flow, hyperbolic_flow).
enum class CurvatureFlowStop {
  converged,           //!< max |K − K̄| < tolerance
  max_iterations,      //!< iteration budget spent
  line_search_failed,  //!< no step of length ≥ 2^-max_line_search_steps was valid and decreasing
  invalid_triangles,   //!< the start point has invalid faces (see CurvatureNewtonProblem::evaluate)
  solver_failed,       //!< no finite Newton direction (CHOLMOD failed, and the LU fallback if enabled)
  stalled,             //!< FlowControl::stall_window short steps without progress
};
std::string to_string(CurvatureFlowStop stop);

struct CurvatureFlowTimings {  //!< seconds, wall clock
  //! setup: the caller's checks and data; the driver adds nothing to it. total: set by the caller.
  double setup = 0, evaluate = 0, assemble = 0, analyse = 0, factorize = 0, solve = 0, total = 0;
};

//! A symmetric sparse pattern fixed once (both triangles stored, compressed columns, sorted),
//! with the index of every entry in valuePtr() for the assemble callback to write into.
class FixedSparsePattern {
 public:
  FixedSparsePattern() = default;
  //! n × n with the diagonal and every (row, col) and (col, row) of `pairs` (duplicates merged).
  FixedSparsePattern(int n, const std::vector<std::pair<int, int>>& pairs);
  //! Index of (row, col) in matrix().valuePtr(), −1 if it is not in the pattern. O(log degree).
  int slot(int row, int col) const;
  Eigen::SparseMatrix<double>& matrix() { return A_; }
  const Eigen::SparseMatrix<double>& matrix() const { return A_; }

 private:
  Eigen::SparseMatrix<double> A_;
};

//! One scheme, as callbacks. u and g have n entries.
struct CurvatureNewtonProblem {
  int n = 0;  //!< unknowns (vertices)
  //! Evaluate at u: g = K(u) − K̄ (the energy's gradient; the target the driver solves for), and
  //! when with_jacobian the data `assemble` needs for ∂K/∂u at u (opaque to the driver).
  //! Returns the number of invalid faces; a point with any is never accepted.
  std::function<int(const std::vector<double>& u, bool with_jacobian, std::vector<double>& g,
                    std::vector<double>& jacobian_data)>
      evaluate;
  //! Optional: false rejects a trial u before it is evaluated (counted as an invalid trial),
  //! e.g. circle packing's u_i < 0. Empty: every u is admissible.
  std::function<bool(const std::vector<double>& u)> admissible;
  //! Builds the pattern of ∂K/∂u (called once, at the first Newton iteration).
  std::function<FixedSparsePattern()> build_pattern;
  //! Adds ∂K/∂u from jacobian_data into values (pattern.matrix().valuePtr(), nonZeros() of
  //! them, zeroed by the driver before the call); with a pinned vertex its row and column must
  //! be the identity's. CHOLMOD reads the lower triangle; the LU fallback the whole matrix.
  std::function<void(const std::vector<double>& jacobian_data, double* values)> assemble;
  //! The reported error of a residual g, e.g. max |g_i + shift| against the caller's K̄
  //! (+∞ if a value is not finite). Empty: max |g_i|.
  std::function<double(const std::vector<double>& g)> error;
  int pinned = -1;           //!< vertex whose u the Newton step keeps (gauge); −1: none
  bool lu_fallback = false;  //!< where CHOLMOD finds ∂K/∂u not SPD, solve it with Eigen's SparseLU
  std::string label;         //!< progress lines read "<label> iteration k: ..."
  std::string invalid_start; //!< "N faces of the start metric <invalid_start>"
};

//! What every curvature Newton solve reports (the base of CirclePackingFlowResult and
//! HyperbolicFlowResult).
struct CurvatureNewtonReport {
  bool ok = false;                    //!< max_curvature_error < tolerance (stop == converged)
  CurvatureFlowStop stop = CurvatureFlowStop::max_iterations;
  std::string message;                //!< why it stopped, in words
  int iterations = 0;
  std::vector<double> error_history;  //!< max |K − K̄|: [0] at the start, [k] after iteration k
  std::vector<double> step_history;   //!< accepted step length t of iteration k (k ≥ 1 at [k−1])
  double max_curvature_error = 0;     //!< of the returned u
  std::vector<double> u;              //!< final conformal factors (the last accepted iterate)
  int n_degenerate_faces = 0;         //!< of the returned u (0 unless the start was invalid)
  int n_factorizations = 0;           //!< CHOLMOD numeric factorisations (one symbolic analysis)
  int n_lu_fallbacks = 0;             //!< Newton systems CHOLMOD rejected as not SPD (SparseLU used)
  int n_step_halvings = 0;            //!< line-search rejections, summed
  int n_invalid_trials = 0;           //!< of those, trials with an invalid face or not admissible
  CurvatureFlowTimings timings;
};

//! Newton's method (or the gradient flow) from u0 with the shared controls; options.gauge_vertex
//! and initial_u are not read (the problem's pinned and u0 are). Per iteration:
//!  - direction: Newton ∂K/∂u d = −g (rhs 0 at the pinned vertex), CHOLMOD supernodal LLT with one
//!    symbolic analysis; if it fails and lu_fallback, SparseLU on the same matrix (counted); no
//!    finite direction stops with solver_failed. Gradient: d = −ε g.
//!  - step: t = 1, halved while u + t d is not admissible, has an invalid face, a value is not
//!    finite, or neither decrease test holds: the energy change by the trapezoid rule,
//!    t/2 (g(0) + g(t))·d ≤ c t g(0)·d with g(0)·d < 0 (exact for quadratics), or the residual
//!    ‖g(t)‖₂ ≤ (1 − c t) ‖g(0)‖₂. No closed-form energy is needed.
//! Stops when error(g) < tolerance (converged), the budget is spent, or as above. Never reports
//! ok unless the returned u meets the tolerance. Options must be valid (not re-checked).
CurvatureNewtonReport curvature_newton(const CurvatureNewtonProblem& problem, std::vector<double> u0,
                                       const FlowControl& options);

//! Newton's quadratic convergence, measured on an error history: C = max e_{k+1} / e_k² over the
//! steps with e_k < below and e_{k+1} > floor (steps into round-off left out), and how many
//! steps that is (C = 0 when none).
struct ConvergenceRate {
  double constant = 0.0;
  int steps = 0;
};
ConvergenceRate quadratic_convergence(const std::vector<double>& error_history, double below = 0.1,
                                      double floor = 1e-13);

}  // namespace msp
