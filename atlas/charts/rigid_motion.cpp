#include "msp/atlas/charts/rigid_motion.h"

#include <cmath>
#include <string>

#include "msp/core/errors.h"

namespace msp {

Eigen::Matrix3d fit_rigid_motion(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q) {
  if (p.empty() || p.size() != q.size())
    throw InvalidInput("fit_rigid_motion: point lists are empty or differ in size");
  Eigen::Vector2d pc, qc;
  centroids(p, q, pc, qc);
  // Minimising Σ |R p'_i − q'_i|² over rotations R(θ): maximise Σ q'·R p', i.e.
  // cos θ Σ p'·q' + sin θ Σ p'×q'.
  double s_dot = 0, s_cross = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d a = p[i] - pc, b = q[i] - qc;
    s_dot += a.dot(b);
    s_cross += a.x() * b.y() - a.y() * b.x();
  }
  const double theta = (s_dot == 0 && s_cross == 0) ? 0.0 : std::atan2(s_cross, s_dot);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 0) = std::cos(theta);
  m(0, 1) = -std::sin(theta);
  m(1, 0) = std::sin(theta);
  m(1, 1) = std::cos(theta);
  m.topRightCorner<2, 1>() = qc - m.topLeftCorner<2, 2>() * pc;
  return m;
}

}  // namespace msp
