#include "msp/atlas/mesh/triangle_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace msp {

TriangleAngles triangle_angles(double lambda0, double lambda1, double lambda2) {
  TriangleAngles t{};
  const double m = std::max({lambda0, lambda1, lambda2});
  const double len[3] = {std::exp(0.5 * (lambda0 - m)), std::exp(0.5 * (lambda1 - m)),
                         std::exp(0.5 * (lambda2 - m))};
  // Sort indices by decreasing length: ix ≥ iy ≥ iz.
  int ix = 0, iy = 1, iz = 2;
  if (len[ix] < len[iy]) std::swap(ix, iy);
  if (len[iy] < len[iz]) std::swap(iy, iz);
  if (len[ix] < len[iy]) std::swap(ix, iy);
  const double x = len[ix], y = len[iy], z = len[iz];
  const double p1 = x + (y + z);  // 2s
  const double p2 = z - (x - y);  // 2(s − x)
  const double p3 = z + (x - y);  // 2(s − y)
  const double p4 = x + (y - z);  // 2(s − z)
  if (!(p2 > 0.0)) {
    t.valid = false;
    t.angle[ix] = std::numbers::pi;
    t.angle[iy] = 0.0;
    t.angle[iz] = 0.0;
    t.cot[0] = t.cot[1] = t.cot[2] = 0.0;
    return t;
  }
  t.valid = true;
  // tan(α/2) = num/den per corner; α = 2 atan2(num, den); cot α = (den² − num²) / (2 num den).
  const double num[3] = {std::sqrt(p3 * p4), std::sqrt(p2 * p4), std::sqrt(p2 * p3)};
  const double den[3] = {std::sqrt(p1 * p2), std::sqrt(p1 * p3), std::sqrt(p1 * p4)};
  const int idx[3] = {ix, iy, iz};
  for (int q = 0; q < 3; ++q) {
    const int k = idx[q];
    if (q > 0) t.angle[k] = 2.0 * std::atan2(num[q], den[q]);
    t.cot[k] = (den[q] - num[q]) * (den[q] + num[q]) / (2.0 * num[q] * den[q]);
  }
  // The largest angle as π minus the others: the three then sum to π up to one rounding, so
  // Gauss-Bonnet holds for the computed angles without a bias that grows with the face count
  // (a bias that would collect at the gauge vertex and stall Newton there).
  t.angle[ix] = (std::numbers::pi - t.angle[iy]) - t.angle[iz];
  return t;
}

double cos_opposite(double lambda_a, double lambda_b, double lambda_c) {
  // (b² + c² − a²)/(2bc) = ½ (b/c + c/b − a²/(bc)), each ratio an exponential of λ's.
  const double r = std::exp(0.5 * (lambda_b - lambda_c));
  return 0.5 * (r + 1.0 / r - std::exp(lambda_a - 0.5 * (lambda_b + lambda_c)));
}

double log_sum_exp(double a, double b) {
  const double m = std::max(a, b);
  return m + std::log1p(std::exp(std::min(a, b) - m));
}

}  // namespace msp
