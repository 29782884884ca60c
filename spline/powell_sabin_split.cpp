// The geometry of the Powell–Sabin 6-split and of the PS triangles (spline/powell_sabin.h):
// the smallest equilateral triangle around a vertex's PS points, and the mini-triangle of the
// split that holds a point.
#include "msp/spline/powell_sabin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "msp/core/errors.h"

namespace msp {

using Vec2 = Eigen::Vector2d;

std::array<Vec2, 3> smallest_equilateral_triangle(const std::vector<Vec2>& points, int orientations, double margin) {
  if (points.empty()) throw InvalidInput("smallest_equilateral_triangle: no points");
  for (const Vec2& p : points)
    if (!p.allFinite()) throw InvalidInput("smallest_equilateral_triangle: a point is not finite");
  constexpr double third = 2 * std::numbers::pi / 3;
  // Outward normals n_k at θ + k·120°; support h_k = max n_k·p. For an equilateral triangle the
  // distances of any inner point to the sides sum to 3r with Σ n_k = 0, so 3r = Σ h_k: minimise it.
  auto support_sum = [&](double theta, std::array<double, 3>* h) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec2 n(std::cos(theta + k * third), std::sin(theta + k * third));
      double best = -std::numeric_limits<double>::infinity();
      for (const Vec2& p : points) best = std::max(best, n.dot(p));
      if (h) (*h)[k] = best;
      sum += best;
    }
    return sum;
  };
  double best_theta = 0, best = std::numeric_limits<double>::infinity();
  const double step = third / orientations;
  for (int i = 0; i < orientations; ++i) {
    const double v = support_sum(i * step, nullptr);
    if (v < best) best = v, best_theta = i * step;
  }
  // Golden-section refinement on [θ − step, θ + step] (the support sum is continuous).
  double lo = best_theta - step, hi = best_theta + step;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 40; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (support_sum(a, nullptr) < support_sum(b, nullptr)) hi = b; else lo = a;
  }
  const double theta = support_sum(0.5 * (lo + hi), nullptr) < best ? 0.5 * (lo + hi) : best_theta;
  std::array<double, 3> h{};
  const double sum = support_sum(theta, &h);
  // Inradius r = Σh/3; a point with single extent (all points equal) gets a tiny triangle.
  double pad = margin * std::max(sum / 3, 0.0);
  if (sum <= 0) pad = std::max(1e-12, 1e-9 * points.front().norm());
  std::array<Vec2, 3> n;
  for (int k = 0; k < 3; ++k) {
    n[k] = Vec2(std::cos(theta + k * third), std::sin(theta + k * third));
    h[k] += pad;
  }
  // Corner between sides k and k+1: solve n_k·x = h_k, n_{k+1}·x = h_{k+1}.
  std::array<Vec2, 3> corner;
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix2d m;
    m.row(0) = n[k].transpose();
    m.row(1) = n[(k + 1) % 3].transpose();
    corner[k] = m.inverse() * Vec2(h[k], h[(k + 1) % 3]);
  }
  // Counter-clockwise order.
  const Vec2 e1 = corner[1] - corner[0], e2 = corner[2] - corner[0];
  if (e1.x() * e2.y() - e1.y() * e2.x() < 0) std::swap(corner[1], corner[2]);
  return corner;
}

MiniTrianglePoint locate_in_split(const Eigen::Vector3d& z, const std::array<double, 3>& s, const Eigen::Vector3d& p) {
  // Sector i = triangle (V_i, V_{i+1}, Z) is the one whose opposite corner k = i+2 minimises
  // p_k / z_k; there p = α V_i + β V_{i+1} + w Z with w = p_k / z_k.
  int k = 0;
  for (int m = 1; m < 3; ++m)
    if (p[m] / z[m] < p[k] / z[k]) k = m;
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double w = p[k] / z[k];
  const double alpha = std::max(0.0, p[i] - w * z[i]), beta = std::max(0.0, p[j] - w * z[j]);
  MiniTrianglePoint r;
  const double t = alpha + beta > 0 ? beta / (alpha + beta) : 0.0;
  if (t <= s[i]) {  // (V_i, R_i, Z): β = γ s
    const double gamma = beta / s[i];
    r.mini = 2 * i;
    r.barycentric = {alpha - gamma * (1 - s[i]), gamma, w};
  } else {  // (R_i, V_{i+1}, Z): α = γ (1 − s)
    const double gamma = alpha / (1 - s[i]);
    r.mini = 2 * i + 1;
    r.barycentric = {gamma, beta - gamma * s[i], w};
  }
  r.barycentric = r.barycentric.cwiseMax(0.0);
  r.barycentric /= r.barycentric.sum();
  return r;
}

std::array<int, 6> mini_triangle_net(int mini) {
  const int i = mini / 2, n = (i + 1) % 3;
  if (mini % 2 == 0) return {i, 3 + i, 6, 7 + i, 16 + i, 13 + i};
  return {3 + i, n, 6, 10 + i, 13 + n, 16 + i};
}

}  // namespace msp
