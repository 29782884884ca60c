#include "msp/atlas/hyperbolic/length_spectrum.h"

#include "msp/core/stopwatch.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "msp/atlas/hyperbolic/dirichlet_domain.h"
#include "msp/atlas/hyperbolic/orbit_index.h"
#include "msp/core/errors.h"

namespace msp {

namespace {

using spectrum::AxisIndex;
using spectrum::Domain;
using spectrum::Mat2;
using spectrum::num;
using spectrum::OrbitIndex;
using spectrum::Vec2;
using spectrum::Vec3;

std::string generator_name(int k) {  // k 0-based
  return std::string(k % 2 == 0 ? "a" : "b") + std::to_string(k / 2 + 1);
}

//! A primitive axis crossing D: the element's translation length, the chord of its axis in D,
//! the tile (search element) and the axis normal.
struct Candidate {
  double length;
  double chord;
  int tile;
  Vec3 axis;
};

//! sinh of a lower bound of d(D, γD) (step 2 of the method, length_spectrum.h): for each side
//! line s of D, the distance beyond s of the nearest point of γD (or of γ⁻¹D). f = ⟨x, ν_s⟩ =
//! sinh(signed distance) is, along an edge x(t) of γD, f(t) = A cosh t + B sinh t, whose minimum
//! may lie inside the edge (√(A² − B²) at tanh t = −B/A), so the vertices alone would not give a
//! bound.
class TileSeparation {
 public:
  explicit TileSeparation(const Domain& dom) {
    const std::size_t nv = dom.vertices.size(), ns = dom.sides.size();
    verts_.resize(3, static_cast<Eigen::Index>(nv));
    for (std::size_t j = 0; j < nv; ++j) verts_.col(static_cast<Eigen::Index>(j)) = dom.vertices[j];
    normals_.resize(static_cast<Eigen::Index>(ns), 3);  // rows: ν with the Minkowski sign folded in
    for (std::size_t s = 0; s < ns; ++s)
      normals_.row(static_cast<Eigen::Index>(s)) =
          Eigen::RowVector3d(dom.normals[s].x(), dom.normals[s].y(), -dom.normals[s].z());
    // Edge lengths of D (the same for every tile γD).
    edge_cosh_.resize(nv);
    edge_sinh_.resize(nv);
    edge_tanh_.resize(nv);
    for (std::size_t j = 0; j < nv; ++j) {
      edge_cosh_[j] = -minkowski_dot(dom.vertices[j], dom.vertices[(j + 1) % nv]);
      edge_sinh_[j] = std::sqrt(std::max(0.0, edge_cosh_[j] * edge_cosh_[j] - 1.0));
      edge_tanh_[j] = edge_sinh_[j] / edge_cosh_[j];
    }
  }

  double operator()(const Mat2& m) const {
    const std::size_t nv = edge_cosh_.size();
    double best = -std::numeric_limits<double>::infinity();
    for (const Mat2& x : {m, inverse_sl2(m)}) {
      const Eigen::MatrixXd f = normals_ * (spectrum::sl2r_lorentz(x) * verts_);  // f(s, j) = sinh sd(γ v_j, side s)
      for (Eigen::Index si = 0; si < f.rows(); ++si) {
        double lo = f.row(si).minCoeff();
        if (lo <= best) continue;
        for (std::size_t j = 0; j < nv && lo > best; ++j) {
          const double a = f(si, static_cast<Eigen::Index>(j)), q = f(si, static_cast<Eigen::Index>((j + 1) % nv));
          if (!(a > 0.0 && q > 0.0 && edge_sinh_[j] > 0.0)) continue;
          const double b = (q - a * edge_cosh_[j]) / edge_sinh_[j];
          const double tt = -b / a;  // tanh t*
          if (tt > 0.0 && tt < edge_tanh_[j]) lo = std::min(lo, std::sqrt(std::max(0.0, a * a - b * b)));
        }
        best = std::max(best, lo);
      }
    }
    return best;
  }

 private:
  Eigen::Matrix3Xd verts_;
  Eigen::MatrixX3d normals_;
  std::vector<double> edge_cosh_, edge_sinh_, edge_tanh_;
};

//! One round of the enumeration at a bound Λ: the tiles γD with d(D, γD) ≤ Λ (search tree over
//! the side pairings) and the primitive axes of length ≤ Λ crossing D.
struct Round {
  std::vector<Mat2> mat;
  std::vector<int> parent, step;
  std::vector<char> kept;  //!< per tile: its separation bound is ≤ Λ
  std::vector<Candidate> prim;
  double zmax = 1.0;  //!< largest cosh d(i, γ i) over the kept tiles
  std::string stop;   //!< why the round did not complete; empty if it did
};

//! The tiles γD with d(D, γD) ≤ bound, by breadth-first search over the side pairings.
Round search_tiles(const Domain& dom, const TileSeparation& separation, double bound, const LengthSpectrumOptions& opt) {
  const double sinh_bound = std::sinh(bound) * (1.0 + 1e-9) + 1e-9;
  OrbitIndex index(0.01, opt.match_distance);
  Round r;
  r.mat = {Mat2::Identity()};
  r.parent = {-1};
  r.step = {0};
  r.kept = {1};
  index.insert(spectrum::orbit_point(r.mat[0]), 0);
  bool overflow = false;
  for (std::size_t e = 0; e < r.mat.size() && !overflow; ++e) {
    if (!r.kept[e]) continue;
    for (std::size_t s = 0; s < dom.sides.size(); ++s) {
      const Mat2 m = r.mat[e] * dom.sides[s].m;
      const Vec3 q = spectrum::orbit_point(m);
      if (index.find(m, q, r.mat) >= 0) continue;
      const int id = static_cast<int>(r.mat.size());
      r.mat.push_back(m);
      r.parent.push_back(static_cast<int>(e));
      r.step.push_back(static_cast<int>(s));
      r.kept.push_back(separation(m) <= sinh_bound ? 1 : 0);
      index.insert(q, id);
      if (r.kept.back()) r.zmax = std::max(r.zmax, q.z());
    }
    if (r.mat.size() > opt.max_elements) overflow = true;
  }
  if (overflow)
    r.stop = "stopped: more than max_elements tiles at length bound " + num(bound);
  else if (r.zmax * 1e-15 > opt.match_distance)
    r.stop = "stopped: orbit points beyond cosh d = " + num(r.zmax) + " cannot be told apart in double precision";
  return r;
}

//! Primitive hyperbolic elements of length ≤ bound among the kept tiles whose axis crosses D,
//! ascending, one per axis (the inverse or a power of an axis already counted is dropped).
std::vector<Candidate> primitive_axes(const Round& r, const Domain& dom, double bound,
                                      const LengthSpectrumOptions& opt) {
  std::vector<Candidate> cand;
  for (std::size_t e = 1; e < r.mat.size(); ++e) {
    if (!r.kept[e]) continue;
    const double tr = std::abs(r.mat[e].trace());
    if (!(tr > 2.0)) continue;
    const double len = translation_length_from_trace(tr);
    if (len > bound) continue;
    const Vec3 n = spectrum::axis_normal(r.mat[e]);
    if (std::abs(n.z()) >= std::tanh(dom.radius) * std::hypot(n.x(), n.y())) continue;  // axis misses D
    const double ch = spectrum::chord_length(dom.poly, Vec2(n.x(), n.y()), n.z());
    if (ch > 0.0) cand.push_back({len, ch, static_cast<int>(e), n});
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) { return x.length < y.length; });
  AxisIndex axes(opt.axis_tolerance);
  std::vector<Candidate> prim;
  for (const Candidate& c : cand) {
    if (axes.contains(c.axis)) continue;
    axes.insert(c.axis);
    prim.push_back(c);
  }
  return prim;
}

//! Clusters of equal length (step 3) → geodesics with multiplicity (step 4) and a
//! representative word; the descriptor `lengths`, ok and the systole.
void cluster_geodesics(const Round& r, const Domain& dom, const std::vector<Eigen::Matrix2d>& generators,
                       const LengthSpectrumOptions& opt, LengthSpectrum& out) {
  const std::vector<Candidate>& prim = r.prim;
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
    const double m = std::round(geo.multiplicity_estimate);
    geo.multiplicity_certified = m >= 1.0 && std::abs(geo.multiplicity_estimate - m) <= 1e-6 * std::max(1.0, m);
    geo.multiplicity = static_cast<int>(std::max(1.0, m));
    out.multiplicities_certified = out.multiplicities_certified && geo.multiplicity_certified;
    for (std::size_t k = i; k < j; ++k) {
      const GroupWord w = canonical_cyclic_word(spectrum::path_word(prim[k].tile, r.parent, r.step, dom.sides));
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
}

//! The generators normalised to det 1 and conjugated so that the base point (base_point_map)
//! is i; `base_point` receives it as (x, y) in the upper half plane.
std::vector<Mat2> centred_generators(const std::vector<Eigen::Matrix2d>& generators, double jitter,
                                     Eigen::Vector2d& base_point) {
  std::vector<Mat2> g;
  for (const Mat2& m : generators) g.push_back(m / std::sqrt(m.determinant()));
  const Mat2 a = spectrum::base_point_map(g, jitter), ai = inverse_sl2(a);
  base_point = Eigen::Vector2d(a(0, 1) / a(1, 1), 1.0 / (a(1, 1) * a(1, 1)));  // A·i = u + i e^t
  for (Mat2& m : g) m = ai * m * a;
  return g;
}

void record_domain(const Domain& dom, LengthSpectrum& out) {
  out.domain_radius = dom.radius;
  out.domain_inradius = dom.inradius;
  out.domain_sides = static_cast<int>(dom.sides.size());
  out.domain_area = dom.area;
  out.domain_area_error = dom.area_error;
  out.domain_elements = dom.elements;
  out.domain_search_radius = dom.search_radius;
}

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
  const std::vector<Mat2> g = centred_generators(generators, opt.base_point_jitter, out.base_point);
  const Domain dom = spectrum::dirichlet_domain(g, opt, out.genus);
  record_domain(dom, out);
  out.seconds_domain = seconds_since(t0);
  const auto t1 = Clock::now();

  // Λ grows in steps until `count` geodesics (with multiplicity) are certified.
  const TileSeparation separation(dom);
  double bound = std::max(opt.length_bound, dom.min_length * (1.0 + 1e-7));
  Round last;  // the last completed round
  bool stopped = false;
  for (;; bound += opt.length_step) {
    ++out.rounds;
    if (bound > opt.max_length_bound) {
      out.message = "stopped at max_length_bound " + num(opt.max_length_bound);
      stopped = true;
      break;
    }
    Round r = search_tiles(dom, separation, bound, opt);
    if (!r.stop.empty()) {
      out.message = r.stop;
      stopped = true;
      break;
    }
    out.tiles = r.mat.size();
    out.max_entry = std::sqrt(2.0 * r.zmax);
    r.prim = primitive_axes(r, dom, bound, opt);
    last = std::move(r);
    double total = 0.0;
    for (const Candidate& c : last.prim) total += c.chord / c.length;
    if (total + 0.5 >= opt.count && bound >= opt.length_bound) break;
  }
  out.certified_bound = stopped ? bound - opt.length_step : bound;
  out.primitive_axes = last.prim.size();
  cluster_geodesics(last, dom, generators, opt, out);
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
