#pragma once
//! Internal: SL(2,R) isometries of H² (upper half plane) in double-double arithmetic (libqd's
//! dd_real, Hida, Li, Bailey, "Library for double-double and quad-double arithmetic", 2007:
//! ~106 bits), for products of many transitions whose entries grow like e^(distance/2), where
//! double and long double run out (atlas/hyperbolic/loop_holonomy.cpp). Conventions of
//! atlas/hyperbolic/hyperbolic_geometry.h: the Cayley image of the SU(1,1) element, so the
//! translation by l along the disk's real axis is diag(e^{l/2}, e^{−l/2}) and the rotation
//! z ↦ e^{iφ} z about the origin is [[cos φ/2, sin φ/2], [−sin φ/2, cos φ/2]].
#include <qd/dd_real.h>

#include <Eigen/Core>

namespace msp::dd {

struct Sl2 {
  dd_real a = 1.0, b = 0.0, c = 0.0, d = 1.0;  // [[a, b], [c, d]]
};

inline Sl2 operator*(const Sl2& x, const Sl2& y) {
  return {x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d, x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d};
}
inline Sl2 inverse(const Sl2& x) { return {x.d, -x.b, -x.c, x.a}; }  // det = 1
inline dd_real determinant(const Sl2& x) { return x.a * x.d - x.b * x.c; }
//! x / sqrt(det x): back onto SL(2,R) after rounding.
inline Sl2 normalised(const Sl2& x) {
  const dd_real s = sqrt(determinant(x));
  return {x.a / s, x.b / s, x.c / s, x.d / s};
}
//! Translation by hyperbolic distance l along the real axis of the disk (origin → tanh(l/2)).
inline Sl2 translation(const dd_real& l) {
  const dd_real e = exp(l / 2.0);
  return {e, 0.0, 0.0, 1.0 / e};
}
//! Rotation about the disk's origin by phi (counterclockwise).
inline Sl2 rotation(const dd_real& phi) {
  dd_real s, c;
  sincos(phi / 2.0, s, c);
  return {c, s, -s, c};
}
template <class T>
Eigen::Matrix<T, 2, 2> to_matrix(const Sl2& x) {
  Eigen::Matrix<T, 2, 2> m;
  auto v = [](const dd_real& y) { return static_cast<T>(y.x[0]) + static_cast<T>(y.x[1]); };
  m << v(x.a), v(x.b), v(x.c), v(x.d);
  return m;
}
//! max |(x ∓ I)_jk|, the smaller sign.
inline dd_real distance_from_plus_minus_identity(const Sl2& x) {
  auto dist = [&](double s) {
    dd_real m = abs(x.a - s);
    if (abs(x.b) > m) m = abs(x.b);
    if (abs(x.c) > m) m = abs(x.c);
    if (abs(x.d - s) > m) m = abs(x.d - s);
    return m;
  };
  const dd_real p = dist(1.0), q = dist(-1.0);
  return p < q ? p : q;
}

}  // namespace msp::dd
