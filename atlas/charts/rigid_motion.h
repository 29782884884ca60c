#pragma once
//! Motions of the plane as homogeneous 3×3 matrices: rigid motions [R b; 0 0 1] (the transition
//! maps and deck transformations of the flat atlas) and, more generally, homographies (the
//! transition maps of the Klein-model atlas of a hyperbolic metric, where isometries are Lorentz
//! matrices acting on (x, y, 1) ~ (X, Y, T)). A matrix and any non-zero multiple of it are the
//! same homography; an affine one has last row exactly (0, 0, 1).
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstddef>
#include <vector>

namespace msp {

//! m applied to the point p: (m (p, 1))_xy / (m (p, 1))_z. For m with last row exactly (0, 0, 1)
//! this is R p + b, evaluated as such (bit-identical to the affine formula). Not guaranteed: a
//! finite result where p lies on m's line at infinity (the division is not checked).
inline Eigen::Vector2d apply_motion(const Eigen::Matrix3d& m, const Eigen::Vector2d& p) {
  const Eigen::Vector2d xy = m.topLeftCorner<2, 2>() * p + m.topRightCorner<2, 1>();
  if (m(2, 0) == 0 && m(2, 1) == 0 && m(2, 2) == 1) return xy;
  return xy / (m(2, 0) * p.x() + m(2, 1) * p.y() + m(2, 2));
}

//! [R b; 0 1] inverted exactly as [Rᵀ −Rᵀb; 0 1] (correct for any affine map with orthogonal
//! linear part; use projective_inverse for general ones).
inline Eigen::Matrix3d rigid_inverse(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const Eigen::Matrix2d rt = m.topLeftCorner<2, 2>().transpose();
  r.topLeftCorner<2, 2>() = rt;
  r.topRightCorner<2, 1>() = -rt * m.topRightCorner<2, 1>();
  return r;
}

//! The homography scaled to determinant 1 (m / ∛det m); a Lorentz matrix of SO⁺(2,1) is left
//! as it is (up to rounding). Not guaranteed: det 1 to rounding for a matrix whose entries span
//! many orders of magnitude (the determinant cancels), where the scale is only approximate.
//! \pre m invertible.
inline Eigen::Matrix3d normalize_homography(const Eigen::Matrix3d& m) { return m / std::cbrt(m.determinant()); }

//! The inverse homography, det-normalised (the matrix inverse of a det-1 m). \pre m invertible.
inline Eigen::Matrix3d projective_inverse(const Eigen::Matrix3d& m) {
  return Eigen::Matrix3d(normalize_homography(m).inverse());
}

//! The centroids of two point lists of the same size (pc of p, qc of q). \pre p.size() == q.size() ≥ 1
inline void centroids(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q, Eigen::Vector2d& pc,
                      Eigen::Vector2d& qc) {
  pc = Eigen::Vector2d::Zero();
  qc = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    pc += p[i];
    qc += q[i];
  }
  pc /= static_cast<double>(p.size());
  qc /= static_cast<double>(q.size());
}

//! The 2D rigid motion (no scale) minimising Σ |R p_i + b − q_i|², as a homogeneous matrix.
//! \pre p.size() == q.size() ≥ 1
Eigen::Matrix3d fit_rigid_motion(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q);

}  // namespace msp
