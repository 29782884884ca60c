#pragma once
//! Exact conversion of a triangular Bézier patch to a tensor-product Bézier patch with one
//! collapsed edge, for CAD export (io/step_writer.h) — no OpenCASCADE here.
//!
//! The map (u, v) ∈ [0,1]² ↦ barycentric λ = (1−u, u(1−v), uv) sends the edge u = 0 to the
//! corner P0, v = 0 to the edge P0P1, v = 1 to P0P2 and u = 1 to P1P2. Under it the Bernstein
//! polynomial B^d_{ijk}(λ) = d!/(i!j!k!) λ0^i λ1^j λ2^k factors as B^d_{j+k}(u) · B^{j+k}_k(v), so
//! row n = j+k of the tensor net (in u) is the row b_{d−n, n−k, k}, k = 0..n, of the triangle
//! net, degree-elevated from n to d in v (Farin, "Curves and Surfaces for CAGD", §5.1 and §18.5 on
//! the triangle-to-square map). Closed form, no solve: the only rounding is that of the
//! elevation's convex combinations (tests/bezier_conversion_test.cpp measures < 1e-13 relative).
#include <array>
#include <vector>

#include "msp/core/triangle_mesh.h"

namespace msp {

//! A tensor-product Bézier patch: control(i, j) = points[i * (degree_v + 1) + j], i = 0..degree_u
//! (the u index), j = 0..degree_v.
struct TensorBezierPatch {
  int degree_u = 0, degree_v = 0;
  std::vector<Vec3> points;
  const Vec3& at(int i, int j) const { return points[static_cast<std::size_t>(i * (degree_v + 1) + j)]; }
  Vec3& at(int i, int j) { return points[static_cast<std::size_t>(i * (degree_v + 1) + j)]; }
  //! The point at (u, v) by de Casteljau in v, then in u.
  Vec3 evaluate(double u, double v) const;
};

//! Ordinates of a triangular Bézier patch of degree d: b_{ijk}, i+j+k = d, at index
//! triangle_ordinate_index(d, i, j, k) (lexicographic in (j+k, k): b_{d00}, b_{d−1,1,0},
//! b_{d−1,0,1}, b_{d−2,2,0}, ...).
int triangle_ordinate_index(int degree, int i, int j, int k);
//! The point at barycentric λ (summing to 1) by de Casteljau. \throw InvalidInput on a wrong size.
Vec3 evaluate_triangle_bezier(int degree, const std::vector<Vec3>& ordinates, const Eigen::Vector3d& barycentric);

//! The tensor patch of degree (d, d) equal to the triangle patch under the map above.
//! \throw InvalidInput if degree < 1 or ordinates.size() != (d+1)(d+2)/2.
TensorBezierPatch triangle_to_tensor_bezier(int degree, const std::vector<Vec3>& ordinates);

//! The quadratic ordinates (in the order above) of a net given as P0, P1, P2, mid P0P1, mid P1P2,
//! mid P2P0 (spline/powell_sabin.h: mini_triangle_net).
std::vector<Vec3> quadratic_net_ordinates(const std::array<Vec3, 6>& net);

}  // namespace msp
