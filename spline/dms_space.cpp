#include "spline/dms_space.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "io/errors.h"
#include "io/stopwatch.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

constexpr int kMaxDegree = 5;
constexpr int kMaxKnots = 3 * (kMaxDegree + 1);
constexpr double kGolden = 0.6180339887498949;  // φ = (√5 − 1)/2

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

//! Third corner of a triangle on the base (0,0)–(l,0) at distances da from the origin and db
//! from (l,0), above the base.
Vec2 apex(double l, double da, double db) {
  const double x = (l * l + da * da - db * db) / (2 * l);
  return {x, std::sqrt(std::max(0.0, da * da - x * x))};
}

Eigen::Matrix2d rotation(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

}  // namespace

bool DmsOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (degree < 1 || degree > kMaxDegree) return fail("degree must be in [1, 5], got " + std::to_string(degree));
  if (!(cloud_fraction > 0 && cloud_fraction <= 0.5))
    return fail("cloud_fraction must be in (0, 0.5], got " + std::to_string(cloud_fraction));
  if (fairing_grid < 1 || fairing_grid > 64)
    return fail("fairing_grid must be in [1, 64], got " + std::to_string(fairing_grid));
  return true;
}

DmsSpace::DmsSpace(const IntrinsicTriangulation& tri, const AffineAtlas& atlas, const DmsOptions& options) : tri_(&tri) {
  const auto start = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("DmsSpace: " + why);
  if (atlas.model != MotionModel::rigid)
    throw InvalidInput("DmsSpace: the atlas must be affine (rigid model), not projective");
  const int nf = tri.n_faces(), nv = tri.n_vertices();
  if (static_cast<int>(atlas.excluded_face.size()) != nf || static_cast<int>(atlas.face_charts.size()) != nf)
    throw InvalidInput("DmsSpace: the atlas was not built on this triangulation");
  n_ = options.degree;
  grid_ = options.fairing_grid;

  in_domain_.assign(nf, 0);
  offset_.assign(nf, -1);
  for (int f = 0; f < nf; ++f) in_domain_[f] = !atlas.excluded_face[f] && !atlas.face_charts[f].empty();
  for (int b0 = n_; b0 >= 0; --b0)
    for (int b1 = n_ - b0; b1 >= 0; --b1) beta_.push_back({b0, b1, n_ - b0 - b1});
  const int g = n_ + 1;
  for (const auto& b : beta_) {
    std::uint32_t mask = 0;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r <= b[c]; ++r) mask |= 1u << (c * g + r);
    beta_mask_.push_back(mask);
    beta_w_.push_back({b[0], g + b[1], 2 * g + b[2]});
  }
  for (int f = 0; f < nf; ++f)
    if (in_domain_[f]) offset_[f] = n_beta() * n_domain_faces_++;

  out_.assign(nv, {});
  for (int h = 0; h < tri.n_halfedges(); ++h) out_[tri.tail(h)].push_back(h);
  face_frame_.assign(nf, {});
  for (int f = 0; f < nf; ++f) {
    const std::array<int, 3> hs = tri.face_halfedges(f);
    const double l0 = tri.length(tri.edge(hs[0])), l1 = tri.length(tri.edge(hs[1])), l2 = tri.length(tri.edge(hs[2]));
    face_frame_[f] = {Vec2(0, 0), Vec2(l0, 0), apex(l0, l2, l1)};
  }
  develop_stars();
  build_clouds(options);
  build_lifts();
  seconds = seconds_since(start);
}

// Star frames as PowellSabinSpace::develop_stars: walk v's domain faces counter-clockwise from
// the first one of its fan, accumulating the corner angles (flat metric lengths only).
void DmsSpace::develop_stars() {
  const IntrinsicTriangulation& tri = *tri_;
  const int nv = tri.n_vertices();
  star_motion_.assign(tri.n_halfedges(), StarMotion{});
  boundary_vertex_.assign(nv, 0);
  auto usable = [&](int h) { return h >= 0 && in_domain_[tri.face(h)]; };
  for (int v = 0; v < nv; ++v) {
    int total = 0, h0 = -1;
    for (int h : out_[v])
      if (usable(h)) ++total, h0 = h;
    if (total == 0) continue;
    int first = h0;
    for (int k = 0; k < total; ++k) {  // clockwise to the start of the fan
      const int t = tri.twin(first);
      if (t < 0 || !usable(tri.next(t)) || tri.next(t) == h0) break;
      first = tri.next(t);
    }
    double phi = 0;
    int reached = 0;
    bool closed = false;
    for (int h = first; usable(h) && reached < total;) {
      const std::array<int, 3> hs = tri.face_halfedges(tri.face(h));
      const int c = static_cast<int>(std::find(hs.begin(), hs.end(), h) - hs.begin());
      const std::array<Vec2, 3>& p = face_frame_[tri.face(h)];
      const Vec2 e1 = p[(c + 1) % 3] - p[c], e2 = p[(c + 2) % 3] - p[c];
      StarMotion& m = star_motion_[h];
      m.rotation = rotation(phi - std::atan2(e1.y(), e1.x()));
      m.translation = -(m.rotation * p[c]);
      m.valid = true;
      ++reached;
      phi += std::atan2(cross(e1, e2), e1.dot(e2));  // corner angle at v
      const int t = tri.twin(tri.prev(h));
      if (t == first) closed = true;
      if (t < 0 || t == first) break;
      h = t;
    }
    if (reached != total)
      throw InvalidInput("DmsSpace: vertex " + std::to_string(v) + ": its domain faces form more than one fan (" +
                         std::to_string(reached) + " of " + std::to_string(total) + " reached going around it)");
    boundary_vertex_[v] = closed ? 0 : 1;
  }
}

void DmsSpace::build_clouds(const DmsOptions& options) {
  const IntrinsicTriangulation& tri = *tri_;
  const int nv = tri.n_vertices(), nf = tri.n_faces(), g = n_ + 1;
  radius_.assign(nv, 0);
  for (int v = 0; v < nv; ++v) {
    double r = std::numeric_limits<double>::infinity();
    for (int h : out_[v]) {
      if (!in_domain_[tri.face(h)]) continue;
      const int f = tri.face(h);
      double perimeter = 0;
      for (int e : tri.face_halfedges(f)) perimeter += tri.length(tri.edge(e));
      r = std::min(r, 2 * tri.face_area(f) / perimeter);
    }
    if (std::isfinite(r)) radius_[v] = options.cloud_fraction * r;
  }
  cloud_.assign(nv, {});
  face_knots_.assign(nf, {});
  auto make_cloud = [&](int v) {
    cloud_[v].assign(static_cast<std::size_t>(g), Vec2::Zero());
    const double theta = 2 * std::numbers::pi * kGolden * v;
    for (int k = 1; k <= n_; ++k) {
      const double a = theta + 2 * std::numbers::pi * kGolden * k;
      cloud_[v][k] = radius_[v] * Vec2(std::cos(a), std::sin(a));
    }
  };
  auto make_face_knots = [&](int f) {
    const std::array<int, 3> hs = tri.face_halfedges(f);
    std::vector<Vec2>& k = face_knots_[f];
    k.assign(static_cast<std::size_t>(3 * g), Vec2::Zero());
    for (int c = 0; c < 3; ++c) {
      const StarMotion& m = star_motion_[hs[c]];
      const std::vector<Vec2>& cl = cloud_[tri.tail(hs[c])];
      k[c * g] = face_frame_[f][c];  // t_{v,0} = v exactly
      for (int r = 1; r < g; ++r) k[c * g + r] = m.rotation.transpose() * (cl[r] - m.translation);
    }
  };
  // The DMS condition: every (t_{i,a}, t_{j,b}, t_{k,c}) positively oriented; returns min ratio.
  auto face_ratio = [&](int f) {
    const std::vector<Vec2>& k = face_knots_[f];
    double worst = std::numeric_limits<double>::infinity();
    for (int a = 0; a < g; ++a)
      for (int b = 0; b < g; ++b)
        for (int c = 0; c < g; ++c)
          worst = std::min(worst, cross(k[g + b] - k[a], k[2 * g + c] - k[a]));
    return worst / (2 * tri.face_area(f));
  };
  for (int v = 0; v < nv; ++v) make_cloud(v);
  for (int f = 0; f < nf; ++f)
    if (in_domain_[f]) make_face_knots(f);
  for (int attempt = 0;; ++attempt) {
    std::vector<int> bad;
    min_ratio_ = std::numeric_limits<double>::infinity();
    for (int f = 0; f < nf; ++f) {
      if (!in_domain_[f]) continue;
      const double r = face_ratio(f);
      min_ratio_ = std::min(min_ratio_, r);
      if (!(r > 1e-3)) bad.push_back(f);
    }
    if (bad.empty()) break;
    if (attempt == 30)
      throw InvalidInput("DmsSpace: face " + std::to_string(bad.front()) +
                         ": no knot clouds satisfy the DMS condition (degenerate triangle, area " +
                         std::to_string(tri.face_area(bad.front())) + ")");
    std::vector<char> shrink(static_cast<std::size_t>(nv), 0);
    for (int f : bad)
      for (int h : tri.face_halfedges(f)) shrink[tri.tail(h)] = 1;
    for (int v = 0; v < nv; ++v)
      if (shrink[v]) radius_[v] *= 0.5, make_cloud(v);
    for (int f = 0; f < nf; ++f) {
      if (!in_domain_[f]) continue;
      bool touched = false;
      for (int h : tri.face_halfedges(f)) touched = touched || shrink[tri.tail(h)];
      if (touched) make_face_knots(f);
    }
  }
  det_.assign(nf, {});
  for (int f = 0; f < nf; ++f) {
    if (!in_domain_[f]) continue;
    const std::vector<Vec2>& k = face_knots_[f];
    for (const auto& w : beta_w_) det_[f].push_back(cross(k[w[1]] - k[w[0]], k[w[2]] - k[w[0]]));
  }
}

// Lifts of F: every domain face G of the star of a corner of F, by x_F = S_h⁻¹ S_g x_G (S the
// star motions; h the corner's halfedge in F, g the corner's halfedge in G), deduplicated by
// (face, motion) to 1e-9 of F's size.
void DmsSpace::build_lifts() {
  const IntrinsicTriangulation& tri = *tri_;
  const int nf = tri.n_faces();
  lifts_.assign(nf, {});
  for (int f = 0; f < nf; ++f) {
    if (!in_domain_[f]) continue;
    std::vector<DmsLift>& lifts = lifts_[f];
    const double scale = std::max({face_frame_[f][1].norm(), face_frame_[f][2].norm(), (face_frame_[f][2] - face_frame_[f][1]).norm()});
    Vec2 lo = face_frame_[f][0], hi = lo;
    for (const Vec2& p : face_frame_[f]) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    auto add = [&](int face, const Eigen::Matrix2d& r, const Vec2& t, bool only_if_near) {
      for (const DmsLift& l : lifts)
        if (l.face == face && (l.rotation - r).norm() < 1e-9 && (l.translation - t).norm() < 1e-9 * scale) return;
      DmsLift l;
      l.face = face;
      l.rotation = r;
      l.translation = t;
      l.box_min = Vec2::Constant(std::numeric_limits<double>::infinity());
      l.box_max = -l.box_min;
      for (const Vec2& k : face_knots_[face]) {
        const Vec2 p = r * k + t;
        l.box_min = l.box_min.cwiseMin(p);
        l.box_max = l.box_max.cwiseMax(p);
      }
      if (only_if_near && (l.box_min.x() > hi.x() || l.box_min.y() > hi.y() || l.box_max.x() < lo.x() || l.box_max.y() < lo.y()))
        return;
      lifts.push_back(l);
    };
    add(f, Eigen::Matrix2d::Identity(), Vec2::Zero(), false);
    for (int h : tri.face_halfedges(f)) {
      const StarMotion& sh = star_motion_[h];
      for (int gh : out_[tri.tail(h)]) {
        if (!in_domain_[tri.face(gh)]) continue;
        const StarMotion& sg = star_motion_[gh];
        add(tri.face(gh), sh.rotation.transpose() * sg.rotation, sh.rotation.transpose() * (sg.translation - sh.translation),
            false);
      }
    }
    // Second ring: the stars of the first ring's corners, kept where their knots' box meets F
    // (a large neighbour's clouds can reach across a small face).
    const std::size_t first_ring = lifts.size();
    for (std::size_t li = 1; li < first_ring; ++li) {
      const DmsLift l = lifts[li];
      for (int h : tri.face_halfedges(l.face)) {
        const StarMotion& sh = star_motion_[h];
        for (int gh : out_[tri.tail(h)]) {
          if (!in_domain_[tri.face(gh)]) continue;
          const StarMotion& sg = star_motion_[gh];
          add(tri.face(gh), l.rotation * sh.rotation.transpose() * sg.rotation,
              l.rotation * sh.rotation.transpose() * (sg.translation - sh.translation) + l.translation, true);
        }
      }
    }
  }
}

double DmsSpace::max_cloud_radius() const { return radius_.empty() ? 0.0 : *std::max_element(radius_.begin(), radius_.end()); }

std::vector<Eigen::Vector2d> DmsSpace::lift_knots(int face, int lift) const {
  const DmsLift& l = lifts_[face][lift];
  std::vector<Vec2> k;
  for (const Vec2& p : face_knots_[l.face]) k.push_back(l.rotation * p + l.translation);
  return k;
}

void DmsSpace::basis_values(int face, const Eigen::Vector3d& barycentric, int derivatives,
                            std::vector<DmsBasisValue>& out) const {
  out.clear();
  const std::array<Vec2, 3>& p = face_frame_[face];
  const Vec2 x = barycentric[0] * p[0] + barycentric[1] * p[1] + barycentric[2] * p[2];
  thread_local SimplexSplineMemo memo;
  std::array<Vec2, kMaxKnots> knots;
  const int count = 3 * (n_ + 1);
  const std::vector<DmsLift>& lifts = lifts_[face];
  for (int li = 0; li < static_cast<int>(lifts.size()); ++li) {
    const DmsLift& l = lifts[li];
    if (x.x() < l.box_min.x() || x.y() < l.box_min.y() || x.x() > l.box_max.x() || x.y() > l.box_max.y()) continue;
    const std::vector<Vec2>& k = face_knots_[l.face];
    if (li == 0)
      std::copy(k.begin(), k.end(), knots.begin());
    else
      for (int i = 0; i < count; ++i) knots[i] = l.rotation * k[i] + l.translation;
    memo.reset(knots.data(), count, x, n_ + 1);
    const std::vector<double>& det = det_[l.face];
    for (int b = 0; b < n_beta(); ++b) {
      SimplexSplineValue v = memo.evaluate(beta_mask_[b], derivatives, beta_w_[b]);
      if (v.value == 0 && v.gradient.isZero(0) && v.hessian.isZero(0)) continue;
      v.value *= det[b];
      v.gradient *= det[b];
      v.hessian *= det[b];
      out.push_back({offset_[l.face] + b, li, b, v});
    }
  }
}

void DmsSpace::basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const {
  thread_local std::vector<DmsBasisValue> values;
  basis_values(face, barycentric, 1, values);
  row.clear();
  for (const DmsBasisValue& v : values) row.add(v.control, v.n.value, v.n.gradient.x(), v.n.gradient.y());
}

std::vector<FairingNode> DmsSpace::fairing_nodes(int face) const {
  std::vector<FairingNode> nodes;
  if (!in_domain_[face]) return nodes;
  const int k = grid_;
  const double weight = tri_->face_area(face) / (k * k);
  std::vector<DmsBasisValue> values;
  auto node = [&](double a, double b) {  // barycentric weights of corners 1 and 2
    basis_values(face, Eigen::Vector3d(1 - a - b, a, b), 2, values);
    FairingNode n;
    n.weight = weight;
    for (const DmsBasisValue& v : values) {
      n.control.push_back(v.control);
      n.uu.push_back(v.n.hessian(0, 0));
      n.uv.push_back(v.n.hessian(0, 1));
      n.vv.push_back(v.n.hessian(1, 1));
    }
    nodes.push_back(std::move(n));
  };
  for (int i = 0; i < k; ++i)
    for (int j = 0; i + j < k; ++j) {
      node((3 * i + 1) / (3.0 * k), (3 * j + 1) / (3.0 * k));                          // upward subtriangle
      if (i + j < k - 1) node((3 * i + 2) / (3.0 * k), (3 * j + 2) / (3.0 * k));      // downward one
    }
  return nodes;
}

std::vector<Vec3> DmsSpace::initial_controls(const std::vector<Vec3>& points) const {
  const IntrinsicTriangulation& tri = *tri_;
  if (static_cast<int>(points.size()) != tri.n_vertices())
    throw InvalidInput("DmsSpace::initial_controls: " + std::to_string(points.size()) + " points for " +
                       std::to_string(tri.n_vertices()) + " vertices");
  std::vector<Vec3> c(static_cast<std::size_t>(n_control_points()), Vec3::Zero());
  for (int f = 0; f < tri.n_faces(); ++f) {
    if (!in_domain_[f]) continue;
    const std::array<int, 3> hs = tri.face_halfedges(f);
    for (int b = 0; b < n_beta(); ++b) {
      Vec3 p = Vec3::Zero();
      for (int i = 0; i < 3; ++i) p += beta_[b][i] * points[tri.tail(hs[i])];
      c[offset_[f] + b] = p / n_;
    }
  }
  return c;
}

}  // namespace msp
