#pragma once
//! Rigid motions of the plane as homogeneous 3×3 matrices [R b; 0 0 1] (the transition maps and
//! deck transformations of the affine atlas).
#include <Eigen/Core>

namespace msp {

//! m applied to the point p: R p + b (also for a general affine m).
inline Eigen::Vector2d apply_motion(const Eigen::Matrix3d& m, const Eigen::Vector2d& p) {
  return m.topLeftCorner<2, 2>() * p + m.topRightCorner<2, 1>();
}

//! [R b; 0 1] inverted exactly as [Rᵀ −Rᵀb; 0 1] (correct for any affine map with orthogonal
//! linear part; use Eigen's inverse for general ones).
inline Eigen::Matrix3d rigid_inverse(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const Eigen::Matrix2d rt = m.topLeftCorner<2, 2>().transpose();
  r.topLeftCorner<2, 2>() = rt;
  r.topRightCorner<2, 1>() = -rt * m.topRightCorner<2, 1>();
  return r;
}

}  // namespace msp
