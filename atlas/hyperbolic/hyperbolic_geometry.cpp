#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "msp/core/errors.h"

namespace msp {
namespace {

using cd = std::complex<double>;

template <class T>
T distance_impl(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Matrix<T, 3, 1>& q) {
  const T a = p.z() * q.z();                    // p_t q_t ≥ 1
  const T b = p.x() * q.x() + p.y() * q.y();    // p_xy · q_xy
  if (b <= 0 && a - b >= 2) return std::acosh(a - b);  // −⟨p, q⟩ = a − b with both terms ≥ 0
  const T wx = q.x() - p.x(), wy = q.y() - p.y();
  const T sx = q.x() + p.x(), sy = q.y() + p.y();
  const T cross = wx * sy - wy * sx;
  // T² − |w|² = 2 + 2(a + b) ≥ 4: a ≥ 1 + |p_xy||q_xy| ≥ 1 + |b|.
  const T chord2 = (4 * (wx * wx + wy * wy) + cross * cross) / (2 + 2 * (a + b));
  return 2 * std::asinh(std::sqrt(chord2) / 2);
}

//! z ↦ (z − p)/(1 − p̄ z) as an SU(1,1) element; s2 = 1 − |p|² (given exactly).
Su11 to_origin(cd p, double s2) {
  const double s = std::sqrt(s2);
  return {cd(1.0 / s, 0.0), -p / s};
}

cd poincare_complex(const Eigen::Vector3d& p) { return cd(p.x(), p.y()) / (1.0 + p.z()); }

}  // namespace

double minkowski_dot(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return p.x() * q.x() + p.y() * q.y() - p.z() * q.z();
}

Eigen::Vector3d hyperboloid_point(double x, double y) { return {x, y, std::sqrt(1.0 + x * x + y * y)}; }
Vector3ld hyperboloid_point(long double x, long double y) { return {x, y, std::sqrt(1.0L + x * x + y * y)}; }

Eigen::Vector2d hyperboloid_to_poincare(const Eigen::Vector3d& p) {
  return Eigen::Vector2d(p.x(), p.y()) / (1.0 + p.z());
}

Eigen::Vector3d poincare_to_hyperboloid(const Eigen::Vector2d& z) {
  const double r = z.norm();
  const double s2 = (1.0 - r) * (1.0 + r);  // 1 − |z|²
  const Eigen::Vector2d xy = 2.0 * z / s2;
  return hyperboloid_point(xy.x(), xy.y());  // t = sqrt(1 + |xy|²) = (1 + |z|²)/(1 − |z|²)
}

Eigen::Vector2d hyperboloid_to_klein(const Eigen::Vector3d& p) { return Eigen::Vector2d(p.x(), p.y()) / p.z(); }

Eigen::Vector3d klein_to_hyperboloid(const Eigen::Vector2d& k) {
  const double r = k.norm();
  const double t = 1.0 / std::sqrt((1.0 - r) * (1.0 + r));
  return {k.x() * t, k.y() * t, t};
}

double poincare_one_minus_r2(const Eigen::Vector3d& p) { return 2.0 / (1.0 + p.z()); }

double hyperbolic_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return distance_impl(p, q); }
long double hyperbolic_distance_ld(const Vector3ld& p, const Vector3ld& q) { return distance_impl(p, q); }

cd apply(const Su11& m, cd z) { return (m.a * z + m.b) / (std::conj(m.b) * z + std::conj(m.a)); }

Su11 compose(const Su11& m, const Su11& n) {
  return {m.a * n.a + m.b * std::conj(n.b), m.a * n.b + m.b * std::conj(n.a)};
}

Su11 inverse(const Su11& m) { return {std::conj(m.a), -m.b}; }

Eigen::Matrix3d lorentz_matrix(const Su11& m) {
  const cd a = m.a, b = m.b;
  const cd a2 = a * a, b2 = b * b, ab = a * b, abc = a * std::conj(b);
  Eigen::Matrix3d L;
  L << (a2 + b2).real(), -(a2 - b2).imag(), 2 * ab.real(),  //
      (a2 + b2).imag(), (a2 - b2).real(), 2 * ab.imag(),    //
      2 * abc.real(), -2 * abc.imag(), std::norm(a) + std::norm(b);
  return L;
}

Su11 su11_from_lorentz(const Eigen::Matrix3d& L) {
  const double abs_a = std::sqrt(std::max(0.0, (1.0 + L(2, 2)) / 2.0));
  const cd a_sq(0.5 * (L(0, 0) + L(1, 1)), 0.5 * (L(1, 0) - L(0, 1)));
  const double phase = std::arg(a_sq) / 2.0;  // in (−π/2, π/2]: Re a ≥ 0
  const cd a = std::polar(abs_a, phase);
  const cd b = cd(L(0, 2), L(1, 2)) / (2.0 * a);
  return {a, b};
}

Eigen::Matrix2d sl2r_from_su11(const Su11& m) {
  Eigen::Matrix2d A;
  A << m.a.real() + m.b.real(), m.a.imag() - m.b.imag(),  //
      -m.a.imag() - m.b.imag(), m.a.real() - m.b.real();
  return A;
}

Su11 su11_from_sl2r(const Eigen::Matrix2d& A) {
  return {cd(0.5 * (A(0, 0) + A(1, 1)), 0.5 * (A(0, 1) - A(1, 0))),
          cd(0.5 * (A(0, 0) - A(1, 1)), -0.5 * (A(0, 1) + A(1, 0)))};
}

cd apply(const Eigen::Matrix2d& A, cd w) { return (A(0, 0) * w + A(0, 1)) / (A(1, 0) * w + A(1, 1)); }

Eigen::Matrix3d lorentz_inverse(const Eigen::Matrix3d& L) {
  const Eigen::Vector3d eta(1.0, 1.0, -1.0);
  return eta.asDiagonal() * L.transpose() * eta.asDiagonal();
}

double lorentz_defect(const Eigen::Matrix3d& L) {
  const Eigen::Matrix3d eta = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();
  return (L.transpose() * eta * L - eta).cwiseAbs().maxCoeff();
}

Su11 su11_from_two_points(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& a2,
                          const Eigen::Vector3d& b2) {
  // Direction of q seen from p: arg τ_p(q) = arg((q − p)/(1 − p̄ q)), with
  // 1 − p̄ q = (1 − |p|²) − p̄ (q − p) and 1 − |p|² = 2/(1 + t_p) exact.
  auto direction = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    const cd zp = poincare_complex(p), w = poincare_complex(q) - zp;
    const cd den = poincare_one_minus_r2(p) - std::conj(zp) * w;
    const cd d = w / den;
    return (d.real() == 0.0 && d.imag() == 0.0) ? 0.0 : std::arg(d);
  };
  const double theta = direction(a, b), theta2 = direction(a2, b2);
  const Su11 t0 = to_origin(poincare_complex(a), poincare_one_minus_r2(a));
  const Su11 t1 = to_origin(poincare_complex(a2), poincare_one_minus_r2(a2));
  const Su11 rot{std::polar(1.0, 0.5 * (theta2 - theta)), cd(0.0, 0.0)};
  return compose(inverse(t1), compose(rot, t0));
}

Eigen::Matrix3d isometry_from_two_points(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& a2, const Eigen::Vector3d& b2) {
  return lorentz_matrix(su11_from_two_points(a, b, a2, b2));
}

double translation_length_from_trace(double trace) {
  const double delta = std::abs(trace) / 2.0 - 1.0;
  if (!(delta > 0.0)) return 0.0;
  return 2.0 * std::log1p(delta + std::sqrt(delta * (2.0 + delta)));
}

Eigen::Matrix3d fit_klein_isometry(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to) {
  if (from.empty() || from.size() != to.size())
    throw InvalidInput("fit_klein_isometry: point lists are empty or differ in size");
  std::vector<Eigen::Vector3d> p, q;
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (!(from[i].squaredNorm() < 1) || !(to[i].squaredNorm() < 1))
      throw InvalidInput("fit_klein_isometry: point pair " + std::to_string(i) + " is not inside the Klein disk");
    p.push_back(klein_to_hyperboloid(from[i]));
    q.push_back(klein_to_hyperboloid(to[i]));
  }
  std::size_t far = 0;
  double best = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double d = hyperbolic_distance(p[0], p[i]);
    if (d > best) {
      best = d;
      far = i;
    }
  }
  if (!(best > 0)) throw InvalidInput("fit_klein_isometry: all source points coincide");
  return isometry_from_two_points(p[0], p[far], q[0], q[far]);
}

}  // namespace msp
