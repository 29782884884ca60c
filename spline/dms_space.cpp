#include "msp/spline/dms_space.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

constexpr int kMaxDegree = 5;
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

DmsSpace::DmsSpace(const IntrinsicTriangulation& tri, const ChartAtlas& atlas, const DmsOptions& options) : tri_(&tri) {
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
  graded_ = options.graded_fairing;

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
  boundary_mask_.assign(static_cast<std::size_t>(tri.n_faces()), 0);
  for (int f = 0; f < tri.n_faces(); ++f) {
    if (!in_domain_[f]) continue;
    const std::array<int, 3> hs = tri.face_halfedges(f);
    for (int c = 0; c < 3; ++c) {
      const int side = hs[(c + 1) % 3], twin = tri.twin(side);  // the side opposite corner c
      if (twin < 0 || !in_domain_[tri.face(twin)]) boundary_mask_[f] |= 1u << c;
      if (boundary_vertex_[tri.tail(hs[c])]) boundary_mask_[f] |= 1u << (3 + c);
    }
  }
  build_clouds(options);
  build_lifts();
  build_tables();
  seconds = seconds_since(start);
}

// Star frames as PowellSabinSpace::develop_stars: walk v's domain faces counter-clockwise from
// the first one of its fan, accumulating the corner angles (flat metric lengths only).
void DmsSpace::develop_stars() {
  const IntrinsicTriangulation& tri = *tri_;
  const int nv = tri.n_vertices();
  star_motion_.assign(tri.n_halfedges(), StarMotion{});
  boundary_vertex_.assign(nv, 0);
  fan_angle_.assign(nv, 0);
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
    fan_angle_[v] = phi;
    // A boundary vertex's fan of 2π or more overlaps itself in its star frame, where the knot
    // clouds and the lifts live: no completion beyond the boundary exists in the plane, and the
    // lifts of the far side of the fan fall onto the near side (eight.hole.off at a 297-vertex
    // domain: six boundary vertices at 5.9–7.2 rad, C¹ jump 0.07, output 92 % off the scan).
    // The open boundary of a surface of genus ≥ 1 carries curvature 2πχ; spread over few
    // vertices it gives such angles.
    if (!closed && phi >= 2 * std::numbers::pi)
      throw InvalidInput("DmsSpace: boundary vertex " + std::to_string(v) + " has a domain angle of " +
                         format_g(phi) + " rad, at least 2π: its star overlaps itself in the plane (a larger domain "
                         "spreads the boundary's curvature over more vertices)");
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
  // Boundary vertices: the placement of dms_space.h, "Domain boundary" — on the two boundary rays
  // at a reflex corner (θ_v ≥ π), on the exterior bisector at a convex one (θ_v < π), at
  // distinct distances in (ρ/2, ρ]. Measured on skull_low (DMS, 600-vertex domain): the rays at
  // the hole loop took the hole points' max error from 2.9 % to 0.81 %; the bisector took
  // demosthenes (open) from 12 % to 0.10 %. The splines lose smoothness only on knot lines that
  // meet the domain at v itself.
  auto make_cloud = [&](int v) {
    cloud_[v].assign(static_cast<std::size_t>(g), Vec2::Zero());
    const double theta = 2 * std::numbers::pi * kGolden * v;
    for (int k = 1; k <= n_; ++k) {
      if (boundary_vertex_[v]) {  // reflex: the two boundary rays, alternately; convex: the exterior bisector
        const double a = fan_angle_[v] >= std::numbers::pi ? (k % 2 ? 0.0 : fan_angle_[v]) : std::numbers::pi + 0.5 * fan_angle_[v];
        cloud_[v][k] = radius_[v] * (n_ + k) / (2.0 * n_) * Vec2(std::cos(a), std::sin(a));
        continue;
      }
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
    auto add = [&](int face, const Eigen::Matrix2d& r, const Vec2& t) {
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
      lifts.push_back(l);
    };
    add(f, Eigen::Matrix2d::Identity(), Vec2::Zero());
    for (int h : tri.face_halfedges(f)) {
      const StarMotion& sh = star_motion_[h];
      for (int gh : out_[tri.tail(h)]) {
        if (!in_domain_[tri.face(gh)]) continue;
        const StarMotion& sg = star_motion_[gh];
        add(tri.face(gh), sh.rotation.transpose() * sg.rotation, sh.rotation.transpose() * (sg.translation - sh.translation));
      }
    }
    // No second ring: with ρ_v below the inradius of every face of v's star, conv(V_β^I) lies in
    // the union of the stars of I's vertices (the disk of radius ρ_v around v lies in v's star,
    // and the hull's bulge along an edge is narrower than the faces' heights), so only faces
    // sharing a vertex with F can be non-zero on F. A second ring, kept by a box test, added
    // faces unfolded around the hole (whose cone angle is 2π(2g−1)) that overlap F in the
    // development but not on the surface: their functions appeared on one side of an edge
    // only, a C¹ jump of 0.8 at edges from hole-loop vertices on eight.off.
  }
}

double DmsSpace::max_cloud_radius() const { return radius_.empty() ? 0.0 : *std::max_element(radius_.begin(), radius_.end()); }

std::vector<Eigen::Vector2d> DmsSpace::lift_knots(int face, int lift) const {
  const DmsLift& l = lifts_[face][lift];
  std::vector<Vec2> k;
  for (const Vec2& p : face_knots_[l.face]) k.push_back(l.rotation * p + l.translation);
  return k;
}

void DmsSpace::build_tables() {
  const int nf = tri_->n_faces(), g = n_ + 1, nb = n_beta();
  for (int c = 0; c < 3; ++c) {
    prefix_mask_[c][0] = 0;
    for (int r = 1; r <= g; ++r) prefix_mask_[c][r] = prefix_mask_[c][r - 1] | (1u << (c * g + r - 1));
  }
  flat_knots_.assign(static_cast<std::size_t>(nf) * 3 * g, Vec2::Zero());
  flat_det_.assign(static_cast<std::size_t>(nf) * nb, 0.0);
  lift_begin_.assign(static_cast<std::size_t>(nf) + 1, 0);
  lift_box_.clear();
  lift_motion_.clear();
  lift_face_.clear();
  for (int f = 0; f < nf; ++f) {
    lift_begin_[f] = static_cast<int>(lift_face_.size());
    if (!in_domain_[f]) continue;
    std::copy(face_knots_[f].begin(), face_knots_[f].end(), flat_knots_.begin() + static_cast<std::ptrdiff_t>(f) * 3 * g);
    std::copy(det_[f].begin(), det_[f].end(), flat_det_.begin() + static_cast<std::ptrdiff_t>(f) * nb);
    for (const DmsLift& l : lifts_[f]) {
      lift_box_.insert(lift_box_.end(), {l.box_min.x(), l.box_min.y(), l.box_max.x(), l.box_max.y()});
      lift_motion_.insert(lift_motion_.end(), {l.rotation(0, 0), l.rotation(1, 0), l.rotation(0, 1), l.rotation(1, 1),
                                               l.translation.x(), l.translation.y()});
      lift_face_.push_back(l.face);
    }
  }
  lift_begin_[nf] = static_cast<int>(lift_face_.size());
}

namespace {

//! Per-thread scratch of the evaluator: M on the DMS sets of one lift, the barycentric
//! coordinates' gradients of the sets' W, and the memo for the sets that lost a cloud.
struct DmsScratch {
  static constexpr int kSide = kMaxDegree + 2;  // prefix lengths 0..n+1
  static constexpr int kSets = kSide * kSide * kSide;
  std::array<double, kSets> value{};
  std::array<char, kSets> live{};
  std::array<std::array<Vec2, 3>, kSets> grad{};
  SimplexSplineMemo memo;
};

}  // namespace

bool DmsSpace::on_boundary(int face, const Eigen::Vector3d& b) const {
  const unsigned mask = boundary_mask_[face];
  if (mask == 0) return false;
  for (int c = 0; c < 3; ++c) {
    if ((mask >> c) & 1u && b[c] <= 1e-12) return true;                     // on the boundary edge opposite c
    if ((mask >> (3 + c)) & 1u && b[c] >= 1 - 1e-12) return true;           // at a boundary vertex
  }
  return false;
}

// The evaluator. For a lift (face G seen from F), M(·|V) is evaluated in G's own frame at
// y = R⁻¹(x − t) (barycentric coordinates, hence the recurrence, are invariant under the rigid
// motion; gradients are rotated back by R, Hessians to R H Rᵀ). The DMS sets of G are
// V(a, b, c) = {t_{i,0..a−1}, t_{j,0..b−1}, t_{k,0..c−1}} (V_β = V(β + 1)); with W the last knot
// of each cloud (the choice of SimplexSplineMemo with groups) the recurrence maps V(a, b, c) to
// V(a − 1, b, c), V(a, b − 1, c), V(a, b, c − 1), so all sets with a, b, c ≥ 1 live in a dense
// table filled bottom-up. A set whose prefix boxes miss y is zero (y is outside its hull). A
// set with an emptied cloud (a = 0, say) has no such structure: SimplexSplineMemo evaluates it
// (greedy W, bitmask memo), as before, unless its knots lie strictly on one side of the line
// through y parallel to the edge they hug (the axis boxes are loose along a slanted edge).
template <class Sink>
void DmsSpace::visit_basis(int face, const Eigen::Vector3d& barycentric_in, int derivatives, Sink&& sink) const {
  const std::array<Vec2, 3>& p = face_frame_[face];
  // On the domain boundary the knots of boundary vertices are collinear (build_clouds) and the
  // splines are not smooth there: a point on a boundary edge or at a boundary vertex is moved
  // 1e-9 of the way to the centroid, so its value and derivatives are the limits from inside.
  Eigen::Vector3d barycentric = barycentric_in;
  if (on_boundary(face, barycentric)) barycentric = (1 - 1e-9) * barycentric + Eigen::Vector3d::Constant(1e-9 / 3);
  const Vec2 x = barycentric[0] * p[0] + barycentric[1] * p[1] + barycentric[2] * p[2];
  thread_local DmsScratch scratch;
  const int n = n_, g = n + 1, count = 3 * g, nb = n_beta();
  constexpr int S = DmsScratch::kSide;
  auto at = [](int a, int b, int c) { return (a * S + b) * S + c; };
  double* value = scratch.value.data();
  char* live = scratch.live.data();
  // The derivatives need every child of the sets they differentiate, also those with λ = 0.
  const int full_from = n + 3 - (derivatives >= 2 ? 1 : 0);
  for (int li = lift_begin_[face], lend = lift_begin_[face + 1]; li < lend; ++li) {
    const double* lb = &lift_box_[4 * static_cast<std::size_t>(li)];
    // The box tests are shortcuts only (the recurrence is exact for any set), so they keep a
    // rounding margin: a point within rounding of a knot (a domain vertex seen through another
    // face's motion) must reach the half-open rule of simplex_spline_base, which decides it as
    // the knot itself; a strict test dropped such sets and lost up to 0.9 of the partition of
    // unity at vertices.
    const double margin = 1e-12 * (std::abs(x.x()) + std::abs(x.y()) + lb[2] - lb[0] + lb[3] - lb[1]);
    if ((x.x() < lb[0] - margin) | (x.y() < lb[1] - margin) | (x.x() > lb[2] + margin) | (x.y() > lb[3] + margin)) continue;
    const int G = lift_face_[li];
    const double* mo = &lift_motion_[6 * static_cast<std::size_t>(li)];
    const bool identity = li == lift_begin_[face];
    Eigen::Matrix2d rot;
    rot << mo[0], mo[2], mo[1], mo[3];
    Vec2 y = identity ? x : Vec2(rot.transpose() * (x - Vec2(mo[4], mo[5])));
    const Vec2* k = &flat_knots_[static_cast<std::size_t>(G) * count];
    // A domain vertex seen through the lift's motion lands within rounding of G's own vertex knot,
    // not on it: the half-open decisions on the many knot lines through that knot then describe
    // no single point (measured: up to 0.9 of the partition of unity lost at vertices). Within
    // 1e-10 of G's size, y is that knot.
    {
      const double size = (k[g] - k[0]).cwiseAbs().sum() + (k[2 * g] - k[0]).cwiseAbs().sum();
      for (int c = 0; c < 3; ++c)
        if ((y - k[c * g]).cwiseAbs().sum() <= 1e-10 * size) y = k[c * g];
    }
    // Boxes of the cloud prefixes t_{c,0..r}.
    std::array<Vec2, 3 * (kMaxDegree + 1)> lo, hi;
    for (int c = 0; c < 3; ++c) {
      lo[c * g] = hi[c * g] = k[c * g];
      for (int r = 1; r < g; ++r) {
        lo[c * g + r] = lo[c * g + r - 1].cwiseMin(k[c * g + r]);
        hi[c * g + r] = hi[c * g + r - 1].cwiseMax(k[c * g + r]);
      }
    }
    const double box_margin = 1e-12 * (std::abs(y.x()) + std::abs(y.y()) + std::abs(k[0].x()) + std::abs(k[0].y()) +
                                       std::abs(k[g].x()) + std::abs(k[2 * g].y()));
    auto outside = [&](int a, int b, int c) {  // all knots of V(a, b, c) on one side of y, beyond rounding
      const Vec2 l = lo[a - 1].cwiseMin(lo[g + b - 1]).cwiseMin(lo[2 * g + c - 1]);
      const Vec2 h = hi[a - 1].cwiseMax(hi[g + b - 1]).cwiseMax(hi[2 * g + c - 1]);
      return l.x() > y.x() + box_margin || l.y() > y.y() + box_margin || h.x() < y.x() - box_margin ||
             h.y() < y.y() - box_margin;
    };
    scratch.memo.reset(k, count, y, g);
    // Slabs along the edge opposite corner l, computed when a set without cloud l first needs
    // them: unit normal ν_l, ranges of ν_l · t over the prefixes of the other two clouds.
    std::array<bool, 3> slab_ready{false, false, false};
    std::array<std::array<double, 2 * 3 * (kMaxDegree + 1)>, 3> slab;
    std::array<double, 3> slab_y{};
    // The edge's two vertex knots lie on the line: within rounding of it y is left to the
    // recurrence (the half-open rule decides a degree-0 set there, alike from every chart).
    const double slab_tolerance =
        1e-11 * (std::abs(y.x()) + std::abs(y.y()) + std::abs(k[g].x()) + std::abs(k[2 * g].x()) + std::abs(k[2 * g].y()));
    auto general = [&](int a, int b, int c) {  // a set with an emptied cloud, into the table
      const int l = a == 0 ? 0 : b == 0 ? 1 : 2;
      if (!slab_ready[l]) {
        slab_ready[l] = true;
        const Vec2 e = k[((l + 2) % 3) * g] - k[((l + 1) % 3) * g];
        const Vec2 nu = Vec2(-e.y(), e.x()).normalized();
        slab_y[l] = nu.dot(y);
        for (int m = 1; m <= 2; ++m) {
          const int cl = (l + m) % 3;
          double mn = std::numeric_limits<double>::infinity(), mx = -mn;
          for (int r = 0; r < g; ++r) {
            const double t = nu.dot(k[cl * g + r]);
            mn = std::min(mn, t), mx = std::max(mx, t);
            slab[l][2 * (cl * g + r)] = mn;
            slab[l][2 * (cl * g + r) + 1] = mx;
          }
        }
      }
      const int len[3] = {a, b, c};
      double mn = std::numeric_limits<double>::infinity(), mx = -mn;
      for (int m = 0; m < 3; ++m)
        if (len[m] > 0) {
          mn = std::min(mn, slab[l][2 * (m * g + len[m] - 1)]);
          mx = std::max(mx, slab[l][2 * (m * g + len[m] - 1) + 1]);
        }
      double v = 0;
      if (mn <= slab_y[l] + slab_tolerance && mx >= slab_y[l] - slab_tolerance)
        v = scratch.memo.value(prefix_mask_[0][a] | prefix_mask_[1][b] | prefix_mask_[2][c]);
      value[at(a, b, c)] = v;
      return v;
    };
    // Size 3: the face's own triangle (degree 0; no box test, as SimplexSplineMemo).
    value[at(1, 1, 1)] = simplex_spline_base(k[0], k[g], k[2 * g], y);
    live[at(1, 1, 1)] = 1;
    bool any = false;
    for (int s = 4; s <= n + 3; ++s)
      for (int a = std::max(1, s - 2 * g); a <= std::min(g, s - 2); ++a)
        for (int b = std::max(1, s - a - g); b <= std::min(g, s - a - 1); ++b) {
          const int c = s - a - b, e = at(a, b, c);
          if (outside(a, b, c)) {
            value[e] = 0;
            live[e] = 0;
            continue;
          }
          live[e] = 1;
          any = true;
          // W = (t_{i,a−1}, t_{j,b−1}, t_{k,c−1}): barycentric coordinates of y, gradients.
          const Vec2& p0 = k[a - 1];
          const Vec2 e1 = k[g + b - 1] - p0, e2 = k[2 * g + c - 1] - p0, r = y - p0;
          const double iv = 1.0 / (e1.x() * e2.y() - e1.y() * e2.x());
          const Vec2 g1(e2.y() * iv, -e2.x() * iv), g2(-e1.y() * iv, e1.x() * iv), g0 = -(g1 + g2);
          const double l1 = g1.dot(r), l2 = g2.dot(r), l0 = 1 - l1 - l2;
          if (s >= n + 2) scratch.grad[e] = {g0, g1, g2};  // for the derivatives
          const bool full = s >= full_from;
          double sum = 0;
          if (l0 != 0 || full) sum += l0 * (a == 1 ? general(0, b, c) : value[at(a - 1, b, c)]);
          if (l1 != 0 || full) sum += l1 * (b == 1 ? general(a, 0, c) : value[at(a, b - 1, c)]);
          if (l2 != 0 || full) sum += l2 * (c == 1 ? general(a, b, 0) : value[at(a, b, c - 1)]);
          value[e] = sum;
        }
    if (!any) continue;  // every V_β is zero near y
    // Gradient of a set from its children (table sets: the stored W; others: the memo).
    auto child_gradient = [&](int a, int b, int c) -> Vec2 {
      if (a == 0 || b == 0 || c == 0)
        return scratch.memo.evaluate(prefix_mask_[0][a] | prefix_mask_[1][b] | prefix_mask_[2][c], 1).gradient;
      const int d = a + b + c - 3, e = at(a, b, c);
      if (d <= 0 || !live[e]) return Vec2::Zero();
      const std::array<Vec2, 3>& gr = scratch.grad[e];
      return d * (value[at(a - 1, b, c)] * gr[0] + value[at(a, b - 1, c)] * gr[1] + value[at(a, b, c - 1)] * gr[2]);
    };
    const double* det = &flat_det_[static_cast<std::size_t>(G) * nb];
    for (int bi = 0; bi < nb; ++bi) {
      const std::array<int, 3>& beta = beta_[bi];
      const int a = beta[0] + 1, b = beta[1] + 1, c = beta[2] + 1, e = at(a, b, c);
      if (!live[e]) continue;  // zero near y: value and derivatives vanish
      SimplexSplineValue v;
      v.value = value[e];
      if (derivatives >= 1) {
        const std::array<Vec2, 3>& gr = scratch.grad[e];
        const double v0 = value[at(a - 1, b, c)], v1 = value[at(a, b - 1, c)], v2 = value[at(a, b, c - 1)];
        v.gradient = n * v0 * gr[0];
        v.gradient += n * v1 * gr[1];
        v.gradient += n * v2 * gr[2];
        if (derivatives >= 2 && n >= 2) {
          v.hessian += n * gr[0] * child_gradient(a - 1, b, c).transpose();
          v.hessian += n * gr[1] * child_gradient(a, b - 1, c).transpose();
          v.hessian += n * gr[2] * child_gradient(a, b, c - 1).transpose();
          v.hessian = 0.5 * (v.hessian + v.hessian.transpose()).eval();
        }
      }
      if (v.value == 0 && v.gradient.isZero(0) && v.hessian.isZero(0)) continue;
      v.value *= det[bi];
      if (identity) {
        v.gradient *= det[bi];
        v.hessian *= det[bi];
      } else {
        v.gradient = det[bi] * (rot * v.gradient);
        v.hessian = det[bi] * (rot * v.hessian * rot.transpose());
      }
      sink(offset_[G] + bi, li - lift_begin_[face], bi, v);
    }
  }
}

void DmsSpace::basis_values(int face, const Eigen::Vector3d& barycentric, int derivatives,
                            std::vector<DmsBasisValue>& out) const {
  out.clear();
  visit_basis(face, barycentric, derivatives, [&](int control, int lift, int beta, const SimplexSplineValue& v) {
    out.push_back({control, lift, beta, v});
  });
}

void DmsSpace::basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const {
  row.clear();
  visit_basis(face, barycentric, 1, [&](int control, int, int, const SimplexSplineValue& v) {
    row.add(control, v.value, v.gradient.x(), v.gradient.y());
  });
}

SplinePoint DmsSpace::evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const {
  SplinePoint p;
  visit_basis(face, barycentric, 1, [&](int m, int, int, const SimplexSplineValue& v) {
    const Vec3& c = control[static_cast<std::size_t>(m)];
    p.position += v.value * c;
    p.du += v.gradient.x() * c;
    p.dv += v.gradient.y() * c;
  });
  const Vec3 nrm = p.du.cross(p.dv);
  if (nrm.norm() > 0) p.normal = nrm.normalized();
  return p;
}

std::vector<FairingNode> DmsSpace::fairing_nodes(int face) const {
  std::vector<FairingNode> nodes;
  if (!in_domain_[face]) return nodes;
  const int k = grid_;
  const double area = tri_->face_area(face);
  std::vector<DmsBasisValue> values;
  using Bary = Eigen::Vector2d;  // barycentric weights of corners 1 and 2
  auto node = [&](const Bary& x, double fraction) {  // a midpoint node for `fraction` of the face's area
    basis_values(face, Eigen::Vector3d(1 - x.x() - x.y(), x.x(), x.y()), 2, values);
    FairingNode n;
    n.weight = fraction * area;
    for (const DmsBasisValue& v : values) {
      n.control.push_back(v.control);
      n.uu.push_back(v.n.hessian(0, 0));
      n.uv.push_back(v.n.hessian(0, 1));
      n.vv.push_back(v.n.hessian(1, 1));
    }
    nodes.push_back(std::move(n));
  };
  // The functions bend on the scale of the knot clouds' radius ρ_v near each vertex v (the
  // N_β with β concentrated at v have all of v's cloud among their knots), far below the grid's
  // cell. With graded_fairing the three corner cells are split 1-to-4 towards their corner until
  // the cell at the corner is at most ρ_v / 2 across (k ≥ 2), the other three children of each
  // split being nodes, at most three times (corner cells 1/(8k) of the face across, 1/64 at
  // k = 8): where the DMS condition has shrunk a cloud far below that, deeper nodes weigh
  // second derivatives of order 1/ρ² and the normal equations lose their accuracy (fertility at
  // 6000 control points with twelve levels: a Ceres solve that did not converge). The price of
  // the grading: DmsOptions::graded_fairing.
  const std::array<int, 3> hs = tri_->face_halfedges(face);
  auto graded = [&](int c, const Bary& p0, const Bary& p1, const Bary& p2, double fraction) {
    const std::array<Eigen::Vector2d, 3>& uv = face_frame_[face];
    auto at = [&](const Bary& x) { return (1 - x.x() - x.y()) * uv[0] + x.x() * uv[1] + x.y() * uv[2]; };
    const double rho = radius_[tri_->tail(hs[c])];
    Bary a = p0, b = p1, d = p2;
    for (int level = 0; graded_ && level < 3 && std::max((at(b) - at(a)).norm(), (at(d) - at(a)).norm()) > 0.5 * rho; ++level) {
      const Bary ab = 0.5 * (a + b), ad = 0.5 * (a + d), bd = 0.5 * (b + d);
      fraction /= 4;
      node((ab + b + bd) / 3, fraction);
      node((ad + bd + d) / 3, fraction);
      node((ab + bd + ad) / 3, fraction);
      b = ab, d = ad;
    }
    node((a + b + d) / 3, fraction);
  };
  const double cell = 1.0 / (k * k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; i + j < k; ++j) {
      const Bary o(static_cast<double>(i) / k, static_cast<double>(j) / k), e1(1.0 / k, 0), e2(0, 1.0 / k);
      if (i == 0 && j == 0) graded(0, o, o + e1, o + e2, cell);
      else if (i == k - 1 && j == 0) graded(1, o + e1, o + e2, o, cell);
      else if (i == 0 && j == k - 1) graded(2, o + e2, o, o + e1, cell);
      else node(o + (e1 + e2) / 3, cell);                                        // upward cell
      if (i + j < k - 1) node(o + 2.0 * (e1 + e2) / 3, cell);                 // downward one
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
