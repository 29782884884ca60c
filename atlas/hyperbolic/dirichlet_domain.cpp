#include "msp/atlas/hyperbolic/dirichlet_domain.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/core/errors.h"

namespace msp::spectrum {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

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
    const Vec3 u = h[(i + m - 1) % m] + minkowski_dot(h[(i + m - 1) % m], v) * v;  // tangent at v
    const Vec3 w = h[(i + 1) % m] + minkowski_dot(h[(i + 1) % m], v) * v;
    const double c = minkowski_dot(u, w) / std::sqrt(minkowski_dot(u, u) * minkowski_dot(w, w));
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

//! The group elements γ with d(i, γ i) ≤ radius, by breadth-first search right-multiplying by
//! the steps; duplicates (equal in the group) merged by orbit point.
struct ElementSearch {
  std::vector<Mat2> mat;
  std::vector<Vec3> pts;            //!< orbit points γ i
  std::vector<int> parent, letter;  //!< search tree: parent element and step
  bool overflow = false;            //!< stopped beyond max_elements
};

ElementSearch search_elements(const std::vector<Generator>& steps, double radius, const LengthSpectrumOptions& opt) {
  const double zmax = std::cosh(radius);
  OrbitIndex index(0.01, opt.match_distance);
  ElementSearch s;
  s.mat = {Mat2::Identity()};
  s.pts = {orbit_point(Mat2::Identity())};
  s.parent = {-1};
  s.letter = {0};
  index.insert(s.pts[0], 0);
  for (std::size_t e = 0; e < s.mat.size(); ++e) {
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const Mat2 m = s.mat[e] * steps[k].m;
      const Vec3 q = orbit_point(m);
      if (q.z() > zmax || index.find(m, q, s.mat) >= 0) continue;
      const int id = static_cast<int>(s.mat.size());
      s.mat.push_back(m);
      s.pts.push_back(q);
      s.parent.push_back(static_cast<int>(e));
      s.letter.push_back(static_cast<int>(k));
      index.insert(q, id);
    }
    if (s.mat.size() > opt.max_elements) break;
  }
  s.overflow = s.mat.size() > opt.max_elements;
  return s;
}

//! The bisector of i and γ i as the Klein half-plane {k : n·k ≤ h}.
void bisector(const ElementSearch& s, int e, Vec2& n, double& h) {
  const Vec3& q = s.pts[at(e)];
  const double zm1 = z_minus_one(s.mat[at(e)]);
  const double sinh_d = std::sqrt(zm1 * (q.z() + 1.0));  // √(X² + Y²)
  n = Vec2(q.x(), q.y()) / sinh_d;
  h = zm1 / sinh_d;  // tanh(d/2)
}

//! The intersection of the bisectors' half-planes in the order given (of growing displacement),
//! stopping once the polygon is compact and the next bisector lies beyond it.
Polygon cut_polygon(const ElementSearch& s, const std::vector<int>& order) {
  Polygon poly;
  poly.v = {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)};
  poly.label = {-1, -1, -1, -1};
  bool is_compact = false;
  double rmax = 2.0;
  for (int e : order) {
    Vec2 n;
    double h;
    bisector(s, e, n, h);
    if (is_compact && h > rmax) break;
    clip(poly, n, h, e);
    if (poly.v.empty()) break;
    is_compact = compact(poly);
    if (is_compact) rmax = max_norm(poly);
  }
  merge_close_vertices(poly, 1e-14);
  return poly;
}

//! Enriches the search steps by the short elements found (displacement ≤ 2 × the polygon's
//! radius + 1), so that a marking with long generators does not force a huge search radius.
void add_short_steps(const ElementSearch& s, const std::vector<int>& order, const Polygon& poly, double radius,
                     std::vector<Generator>& steps) {
  const double reach = compact(poly) ? std::cosh(2.0 * std::atanh(max_norm(poly)) + 1.0) : std::cosh(radius / 2.0);
  std::vector<Generator> more;
  for (int e : order) {
    if (s.pts[at(e)].z() > reach || more.size() >= 400) break;
    more.push_back({s.mat[at(e)], path_word(e, s.parent, s.letter, steps)});
  }
  for (Generator& m : more) {
    const Vec3 q = orbit_point(m.m);
    bool known = steps.size() >= 600;
    for (std::size_t k = 0; k < steps.size() && !known; ++k)
      known = (orbit_point(steps[k].m) - q).cwiseAbs().maxCoeff() <= 1e-9 * q.z();
    if (!known) steps.push_back(std::move(m));
  }
}

//! The domain of a certified polygon: its vertices, the side pairings (every element whose
//! bisector touches the polygon: sides, and lines through a vertex only, which are harmless
//! extra steps) with their words, closed under inversion, their normals and the inradius.
Domain make_domain(const ElementSearch& s, const std::vector<int>& order, const std::vector<Generator>& steps,
                   const Polygon& poly, double area, double target, double radius) {
  Domain dom;
  for (int e : order) {
    const double tr = std::abs(s.mat[at(e)].trace());
    if (tr > 2.0) dom.min_length = std::min(dom.min_length, translation_length_from_trace(tr));
  }
  dom.poly = poly;
  dom.area = area;
  dom.area_error = std::abs(area - target);
  dom.radius = std::atanh(max_norm(poly));
  dom.search_radius = radius;
  dom.elements = s.mat.size();
  dom.inradius = std::numeric_limits<double>::infinity();
  for (const Vec2& v : poly.v) dom.vertices.push_back(klein_to_hyperboloid(v));
  for (int e : order) {
    Vec2 n;
    double h;
    bisector(s, e, n, h);
    if (h > max_norm(poly) + 1e-9) break;
    double f = -std::numeric_limits<double>::infinity();
    for (const Vec2& v : poly.v) f = std::max(f, n.dot(v) - h);
    if (f >= -1e-9) dom.sides.push_back({s.mat[at(e)], path_word(e, s.parent, s.letter, steps)});
  }
  // Close under inversion (paired sides are both found; this only guards rounding at 1e-9).
  const std::size_t nsides = dom.sides.size();
  for (std::size_t i = 0; i < nsides; ++i) {
    const Mat2 inv = inverse_sl2(dom.sides[i].m);
    const Vec3 q = orbit_point(inv);
    bool found = false;
    for (const Generator& g : dom.sides) found = found || (orbit_point(g.m) - q).cwiseAbs().maxCoeff() <= 1e-9 * q.z();
    if (!found) dom.sides.push_back({inv, inverse_word(dom.sides[i].word)});
  }
  for (const Generator& g : dom.sides) {
    const Vec3 q = orbit_point(g.m);
    const double zm1 = z_minus_one(g.m);
    dom.normals.push_back(Vec3(q.x(), q.y(), zm1) / std::sqrt(2.0 * zm1));
    dom.inradius = std::min(dom.inradius, std::acosh(1.0 + zm1) / 2.0);
  }
  return dom;
}

}  // namespace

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

Domain dirichlet_domain(const std::vector<Mat2>& g, const LengthSpectrumOptions& opt, int genus) {
  const double target = 4.0 * std::numbers::pi * (genus - 1);
  double dmax = 0.0;
  for (const Mat2& s : g) dmax = std::max(dmax, std::acosh(std::max(1.0, orbit_point(s).z())));
  std::string last;
  // Steps of the search: the generators and their inverses, enriched after every attempt
  // (add_short_steps).
  std::vector<Generator> steps;
  const int ng = static_cast<int>(g.size());
  for (int k = 0; k < ng; ++k) steps.push_back({g[at(k)], {k + 1}});
  for (int k = 0; k < ng; ++k) steps.push_back({inverse_sl2(g[at(k)]), {-(k + 1)}});
  for (double radius = dmax + 0.5; radius < 40.0; radius += 1.0) {
    const ElementSearch s = search_elements(steps, radius, opt);
    if (s.overflow) {
      last = "more than max_elements group elements within displacement " + num(radius);
      break;
    }
    std::vector<int> order;
    for (std::size_t e = 1; e < s.mat.size(); ++e) order.push_back(static_cast<int>(e));
    std::sort(order.begin(), order.end(), [&](int a, int b) { return s.pts[at(a)].z() < s.pts[at(b)].z(); });
    const Polygon poly = cut_polygon(s, order);
    add_short_steps(s, order, poly, radius, steps);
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
    return make_domain(s, order, steps, poly, area, target, radius);
  }
  throw SolverError("length_spectrum: no Dirichlet domain of area 4π(g−1) certified (" + last +
                    "): the generators do not generate a Fuchsian group of a closed genus-" +
                    std::to_string(genus) + " surface, or max_elements is too small");
}

}  // namespace msp::spectrum
