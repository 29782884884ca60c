#include "msp/spline/bezier_conversion.h"

#include <algorithm>
#include <string>

#include "msp/core/errors.h"

namespace msp {

namespace {
double binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  double b = 1;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}
}  // namespace

Vec3 TensorBezierPatch::evaluate(double u, double v) const {
  std::vector<Vec3> row(static_cast<std::size_t>(degree_u + 1));
  std::vector<Vec3> work(static_cast<std::size_t>(degree_v + 1));
  for (int i = 0; i <= degree_u; ++i) {
    for (int j = 0; j <= degree_v; ++j) work[static_cast<std::size_t>(j)] = at(i, j);
    for (int r = 1; r <= degree_v; ++r)
      for (int j = 0; j + r <= degree_v; ++j)
        work[static_cast<std::size_t>(j)] =
            (1 - v) * work[static_cast<std::size_t>(j)] + v * work[static_cast<std::size_t>(j + 1)];
    row[static_cast<std::size_t>(i)] = work[0];
  }
  for (int r = 1; r <= degree_u; ++r)
    for (int i = 0; i + r <= degree_u; ++i)
      row[static_cast<std::size_t>(i)] =
          (1 - u) * row[static_cast<std::size_t>(i)] + u * row[static_cast<std::size_t>(i + 1)];
  return row[0];
}

int triangle_ordinate_index(int /*degree*/, int /*i*/, int j, int k) {
  const int n = j + k;
  return n * (n + 1) / 2 + k;
}

Vec3 evaluate_triangle_bezier(int degree, const std::vector<Vec3>& ordinates, const Eigen::Vector3d& l) {
  const std::size_t expected = static_cast<std::size_t>((degree + 1) * (degree + 2) / 2);
  if (degree < 0 || ordinates.size() != expected)
    throw InvalidInput("evaluate_triangle_bezier: " + std::to_string(ordinates.size()) + " ordinates for degree " +
                       std::to_string(degree) + " (expected " + std::to_string(expected) + ")");
  std::vector<Vec3> b = ordinates;
  for (int d = degree; d > 0; --d) {  // level d → d−1: b_{ijk} ← λ0 b_{i+1,j,k} + λ1 b_{i,j+1,k} + λ2 b_{i,j,k+1}
    std::vector<Vec3> next(static_cast<std::size_t>(d * (d + 1) / 2));
    for (int n = 0; n < d; ++n)
      for (int k = 0; k <= n; ++k) {
        const int j = n - k, i = d - 1 - n;
        next[static_cast<std::size_t>(triangle_ordinate_index(d - 1, i, j, k))] =
            l[0] * b[static_cast<std::size_t>(triangle_ordinate_index(d, i + 1, j, k))] +
            l[1] * b[static_cast<std::size_t>(triangle_ordinate_index(d, i, j + 1, k))] +
            l[2] * b[static_cast<std::size_t>(triangle_ordinate_index(d, i, j, k + 1))];
      }
    b.swap(next);
  }
  return b[0];
}

TensorBezierPatch triangle_to_tensor_bezier(int degree, const std::vector<Vec3>& ordinates) {
  const std::size_t expected = static_cast<std::size_t>((degree + 1) * (degree + 2) / 2);
  if (degree < 1 || ordinates.size() != expected)
    throw InvalidInput("triangle_to_tensor_bezier: " + std::to_string(ordinates.size()) + " ordinates for degree " +
                       std::to_string(degree) + " (expected " + std::to_string(expected) + ", degree >= 1)");
  const int d = degree;
  TensorBezierPatch t;
  t.degree_u = t.degree_v = d;
  t.points.assign(static_cast<std::size_t>((d + 1) * (d + 1)), Vec3::Zero());
  for (int n = 0; n <= d; ++n) {
    // Row n: degree-n Bernstein coefficients p_k = b_{d−n, n−k, k}, elevated to degree d:
    // q_m = Σ_k C(n,k) C(d−n, m−k) / C(d,m) p_k (Farin §6.1).
    for (int m = 0; m <= d; ++m) {
      Vec3 q = Vec3::Zero();
      for (int k = std::max(0, m - (d - n)); k <= std::min(n, m); ++k)
        q += binomial(n, k) * binomial(d - n, m - k) / binomial(d, m) *
             ordinates[static_cast<std::size_t>(triangle_ordinate_index(d, d - n, n - k, k))];
      t.at(n, m) = q;
    }
  }
  return t;
}

std::vector<Vec3> quadratic_net_ordinates(const std::array<Vec3, 6>& net) {
  // b200 = P0, b110 = mid P0P1, b101 = mid P2P0, b020 = P1, b011 = mid P1P2, b002 = P2.
  return {net[0], net[3], net[5], net[1], net[4], net[2]};
}

}  // namespace msp
