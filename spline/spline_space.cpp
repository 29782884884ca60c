#include "msp/spline/spline_space.h"

namespace msp {

Eigen::Matrix<double, 3, 2> barycentric_gradients(const std::array<Eigen::Vector2d, 3>& x) {
  const double area2 = (x[1] - x[0]).x() * (x[2] - x[0]).y() - (x[1] - x[0]).y() * (x[2] - x[0]).x();
  Eigen::Matrix<double, 3, 2> g;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector2d e = x[(a + 2) % 3] - x[(a + 1) % 3];  // the side opposite a
    g(a, 0) = -e.y() / area2;
    g(a, 1) = e.x() / area2;
  }
  return g;
}

Eigen::Vector3d barycentric_in(const std::array<Eigen::Vector2d, 3>& t, const Eigen::Vector2d& p) {
  const Eigen::Vector2d e1 = t[1] - t[0], e2 = t[2] - t[0], d = p - t[0];
  const double det = e1.x() * e2.y() - e1.y() * e2.x();
  const double b1 = (d.x() * e2.y() - d.y() * e2.x()) / det;
  const double b2 = (e1.x() * d.y() - e1.y() * d.x()) / det;
  return {1 - b1 - b2, b1, b2};
}

SplinePoint combine(const BasisRow& row, const std::vector<Vec3>& control) {
  SplinePoint p;
  for (std::size_t m = 0; m < row.size(); ++m) {
    const Vec3& c = control[static_cast<std::size_t>(row.control[m])];
    p.position += row.value[m] * c;
    p.du += row.du[m] * c;
    p.dv += row.dv[m] * c;
  }
  const Vec3 n = p.du.cross(p.dv);
  if (n.norm() > 0) p.normal = n.normalized();
  return p;
}

SplinePoint SplineSpace::evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const {
  BasisRow row;
  basis(face, barycentric, row);
  return combine(row, control);
}

}  // namespace msp
