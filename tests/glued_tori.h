#pragma once
// Genus-2 Fuchsian groups with known lengths, for the length-spectrum and Teichmüller tests:
// one-holed tori from their Fricke traces and two of them glued along the common cuff.
#include <Eigen/Dense>

#include <cmath>
#include <utility>
#include <vector>

namespace msp::test {

using Mat2 = Eigen::Matrix2d;
inline Mat2 inv(const Mat2& m) { return m.inverse(); }

inline std::pair<Mat2, Mat2> torus(double x, double y, double z) {  // tr A = x, tr B = y, tr AB = z
  const double lam = (x + std::sqrt(x * x - 4)) / 2;
  const double p = (z - y / lam) / (lam - 1 / lam), s = y - p;
  Mat2 a, b;
  a << lam, 0, 0, 1 / lam;
  b << p, 1, p * s - 1, s;
  return {a, b};
}

inline Mat2 eigenbasis(const Mat2& k) {
  const double t = k.trace(), disc = std::sqrt(t * t - 4);
  const double mu[2] = {(t - disc) / 2, (t + disc) / 2};
  Mat2 p;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d v1(k(0, 1), mu[j] - k(0, 0)), v2(mu[j] - k(1, 1), k(1, 0));
    p.col(j) = v1.norm() > v2.norm() ? v1 : v2;
  }
  return p;
}

// Genus 2 from two one-holed tori (traces x1, y1, z1 and x2, y2, z2) with equal boundary
// traces, torus 2 conjugated so that [a1,b1][a2,b2] = I and twisted by tau along the cuff.
struct Glued {
  std::vector<Mat2> g;
  double z2;
};
inline Glued glued_tori(double x1, double y1, double z1, double x2, double y2, double tau) {
  const double kappa = x1 * x1 + y1 * y1 + z1 * z1 - x1 * y1 * z1;
  const double q = x2 * x2 + y2 * y2 - kappa, bb = x2 * y2;
  const double z2 = (bb - std::sqrt(bb * bb - 4 * q)) / 2;
  const auto [a1, b1] = torus(x1, y1, z1);
  const auto [a2p, b2p] = torus(x2, y2, z2);
  const Mat2 k1 = a1 * b1 * inv(a1) * inv(b1), k2 = a2p * b2p * inv(a2p) * inv(b2p);
  const Mat2 pq = eigenbasis(inv(k1)), pp = eigenbasis(k2);
  Mat2 d = Mat2::Zero();
  d(0, 0) = std::exp(tau / 2);
  d(1, 1) = std::exp(-tau / 2) * pp.determinant() / pq.determinant();
  const Mat2 c = pq * d * pp.inverse();
  return {{a1, b1, c * a2p * inv(c), c * b2p * inv(c)}, z2};
}

}  // namespace msp::test
