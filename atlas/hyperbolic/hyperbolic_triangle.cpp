#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"

#include <cmath>
#include <numbers>
#include <utility>

namespace msp {
namespace {

// E(x) = 1 − e^{−2x} = 2 e^{−x} sinh x, exact for small x through expm1.
double one_minus_exp2(double x) { return -std::expm1(-2.0 * x); }

// tan(θ/2) of the three corners; false if the triangle inequality fails. t[k] belongs to the
// corner opposite side k.
bool half_angle_tangents(const double l[3], double t[3]) {
  int ix = 0, iy = 1, iz = 2;  // l[ix] ≥ l[iy] ≥ l[iz]
  if (l[ix] < l[iy]) std::swap(ix, iy);
  if (l[iy] < l[iz]) std::swap(iy, iz);
  if (l[ix] < l[iy]) std::swap(ix, iy);
  const double x = l[ix], y = l[iy], z = l[iz];
  double sm[3];                     // s − l_k, Kahan's ordering
  sm[ix] = 0.5 * (z - (x - y));
  sm[iy] = 0.5 * (z + (x - y));
  sm[iz] = 0.5 * (x + (y - z));
  const double s = 0.5 * (x + (y + z));
  if (!(sm[ix] > 0.0)) return false;  // the smallest of the three differences
  const double Es = one_minus_exp2(s);
  double E[3];
  for (int k = 0; k < 3; ++k) E[k] = one_minus_exp2(sm[k]);
  for (int k = 0; k < 3; ++k) {
    const int j = (k + 1) % 3, i = (k + 2) % 3;
    // tan²(θ_k/2) = sinh(s−l_j) sinh(s−l_i) / (sinh s sinh(s−l_k)) = e^{−2(s−l_k)} E_j E_i / (E_s E_k)
    t[k] = std::sqrt(std::exp(-2.0 * sm[k]) * (E[j] / Es) * (E[i] / E[k]));
  }
  return true;
}

}  // namespace

HyperbolicTriangleAngles hyperbolic_triangle_angles(double l0, double l1, double l2) {
  const double l[3] = {l0, l1, l2};
  HyperbolicTriangleAngles r{};
  double t[3];
  if (!half_angle_tangents(l, t)) {
    int longest = 0;
    for (int k = 1; k < 3; ++k)
      if (l[k] > l[longest]) longest = k;
    for (int k = 0; k < 3; ++k) r.angle[k] = k == longest ? std::numbers::pi : 0.0;
    r.valid = false;
    return r;
  }
  for (int k = 0; k < 3; ++k) r.angle[k] = 2.0 * std::atan(t[k]);
  r.valid = true;
  return r;
}

bool hyperbolic_triangle_inequality(double l0, double l1, double l2) {
  if (!(l0 > 0.0 && l1 > 0.0 && l2 > 0.0) || !std::isfinite(l0 + l1 + l2)) return false;
  return l0 < l1 + l2 && l1 < l2 + l0 && l2 < l0 + l1;
}

double hyperbolic_triangle_area(const HyperbolicTriangleAngles& a) {
  if (!a.valid) return 0.0;
  return std::numbers::pi - (a.angle[0] + a.angle[1] + a.angle[2]);
}

double hyperbolic_triangle_area_from_lengths(double l0, double l1, double l2) {
  double x = l0, y = l1, z = l2;
  if (x < y) std::swap(x, y);
  if (y < z) std::swap(y, z);
  if (x < y) std::swap(x, y);
  const double sx = 0.5 * (z - (x - y)), sy = 0.5 * (z + (x - y)), sz = 0.5 * (x + (y - z));
  const double s = 0.5 * (x + (y + z));
  if (!(sx > 0.0)) return 0.0;
  const double q = std::tanh(0.5 * s) * std::tanh(0.5 * sx) * std::tanh(0.5 * sy) * std::tanh(0.5 * sz);
  return 4.0 * std::atan(std::sqrt(q));
}

HyperbolicAngleDerivatives hyperbolic_angle_derivatives(double l0, double l1, double l2,
                                                        const HyperbolicTriangleAngles& angles) {
  HyperbolicAngleDerivatives D{};
  if (!angles.valid) return D;
  const double l[3] = {l0, l1, l2};
  double t[3];
  if (!half_angle_tangents(l, t)) return D;
  double sh[3], sn[3], cs[3];
  for (int k = 0; k < 3; ++k) {
    sh[k] = std::sinh(l[k]);
    sn[k] = 2.0 / (t[k] + 1.0 / t[k]);           // sin θ = 2t/(1+t²), accurate near θ = π
    cs[k] = (1.0 - t[k]) * (1.0 + t[k]) / (1.0 + t[k] * t[k]);
  }
  // A = sinh l_j sinh l_k sin θ_i, the same for every i (sine law); averaged.
  const double A = (sh[1] * sh[2] * sn[0] + sh[2] * sh[0] * sn[1] + sh[0] * sh[1] * sn[2]) / 3.0;
  if (!(A > 0.0)) return D;
  for (int i = 0; i < 3; ++i) {
    const double dii = sh[i] / A;
    D.d[i][i] = dii;
    for (int j = 0; j < 3; ++j) {
      if (j == i) continue;
      const int k = 3 - i - j;
      D.d[i][j] = -cs[k] * dii;
    }
  }
  return D;
}

double equilateral_hyperbolic_angle(double l) { return 2.0 * std::atan(1.0 / std::sqrt(1.0 + 2.0 * std::cosh(l))); }

}  // namespace msp
