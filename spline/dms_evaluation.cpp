// The DMS evaluator (spline/dms_space.h): the basis functions N_β of a face and their first and
// second derivatives at a point, by the simplex-spline recurrence over every lift of the face.
#include "msp/spline/dms_space.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace msp {

using Vec2 = Eigen::Vector2d;

namespace {

constexpr int kMaxKnots = 3 * (DmsOptions::max_degree + 1);
using PrefixMasks = std::array<std::array<std::uint32_t, 8>, 3>;

//! Per-thread scratch of the evaluator: M on the DMS sets of one lift, the barycentric
//! coordinates' gradients of the sets' W, and the memo for the sets that lost a cloud.
struct DmsScratch {
  static constexpr int kSide = DmsOptions::max_degree + 2;  // prefix lengths 0..n+1
  static constexpr int kSets = kSide * kSide * kSide;
  std::array<double, kSets> value{};
  std::array<char, kSets> live{};
  std::array<std::array<Vec2, 3>, kSets> grad{};
  SimplexSplineMemo memo;
  static int at(int a, int b, int c) { return (a * kSide + b) * kSide + c; }
};

//! Boxes of the cloud prefixes t_{c,0..r} of a lift's knots k (3g of them), and the test that
//! all knots of V(a, b, c) lie on one side of y, beyond rounding.
class PrefixBoxes {
 public:
  PrefixBoxes(const Vec2* k, int g, const Vec2& y) : g_(g), y_(y) {
    for (int c = 0; c < 3; ++c) {
      lo_[c * g] = hi_[c * g] = k[c * g];
      for (int r = 1; r < g; ++r) {
        lo_[c * g + r] = lo_[c * g + r - 1].cwiseMin(k[c * g + r]);
        hi_[c * g + r] = hi_[c * g + r - 1].cwiseMax(k[c * g + r]);
      }
    }
    margin_ = 1e-12 * (std::abs(y.x()) + std::abs(y.y()) + std::abs(k[0].x()) + std::abs(k[0].y()) +
                       std::abs(k[g].x()) + std::abs(k[2 * g].y()));
  }
  bool outside(int a, int b, int c) const {
    const Vec2 l = lo_[a - 1].cwiseMin(lo_[g_ + b - 1]).cwiseMin(lo_[2 * g_ + c - 1]);
    const Vec2 h = hi_[a - 1].cwiseMax(hi_[g_ + b - 1]).cwiseMax(hi_[2 * g_ + c - 1]);
    return l.x() > y_.x() + margin_ || l.y() > y_.y() + margin_ || h.x() < y_.x() - margin_ ||
           h.y() < y_.y() - margin_;
  }

 private:
  int g_;
  Vec2 y_;
  double margin_ = 0;
  std::array<Vec2, kMaxKnots> lo_, hi_;
};

//! The sets with an emptied cloud (a = 0, b = 0 or c = 0): M by the memo, unless the set's knots
//! lie strictly on one side of the line through y parallel to the edge opposite the emptied
//! cloud l. The slabs (unit normal ν_l, ranges of ν_l · t over the prefixes of the other two
//! clouds) are computed when a set without cloud l first needs them.
class EmptiedCloudSets {
 public:
  EmptiedCloudSets(const Vec2* k, int g, const Vec2& y, const PrefixMasks& prefix_mask, SimplexSplineMemo& memo)
      : k_(k), g_(g), y_(y), prefix_mask_(prefix_mask), memo_(memo) {
    // The edge's two vertex knots lie on the line: within rounding of it y is left to the
    // recurrence (the half-open rule decides a degree-0 set there, alike from every chart).
    tolerance_ = 1e-11 * (std::abs(y.x()) + std::abs(y.y()) + std::abs(k[g].x()) + std::abs(k[2 * g].x()) +
                          std::abs(k[2 * g].y()));
  }
  double value(int a, int b, int c) {
    const int l = a == 0 ? 0 : b == 0 ? 1 : 2;
    if (!ready_[l]) prepare(l);
    const int len[3] = {a, b, c};
    double mn = std::numeric_limits<double>::infinity(), mx = -mn;
    for (int m = 0; m < 3; ++m)
      if (len[m] > 0) {
        mn = std::min(mn, slab_[l][2 * (m * g_ + len[m] - 1)]);
        mx = std::max(mx, slab_[l][2 * (m * g_ + len[m] - 1) + 1]);
      }
    if (mn <= slab_y_[l] + tolerance_ && mx >= slab_y_[l] - tolerance_)
      return memo_.value(prefix_mask_[0][a] | prefix_mask_[1][b] | prefix_mask_[2][c]);
    return 0;
  }

 private:
  void prepare(int l) {
    ready_[l] = true;
    const Vec2 e = k_[((l + 2) % 3) * g_] - k_[((l + 1) % 3) * g_];
    const Vec2 nu = Vec2(-e.y(), e.x()).normalized();
    slab_y_[l] = nu.dot(y_);
    for (int m = 1; m <= 2; ++m) {
      const int cl = (l + m) % 3;
      double mn = std::numeric_limits<double>::infinity(), mx = -mn;
      for (int r = 0; r < g_; ++r) {
        const double t = nu.dot(k_[cl * g_ + r]);
        mn = std::min(mn, t), mx = std::max(mx, t);
        slab_[l][2 * (cl * g_ + r)] = mn;
        slab_[l][2 * (cl * g_ + r) + 1] = mx;
      }
    }
  }
  const Vec2* k_;
  int g_;
  Vec2 y_;
  const PrefixMasks& prefix_mask_;
  SimplexSplineMemo& memo_;
  double tolerance_ = 0;
  std::array<bool, 3> ready_{false, false, false};
  std::array<std::array<double, 2 * kMaxKnots>, 3> slab_;
  std::array<double, 3> slab_y_{};
};

//! M(y | V(a, b, c)) for every set with a + b + c ≤ n + 3 of a lift's knots k into the scratch
//! table, bottom-up (the recurrence of the comment at DmsSpace::visit_basis); the gradients of
//! the barycentric coordinates of W for the sets of sizes n + 2 and n + 3. Returns false when
//! every V_β is zero near y.
bool fill_set_table(const Vec2* k, int n, const Vec2& y, int derivatives, const PrefixMasks& prefix_mask,
                    DmsScratch& scratch) {
  const int g = n + 1;
  auto at = &DmsScratch::at;
  double* value = scratch.value.data();
  char* live = scratch.live.data();
  // The derivatives need every child of the sets they differentiate, also those with λ = 0.
  const int full_from = n + 3 - (derivatives >= 2 ? 1 : 0);
  const PrefixBoxes boxes(k, g, y);
  scratch.memo.reset(k, 3 * g, y, g);
  EmptiedCloudSets emptied(k, g, y, prefix_mask, scratch.memo);
  auto general = [&](int a, int b, int c) {  // a set with an emptied cloud, into the table
    const double v = emptied.value(a, b, c);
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
        if (boxes.outside(a, b, c)) {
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
  return any;
}

//! N_β of degree n with its gradient and (derivatives ≥ 2) Hessian in the lift's own frame, from
//! the filled table: V_β = V(a, b, c) with its three children.
SimplexSplineValue set_derivatives(int a, int b, int c, int n, int derivatives, const PrefixMasks& prefix_mask,
                                   DmsScratch& scratch) {
  auto at = &DmsScratch::at;
  const double* value = scratch.value.data();
  // Gradient of a set from its children (table sets: the stored W; others: the memo).
  auto child_gradient = [&](int a1, int b1, int c1) -> Vec2 {
    if (a1 == 0 || b1 == 0 || c1 == 0)
      return scratch.memo.evaluate(prefix_mask[0][a1] | prefix_mask[1][b1] | prefix_mask[2][c1], 1).gradient;
    const int d = a1 + b1 + c1 - 3, e = at(a1, b1, c1);
    if (d <= 0 || !scratch.live[e]) return Vec2::Zero();
    const std::array<Vec2, 3>& gr = scratch.grad[e];
    return d * (value[at(a1 - 1, b1, c1)] * gr[0] + value[at(a1, b1 - 1, c1)] * gr[1] + value[at(a1, b1, c1 - 1)] * gr[2]);
  };
  const int e = at(a, b, c);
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
  return v;
}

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
    // no single point (up to 0.9 of the partition of unity was lost at vertices). Within 1e-10
    // of G's size, y is that knot.
    {
      const double size = (k[g] - k[0]).cwiseAbs().sum() + (k[2 * g] - k[0]).cwiseAbs().sum();
      for (int c = 0; c < 3; ++c)
        if ((y - k[c * g]).cwiseAbs().sum() <= 1e-10 * size) y = k[c * g];
    }
    if (!fill_set_table(k, n, y, derivatives, prefix_mask_, scratch)) continue;  // every V_β is zero near y
    const double* det = &flat_det_[static_cast<std::size_t>(G) * nb];
    for (int bi = 0; bi < nb; ++bi) {
      const std::array<int, 3>& beta = beta_[bi];
      const int a = beta[0] + 1, b = beta[1] + 1, c = beta[2] + 1;
      if (!scratch.live[DmsScratch::at(a, b, c)]) continue;  // zero near y: value and derivatives vanish
      SimplexSplineValue v = set_derivatives(a, b, c, n, derivatives, prefix_mask_, scratch);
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

}  // namespace msp
