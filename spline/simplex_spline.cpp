#include "msp/spline/simplex_spline.h"

#include <bit>
#include <cmath>
#include <numbers>
#include <string>

#include "msp/core/errors.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

//! Barycentric coordinates of x with respect to (p0, p1, p2) and their gradients.
struct Barycentric {
  std::array<double, 3> l{};
  std::array<Vec2, 3> g{};
};

Barycentric barycentric(const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& x) {
  const Vec2 a = p1 - p0, b = p2 - p0, r = x - p0;
  const double inv = 1.0 / cross(a, b);
  Barycentric out;
  out.g[1] = Vec2(b.y(), -b.x()) * inv;  // ∇λ1 = rows of [a b]⁻¹
  out.g[2] = Vec2(-a.y(), a.x()) * inv;
  out.g[0] = -(out.g[1] + out.g[2]);
  out.l[1] = out.g[1].dot(r);
  out.l[2] = out.g[2].dot(r);
  out.l[0] = 1 - out.l[1] - out.l[2];
  return out;
}

//! Number of knots of a subset (SWAR: std::popcount is a library call without -mpopcnt).
int count_bits(std::uint32_t v) {
  v = v - ((v >> 1) & 0x55555555u);
  v = (v & 0x33333333u) + ((v >> 2) & 0x33333333u);
  return static_cast<int>((((v + (v >> 4)) & 0x0F0F0F0Fu) * 0x01010101u) >> 24);
}

bool lexicographic_less(const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); }

}  // namespace

Eigen::Vector2d half_open_direction() { return {1.0, 1e-3 * std::numbers::pi}; }

SimplexSplineMemo::SimplexSplineMemo() : table_(std::size_t{1} << kBits) {}

void SimplexSplineMemo::reset(const Eigen::Vector2d* knots, int count, const Eigen::Vector2d& x, int groups) {
  knots_ = knots;
  count_ = count;
  groups_ = groups;
  x_ = x;
  evaluated_ = 0;
  if (++stamp_ == 0) {  // wrapped: clear once every 2³² resets
    for (Slot& s : table_) s.stamp = 0;
    stamp_ = 1;
  }
}

// Half-open triangle rule (file comment): each side's orientation test is computed with the
// side's knots in lexicographic order, so neighbours decide a point on a shared side alike.
double simplex_spline_base(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& x) {
  const double det = cross(b - a, c - a);
  if (det == 0) return 0;
  const Vec2 d = half_open_direction();
  const Vec2* v[3] = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Vec2* p = v[(k + 1) % 3];
    const Vec2* q = v[(k + 2) % 3];
    if (lexicographic_less(*q, *p)) std::swap(p, q);
    const Vec2 e = *q - *p;
    const Vec2 r = x - *p;
    const double sigma = cross(e, *v[k] - *p);  // the side of the opposite knot
    double s = cross(e, r);
    // A point within rounding of the side's line is on it: the direction rule then decides as
    // for x + εd on every such line at once (with exact zero tests only, a point on several
    // concurrent knot lines — a vertex on a line of collinear vertices — got decisions that no
    // single nearby point has, and the recurrence lost its consistency there).
    const double en = std::abs(e.x()) + std::abs(e.y());
    if (std::abs(s) <= 1e-13 * en * (en + std::abs(r.x()) + std::abs(r.y()))) s = 0;
    if (s * sigma > 0) continue;
    if (s == 0 && cross(e, d) * sigma > 0) continue;
    return 0;
  }
  return 1.0 / std::abs(det);
}

double SimplexSplineMemo::base(std::uint32_t subset) const {
  int idx[3], n = 0;
  for (std::uint32_t m = subset; m != 0; m &= m - 1) idx[n++] = std::countr_zero(m);
  return simplex_spline_base(knots_[idx[0]], knots_[idx[1]], knots_[idx[2]], x_);
}

bool SimplexSplineMemo::choose_w(std::uint32_t subset, std::array<int, 3>& w) const {
  if (groups_ > 0) {
    const std::uint32_t group_mask = (groups_ >= 32) ? ~0u : ((1u << groups_) - 1);
    int present = 0;
    std::array<int, 3> last{};
    for (int start = 0; start < count_; start += groups_) {
      const std::uint32_t bits = (subset >> start) & group_mask;
      if (bits == 0) continue;
      if (present == 3) {
        present = 4;
        break;
      }
      last[present++] = start + 31 - std::countl_zero(bits);
    }
    if (present == 3 && cross(knots_[last[1]] - knots_[last[0]], knots_[last[2]] - knots_[last[0]]) != 0) {
      w = last;
      return true;
    }
  }
  // Greedy: the last knot, the knot farthest from it, the knot of largest |det| with both.
  const int w0 = 31 - std::countl_zero(subset);
  int w1 = -1, w2 = -1;
  double best = 0;
  for (std::uint32_t m = subset; m != 0; m &= m - 1) {
    const int k = std::countr_zero(m);
    const double d = (knots_[k] - knots_[w0]).squaredNorm();
    if (d > best) best = d, w1 = k;
  }
  if (w1 < 0) return false;
  const double d01 = best;
  best = 0;
  const Vec2 e = knots_[w1] - knots_[w0];
  for (std::uint32_t m = subset; m != 0; m &= m - 1) {
    const int k = std::countr_zero(m);
    const double c = std::abs(cross(e, knots_[k] - knots_[w0]));
    if (c > best) best = c, w2 = k;
  }
  if (w2 < 0 || best <= 1e-14 * d01) return false;  // all knots collinear: M = 0 off a line
  w = {w0, w1, w2};
  return true;
}

double SimplexSplineMemo::compute(std::uint32_t subset) {
  ++evaluated_;
  if (count_bits(subset) == 3) return base(subset);
  // Bounding box: M vanishes outside conv(subset). A shortcut only, so with a rounding margin:
  // a point within rounding of a knot must reach the half-open rule of the base case.
  double x0 = x_.x(), y0 = x_.y();
  double margin = std::abs(x0) + std::abs(y0);
  for (std::uint32_t m = subset; m != 0; m &= m - 1) margin += std::abs(knots_[std::countr_zero(m)].x()) + std::abs(knots_[std::countr_zero(m)].y());
  margin *= 1e-12;
  bool below_x = true, above_x = true, below_y = true, above_y = true;
  for (std::uint32_t m = subset; m != 0; m &= m - 1) {
    const Vec2& k = knots_[std::countr_zero(m)];
    below_x = below_x && k.x() > x0 + margin;
    above_x = above_x && k.x() < x0 - margin;
    below_y = below_y && k.y() > y0 + margin;
    above_y = above_y && k.y() < y0 - margin;
  }
  if (below_x || above_x || below_y || above_y) return 0;
  std::array<int, 3> w;
  if (!choose_w(subset, w)) return 0;
  const Barycentric b = barycentric(knots_[w[0]], knots_[w[1]], knots_[w[2]], x_);
  double sum = 0;
  for (int k = 0; k < 3; ++k)
    if (b.l[k] != 0) sum += b.l[k] * value(subset & ~(1u << w[k]));
  return sum;
}

double SimplexSplineMemo::value(std::uint32_t subset) {
  const std::uint32_t mask = (1u << kBits) - 1;
  std::uint32_t h = (subset * 0x9E3779B1u) >> (32 - kBits);
  for (int probe = 0; probe < 64; ++probe, h = (h + 1) & mask) {
    Slot& s = table_[h];
    if (s.stamp == stamp_ && s.key == subset) return s.value;
    if (s.stamp != stamp_) {
      const double v = compute(subset);
      Slot& t = table_[h];  // (no rehash: the reference stays valid, but the slot may be taken)
      if (t.stamp != stamp_) {
        t.key = subset;
        t.stamp = stamp_;
        t.value = v;
      }
      return v;
    }
  }
  return compute(subset);  // crowded table: correct, just not memoised
}

Eigen::Vector2d SimplexSplineMemo::gradient(std::uint32_t subset) {
  const int n = count_bits(subset) - 3;
  std::array<int, 3> w;
  if (n <= 0 || !choose_w(subset, w)) return Vec2::Zero();
  const Barycentric b = barycentric(knots_[w[0]], knots_[w[1]], knots_[w[2]], x_);
  Vec2 g = Vec2::Zero();
  for (int k = 0; k < 3; ++k) g += b.g[k] * value(subset & ~(1u << w[k]));
  return n * g;
}

SimplexSplineValue SimplexSplineMemo::evaluate(std::uint32_t subset, int derivatives) {
  std::array<int, 3> w;
  if (count_bits(subset) == 3) {
    SimplexSplineValue r;
    r.value = value(subset);
    return r;
  }
  if (!choose_w(subset, w)) return {};
  return evaluate(subset, derivatives, w);
}

SimplexSplineValue SimplexSplineMemo::evaluate(std::uint32_t subset, int derivatives, const std::array<int, 3>& w) {
  SimplexSplineValue r;
  const int n = count_bits(subset) - 3;
  if (n == 0) {
    r.value = value(subset);
    return r;
  }
  const Barycentric b = barycentric(knots_[w[0]], knots_[w[1]], knots_[w[2]], x_);
  std::array<double, 3> sub{};
  for (int k = 0; k < 3; ++k) {
    sub[k] = value(subset & ~(1u << w[k]));
    r.value += b.l[k] * sub[k];
  }
  if (derivatives >= 1)
    for (int k = 0; k < 3; ++k) r.gradient += n * sub[k] * b.g[k];
  if (derivatives >= 2 && n >= 2) {
    for (int k = 0; k < 3; ++k) r.hessian += n * b.g[k] * gradient(subset & ~(1u << w[k])).transpose();
    r.hessian = 0.5 * (r.hessian + r.hessian.transpose()).eval();
  }
  return r;
}

namespace {

SimplexSplineValue evaluate_public(const std::vector<Eigen::Vector2d>& knots, const Eigen::Vector2d& x, int derivatives,
                                   const std::array<int, 3>* w) {
  const int m = static_cast<int>(knots.size());
  if (m < 3 || m > 8) throw InvalidInput("simplex_spline: " + std::to_string(m) + " knots (3 to 8 supported)");
  if (derivatives < 0 || derivatives > 2)
    throw InvalidInput("simplex_spline: derivatives = " + std::to_string(derivatives) + " (0, 1 or 2)");
  thread_local SimplexSplineMemo memo;
  memo.reset(knots.data(), m, x);
  const std::uint32_t all = (1u << m) - 1;
  if (w == nullptr) return memo.evaluate(all, derivatives);
  const std::array<int, 3>& v = *w;
  for (int k = 0; k < 3; ++k)
    if (v[k] < 0 || v[k] >= m) throw InvalidInput("simplex_spline: W index " + std::to_string(v[k]) + " out of range");
  if (cross(knots[v[1]] - knots[v[0]], knots[v[2]] - knots[v[0]]) == 0)
    throw InvalidInput("simplex_spline: W knots " + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " +
                       std::to_string(v[2]) + " are collinear");
  return memo.evaluate(all, derivatives, v);
}

}  // namespace

SimplexSplineValue simplex_spline(const std::vector<Eigen::Vector2d>& knots, const Eigen::Vector2d& x, int derivatives) {
  return evaluate_public(knots, x, derivatives, nullptr);
}

SimplexSplineValue simplex_spline(const std::vector<Eigen::Vector2d>& knots, const Eigen::Vector2d& x, int derivatives,
                                  const std::array<int, 3>& w) {
  return evaluate_public(knots, x, derivatives, &w);
}

}  // namespace msp
