#pragma once
//! Discrete Euclidean Ricci flow by vertex scaling (discrete Yamabe flow): find conformal
//! factors u with ℓ_ij = ℓ⁰_ij e^{(u_i+u_j)/2} such that the curvature K_i equals a prescribed
//! K̄_i at every vertex (Luo 2004; Springborn, Schröder, Pinkall 2008). With intrinsic Delaunay
//! flips (Ptolemy) the problem is solvable for every Gauss–Bonnet-admissible target
//! (Gillespie, Springborn, Crane 2021) and the metric lives on the final, flipped triangulation.
#include "msp/atlas/metric/flow_control.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/core/progress.h"

#include <cstddef>
#include <string>
#include <vector>

namespace msp {

using RicciFlowMethod = FlowMethod;

//! The shared controls (tolerance over the free vertices, method, line search, gauge — ignored
//! when fixed_vertices has a 1 —, initial_u: empty means 0, progress) plus vertex scaling's own.
struct RicciFlowOptions : FlowControl {
  bool use_delaunay_flips = true; //!< keep the triangulation intrinsic Delaunay by Ptolemy flips
  //! Dirichlet vertices, one entry per vertex (empty: none): 1 keeps u_i at its initial value.
  //! u = 0 on the boundary with K̄ = 0 inside is the natural ("free") boundary: the boundary
  //! curvature comes out of the solve (Springborn, Schröder, Pinkall 2008, §5). Fixed vertices
  //! leave the Newton system, their targets are ignored (any value, NaN included) and do not
  //! count in the stopping test, and Gauss–Bonnet is not checked.
  std::vector<char> fixed_vertices;
  bool is_valid(std::string* why = nullptr) const;
};

enum class RicciFlowStop {
  converged,             //!< max |K − K̄| < tolerance
  max_iterations,        //!< iteration budget spent
  line_search_failed,    //!< no step of length ≥ 2^-max_line_search_steps decreased the energy
  invalid_triangles,     //!< (flips disabled) the start metric violates a triangle inequality
  flip_limit,            //!< the Delaunay flips reached their cap (FlipLimitReached); the last accepted point is kept
};

struct RicciFlowTimings {  //!< seconds, wall clock
  double setup = 0, delaunay = 0, evaluate = 0, assemble = 0, analyse = 0, factorize = 0, solve = 0, total = 0;
};

struct RicciFlowResult {
  bool ok = false;                     //!< max_curvature_error < tolerance (stop == converged)
  RicciFlowStop stop = RicciFlowStop::max_iterations;
  std::string message;                 //!< why it stopped, in words
  int iterations = 0;
  std::vector<double> error_history;   //!< max |K − K̄|: [0] at the start, [k] after iteration k
  double max_curvature_error = 0;      //!< of the returned metric
  //! Σ K̄ − 2πχ of the target as given (0 when vertices are fixed: not checked then). The
  //! admitted residual (≤ tolerance::gauss_bonnet) is removed before solving, see target_curvature.
  double gauss_bonnet_residual = 0;
  //! The target that was solved for: without fixed vertices K̄_i − δ/n (δ the residual above,
  //! so that Σ = 2πχ to rounding and the tolerance is reachable); with fixed vertices the
  //! caller's K̄, where the entries of fixed vertices are unused. Errors are against this.
  std::vector<double> target_curvature;
  std::vector<double> u;               //!< final conformal factor per vertex
  //! Final triangulation: connectivity after flips, base metric λ⁰ (Ptolemy-updated) and u.
  IntrinsicTriangulation triangulation;
  std::vector<double> edge_lengths;    //!< final ℓ per edge of `triangulation`
  std::size_t n_flips = 0;             //!< Ptolemy flips, all line-search trials included
  int n_analyses = 0;                  //!< symbolic factorisations (one per connectivity change)
  int n_orderings = 0;                 //!< of which fill-reducing orderings (AMD and METIS, best kept)
  int n_factorizations = 0;            //!< numeric factorisations
  int n_step_halvings = 0;             //!< line-search rejections, summed
  int n_solver_fallbacks = 0;          //!< Newton systems CHOLMOD failed on (steepest descent used)
  RicciFlowTimings timings;
  std::string brief_report() const;    //!< one line: stop reason, iterations, error, flips, time
};

//! Solve for the flat cone metric with curvatures K̄ (per vertex; boundary vertices take the
//! prescribed geodesic curvature, i.e. a fixed boundary, unless they are in
//! options.fixed_vertices). The input triangulation's current metric (λ⁰ + u) is the base
//! metric; the input's own u is absorbed.
//! Line search: Armijo on the energy, except where the predicted decrease is below the energy's
//! rounding bound (see accept_line_search_step).
//! \pre tri is connected.
//! \throw InvalidInput if options are invalid, the target, initial_u or fixed_vertices has the
//!        wrong size, a free vertex's target is not finite, or (no vertex fixed)
//!        |Σ K̄ − 2πχ| > tolerance::gauss_bonnet (the message gives the residual).
//! Never reports ok unless the returned metric meets the tolerance; all returned values
//! are finite.
RicciFlowResult vertex_scaling_flow(const IntrinsicTriangulation& tri, const std::vector<double>& target_curvature,
                                    const RicciFlowOptions& options = {});

//! What the line search knows about one point u (current or trial).
struct LineSearchPoint {
  double energy = 0.0;           //!< E(u) as computed
  double energy_rounding = 0.0;  //!< bound on its rounding error (VertexScalingEvaluation)
  double gradient_norm = 0.0;    //!< ‖∇E(u)‖₂ over the free vertices
};

//! The step rule of vertex_scaling_flow, exposed for tests. slope = ∇E·d < 0 at the current
//! point, step = t. Accepts u + t d if
//!  - Armijo: E(trial) ≤ E(current) + c t slope, or
//!  - the predicted decrease t |slope| is at most 4 × (rounding(current) + rounding(trial)), so
//!    the energies cannot resolve it (on large meshes near the solution the decrease falls below
//!    the rounding): then accept iff E did not rise by more than that rounding and the
//!    gradient norm decreased (Newton's quadratic convergence shows in ‖∇E‖).
//! Non-finite values are never accepted.
bool accept_line_search_step(const LineSearchPoint& current, const LineSearchPoint& trial, double step, double slope,
                             double armijo);

std::string to_string(RicciFlowStop stop);

}  // namespace msp
