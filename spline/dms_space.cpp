#include "msp/spline/dms_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

constexpr double kGolden = 0.6180339887498949;  // φ = (√5 − 1)/2

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

bool DmsOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (degree < 1 || degree > DmsOptions::max_degree) return fail("degree must be in [1, 5], got " + std::to_string(degree));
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
  face_frame_ = face_frames(tri);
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

// Star frames (spline/star_frames.h), and the boundary vertices with their domain angles.
void DmsSpace::develop_stars() {
  // A boundary vertex's fan of 2π or more overlaps itself in its star frame, where the knot
  // clouds and the lifts live: no completion beyond the boundary exists in the plane, and the
  // lifts of the far side of the fan fall onto the near side (C¹ jumps and an output far off the
  // scan). The open boundary of a surface of genus ≥ 1 carries curvature 2πχ; spread over few
  // vertices it gives such angles.
  auto check = [](int v, bool closed, double phi) {
    if (!closed && phi >= 2 * std::numbers::pi)
      throw InvalidInput("DmsSpace: boundary vertex " + std::to_string(v) + " has a domain angle of " +
                         format_g(phi) + " rad, at least 2π: its star overlaps itself in the plane (a larger domain "
                         "spreads the boundary's curvature over more vertices)");
  };
  StarFrames stars = msp::develop_stars(*tri_, in_domain_, face_frame_, out_, "DmsSpace", check);
  star_motion_ = std::move(stars.motion);
  fan_angle_ = std::move(stars.fan_angle);
  boundary_vertex_ = std::move(stars.boundary);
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
  // distinct distances in (ρ/2, ρ]. The splines lose smoothness only on knot lines that meet the
  // domain at v itself.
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
    // only (C¹ jumps at edges from hole-loop vertices).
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
  // second derivatives of order 1/ρ² and the normal equations lose their accuracy (a Ceres solve
  // that did not converge with twelve levels). The price of the grading:
  // DmsOptions::graded_fairing.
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
