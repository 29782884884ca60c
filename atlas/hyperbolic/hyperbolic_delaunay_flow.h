#pragma once
//! The hyperbolic vertex-scaling flow with Delaunay (Ptolemy) flips inside the Newton iteration:
//! the discrete uniformization of Gu, Guo, Luo, Sun, Wu, "A discrete uniformization theorem for
//! polyhedral surfaces II", J. Differential Geom. 109 (2018), in the Penner coordinates of
//! Gillespie, Springborn, Crane, "Discrete conformal equivalence of polyhedral surfaces",
//! SIGGRAPH 2021 (§2.4–2.5, there for the Euclidean case).
//!
//! λ-lengths. A hyperbolic triangle with sides l is an ideal triangle decorated by horocycles whose
//! λ-lengths are λ = sinh(l/2) (Bobenko, Pinkall, Springborn, "Discrete conformal maps and ideal
//! hyperbolic polyhedra", Geom. Topol. 19 (2015), §6: in the hyperboloid model the chord between
//! two points at distance l has Minkowski length 2 sinh(l/2)). Vertex scaling is then the
//! Euclidean one on λ, λ_ij = e^{(u_i+u_j)/2} λ⁰_ij (BPS 2015: sinh(l/2) = e^{(u_i+u_j)/2} sinh(l⁰/2)),
//! so the IntrinsicTriangulation's Penner coordinates store 2 log λ and its Ptolemy flip
//!   λ_kl λ_ij = λ_ik λ_jl + λ_il λ_jk   (Penner's relation; for a cyclic hyperbolic
//! quadrilateral it is the hyperbolic Ptolemy theorem, sinh(e/2) sinh(f/2) = sinh(a/2) sinh(c/2)
//! + sinh(b/2) sinh(d/2), GGLSW 2018 II, the "diagonal switch")
//! keeps the decorated surface, i.e. the discrete conformal class.
//!
//! Delaunay. The edge ij is Delaunay iff cos α + cos β ≥ 0 in the triangles with sides λ
//! (IntrinsicTriangulation::delaunay_margin, GSC 2021 §2.5, defined for any positive λ: the
//! Epstein–Penner condition of the decorated surface). In the hyperboloid model the three vertices
//! of a face span a plane whose section is the face's circumcircle (circle, horocycle or
//! hypercycle) and whose induced metric makes the chords 2λ; the test is whether the fourth vertex
//! lies beyond that plane, the hyperbolic empty-circle test, which GGLSW II state on angles as
//! α + β ≤ (sum of the four other angles of the two triangles at the edge's ends); the test
//! checks the two agree. A λ-Delaunay face satisfies λ_a < λ_b + λ_c, hence (asinh concave,
//! asinh 0 = 0, so subadditive) l_a < l_b + l_c: every face of every Newton trial is a hyperbolic
//! triangle, and no step is cut short by a triangle inequality.
//!
//! Newton. The energy f(u) = ∫ Σ (K_i − K̄_i) du_i is convex and C¹ across the flips (K is
//! continuous: at a tie the two diagonals give the same hyperbolic metric), with Hessian ∂K/∂u on
//! each Delaunay cell (atlas/hyperbolic/hyperbolic_metric.h); GGLSW II prove a solution exists for
//! every K̄ with Σ K̄ > 2πχ on closed surfaces. Per iteration: flip to Delaunay at u, CHOLMOD
//! supernodal LLT of ∂K/∂u (analysed again only when the connectivity changed), d = −(∂K/∂u)⁻¹ g,
//! and the line search of curvature_newton (atlas/metric/curvature_newton.h) on f along u + t d:
//! each trial is flipped to Delaunay first (on a copy), then accepted iff the trapezoid estimate
//! of f(u+td) − f(u), t/2 (g(0) + g(t))·d ≤ c t g(0)·d, or ‖g(t)‖₂ ≤ (1 − c t)‖g(0)‖₂.
//!
//! Boundary (geodesic, K̄ = 0 at boundary vertices): only interior edges flip (the surface's double
//! would also flip boundary edges, which a bordered triangulation cannot); a flip that leaves a
//! boundary vertex in a single face makes K̄ = 0 unreachable there, and the flow says so.
#include "msp/atlas/hyperbolic/hyperbolic_metric.h"

#include <cstddef>
#include <vector>

namespace msp {

struct HyperbolicDelaunayFlowResult : HyperbolicFlowResult {
  //! The final triangulation: connectivity after the flips, Penner coordinates 2 log λ⁰ and u
  //! (its lengths are λ = sinh(l/2), not hyperbolic lengths; edge_lengths are).
  IntrinsicTriangulation triangulation;
  std::size_t n_flips = 0;  //!< Ptolemy flips of the accepted iterates
  std::size_t n_trial_flips = 0;  //!< Ptolemy flips of all line-search trials (rejected ones included)
  int n_analyses = 0;       //!< symbolic factorisations (one per connectivity)
};

//! Solve K(u) = K̄ for the hyperbolic vertex-scaling metric of `tri` (its current lengths times
//! length_scale are the hyperbolic lengths l⁰; options.initial_u empty means u = 0), flipping to
//! λ-Delaunay before every evaluation. Stops as hyperbolic_flow does (converged, max_iterations,
//! line_search_failed, solver_failed) and additionally with invalid_triangles if a flip sequence
//! does not end (FlipLimitReached, message says so). Never reports converged unless the returned u
//! meets the tolerance.
//! \throw InvalidInput if length_scale, a length, the options or the target are invalid (as
//!        hyperbolic_flow), or Σ K̄ ≤ 2πχ.
HyperbolicDelaunayFlowResult hyperbolic_delaunay_flow(const IntrinsicTriangulation& tri, double length_scale,
                                                      const std::vector<double>& target_curvature,
                                                      const HyperbolicFlowOptions& options = {});

//! The hyperbolic empty-circle test of GGLSW 2018 II on angles, for tests: with the hyperbolic
//! lengths l (per edge of tri), the interior edge e is Delaunay iff the two angles opposite it sum
//! to at most the four other angles of its two triangles. Returns that sum minus the opposite
//! pair (≥ 0: Delaunay); +inf on a boundary edge.
double hyperbolic_delaunay_angle_margin(const IntrinsicTriangulation& tri, const std::vector<double>& lengths, int e);

}  // namespace msp
