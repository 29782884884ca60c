#pragma once
//! The unified discrete conformal metric of Zhang, Guo, Zeng, Luo, Yau, Gu, "The unified discrete
//! surface Ricci flow", Graphical Models 76 (2014), §3 (Euclidean background): per vertex a
//! conformal factor u_i (γ_i = e^{u_i}, the circle radius) and a scheme coefficient ε_i ∈ {0, 1},
//! per edge a conformal invariant η_ij, and
//!   l_ij² = ε_i e^{2u_i} + ε_j e^{2u_j} + 2 η_ij e^{u_i+u_j}.
//! Schemes (ibid., Table 1):
//!   Thurston circle packing  ε = 1, η = cos Φ, Φ ∈ [0, π/2] (Thurston 1980; Chow, Luo 2003);
//!   inversive distance       ε = 1, η = I = (l² − γ_i² − γ_j²)/(2γ_iγ_j), any I > −1
//!                            (Bowers, Stephenson 2004; Yang, Guo, Luo, Hu, Gu 2009);
//!   vertex scaling (Yamabe)  ε = 0, η = l⁰²/2, so l = l⁰ e^{(u_i+u_j)/2} (Luo 2004).
//! Everything here is scale-free: adding a constant to all u multiplies every length by the same
//! factor, so angles and curvatures do not change (the constants are in the Jacobian's kernel).
//!
//! The connectivity is an IntrinsicTriangulation (edges by id, loops and multi-edges allowed);
//! its *current* lengths are the input metric. Its own conformal factors are not used again:
//! the metric here is (ε, η) plus an explicit u.
#include "msp/atlas/mesh/intrinsic_triangulation.h"

#include <Eigen/Sparse>

#include <optional>
#include <string>
#include <vector>

namespace msp {

enum class ConformalScheme {
  thurston,            //!< intersection-angle circle packing, Φ ∈ [0, π/2]
  inversive_distance,  //!< reproduces the input lengths exactly at u = u0
  vertex_scaling,      //!< discrete Yamabe; the Hessian is the cotan Laplacian
};
const char* to_string(ConformalScheme scheme);

//! How the initial radii γ_i are taken from the input lengths. Both use the per-corner values
//! r_i^f = (l_ij + l_ik − l_jk)/2 of each face f = ijk (the tangent radii of f's incircle
//! construction: r_i^f + r_j^f = l_ij exactly).
enum class RadiusInit {
  face_minimum,  //!< γ_i = min_f r_i^f. Then γ_i + γ_j ≤ l_ij on every edge: the circles never
                 //!< overlap, I ≥ 1, and for Thurston every Φ clamps to 0 (tangency). This is
                 //!< the rule of Gu's reference implementation of Zhang et al. 2014
                 //!< (MeshLib, UnifiedRicciFlow.h, __inversive_distance_CP_E2).
  face_mean,     //!< γ_i = mean_f r_i^f ("radii averaged from faces"). Circles of
                 //!< neighbouring vertices may overlap, so some Φ ∈ (0, π/2] survive the clamp.
  least_squares, //!< the shared papers' own rule (Gu et al. 2008 §3.5 Eq. (11); the Euclidean
                 //!< Ricci flow paper §4.1): minimise Σ_e (l_e² − l_e(Γ, Φ)²)² over Γ and
                 //!< Φ ∈ [0, π/2]. For fixed Γ the best Φ is the clamped cosine law, so this is
                 //!< min over γ > 0 of Σ_e max(0, l − γ_i − γ_j)² + max(0, |(γ_i, γ_j)| − l)²
                 //!< (squared hinge violations of γ_i + γ_j ≥ l ≥ |(γ_i, γ_j)|, convex in γ;
                 //!< msp minimises the hinge in lengths, not squared lengths). Solved by damped
                 //!< Gauss–Newton from face_mean, at most 100 iterations; zero residual — exact
                 //!< lengths — where the constraints are feasible, not guaranteed otherwise.
};
const char* to_string(RadiusInit init);

struct UnifiedMetric {
  ConformalScheme scheme = ConformalScheme::vertex_scaling;
  RadiusInit radius_init = RadiusInit::face_mean;  //!< what was used (ignored by vertex scaling)
  std::vector<double> epsilon;  //!< per vertex, 0 or 1
  std::vector<double> eta;      //!< per edge (edge ids of the triangulation)
  std::vector<double> u0;       //!< per vertex: log of the initial radii (0 for vertex scaling)
  int n_clamped_low = 0;        //!< Thurston: edges whose cosine-law cos Φ exceeded 1 (set Φ = 0)
  int n_clamped_high = 0;       //!< Thurston: edges whose cos Φ was below 0 (set Φ = π/2)
};

//! Build the scheme's (ε, η, u0) from the triangulation's current edge lengths l.
//! Thurston: γ from `init`, cos Φ_ij = (l² − γ_i² − γ_j²)/(2γ_iγ_j) clamped to [0, 1] — the
//! lengths at u0 then differ from l wherever the clamp acted (measure with
//! unified_edge_lengths). Inversive distance: γ from `init`, I from the same formula unclamped,
//! so l is reproduced at u0 up to rounding. Vertex scaling: u0 = 0, η = l²/2.
//! \throw InvalidInput if a length or an initial radius is not positive and finite (a radius
//!        r_i^f ≤ 0 means face f violates the triangle inequality), naming the element.
//! Without `init`, default_radius_init(scheme) is used.
UnifiedMetric make_unified_metric(const IntrinsicTriangulation& tri, ConformalScheme scheme,
                                  std::optional<RadiusInit> init = std::nullopt);

//! Thurston: face_mean ("radii averaged from faces"; keeps some Φ > 0). Inversive
//! distance: face_minimum (Gu's reference code; all I ≥ 1, whereas face_mean can give I < −1,
//! i.e. circles containing their neighbours' centres; docs/benchmarks.md). Vertex scaling:
//! irrelevant (face_mean is reported).
RadiusInit default_radius_init(ConformalScheme scheme);

//! log l_e² = u_i + u_j + log(ε_i e^{u_i−u_j} + ε_j e^{u_j−u_i} + 2η_e) for every edge (overflow-free
//! Penner coordinate λ_e = 2 log l_e). NaN where l_e² ≤ 0 (possible only for inversive distance
//! with I < −1 or virtual radii).
std::vector<double> unified_log_lengths(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                        const std::vector<double>& u);
//! l_e per edge (NaN where l_e² ≤ 0).
std::vector<double> unified_edge_lengths(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                         const std::vector<double>& u);

//! Curvatures and (optionally) the per-halfedge Jacobian weights of one metric.
struct UnifiedEvaluation {
  std::vector<double> curvature;  //!< K_i = 2π − Σθ (interior), π − Σθ (boundary)
  //! Per halfedge h of face f, from a = tail(h) to b = head(h), opposite vertex c:
  //!   w_h = ∂θ_a/∂u_b = ∂θ_b/∂u_a = d_c / l_ab   (Zhang et al. 2014, power-circle Hessian, Euclidean)
  //! with d_c the signed distance from f's power centre (the point of equal power
  //! |x − v_i|² − ε_iγ_i² to all three vertex circles) to the side ab, positive inside f.
  //! For vertex scaling the power centre is the circumcentre and w_h = ½ cot θ_c.
  //! 0 on faces that violate the triangle inequality. Empty unless requested.
  std::vector<double> halfedge_weight;
  int n_degenerate_faces = 0;  //!< faces with l_e² ≤ 0 or a failed triangle inequality
};

//! Angles by Kahan's half-angle formula (triangle_angles; degenerate faces take the (π, 0, 0)
//! extension so K stays defined), then K; with_jacobian also fills halfedge_weight.
UnifiedEvaluation evaluate_unified(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                   const std::vector<double>& u, bool with_jacobian);

//! ∂K/∂u, n_vertices × n_vertices, both triangles: ∂K_i/∂u_j = −Σ w over the halfedges between
//! i ≠ j, ∂K_i/∂u_i = Σ w over the halfedges at i (loops contribute nothing). Symmetric; rows
//! sum to 0 (scale invariance). Positive semidefinite with the constants as kernel for Thurston
//! with Φ ∈ [0, π/2] (Chow, Luo 2003) and for vertex scaling (the cotan Laplacian; positive
//! off-diagonal weights on Delaunay meshes); for inversive distance it is not guaranteed for
//! every u (R. Guo, "Local rigidity of inversive distance circle packing", 2011, treats I ≥ 0):
//! measure, do not assume.
Eigen::SparseMatrix<double> unified_curvature_jacobian(const IntrinsicTriangulation& tri, const UnifiedMetric& metric,
                                                       const std::vector<double>& u);

//! Assembles the same matrix from precomputed halfedge weights (see UnifiedEvaluation).
Eigen::SparseMatrix<double> assemble_curvature_jacobian(const IntrinsicTriangulation& tri,
                                                        const std::vector<double>& halfedge_weight);

}  // namespace msp
