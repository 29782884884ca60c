#pragma once
//! The convex energy of discrete conformal maps by vertex scaling, its gradient and Hessian,
//! evaluated on the current metric of an intrinsic triangulation (λ = λ⁰ + u_i + u_j).
//!
//! Springborn, Schröder, Pinkall 2008, "Conformal equivalence of triangle meshes", §4, Eq. (9)
//! (with f from their Eq. (8)): for Penner coordinates λ = 2 log ℓ,
//!   E(u) = Σ_faces Σ_k [ (α_k − π/2) λ_k + 2 Л(α_k) ] + Σ_i Θ_i u_i,
//! α_k the angle opposite side k and Θ_i the target angle sum. Using ∂f/∂λ_k = α_k/2 for
//! f = ½ Σ α_k λ_k + Σ Л(α_k) one gets
//!   ∂E/∂u_i = Θ_i − Σ_corners θ_i = K_i − K̄_i      (sign: E is convex, minimise it),
//!   ∂²E/∂u_i∂u_j = −½ (cot α_ij + cot β_ij), ∂²E/∂u_i² = ½ Σ_j (cot α_ij + cot β_ij),
//! i.e. the cotan Laplacian (SSP 2008, Eq. (10)). Degenerate triangles use the extension
//! α = (π, 0, 0) (Bobenko, Pinkall, Springborn 2015), where E stays C¹ and convex.
//! On the intrinsic Delaunay triangulation of u (Ptolemy flips) E is C² in u (GSC 2021, §4).
#include "msp/atlas/mesh/intrinsic_triangulation.h"

#include <Eigen/Sparse>

#include <cmath>
#include <vector>

namespace msp {

//! Neumaier's compensated summation (improved Kahan-Babuška): the error of the sum is about
//! 2 eps |Σ x| + O(n eps²) Σ|x| instead of up to n eps Σ|x| for a plain loop (regular meshes
//! round their many identical terms the same way, so the plain loop's bound is reached).
struct NeumaierSum {
  double sum = 0.0, compensation = 0.0;
  void add(double x) {
    const double t = sum + x;
    compensation += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + compensation; }
};

//! Θ_i = 2π − K̄_i at interior vertices, π − K̄_i at boundary vertices.
//! \throw InvalidInput if the size is wrong or a value is not finite.
std::vector<double> target_angle_sums(const IntrinsicTriangulation& tri, const std::vector<double>& target_curvature);

struct VertexScalingEvaluation {
  double energy = 0.0;           //!< E(u), summed with NeumaierSum; 0 if not requested
  //! Bound on |computed E − exact E| (absolute): 8 eps Σ(|term| + |λ|) over all terms. On large
  //! meshes it exceeds a converged Newton step's decrease (see accept_line_search_step).
  double energy_rounding = 0.0;
  int n_degenerate_faces = 0; //!< faces violating the triangle inequality (extension used)
};

//! One pass over the faces: gradient[i] = Θ_i − Σθ_i (resized to n_vertices), and if
//! halfedge_cot is given, the cotangent of the angle opposite each halfedge (0 where degenerate).
//! No allocation when the output vectors already have the right size.
VertexScalingEvaluation evaluate_vertex_scaling(const IntrinsicTriangulation& tri, const std::vector<double>& theta,
                                                bool with_energy, std::vector<double>& gradient,
                                                std::vector<double>* halfedge_cot = nullptr);

//! E(u) for the triangulation's current conformal factors.
double vertex_scaling_energy(const IntrinsicTriangulation& tri, const std::vector<double>& theta);
//! ∇E(u) = K − K̄.
std::vector<double> vertex_scaling_gradient(const IntrinsicTriangulation& tri, const std::vector<double>& theta);
//! The full symmetric Hessian (cotan Laplacian, both triangles), n_vertices × n_vertices.
//! Loops contribute nothing; multi-edges add up.
Eigen::SparseMatrix<double> vertex_scaling_hessian(const IntrinsicTriangulation& tri);

}  // namespace msp
