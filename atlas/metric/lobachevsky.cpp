#include "msp/atlas/metric/lobachevsky.h"

#include <array>
#include <cmath>
#include <numbers>

namespace msp {
namespace {

constexpr int kTerms = 30;

// c_n = ζ(2n) / (n (2n+1)), the coefficients of the series
//   Cl₂(θ) = θ − θ log θ + θ Σ_{n≥1} c_n (θ/2π)^{2n},  0 ≤ θ < 2π
// (Abramowitz-Stegun 27.8.2 with |B_2n| = 2 (2n)! ζ(2n) / (2π)^{2n}). On [0, π] the ratio of
// consecutive terms is at most 1/4, so 30 terms reach double precision.
std::array<double, kTerms> clausen_coefficients() {
  std::array<double, kTerms> c{};
  const double pi2 = std::numbers::pi * std::numbers::pi;
  for (int n = 1; n <= kTerms; ++n) {
    double zeta = 0.0;
    if (n == 1) {
      zeta = pi2 / 6.0;
    } else if (n == 2) {
      zeta = pi2 * pi2 / 90.0;
    } else if (n == 3) {
      zeta = pi2 * pi2 * pi2 / 945.0;
    } else {
      // n >= 4: Σ k^{-2n} converges fast; sum from the small terms up for accuracy.
      for (int k = 2000; k >= 1; --k) zeta += std::pow(static_cast<double>(k), -2.0 * n);
    }
    c[n - 1] = zeta / (n * (2.0 * n + 1.0));
  }
  return c;
}

// Clausen's function Cl₂ on [0, π].
double clausen_0_pi(double theta) {
  static const std::array<double, kTerms> c = clausen_coefficients();
  if (theta <= 0.0) return 0.0;
  const double x = theta / (2.0 * std::numbers::pi);
  const double x2 = x * x;
  double s = 0.0;
  for (int n = kTerms - 1; n >= 0; --n) s = s * x2 + c[n];
  s *= x2;
  return theta - theta * std::log(theta) + theta * s;
}

}  // namespace

double lobachevsky(double x) {
  const double pi = std::numbers::pi;
  // Reduce to [0, π): Л is π-periodic.
  double r = std::fmod(x, pi);
  if (r < 0.0) r += pi;
  const double theta = 2.0 * r;  // in [0, 2π)
  if (theta <= pi) return 0.5 * clausen_0_pi(theta);
  return -0.5 * clausen_0_pi(2.0 * pi - theta);  // Cl₂(2π − θ) = −Cl₂(θ)
}

}  // namespace msp
