#pragma once
//! Discrete Euclidean Ricci flow on a fixed triangulation for any scheme of the unified metric
//! (atlas/metric/unified_metric.h): find u with K(u) = K̄, by Newton's method on the convex Ricci energy
//! E(u) = ∫ Σ (K_i − K̄_i) du_i (Chow, Luo 2003; Zhang et al. 2014) or by the papers' gradient
//! flow u ← u − ε (K − K̄) (Gu et al., "Manifold splines with a single extraordinary point",
//! 2008, Eq. (8)).
//!
//! No edge flips: the circle-packing schemes are not flip-compatible in general, so the
//! triangulation stays the input's. What that implies, stated plainly:
//!  - Thurston (Φ ∈ [0, π/2]): every triangle stays valid for every u and E is convex, but a
//!    solution exists only if K̄ satisfies Thurston's inequalities for the given Φ (Chow, Luo
//!    2003, the existence theorem: for every proper vertex subset I, Σ_I K̄ > −Σ_{(e,v)∈Lk(I)} (π − Φ_e) +
//!    2πχ(F_I)); e.g. a cone of angle Θ at v needs Σ over v's opposite edges of (π − Φ_e) > Θ.
//!    When it fails, u diverges and the flow reports the error where it stalled.
//!  - Inversive distance: reproduces the input metric at u0; along the flow a triangle may
//!    violate the triangle inequality; such steps are rejected (halved), and the flow stops
//!    with line_search_failed if no step stays valid.
//!  - Vertex scaling works too but without flips; vertex_scaling_flow (ricci_flow.h) is the
//!    robust solver for that scheme.
#include "msp/atlas/metric/curvature_newton.h"
#include "msp/atlas/metric/flow_control.h"
#include "msp/atlas/metric/unified_metric.h"
#include "msp/core/progress.h"

#include <string>
#include <vector>

namespace msp {

using CirclePackingMethod = FlowMethod;

//! The shared controls (atlas/metric/flow_control.h); an empty initial_u means the metric's u0.
struct CirclePackingFlowOptions : FlowControl {};

//! converged, max_iterations, line_search_failed, invalid_triangles (the start metric violates a
//! triangle inequality), solver_failed (neither CHOLMOD nor the LU fallback gave a finite
//! Newton direction); see atlas/metric/curvature_newton.h.
using CirclePackingStop = CurvatureFlowStop;
using CirclePackingTimings = CurvatureFlowTimings;

//! The driver's report (atlas/metric/curvature_newton.h: stop, histories, counters, timings, u) and the
//! Euclidean scheme's own results.
struct CirclePackingFlowResult : CurvatureNewtonReport {
  ConformalScheme scheme = ConformalScheme::thurston;
  double gauss_bonnet_residual = 0;   //!< Σ K̄ − 2πχ as given
  std::vector<double> edge_lengths;   //!< final l per edge; empty only if the start had l² ≤ 0
  std::string brief_report() const;   //!< one line: scheme, stop reason, iterations, error, time
};

//! Solve K(u) = K̄ for the unified metric on tri's connectivity (tri's lengths are not used:
//! the metric is `metric` + u). Boundary vertices take the prescribed geodesic curvature.
//! Solved by the shared driver, curvature_newton (atlas/metric/curvature_newton.h): Newton step
//! ∂K/∂u d = K̄ − K with u_gauge fixed (the constants are the Jacobian's kernel on every
//! Euclidean scheme, with or without boundary), CHOLMOD supernodal LLT with one symbolic
//! analysis (the pattern, the triangulation's edges, never changes); where CHOLMOD reports the
//! matrix not positive definite (possible for inversive distance) Eigen's SparseLU solves the
//! same system and n_lu_fallbacks counts it. Step control as documented there: t = 1, halved
//! while a face violates the triangle inequality, a value is not finite, or neither the
//! trapezoid energy estimate nor the residual-decrease test holds.
//! The admitted Gauss–Bonnet residual (≤ 1e-9) is spread evenly over K̄ as in
//! vertex_scaling_flow; errors are measured against the caller's K̄.
//! \throw InvalidInput if options are invalid, sizes do not match, K̄ is not finite, or
//!        |Σ K̄ − 2πχ| > 1e-9 (the message gives the residual).
//! Never reports ok unless the returned u meets the tolerance; returned values are
//! finite (the last accepted iterate).
CirclePackingFlowResult circle_packing_flow(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                            const std::vector<double>& target_curvature,
                                            const CirclePackingFlowOptions& options = {});

}  // namespace msp
