#include "msp/atlas/hyperbolic/length_spectrum.h"

#include "msp/core/stopwatch.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "msp/core/errors.h"

namespace msp {

namespace {

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
std::string num(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

std::string generator_name(int k) {  // k 0-based
  return std::string(k % 2 == 0 ? "a" : "b") + std::to_string(k / 2 + 1);
}

// The hyperboloid model used throughout: a point is the symmetric matrix S = [[Z+X, Y], [Y, Z−X]]
// with det S = Z² − X² − Y² = 1, Z > 0; SL(2,R) acts by S ↦ M S Mᵀ, and i ∈ H² is I, i.e.
// (0, 0, 1). The Minkowski form is <u, v> = ux vx + uy vy − uz vz, cosh d(P, Q) = −<P, Q>.
// The Klein model is (X/Z, Y/Z); geodesics are straight chords there.

//! The orbit point M·i: (X, Y, Z) from M Mᵀ; Z = cosh d(i, M i) = |M|_F² / 2.
Vec3 orbit_point(const Mat2& m) {
  const double a = m(0, 0), b = m(0, 1), c = m(1, 0), d = m(1, 1);
  return {(a * a + b * b - c * c - d * d) / 2.0, a * c + b * d, (a * a + b * b + c * c + d * d) / 2.0};
}

//! Z − 1 = cosh d − 1 without cancellation: ((a − d)² + (b + c)²) / 2 when det = 1.
double z_minus_one(const Mat2& m) {
  const double p = m(0, 0) - m(1, 1), q = m(0, 1) + m(1, 0);
  return (p * p + q * q) / 2.0;
}

double minkowski(const Vec3& u, const Vec3& v) { return u.x() * v.x() + u.y() * v.y() - u.z() * v.z(); }

//! The SO(2,1) matrix of M in the coordinates (X, Y, Z).
Eigen::Matrix3d lorentz(const Mat2& m) {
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

//! Unit spacelike normal of the axis of a hyperbolic M: the symmetric part of M J,
//! J = [[0, 1], [−1, 0]], is fixed by S ↦ M S Mᵀ (M J Mᵀ = J); the axis is n^⊥ ∩ H².
//! n(M⁻¹) = −n(M): the sign is the orientation.
Vec3 axis_normal(const Mat2& m) {
  const double a = m(0, 0), b = m(0, 1), c = m(1, 0), d = m(1, 1);
  Vec3 n((-b - c) / 2.0, (a - d) / 2.0, (c - b) / 2.0);
  const double q = minkowski(n, n);  // (tr² − 4) / 4 > 0
  return n / std::sqrt(q);
}

Mat2 inverse_sl2(const Mat2& m) {
  Mat2 r;
  r << m(1, 1), -m(0, 1), -m(1, 0), m(0, 0);
  return r;
}

//! Group elements identified by their orbit point γ·i (the action is free: distinct elements
//! have orbit points at least the systole apart). Points are hashed on hyperbolic polar cells
//! of size `cell` (rings of width cell, each cut into arcs of length about cell), and a
//! candidate matches when d(γ1 i, γ2 i) < `match`, computed from γ1⁻¹ γ2 without cancellation.
//! The match distance absorbs rounding and an inexact relation (words equal in the group give
//! slightly different matrices); it must stay below the systole.
class OrbitIndex {
 public:
  OrbitIndex(double cell, double match) : cell_(cell), match_(std::cosh(match) - 1.0) {}

  //! Index of a stored element with the same orbit point as m, or −1.
  int find(const Mat2& m, const Vec3& q, const std::vector<Mat2>& mats) const {
    const double r = std::acosh(std::max(1.0, q.z())), theta = std::atan2(q.y(), q.x());
    const std::int64_t ring = static_cast<std::int64_t>(std::floor(r / cell_));
    const Mat2 mi = inverse_sl2(m);
    for (std::int64_t j = std::max<std::int64_t>(0, ring - 1); j <= ring + 1; ++j) {
      const std::int64_t n = arcs(j);
      const std::int64_t a = arc(theta, n);
      for (std::int64_t da = -1; da <= 1; ++da) {
        if (n < 3 && da != 0) continue;
        const auto it = head_.find(pack(j, ((a + da) % n + n) % n));
        for (int e = it == head_.end() ? -1 : it->second; e >= 0; e = next_[static_cast<std::size_t>(e)])
          if (z_minus_one(mi * mats[static_cast<std::size_t>(e)]) < match_) return e;
      }
    }
    return -1;
  }
  void insert(const Vec3& q, int id) {
    if (next_.size() <= static_cast<std::size_t>(id)) next_.resize(static_cast<std::size_t>(id) + 1, -1);
    const double r = std::acosh(std::max(1.0, q.z()));
    const std::int64_t ring = static_cast<std::int64_t>(std::floor(r / cell_));
    auto [it, fresh] = head_.try_emplace(pack(ring, arc(std::atan2(q.y(), q.x()), arcs(ring))), id);
    if (!fresh) {
      next_[static_cast<std::size_t>(id)] = it->second;
      it->second = id;
    }
  }

 private:
  std::int64_t arcs(std::int64_t ring) const {
    if (ring == 0) return 1;
    return static_cast<std::int64_t>(std::ceil(2.0 * std::numbers::pi * std::sinh(static_cast<double>(ring + 1) * cell_) / cell_));
  }
  static std::int64_t arc(double theta, std::int64_t n) {
    const double t = (theta + std::numbers::pi) / (2.0 * std::numbers::pi);
    return std::min(n - 1, static_cast<std::int64_t>(std::floor(t * static_cast<double>(n))));
  }
  static std::uint64_t pack(std::int64_t x, std::int64_t y) {
    return static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^ (static_cast<std::uint64_t>(y) + 0x632BE59BD9B4E019ULL);
  }
  double cell_, match_;
  std::unordered_map<std::uint64_t, int> head_;
  std::vector<int> next_;
};

//! Axes (unit normals, up to sign) hashed on a grid; equal when all coordinates agree to tol.
class AxisIndex {
 public:
  explicit AxisIndex(double tol) : tol_(tol) {}
  bool contains(const Vec3& n) const {
    for (const Vec3& v : {n, Vec3(-n)}) {
      const std::int64_t ix = key(v.x()), iy = key(v.y());
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          const auto it = cells_.find(pack(ix + dx, iy + dy));
          if (it == cells_.end()) continue;
          for (const Vec3& w : it->second)
            if ((w - v).cwiseAbs().maxCoeff() <= tol_) return true;
        }
    }
    return false;
  }
  void insert(const Vec3& n) { cells_[pack(key(n.x()), key(n.y()))].push_back(n); }

 private:
  std::int64_t key(double x) const { return static_cast<std::int64_t>(std::floor(x / (4.0 * tol_))); }
  static std::uint64_t pack(std::int64_t x, std::int64_t y) {
    return static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^ (static_cast<std::uint64_t>(y) + 0x632BE59BD9B4E019ULL);
  }
  double tol_;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> cells_;
};

//! A convex polygon in the Klein model; label[i] is the half-plane of the edge v[i] → v[i+1]
//! (−1: the initial square).
struct Polygon {
  std::vector<Vec2> v;
  std::vector<int> label;
};

//! Sutherland–Hodgman: keep n·k ≤ h.
void clip(Polygon& poly, const Vec2& n, double h, int label) {
  Polygon out;
  const std::size_t m = poly.v.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& cur = poly.v[i];
    const Vec2& nxt = poly.v[(i + 1) % m];
    const double fc = n.dot(cur) - h, fn = n.dot(nxt) - h;
    if (fc <= 0.0) {
      out.v.push_back(cur);
      out.label.push_back(poly.label[i]);
      if (fn > 0.0) {
        out.v.push_back(cur + (nxt - cur) * (fc / (fc - fn)));
        out.label.push_back(label);
      }
    } else if (fn <= 0.0) {
      out.v.push_back(cur + (nxt - cur) * (fc / (fc - fn)));
      out.label.push_back(poly.label[i]);
    }
  }
  poly = std::move(out);
}

bool compact(const Polygon& poly) {
  if (poly.v.size() < 3) return false;
  for (std::size_t i = 0; i < poly.v.size(); ++i)
    if (poly.label[i] < 0 || poly.v[i].squaredNorm() >= 1.0) return false;
  return true;
}

double max_norm(const Polygon& poly) {
  double r = 0.0;
  for (const Vec2& v : poly.v) r = std::max(r, v.norm());
  return r;
}

Vec3 klein_to_hyperboloid(const Vec2& k) {
  const double s = 1.0 / std::sqrt(1.0 - k.squaredNorm());
  return {k.x() * s, k.y() * s, s};
}

double klein_distance(const Vec2& p, const Vec2& q) {
  const double c = (1.0 - p.dot(q)) / std::sqrt((1.0 - p.squaredNorm()) * (1.0 - q.squaredNorm()));
  return std::acosh(std::max(1.0, c));
}

//! Hyperbolic area by Gauss–Bonnet, (n − 2)π − Σ interior angles.
double polygon_area(const Polygon& poly) {
  const std::size_t m = poly.v.size();
  std::vector<Vec3> h(m);
  for (std::size_t i = 0; i < m; ++i) h[i] = klein_to_hyperboloid(poly.v[i]);
  double angles = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& v = h[i];
    const Vec3 u = h[(i + m - 1) % m] + minkowski(h[(i + m - 1) % m], v) * v;  // tangent at v
    const Vec3 w = h[(i + 1) % m] + minkowski(h[(i + 1) % m], v) * v;
    const double c = minkowski(u, w) / std::sqrt(minkowski(u, u) * minkowski(w, w));
    angles += std::acos(std::clamp(c, -1.0, 1.0));
  }
  return (static_cast<double>(m) - 2.0) * std::numbers::pi - angles;
}

//! Merge vertices closer than eps (rounding leftovers of clipping through a common vertex).
void merge_close_vertices(Polygon& poly, double eps) {
  Polygon out;
  for (std::size_t i = 0; i < poly.v.size(); ++i) {
    if (!out.v.empty() && (poly.v[i] - out.v.back()).norm() < eps) {
      out.label.back() = poly.label[i];
      continue;
    }
    out.v.push_back(poly.v[i]);
    out.label.push_back(poly.label[i]);
  }
  while (out.v.size() > 1 && (out.v.front() - out.v.back()).norm() < eps) {
    out.v.pop_back();
    out.label.pop_back();
  }
  poly = std::move(out);
}

//! Hyperbolic length of the chord of the line {n·k = h} (Klein) inside the polygon; 0 if none.
double chord_length(const Polygon& poly, const Vec2& n, double h) {
  const std::size_t m = poly.v.size();
  const Vec2 dir(-n.y(), n.x());
  double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
  Vec2 pmin = Vec2::Zero(), pmax = Vec2::Zero();
  int hits = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& a = poly.v[i];
    const Vec2& b = poly.v[(i + 1) % m];
    const double fa = n.dot(a) - h, fb = n.dot(b) - h;
    if ((fa < 0.0) == (fb < 0.0)) continue;
    const Vec2 p = a + (b - a) * (fa / (fa - fb));
    const double t = dir.dot(p);
    ++hits;
    if (t < tmin) {
      tmin = t;
      pmin = p;
    }
    if (t > tmax) {
      tmax = t;
      pmax = p;
    }
  }
  if (hits < 2) return 0.0;
  return klein_distance(pmin, pmax);
}

struct Generator {
  Mat2 m;
  GroupWord word;  // in the canonical letters
};

//! Words of search elements: parent links, each step a generator with its word.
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

//! Base point: minimise Σ_s |A⁻¹ s A|_F² = Σ_s 2 cosh d(x, s x) over x = A·i (pattern search in
//! hyperbolic steps; the function is convex along geodesics).
Mat2 base_point_map(const std::vector<Mat2>& g, double jitter) {
  auto map_of = [](double u, double t) {
    Mat2 a;
    a << std::exp(t / 2), u * std::exp(-t / 2), 0.0, std::exp(-t / 2);
    return a;
  };
  auto cost = [&](double u, double t) {
    const Mat2 a = map_of(u, t), ai = inverse_sl2(a);
    double f = 0.0;
    for (const Mat2& s : g) f += (ai * s * a).squaredNorm();
    return f;
  };
  double u = 0.0, t = 0.0, f = cost(u, t), step = 0.5;
  for (int it = 0; it < 10000 && step > 1e-9; ++it) {
    bool moved = false;
    const double du[4] = {1, -1, 0, 0}, dt[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const double u2 = u + du[k] * step * std::exp(t), t2 = t + dt[k] * step;
      const double f2 = cost(u2, t2);
      if (f2 < f) {
        u = u2;
        t = t2;
        f = f2;
        moved = true;
        break;
      }
    }
    step = moved ? std::min(4.0, step * 2.0) : step / 2.0;
  }
  u += jitter * std::cos(1.0) * std::exp(t);
  t += jitter * std::sin(1.0);
  return map_of(u, t);
}

struct Domain {
  Polygon poly;
  std::vector<Generator> sides;  // side pairings (closed under inverse)
  std::vector<Vec3> vertices;    // hyperboloid
  std::vector<Vec3> normals;     // unit outward normals of the sides: <x, ν> ≤ 0 on D
  double radius = 0, inradius = 0, area = 0, area_error = 0, search_radius = 0;
  std::size_t elements = 0;
  double min_length = std::numeric_limits<double>::infinity();  // ≥ systole
};

Domain dirichlet_domain(const std::vector<Mat2>& g, const LengthSpectrumOptions& opt, int genus) {
  const double target = 4.0 * std::numbers::pi * (genus - 1);
  const int ng = static_cast<int>(g.size());
  double dmax = 0.0;
  for (const Mat2& s : g) dmax = std::max(dmax, std::acosh(std::max(1.0, orbit_point(s).z())));
  std::string last;
  // Steps of the search: the generators and their inverses, enriched after every attempt by
  // the short elements found (displacement ≤ 2 × the polygon's radius + 1), so that a marking
  // with long generators does not force a huge search radius.
  std::vector<Generator> steps;
  for (int k = 0; k < ng; ++k) steps.push_back({g[static_cast<std::size_t>(k)], {k + 1}});
  for (int k = 0; k < ng; ++k) steps.push_back({inverse_sl2(g[static_cast<std::size_t>(k)]), {-(k + 1)}});
  for (double radius = dmax + 0.5; radius < 40.0; radius += 1.0) {
    // Breadth-first search over elements with d(i, γ i) ≤ radius, right-multiplying by the
    // steps; duplicates (equal in the group) merged by orbit point.
    const double zmax = std::cosh(radius);
    OrbitIndex index(0.01, opt.match_distance);
    std::vector<Mat2> mat{Mat2::Identity()};
    std::vector<Vec3> pts{orbit_point(Mat2::Identity())};
    std::vector<int> parent{-1}, letter{0};
    index.insert(pts[0], 0);
    for (std::size_t e = 0; e < mat.size(); ++e) {
      for (std::size_t k = 0; k < steps.size(); ++k) {
        const Mat2 m = mat[e] * steps[k].m;
        const Vec3 q = orbit_point(m);
        if (q.z() > zmax || index.find(m, q, mat) >= 0) continue;
        const int id = static_cast<int>(mat.size());
        mat.push_back(m);
        pts.push_back(q);
        parent.push_back(static_cast<int>(e));
        letter.push_back(static_cast<int>(k));
        index.insert(q, id);
      }
      if (mat.size() > opt.max_elements) break;
    }
    if (mat.size() > opt.max_elements) {
      last = "more than max_elements group elements within displacement " + num(radius);
      break;
    }
    // Intersect the half-planes {k : X kx + Y ky ≤ Z − 1} (Klein) of the bisectors of i, γ i.
    std::vector<int> order;
    for (std::size_t e = 1; e < mat.size(); ++e) order.push_back(static_cast<int>(e));
    std::sort(order.begin(), order.end(), [&](int a, int b) { return pts[static_cast<std::size_t>(a)].z() < pts[static_cast<std::size_t>(b)].z(); });
    Domain dom;
    for (int e : order) {
      const double tr = std::abs(mat[static_cast<std::size_t>(e)].trace());
      if (tr > 2.0) dom.min_length = std::min(dom.min_length, translation_length_from_trace(tr));
    }
    Polygon poly;
    poly.v = {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)};
    poly.label = {-1, -1, -1, -1};
    auto half_plane = [&](int e, Vec2& n, double& h) {
      const Vec3& q = pts[static_cast<std::size_t>(e)];
      const double zm1 = z_minus_one(mat[static_cast<std::size_t>(e)]);
      const double s = std::sqrt(zm1 * (q.z() + 1.0));  // sinh d = √(X² + Y²)
      n = Vec2(q.x(), q.y()) / s;
      h = zm1 / s;  // tanh(d/2)
    };
    bool is_compact = false;
    double rmax = 2.0;
    for (int e : order) {
      Vec2 n;
      double h;
      half_plane(e, n, h);
      if (is_compact && h > rmax) break;
      clip(poly, n, h, e);
      if (poly.v.empty()) break;
      is_compact = compact(poly);
      if (is_compact) rmax = max_norm(poly);
    }
    merge_close_vertices(poly, 1e-14);
    {
      const double reach = compact(poly) ? std::cosh(2.0 * std::atanh(max_norm(poly)) + 1.0) : std::cosh(radius / 2.0);
      std::vector<Generator> more;
      for (int e : order) {
        if (pts[static_cast<std::size_t>(e)].z() > reach || more.size() >= 400) break;
        more.push_back({mat[static_cast<std::size_t>(e)], path_word(e, parent, letter, steps)});
      }
      for (Generator& m : more) {
        const Vec3 q = orbit_point(m.m);
        bool known = steps.size() >= 600;
        for (std::size_t k = 0; k < steps.size() && !known; ++k)
          known = (orbit_point(steps[k].m) - q).cwiseAbs().maxCoeff() <= 1e-9 * q.z();
        if (!known) steps.push_back(std::move(m));
      }
    }
    if (!compact(poly)) {
      last = "the Dirichlet polygon of the elements within displacement " + num(radius) + " is not compact";
      continue;
    }
    const double area = polygon_area(poly);
    if (!(area >= target * (1.0 - opt.domain_area_tolerance)))
      throw SolverError("length_spectrum: the Dirichlet polygon has area " + num(area) + " < 4π(g−1) = " +
                        num(target) + ": the generators do not generate a Fuchsian group of a closed genus-" +
                        std::to_string(genus) + " surface");
    if (area > target * (1.0 + opt.domain_area_tolerance)) {
      last = "the Dirichlet polygon within displacement " + num(radius) + " has area " + num(area) +
             " > 4π(g−1) = " + num(target);
      continue;
    }
    dom.poly = poly;
    dom.area = area;
    dom.area_error = std::abs(area - target);
    dom.radius = std::atanh(max_norm(poly));
    dom.search_radius = radius;
    dom.elements = mat.size();
    dom.inradius = std::numeric_limits<double>::infinity();
    for (const Vec2& v : poly.v) dom.vertices.push_back(klein_to_hyperboloid(v));
    // Side pairings: every element whose bisector touches the polygon (sides, and lines through
    // a vertex only, which are harmless extra steps).
    std::vector<int> side_ids;
    for (int e : order) {
      Vec2 n;
      double h;
      half_plane(e, n, h);
      if (h > max_norm(poly) + 1e-9) break;
      double f = -std::numeric_limits<double>::infinity();
      for (const Vec2& v : poly.v) f = std::max(f, n.dot(v) - h);
      if (f >= -1e-9) side_ids.push_back(e);
    }
    for (int e : side_ids)  // words in the canonical letters, from the search's parent links
      dom.sides.push_back({mat[static_cast<std::size_t>(e)], path_word(e, parent, letter, steps)});
    // Close under inversion (paired sides are both found; this only guards rounding at 1e-9).
    const std::size_t nsides = dom.sides.size();
    for (std::size_t i = 0; i < nsides; ++i) {
      const Mat2 inv = inverse_sl2(dom.sides[i].m);
      const Vec3 q = orbit_point(inv);
      bool found = false;
      for (const Generator& s : dom.sides) found = found || (orbit_point(s.m) - q).cwiseAbs().maxCoeff() <= 1e-9 * q.z();
      if (!found) dom.sides.push_back({inv, inverse_word(dom.sides[i].word)});
    }
    for (const Generator& s : dom.sides) {
      const Vec3 q = orbit_point(s.m);
      const double zm1 = z_minus_one(s.m);
      dom.normals.push_back(Vec3(q.x(), q.y(), zm1) / std::sqrt(2.0 * zm1));
      dom.inradius = std::min(dom.inradius, std::acosh(1.0 + zm1) / 2.0);
    }
    return dom;
  }
  throw SolverError("length_spectrum: no Dirichlet domain of area 4π(g−1) certified (" + last +
                    "): the generators do not generate a Fuchsian group of a closed genus-" +
                    std::to_string(genus) + " surface, or max_elements is too small");
}

struct Candidate {
  double length;
  double chord;
  int tile;
  Vec3 axis;
};

}  // namespace

double geodesic_length(const Eigen::Matrix2d& m) {
  const double trace = m.trace();
  if (!std::isfinite(trace)) throw InvalidInput("geodesic length: the trace " + num(trace) + " is not finite");
  if (!(std::abs(trace) / 2.0 - 1.0 > 0.0))
    throw InvalidInput("geodesic length: |tr| = " + num(std::abs(trace)) + " ≤ 2, the element is not hyperbolic");
  return translation_length_from_trace(trace);
}

Eigen::Matrix2d evaluate_word(const std::vector<Eigen::Matrix2d>& generators, const GroupWord& word) {
  Mat2 r = Mat2::Identity();
  const int n = static_cast<int>(generators.size());
  for (int l : word) {
    if (l == 0 || std::abs(l) > n)
      throw InvalidInput("evaluate_word: letter " + std::to_string(l) + " out of range for " + std::to_string(n) +
                         " generators");
    const Mat2& g = generators[static_cast<std::size_t>(std::abs(l) - 1)];
    r = r * (l > 0 ? g : inverse_sl2(g));
  }
  return r;
}

GroupWord canonical_cyclic_word(const GroupWord& word) {
  const GroupWord w = cyclically_reduce_word(word);
  if (w.empty()) return w;
  GroupWord best;
  for (const GroupWord& v : {w, inverse_word(w)}) {
    for (std::size_t r = 0; r < v.size(); ++r) {
      GroupWord rot(v.begin() + static_cast<std::ptrdiff_t>(r), v.end());
      rot.insert(rot.end(), v.begin(), v.begin() + static_cast<std::ptrdiff_t>(r));
      if (best.empty() || rot < best) best = std::move(rot);
    }
  }
  return best;
}

std::string word_to_string(const GroupWord& word) {
  std::string s;
  for (int l : word) {
    if (!s.empty()) s += ' ';
    s += generator_name(std::abs(l) - 1);
    if (l < 0) s += "^-1";
  }
  return s.empty() ? "1" : s;
}

SurfaceGroupCheck check_surface_group(const std::vector<Eigen::Matrix2d>& generators, double det_tolerance,
                                      double relation_tolerance, double parabolic_tolerance, const GroupWord& relator) {
  SurfaceGroupCheck c;
  const std::size_t n = generators.size();
  if (n < 4 || n % 2 != 0)
    throw InvalidInput("surface group: " + std::to_string(n) +
                       " generators; canonical generators a1, b1, …, ag, bg of a closed surface of genus g ≥ 2 "
                       "are 2g ≥ 4 matrices");
  c.genus = static_cast<int>(n / 2);
  c.min_abs_trace = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    const Mat2& m = generators[k];
    const std::string name = "generator " + generator_name(static_cast<int>(k));
    if (!m.allFinite()) throw InvalidInput("surface group: " + name + " has a non-finite entry");
    const double err = std::abs(m.determinant() - 1.0) / std::max(1.0, m.squaredNorm());
    c.max_det_error = std::max(c.max_det_error, err);
    if (err > det_tolerance)
      throw InvalidInput("surface group: " + name + " has det " + num(m.determinant()) + " ≠ 1 (tolerance " +
                         num(det_tolerance) + ")");
    const double t = std::abs(m.trace());
    c.min_abs_trace = std::min(c.min_abs_trace, t);
    if (!(t > 2.0 + parabolic_tolerance))
      throw InvalidInput("surface group: " + name + " has |tr| = " + num(t) +
                         (t >= 2.0 - parabolic_tolerance ? " (parabolic)" : " (elliptic)") +
                         "; generators of a closed hyperbolic surface are hyperbolic (|tr| > 2)");
  }
  Mat2 p = Mat2::Identity();
  if (!relator.empty()) {
    p = evaluate_word(generators, relator);
  } else {
    for (int i = 0; i < c.genus; ++i) {
      const Mat2& a = generators[static_cast<std::size_t>(2 * i)];
      const Mat2& b = generators[static_cast<std::size_t>(2 * i + 1)];
      p = p * a * b * inverse_sl2(a) * inverse_sl2(b);
    }
  }
  c.relation_residual = std::min((p - Mat2::Identity()).cwiseAbs().maxCoeff(), (p + Mat2::Identity()).cwiseAbs().maxCoeff());
  if (!(c.relation_residual <= relation_tolerance))
    throw InvalidInput("surface group: the relation " +
                       (relator.empty() ? std::string("a1 b1 a1^-1 b1^-1 ⋯ ag bg ag^-1 bg^-1") : word_to_string(relator)) +
                       " = ±I fails by " +
                       num(c.relation_residual) + " (tolerance " + num(relation_tolerance) + ")");
  return c;
}

bool LengthSpectrumOptions::is_valid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (count < 1) return fail("count must be ≥ 1");
  if (!std::isfinite(length_bound) || length_bound < 0) return fail("length_bound must be finite and ≥ 0");
  if (!(cluster_tolerance >= 0 && cluster_tolerance < 1e-2)) return fail("cluster_tolerance must be in [0, 1e-2)");
  if (!(det_tolerance >= 0) || !(relation_tolerance >= 0)) return fail("det/relation tolerances must be ≥ 0");
  if (!(base_point_jitter >= 0 && base_point_jitter < 1)) return fail("base_point_jitter must be in [0, 1)");
  if (!(domain_area_tolerance > 0 && domain_area_tolerance < 1e-2)) return fail("domain_area_tolerance must be in (0, 1e-2)");
  if (!(length_step > 0 && std::isfinite(length_step))) return fail("length_step must be > 0");
  if (!(max_length_bound > 0 && std::isfinite(max_length_bound))) return fail("max_length_bound must be > 0");
  if (max_elements < 1000) return fail("max_elements must be ≥ 1000");
  if (!(match_distance > 0 && match_distance < 0.1)) return fail("match_distance must be in (0, 0.1)");
  if (!(axis_tolerance > 0 && axis_tolerance < 1e-2)) return fail("axis_tolerance must be in (0, 1e-2)");
  return true;
}

LengthSpectrum length_spectrum(const std::vector<Eigen::Matrix2d>& generators, const LengthSpectrumOptions& opt) {
  std::string why;
  if (!opt.is_valid(&why)) throw InvalidInput("length_spectrum options: " + why);
  LengthSpectrum out;
  out.input = check_surface_group(generators, opt.det_tolerance, opt.relation_tolerance, 1e-9, opt.relator);
  out.genus = out.input.genus;
  const auto t0 = Clock::now();

  // Normalise det to 1 and move the base point to i.
  std::vector<Mat2> g;
  for (const Mat2& m : generators) g.push_back(m / std::sqrt(m.determinant()));
  const Mat2 a = base_point_map(g, opt.base_point_jitter), ai = inverse_sl2(a);
  {
    const Eigen::Vector2d z(a(0, 1) / a(1, 1), 1.0 / (a(1, 1) * a(1, 1)));  // A·i = u + i e^t
    out.base_point = z;
  }
  for (Mat2& m : g) m = ai * m * a;

  const Domain dom = dirichlet_domain(g, opt, out.genus);
  out.domain_radius = dom.radius;
  out.domain_inradius = dom.inradius;
  out.domain_sides = static_cast<int>(dom.sides.size());
  out.domain_area = dom.area;
  out.domain_area_error = dom.area_error;
  out.domain_elements = dom.elements;
  out.domain_search_radius = dom.search_radius;
  out.seconds_domain = seconds_since(t0);
  const auto t1 = Clock::now();

  const std::size_t nv = dom.vertices.size(), ns = dom.sides.size();
  Eigen::Matrix3Xd verts(3, static_cast<Eigen::Index>(nv));
  for (std::size_t j = 0; j < nv; ++j) verts.col(static_cast<Eigen::Index>(j)) = dom.vertices[j];
  Eigen::MatrixX3d normals_j(static_cast<Eigen::Index>(ns), 3);  // rows: ν with the Minkowski sign folded in
  for (std::size_t s = 0; s < ns; ++s)
    normals_j.row(static_cast<Eigen::Index>(s)) = Eigen::RowVector3d(dom.normals[s].x(), dom.normals[s].y(), -dom.normals[s].z());
  // Edge lengths of D (the same for every tile γD).
  std::vector<double> edge_cosh(nv), edge_sinh(nv), edge_tanh(nv);
  for (std::size_t j = 0; j < nv; ++j) {
    edge_cosh[j] = -minkowski(dom.vertices[j], dom.vertices[(j + 1) % nv]);
    edge_sinh[j] = std::sqrt(std::max(0.0, edge_cosh[j] * edge_cosh[j] - 1.0));
    edge_tanh[j] = edge_sinh[j] / edge_cosh[j];
  }
  // sinh of a lower bound of d(D, γD): for each side line s of D, the distance beyond s of the
  // nearest point of γD (or of γ⁻¹D). f = <x, ν_s> = sinh(signed distance) is, along an edge
  // x(t) of γD, f(t) = A cosh t + B sinh t, whose minimum may lie inside the edge
  // (√(A² − B²) at tanh t = −B/A), so the vertices alone would not give a bound.
  auto separation = [&](const Mat2& m) {
    double best = -std::numeric_limits<double>::infinity();
    for (const Mat2& x : {m, inverse_sl2(m)}) {
      const Eigen::MatrixXd f = normals_j * (lorentz(x) * verts);  // f(s, j) = sinh sd(γ v_j, side s)
      for (Eigen::Index si = 0; si < f.rows(); ++si) {
        double lo = f.row(si).minCoeff();
        if (lo <= best) continue;
        for (std::size_t j = 0; j < nv && lo > best; ++j) {
          const double a = f(si, static_cast<Eigen::Index>(j)), q = f(si, static_cast<Eigen::Index>((j + 1) % nv));
          if (!(a > 0.0 && q > 0.0 && edge_sinh[j] > 0.0)) continue;
          const double b = (q - a * edge_cosh[j]) / edge_sinh[j];
          const double tt = -b / a;  // tanh t*
          if (tt > 0.0 && tt < edge_tanh[j]) lo = std::min(lo, std::sqrt(std::max(0.0, a * a - b * b)));
        }
        best = std::max(best, lo);
      }
    }
    return best;
  };

  double bound = std::max(opt.length_bound, dom.min_length * (1.0 + 1e-7));
  std::vector<Candidate> prim;
  std::vector<Mat2> mat;
  std::vector<int> parent, step;
  bool stopped = false;
  for (;; bound += opt.length_step) {
    ++out.rounds;
    if (bound > opt.max_length_bound) {
      out.message = "stopped at max_length_bound " + num(opt.max_length_bound);
      stopped = true;
      break;
    }
    // Tiles γD with d(D, γD) ≤ Λ, by breadth-first search over the side pairings.
    const double sinh_bound = std::sinh(bound) * (1.0 + 1e-9) + 1e-9;
    OrbitIndex index(0.01, opt.match_distance);
    std::vector<Vec3> pts;
    std::vector<Mat2> r_mat{Mat2::Identity()};
    std::vector<int> r_parent{-1}, r_step{0};
    std::vector<char> kept{1};
    pts.push_back(orbit_point(r_mat[0]));
    index.insert(pts[0], 0);
    double zmax = 1.0;
    bool overflow = false;
    for (std::size_t e = 0; e < r_mat.size() && !overflow; ++e) {
      if (!kept[e]) continue;
      for (std::size_t s = 0; s < ns; ++s) {
        const Mat2 m = r_mat[e] * dom.sides[s].m;
        const Vec3 q = orbit_point(m);
        if (index.find(m, q, r_mat) >= 0) continue;
        const int id = static_cast<int>(r_mat.size());
        r_mat.push_back(m);
        pts.push_back(q);
        r_parent.push_back(static_cast<int>(e));
        r_step.push_back(static_cast<int>(s));
        kept.push_back(separation(m) <= sinh_bound ? 1 : 0);
        index.insert(q, id);
        if (kept.back()) zmax = std::max(zmax, q.z());
      }
      if (r_mat.size() > opt.max_elements) overflow = true;
    }
    if (overflow) {
      out.message = "stopped: more than max_elements tiles at length bound " + num(bound);
      stopped = true;
      break;
    }
    if (zmax * 1e-15 > opt.match_distance) {
      out.message = "stopped: orbit points beyond cosh d = " + num(zmax) + " cannot be told apart in double precision";
      stopped = true;
      break;
    }
    out.tiles = r_mat.size();
    out.max_entry = std::sqrt(2.0 * zmax);
    // Primitive hyperbolic elements of length ≤ Λ whose axis crosses D.
    std::vector<Candidate> cand;
    for (std::size_t e = 1; e < r_mat.size(); ++e) {
      if (!kept[e]) continue;
      const double tr = std::abs(r_mat[e].trace());
      if (!(tr > 2.0)) continue;
      const double len = translation_length_from_trace(tr);
      if (len > bound) continue;
      const Vec3 n = axis_normal(r_mat[e]);
      if (std::abs(n.z()) >= std::tanh(dom.radius) * std::hypot(n.x(), n.y())) continue;  // axis misses D
      const double ch = chord_length(dom.poly, Vec2(n.x(), n.y()), n.z());
      if (ch > 0.0) cand.push_back({len, ch, static_cast<int>(e), n});
    }
    std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) { return x.length < y.length; });
    AxisIndex axes(opt.axis_tolerance);
    prim.clear();
    for (const Candidate& c : cand) {
      if (axes.contains(c.axis)) continue;  // the inverse, or a power of an axis already counted
      axes.insert(c.axis);
      prim.push_back(c);
    }
    mat = std::move(r_mat);
    parent = std::move(r_parent);
    step = std::move(r_step);
    double total = 0.0;
    for (const Candidate& c : prim) total += c.chord / c.length;
    if (total + 0.5 >= opt.count && bound >= opt.length_bound) break;
  }
  out.certified_bound = stopped ? bound - opt.length_step : bound;
  // When stopped, prim, mat, parent and step are those of the last completed round.
  out.primitive_axes = prim.size();

  // Clusters of equal length → geodesics with multiplicity and a representative word.
  out.multiplicities_certified = true;
  for (std::size_t i = 0; i < prim.size();) {
    std::size_t j = i;
    double sum_len = 0.0, sum_chord = 0.0;
    while (j < prim.size() && prim[j].length - prim[i].length <= opt.cluster_tolerance * prim[i].length) {
      sum_len += prim[j].length;
      sum_chord += prim[j].chord;
      ++j;
    }
    ClosedGeodesic geo;
    geo.length = sum_len / static_cast<double>(j - i);
    geo.multiplicity_estimate = sum_chord / geo.length;
    const double r = std::round(geo.multiplicity_estimate);
    geo.multiplicity_certified = r >= 1.0 && std::abs(geo.multiplicity_estimate - r) <= 1e-6 * std::max(1.0, r);
    geo.multiplicity = static_cast<int>(std::max(1.0, r));
    out.multiplicities_certified = out.multiplicities_certified && geo.multiplicity_certified;
    for (std::size_t k = i; k < j; ++k) {
      const GroupWord w = canonical_cyclic_word(path_word(prim[k].tile, parent, step, dom.sides));
      if (geo.word.empty() || w.size() < geo.word.size() || (w.size() == geo.word.size() && w < geo.word)) geo.word = w;
    }
    geo.abs_trace = std::abs(evaluate_word(generators, geo.word).trace());
    out.max_word_length = std::max(out.max_word_length, static_cast<int>(geo.word.size()));
    out.geodesics.push_back(std::move(geo));
    i = j;
  }
  for (const ClosedGeodesic& geo : out.geodesics)
    for (int k = 0; k < geo.multiplicity && static_cast<int>(out.lengths.size()) < opt.count; ++k)
      out.lengths.push_back(geo.length);
  out.ok = static_cast<int>(out.lengths.size()) >= opt.count;
  if (!out.ok && out.message.empty()) out.message = "fewer than count geodesics certified";
  if (!out.geodesics.empty()) {
    out.systole = out.geodesics.front().length;
    out.systole_word = out.geodesics.front().word;
    out.systole_multiplicity = out.geodesics.front().multiplicity;
  }
  out.seconds_enumeration = seconds_since(t1);
  return out;
}

double length_spectrum_distance(const LengthSpectrum& a, const LengthSpectrum& b, int count) {
  if (count < 1) throw InvalidInput("length_spectrum_distance: count " + std::to_string(count) + " < 1");
  const std::size_t n = static_cast<std::size_t>(count);
  if (a.lengths.size() < n || b.lengths.size() < n)
    throw InvalidInput("length_spectrum_distance: a spectrum has " +
                       std::to_string(std::min(a.lengths.size(), b.lengths.size())) + " < " + std::to_string(count) +
                       " lengths");
  double d2 = 0.0, na = 0.0, nb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    d2 += (a.lengths[i] - b.lengths[i]) * (a.lengths[i] - b.lengths[i]);
    na += a.lengths[i] * a.lengths[i];
    nb += b.lengths[i] * b.lengths[i];
  }
  return 2.0 * std::sqrt(d2) / (std::sqrt(na) + std::sqrt(nb));
}

}  // namespace msp
