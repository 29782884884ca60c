#include "msp/atlas/hyperbolic/orbit_index.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"

namespace msp::spectrum {

std::string num(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

Vec3 orbit_point(const Mat2& m) {
  const double a = m(0, 0), b = m(0, 1), c = m(1, 0), d = m(1, 1);
  return {(a * a + b * b - c * c - d * d) / 2.0, a * c + b * d, (a * a + b * b + c * c + d * d) / 2.0};
}

double z_minus_one(const Mat2& m) {
  const double p = m(0, 0) - m(1, 1), q = m(0, 1) + m(1, 0);
  return (p * p + q * q) / 2.0;
}

Eigen::Matrix3d sl2r_lorentz(const Mat2& m) {
  auto image = [&m](const Mat2& s) {
    const Mat2 t = m * s * m.transpose();
    return Vec3((t(0, 0) - t(1, 1)) / 2.0, t(0, 1), (t(0, 0) + t(1, 1)) / 2.0);
  };
  Mat2 ex, ey;
  ex << 1, 0, 0, -1;
  ey << 0, 1, 1, 0;
  Eigen::Matrix3d l;
  l.col(0) = image(ex);
  l.col(1) = image(ey);
  l.col(2) = image(Mat2::Identity());
  return l;
}

Vec3 axis_normal(const Mat2& m) {
  const double a = m(0, 0), b = m(0, 1), c = m(1, 0), d = m(1, 1);
  Vec3 n((-b - c) / 2.0, (a - d) / 2.0, (c - b) / 2.0);
  const double q = minkowski_dot(n, n);  // (tr² − 4) / 4 > 0
  return n / std::sqrt(q);
}

std::uint64_t cell_key(std::int64_t x, std::int64_t y) {
  return static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^ (static_cast<std::uint64_t>(y) + 0x632BE59BD9B4E019ULL);
}

OrbitIndex::OrbitIndex(double cell, double match) : cell_(cell), match_(std::cosh(match) - 1.0) {}

int OrbitIndex::find(const Mat2& m, const Vec3& q, const std::vector<Mat2>& mats) const {
  const double r = std::acosh(std::max(1.0, q.z())), theta = std::atan2(q.y(), q.x());
  const std::int64_t ring = static_cast<std::int64_t>(std::floor(r / cell_));
  const Mat2 mi = inverse_sl2(m);
  for (std::int64_t j = std::max<std::int64_t>(0, ring - 1); j <= ring + 1; ++j) {
    const std::int64_t n = arcs(j);
    const std::int64_t a = arc(theta, n);
    for (std::int64_t da = -1; da <= 1; ++da) {
      if (n < 3 && da != 0) continue;
      const auto it = head_.find(cell_key(j, ((a + da) % n + n) % n));
      for (int e = it == head_.end() ? -1 : it->second; e >= 0; e = next_[static_cast<std::size_t>(e)])
        if (z_minus_one(mi * mats[static_cast<std::size_t>(e)]) < match_) return e;
    }
  }
  return -1;
}

void OrbitIndex::insert(const Vec3& q, int id) {
  if (next_.size() <= static_cast<std::size_t>(id)) next_.resize(static_cast<std::size_t>(id) + 1, -1);
  const double r = std::acosh(std::max(1.0, q.z()));
  const std::int64_t ring = static_cast<std::int64_t>(std::floor(r / cell_));
  auto [it, fresh] = head_.try_emplace(cell_key(ring, arc(std::atan2(q.y(), q.x()), arcs(ring))), id);
  if (!fresh) {
    next_[static_cast<std::size_t>(id)] = it->second;
    it->second = id;
  }
}

std::int64_t OrbitIndex::arcs(std::int64_t ring) const {
  if (ring == 0) return 1;
  return static_cast<std::int64_t>(
      std::ceil(2.0 * std::numbers::pi * std::sinh(static_cast<double>(ring + 1) * cell_) / cell_));
}

std::int64_t OrbitIndex::arc(double theta, std::int64_t n) {
  const double t = (theta + std::numbers::pi) / (2.0 * std::numbers::pi);
  return std::min(n - 1, static_cast<std::int64_t>(std::floor(t * static_cast<double>(n))));
}

bool AxisIndex::contains(const Vec3& n) const {
  for (const Vec3& v : {n, Vec3(-n)}) {
    const std::int64_t ix = key(v.x()), iy = key(v.y());
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(cell_key(ix + dx, iy + dy));
        if (it == cells_.end()) continue;
        for (const Vec3& w : it->second)
          if ((w - v).cwiseAbs().maxCoeff() <= tol_) return true;
      }
  }
  return false;
}

void AxisIndex::insert(const Vec3& n) { cells_[cell_key(key(n.x()), key(n.y()))].push_back(n); }

std::int64_t AxisIndex::key(double x) const { return static_cast<std::int64_t>(std::floor(x / (4.0 * tol_))); }

GroupWord path_word(int e, const std::vector<int>& parent, const std::vector<int>& step,
                    const std::vector<Generator>& gens) {
  std::vector<int> steps;
  for (int x = e; parent[static_cast<std::size_t>(x)] >= 0; x = parent[static_cast<std::size_t>(x)])
    steps.push_back(step[static_cast<std::size_t>(x)]);
  GroupWord w;
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    const GroupWord& g = gens[static_cast<std::size_t>(*it)].word;
    w.insert(w.end(), g.begin(), g.end());
  }
  return reduce_word(w);
}

}  // namespace msp::spectrum
