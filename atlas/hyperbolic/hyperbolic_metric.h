#pragma once
//! Discrete hyperbolic Ricci flow on a fixed triangulation: find per-vertex conformal factors u
//! such that the hyperbolic metric they define (every face a triangle of H², curvature −1) has
//! prescribed vertex curvatures K̄ — K̄ ≡ 0 gives the hyperbolic uniformization metric of a
//! closed surface with χ < 0 (Gauss–Bonnet: total area −2πχ). Two schemes:
//!  - Thurston circle packing (Jin, Luo, Gu, "Computing surface hyperbolic structure and real
//!    projective structure", SPM 2006; Jin, Zeng, Luo, Gu, "Computing Teichmüller shape space",
//!    TVCG 2009, §4.1 and Algorithm 1): radii γ_i, fixed intersection angles Φ_ij ∈ [0, π/2],
//!      cosh l_ij = cosh γ_i cosh γ_j + sinh γ_i sinh γ_j cos Φ_ij,  u_i = ln tanh(γ_i/2) < 0.
//!  - Vertex scaling (Bobenko, Pinkall, Springborn, "Discrete conformal maps and ideal
//!    hyperbolic polyhedra", Geom. Topol. 19 (2015), the hyperbolic discrete conformal equivalence):
//!      sinh(l_ij/2) = e^{(u_i+u_j)/2} sinh(l⁰_ij/2),  u unconstrained.
//! The energy f(u) = ∫ Σ (K_i − K̄_i) du_i has Hessian ∂K/∂u, symmetric positive definite in
//! both schemes (Chow, Luo 2003, hyperbolic case, for circle packing; BPS 2015 for vertex scaling
//! while the triangles are valid) — tests measure it rather than assume it: no kernel, so no gauge vertex.
//!
//! The input triangulation's current (Euclidean) edge lengths, times length_scale, are read as
//! hyperbolic lengths. No edge flips: circle-packing metrics are not flip-compatible, and the
//! vertex-scaling flow here does not flip either, so it may stop at a triangle inequality.
#include "msp/atlas/metric/curvature_newton.h"
#include "msp/atlas/metric/flow_control.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"

#include <Eigen/Sparse>

#include <string>
#include <vector>

namespace msp {

enum class HyperbolicScheme {
  circle_packing,  //!< Thurston's hyperbolic circle packing with fixed Φ (the papers' scheme)
  vertex_scaling,  //!< hyperbolic discrete conformal vertex scaling (BPS 2015)
};
const char* to_string(HyperbolicScheme scheme);

struct HyperbolicMetric {
  HyperbolicScheme scheme = HyperbolicScheme::circle_packing;
  double length_scale = 1.0;  //!< input lengths were multiplied by this (dimensionless)
  //! Per edge: circle packing cos Φ_e ∈ [0, 1]; vertex scaling sinh(l⁰_e/2).
  std::vector<double> eta;
  //! Per vertex: circle packing ln tanh(γ_i/2) of the initial radii; vertex scaling 0.
  std::vector<double> u0;
  int n_clamped_low = 0;   //!< circle packing: edges whose cos Φ exceeded 1 (set Φ = 0, tangency)
  int n_clamped_high = 0;  //!< circle packing: edges whose cos Φ was below 0 (set Φ = π/2)
};

//! Build the scheme's data from the triangulation's current lengths l (times length_scale).
//! Circle packing, Algorithm 1 of Jin et al. 2009: γ_i = mean over the faces at i of the corner
//! radii (l_ij + l_ik − l_jk)/2 (the Euclidean code's RadiusInit::face_mean), then cos Φ_ij from
//! the hyperbolic cosine law, clamped to [0, 1], evaluated as
//!   cos Φ = 1 + 2 sinh((l+γ_i+γ_j)/2) sinh((l−γ_i−γ_j)/2) / (sinh γ_i sinh γ_j).
//! Vertex scaling: u0 = 0, η = sinh(l/2), so the start metric is the input.
//! \throw InvalidInput if length_scale or a length is not positive and finite, or a corner
//!        radius is not positive (a face violates the triangle inequality), naming the element.
HyperbolicMetric make_hyperbolic_metric(const IntrinsicTriangulation& tri, HyperbolicScheme scheme,
                                        double length_scale = 1.0);

//! sqrt(−2πχ / A), A the Euclidean area of tri's current metric: the length_scale that gives the
//! input the total area of the uniformized hyperbolic surface (Gauss–Bonnet), so that the flow
//! starts at the right size. A heuristic, not from the papers (they use the lengths as given).
//! \throw InvalidInput if χ ≥ 0 or the area is not positive.
double uniformization_length_scale(const IntrinsicTriangulation& tri);

//! Hyperbolic length per edge for conformal factors u. Circle packing evaluates
//! sinh²(l/2) = sinh²((γ_i+γ_j)/2) − sinh γ_i sinh γ_j (1 − cos Φ)/2 (no cancellation for
//! cos Φ ∈ [0, 1]) with γ = 2 artanh(e^u); NaN on an edge with u_i ≥ 0 (no such radius).
std::vector<double> hyperbolic_edge_lengths(const IntrinsicTriangulation& tri, const HyperbolicMetric& metric,
                                            const std::vector<double>& u);

struct HyperbolicEvaluation {
  std::vector<double> curvature;  //!< K_i = 2π − Σθ (interior), π − Σθ (boundary)
  double area = 0.0;              //!< Σ (π − Σθ) over the valid faces
  //! Per face f with corners v_a = tail(h_a) (h_0 = face_halfedge(f), h_{a+1} = next(h_a)):
  //! face_jacobian[9f + 3a + b] = ∂θ_{v_a}/∂u_{v_b} (0 on invalid faces). Empty unless requested.
  std::vector<double> face_jacobian;
  int n_degenerate_faces = 0;  //!< faces failing the triangle inequality or with a NaN length
};

//! Angles (hyperbolic_triangle_angles; invalid faces take the (π, 0, 0) extension), K, area and
//! optionally the per-face Jacobian ∂θ/∂u = ∂θ/∂l · ∂l/∂u, with ∂l_ij/∂u_i =
//! sinh γ_i (sinh γ_i cosh γ_j + cosh γ_i sinh γ_j cos Φ_ij)/sinh l_ij (circle packing,
//! dγ/du = sinh γ) or tanh(l_ij/2) (vertex scaling).
HyperbolicEvaluation evaluate_hyperbolic(const IntrinsicTriangulation& tri, const HyperbolicMetric& metric,
                                         const std::vector<double>& u, bool with_jacobian);

//! ∂K/∂u (n_vertices²; both triangles): −Σ over faces of ∂θ_{v_a}/∂u_{v_b} summed into
//! (v_a, v_b). The Hessian of the flow energy; tests check symmetry and definiteness.
Eigen::SparseMatrix<double> hyperbolic_curvature_jacobian(const IntrinsicTriangulation& tri,
                                                          const HyperbolicMetric& metric,
                                                          const std::vector<double>& u);

//! The shared controls (atlas/metric/flow_control.h); gauge_vertex is ignored (no kernel), an empty
//! initial_u means metric.u0.
struct HyperbolicFlowOptions : FlowControl {};

//! converged, max_iterations, line_search_failed, invalid_triangles, solver_failed (CHOLMOD
//! found ∂K/∂u not positive definite: no LU fallback here); see atlas/metric/curvature_newton.h.
using HyperbolicFlowStop = CurvatureFlowStop;
using HyperbolicFlowTimings = CurvatureFlowTimings;

//! The driver's report (atlas/metric/curvature_newton.h: stop, histories, counters, timings, u;
//! n_lu_fallbacks is always 0) and the hyperbolic results.
struct HyperbolicFlowResult : CurvatureNewtonReport {
  HyperbolicScheme scheme = HyperbolicScheme::circle_packing;
  //! Σ over faces of L'Huilier's area of the returned lengths (independent of the angles).
  double hyperbolic_area = 0;
  double target_area = 0;             //!< Σ K̄ − 2πχ: the area Gauss–Bonnet requires at K = K̄
  std::vector<double> edge_lengths;   //!< final hyperbolic length per edge
  std::string brief_report() const;   //!< one line: scheme, stop, iterations, error, area, time
};

//! Solve K(u) = K̄ for the hyperbolic metric on tri's connectivity, by the driver shared with
//! circle_packing_flow (curvature_newton, atlas/metric/curvature_newton.h). Newton: ∂K/∂u d = K̄ − K by
//! CHOLMOD supernodal LLT (one symbolic analysis; the pattern, all corner pairs of the faces,
//! is fixed), nothing pinned. Step control as documented there (no closed-form energy is
//! used): t = 1, halved while a face is invalid, (circle packing) some u_i ≥ 0 (not admissible),
//! a value is not finite, or neither the trapezoid energy estimate t/2 (g(0) + g(t))·d ≤
//! c t g(0)·d nor ‖K − K̄‖₂ ≤ (1 − c t)‖K − K̄‖₂(0) holds.
//! Boundary vertices take their K̄ as geodesic curvature (K̄ = 0: geodesic boundary).
//! \throw InvalidInput if options are invalid, sizes do not match, K̄ is not finite, (circle
//!        packing) an initial_u is ≥ 0, Σ K̄ ≤ 2πχ (Gauss–Bonnet would need a non-positive area),
//!        or a boundary vertex with one face has K̄ ∉ (0, π) (its π − θ is always in there; so a
//!        geodesic boundary needs every boundary vertex in two faces or more).
//! Never reports converged unless the returned u meets the tolerance; returned values finite.
HyperbolicFlowResult hyperbolic_flow(const IntrinsicTriangulation& tri, const HyperbolicMetric& metric,
                                     const std::vector<double>& target_curvature,
                                     const HyperbolicFlowOptions& options = {});

}  // namespace msp
