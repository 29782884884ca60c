#include "msp/atlas/flat/circle_domain.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "msp/core/errors.h"

namespace msp {
namespace {

using Complex = std::complex<double>;

std::string describe(const Circle& c) {
  return "circle (" + std::to_string(c.center.real()) + ", " + std::to_string(c.center.imag()) + ") radius " +
         std::to_string(c.radius);
}

//! Geometric residuals |q_i − c| − r and their max / rms.
void measure(const std::vector<Complex>& points, CircleFit& fit) {
  double worst = 0, sum2 = 0;
  for (const Complex& p : points) {
    const double r = std::abs(p - fit.circle.center) - fit.circle.radius;
    worst = std::max(worst, std::abs(r));
    sum2 += r * r;
  }
  fit.max_residual = worst;
  fit.rms_residual = std::sqrt(sum2 / static_cast<double>(points.size()));
}

}  // namespace

CircleFit fit_circle(const std::vector<Complex>& points, int max_iterations) {
  const Eigen::Index n = static_cast<Eigen::Index>(points.size());
  if (n < 3) throw InvalidInput("fit_circle: " + std::to_string(n) + " points (a circle needs at least 3)");
  // Centre and scale the points so that the linear system is well conditioned.
  Complex mean = 0;
  for (const Complex& p : points) mean += p;
  mean /= static_cast<double>(n);
  double scale = 0;
  for (const Complex& p : points) scale = std::max(scale, std::abs(p - mean));
  if (!(scale > 0) || !std::isfinite(scale)) throw InvalidInput("fit_circle: the points coincide or are not finite");
  std::vector<Complex> q;
  q.reserve(points.size());
  for (const Complex& p : points) q.push_back((p - mean) / scale);

  // Kåsa: x² + y² + D x + E y + F = 0 in the least-squares sense.
  Eigen::MatrixX3d a(n, 3);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex z = q[static_cast<std::size_t>(i)];
    a(i, 0) = z.real();
    a(i, 1) = z.imag();
    a(i, 2) = 1;
    rhs(i) = -std::norm(z);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixX3d> qr(a);
  qr.setThreshold(1e-12);
  if (qr.rank() < 3) throw InvalidInput("fit_circle: the points are collinear");
  const Eigen::Vector3d def = qr.solve(rhs);
  double cx = -def(0) / 2, cy = -def(1) / 2;
  const double r2 = cx * cx + cy * cy - def(2);
  if (!(r2 > 0)) throw InvalidInput("fit_circle: the algebraic fit has no real radius (points nearly collinear)");
  double r = std::sqrt(r2);

  // Gauss–Newton on the geometric residuals d_i − r, d_i = |q_i − c|.
  CircleFit fit;
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const Complex& z : q) {
      const double dx = z.real() - cx, dy = z.imag() - cy, d = std::hypot(dx, dy);
      if (d == 0) continue;
      const Eigen::Vector3d j(-dx / d, -dy / d, -1.0);
      jtj += j * j.transpose();
      jtr += j * (d - r);
    }
    const Eigen::Vector3d step = jtj.ldlt().solve(-jtr);
    if (!step.allFinite()) {
      fit.message = "fit_circle: Gauss–Newton step not finite at iteration " + std::to_string(it + 1);
      break;
    }
    cx += step(0);
    cy += step(1);
    r += step(2);
    fit.iterations = it + 1;
    if (step.norm() <= 1e-15 * std::abs(r)) {
      fit.ok = true;
      break;
    }
  }
  if (!fit.ok && fit.message.empty())
    fit.message = "fit_circle: the Gauss–Newton step did not fall below 1e-15 of the radius in " +
                  std::to_string(max_iterations) + " iterations";
  fit.circle = {mean + scale * Complex(cx, cy), scale * std::abs(r)};
  measure(points, fit);
  return fit;
}

Complex DiskAutomorphism::operator()(Complex z) const {
  return std::polar(1.0, theta) * (z - a) / (1.0 - std::conj(a) * z);
}

Circle map_circle(const DiskAutomorphism& f, const Circle& circle) {
  Complex direction = 1;  // a = 0: f is a rotation, any line through the centre will do
  if (f.a != Complex(0)) {
    const Complex pole = 1.0 / std::conj(f.a);
    const Complex away = circle.center - pole;
    if (std::abs(away) > 0) direction = away / std::abs(away);
  }
  const Complex p = f(circle.center + circle.radius * direction), q = f(circle.center - circle.radius * direction);
  return {(p + q) / 2.0, std::abs(p - q) / 2};
}

NormalizedCircleDomain normalize_circle_domain(const std::vector<Circle>& circles) {
  if (circles.empty()) throw InvalidInput("normalize_circle_domain: no circles");
  for (const Circle& c : circles)
    if (!(c.radius > 0) || !std::isfinite(c.radius) || !std::isfinite(c.center.real()) ||
        !std::isfinite(c.center.imag()))
      throw InvalidInput("normalize_circle_domain: " + describe(c) + " is not a proper circle");
  NormalizedCircleDomain out;
  out.outer_center = circles[0].center;
  out.outer_radius = circles[0].radius;
  // Step 1: the similarity to the unit circle.
  std::vector<Circle> unit;
  for (const Circle& c : circles)
    unit.push_back({(c.center - out.outer_center) / out.outer_radius, c.radius / out.outer_radius});
  for (std::size_t k = 1; k < unit.size(); ++k)
    if (std::abs(unit[k].center) + unit[k].radius >= 1)
      throw InvalidInput("normalize_circle_domain: inner " + describe(circles[k]) + " is not inside the outer " +
                         describe(circles[0]));
  // Step 2: rotate the first inner centre onto [0, 1), then φ_a(x) = (x − a)/(1 − a x) with real a
  // such that φ_a(x₁) = −φ_a(x₂) for its real-axis points x₁,₂ = d ∓ ρ. Clearing denominators,
  // s a² − 2 (1 + p) a + s = 0 with s = x₁ + x₂, p = x₁ x₂; the roots multiply to 1, the one in
  // (−1, 1) is a = s / ((1 + p) + sqrt((1 + p)² − s²)) (the discriminant is
  // (1 − x₁)(1 − x₂)(1 + x₁)(1 + x₂) > 0).
  if (unit.size() >= 2) {
    const double d = std::abs(unit[1].center), rho = unit[1].radius;
    const double alpha = d > 0 ? std::arg(unit[1].center) : 0.0;
    const double x1 = d - rho, x2 = d + rho, s = x1 + x2, p = x1 * x2;
    const double a = s / ((1 + p) + std::sqrt((1 - x1) * (1 - x2) * (1 + x1) * (1 + x2)));
    // φ_a(e^{−iα} z) = e^{−iα} (z − a e^{iα}) / (1 − a e^{−iα} z).
    out.automorphism = {std::polar(a, alpha), -alpha};
  }
  // Step 3: the rotation that puts the second inner centre on the positive real axis.
  if (unit.size() >= 3) {
    const Complex c2 = map_circle(out.automorphism, unit[2]).center;
    if (std::abs(c2) > 0) out.automorphism.theta -= std::arg(c2);
  }
  out.circles.push_back({0.0, 1.0});
  for (std::size_t k = 1; k < unit.size(); ++k) out.circles.push_back(map_circle(out.automorphism, unit[k]));
  return out;
}

}  // namespace msp
