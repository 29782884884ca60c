// Manifold triangular B-splines (spline/dms_space.h): partition of unity and non-negativity,
// reproduction of the polynomials of degree n through the blossom, C^{n−1} across a knot line
// inside a face, chart independence on a torus and on a genus-2 mesh, option validation.
#include "msp/spline/dms_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "test_support.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

struct Fixture {
  FlatAtlasResult atlas;
  std::unique_ptr<DmsSpace> space;
};

std::unique_ptr<Fixture> build(const TriangleMesh& mesh, const DmsOptions& options = {}) {
  auto f = std::make_unique<Fixture>();
  f->atlas = compute_flat_atlas(mesh);
  EXPECT_TRUE(f->atlas.ok) << f->atlas.message;
  f->space = std::make_unique<DmsSpace>(f->atlas.metric.flow.triangulation, f->atlas.atlas, options);
  return f;
}

Eigen::Vector3d random_barycentric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  double a = u(rng), b = u(rng);
  if (a + b > 1) a = 1 - a, b = 1 - b;
  return {1 - a - b, a, b};
}

//! A face none of whose lifts (the triangles that may contribute on it) has a corner on the
//! domain boundary: outside the boundary band. (Checking the face's own corners only is not
//! enough: a small face next to a boundary-adjacent one is within reach of the boundary
//! vertices' clouds, where the excluded faces' missing functions leave |Σ N − 1| > 0.)
bool interior_face(const DmsSpace& s, int f) {
  if (!s.in_domain(f)) return false;
  const IntrinsicTriangulation& tri = s.triangulation();
  for (const DmsLift& l : s.lifts(f))
    for (int h : tri.face_halfedges(l.face))
      if (s.is_boundary_vertex(tri.tail(h))) return false;
  return true;
}

struct UnityStats {
  double worst_interior = 0, worst_gradient = 0, most_negative = 0, worst_band = 0;
  int points = 0;
};

UnityStats measure_unity(const DmsSpace& s, int per_face, unsigned seed) {
  std::mt19937 rng(seed);
  UnityStats st;
  std::vector<DmsBasisValue> values;
  for (int f = 0; f < s.n_faces(); ++f) {
    if (!s.in_domain(f)) continue;
    const bool interior = interior_face(s, f);
    for (int k = 0; k < per_face; ++k) {
      s.basis_values(f, random_barycentric(rng), 1, values);
      double sum = 0, scale = 1;
      Vec2 g = Vec2::Zero();
      for (const DmsBasisValue& v : values) {
        sum += v.n.value;
        g += v.n.gradient;
        scale = std::max(scale, v.n.gradient.norm());
        st.most_negative = std::min(st.most_negative, v.n.value);
      }
      if (interior) {
        st.worst_interior = std::max(st.worst_interior, std::abs(sum - 1));
        st.worst_gradient = std::max(st.worst_gradient, g.norm() / scale);
        ++st.points;
      } else {
        st.worst_band = std::max(st.worst_band, std::abs(sum - 1));
      }
    }
  }
  return st;
}

//! Reproduction of F = ℓ1^n + 0.7 ℓ2^n on every domain face, in its frame: the coefficient of
//! N_β^I is the blossom at the knots of V_β^I less the three last ones, Π ℓ(t) (DMS 1992,
//! Thm. 4.2). Returns the worst value and gradient errors (relative to max(1, |coefficients|)).
std::pair<double, double> reproduction_error(const DmsSpace& s, unsigned seed) {
  const int n = s.degree();
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  double worst = 0, worst_d = 0;
  std::vector<DmsBasisValue> values;
  for (int f = 0; f < s.n_faces(); ++f) {
    if (!s.in_domain(f)) continue;
    std::array<Eigen::Vector3d, 2> l;
    for (auto& a : l) a = Eigen::Vector3d(g(rng), g(rng), g(rng));  // ℓ(x) = a0 + a1 x + a2 y
    const double weight[2] = {1.0, 0.7};
    auto ell = [&](int i, const Vec2& x) { return l[i][0] + l[i][1] * x.x() + l[i][2] * x.y(); };
    std::vector<std::vector<Vec2>> knots;
    for (int li = 0; li < static_cast<int>(s.lifts(f).size()); ++li) knots.push_back(s.lift_knots(f, li));
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d b = random_barycentric(rng);
      const auto p = s.uv_corners(f);
      const Vec2 x = b[0] * p[0] + b[1] * p[1] + b[2] * p[2];
      s.basis_values(f, b, 1, values);
      double value = 0, exact = 0, scale = 0;
      Vec2 grad = Vec2::Zero(), exact_grad = Vec2::Zero();
      for (int i = 0; i < 2; ++i) {
        exact += weight[i] * std::pow(ell(i, x), n);
        exact_grad += weight[i] * n * std::pow(ell(i, x), n - 1) * Vec2(l[i][1], l[i][2]);
      }
      for (const DmsBasisValue& v : values) {
        const std::array<int, 3>& beta = s.multi_indices()[v.beta];
        double c = 0;
        for (int i = 0; i < 2; ++i) {
          double blossom = weight[i];
          for (int corner = 0; corner < 3; ++corner)
            for (int r = 0; r < beta[corner]; ++r) blossom *= ell(i, knots[v.lift][corner * (n + 1) + r]);
          c += blossom;
        }
        value += c * v.n.value;
        grad += c * v.n.gradient;
        scale = std::max(scale, std::abs(c));
      }
      worst = std::max(worst, std::abs(value - exact) / std::max(1.0, scale));
      worst_d = std::max(worst_d, (grad - exact_grad).norm() / std::max(1.0, exact_grad.norm() + scale));
    }
  }
  return {worst, worst_d};
}

TEST(DmsSpace, PlanarDiskUnityPositivityAndPolynomialReproduction) {
  const TriangleMesh disk = test::make_disk(4, 12, 1.0);
  for (int n = 2; n <= 5; ++n) {
    DmsOptions o;
    o.degree = n;
    const auto fx = build(disk, o);
    const DmsSpace& s = *fx->space;
    EXPECT_EQ(s.scheme(), "dms");
    EXPECT_EQ(s.degree(), n);
    EXPECT_EQ(s.n_control_points(), s.n_domain_faces() * (n + 1) * (n + 2) / 2);
    EXPECT_GT(s.min_knot_determinant_ratio(), 0.0);
    const UnityStats st = measure_unity(s, n <= 3 ? 6 : 2, 11 + n);
    EXPECT_GT(st.points, 0);
    EXPECT_LT(st.worst_interior, 1e-12) << "n = " << n;
    EXPECT_LT(st.worst_gradient, 1e-11) << "n = " << n;
    EXPECT_GE(st.most_negative, -1e-14) << "n = " << n;
    // Up to the boundary: every boundary vertex of this disk is a convex corner (150°), whose
    // cloud lies on the exterior bisector (dms_space.h, "Domain boundary"; circular clouds gave
    // 0.13–0.63 here).
    EXPECT_LT(st.worst_band, 1e-12) << "n = " << n;

    const auto [worst, worst_d] = reproduction_error(s, 100 + n);
    EXPECT_LT(worst, 1e-10) << "n = " << n;
    EXPECT_LT(worst_d, 1e-9) << "n = " << n;
  }
}

// A jittered planar annulus: its outer loop has convex corners (exterior-bisector clouds), its
// inner loop reflex ones (clouds on the two boundary edges). Unity and reproduction hold on every
// face, up to both loops, for every degree.
TEST(DmsSpace, PlanarAnnulusUnityAndReproductionUpToBothBoundaries) {
  const TriangleMesh annulus = test::make_planar_annulus(0.4, 1.0, 24, 5, 0.2, 7);
  for (int n = 2; n <= 5; ++n) {
    DmsOptions o;
    o.degree = n;
    const auto fx = build(annulus, o);
    const DmsSpace& s = *fx->space;
    int convex = 0, reflex = 0;  // a reflex corner has t_{v,1} on its first boundary edge (the +x ray)
    for (int v = 0; v < s.triangulation().n_vertices(); ++v)
      if (s.is_boundary_vertex(v)) ++(s.knot_cloud(v)[1].norm() > 0 && std::abs(s.knot_cloud(v)[1].y()) < 1e-15 ? reflex : convex);
    const UnityStats st = measure_unity(s, n <= 3 ? 6 : 2, 31 + n);
    const auto [worst, worst_d] = reproduction_error(s, 200 + n);
    EXPECT_GT(convex, 0);
    EXPECT_GT(reflex, 0);
    EXPECT_LT(st.worst_interior, 1e-12) << "n = " << n;
    EXPECT_LT(st.worst_band, 1e-12) << "n = " << n;
    EXPECT_GE(st.most_negative, -1e-14) << "n = " << n;
    EXPECT_LT(worst, 1e-10) << "n = " << n;
    EXPECT_LT(worst_d, 1e-9) << "n = " << n;
  }
}

//! Jumps of every basis function's value, gradient and Hessian between x ± h ν, relative to
//! the largest magnitude seen.
std::array<double, 3> jumps(const DmsSpace& s, int f, const Vec2& x, const Vec2& nu, double h) {
  const auto p = s.uv_corners(f);
  auto bary = [&](const Vec2& y) {
    Eigen::Matrix2d a;
    a << p[1] - p[0], p[2] - p[0];
    const Vec2 l = a.inverse() * (y - p[0]);
    return Eigen::Vector3d(1 - l.sum(), l[0], l[1]);
  };
  std::vector<DmsBasisValue> plus, minus;
  s.basis_values(f, bary(x + h * nu), 2, plus);
  s.basis_values(f, bary(x - h * nu), 2, minus);
  std::map<std::pair<int, int>, std::array<SimplexSplineValue, 2>> by;
  for (const auto& v : plus) by[{v.lift, v.beta}][0] = v.n;
  for (const auto& v : minus) by[{v.lift, v.beta}][1] = v.n;
  std::array<double, 3> jump{}, scale{1e-300, 1e-300, 1e-300};
  for (const auto& [key, v] : by) {
    jump[0] = std::max(jump[0], std::abs(v[0].value - v[1].value));
    jump[1] = std::max(jump[1], (v[0].gradient - v[1].gradient).norm());
    jump[2] = std::max(jump[2], (v[0].hessian - v[1].hessian).norm());
    scale[0] = std::max(scale[0], std::abs(v[0].value));
    scale[1] = std::max(scale[1], v[0].gradient.norm());
    scale[2] = std::max(scale[2], v[0].hessian.norm());
  }
  return {jump[0] / scale[0], jump[1] / scale[1], jump[2] / scale[2]};
}

// The line through two knots of one cloud, t_{0,a} and t_{0,b}, is a knot line of every N_β
// with β0 ≥ max(a, b) and crosses the face; the pieces are polynomial between knot lines only,
// so this is where C^{n−1} is tested (across a domain edge that is not a knot line continuity
// is trivial). Approaching from both sides at distance h: a C^k quantity jumps by O(h).
TEST(DmsSpace, SmoothnessAcrossAKnotLineInsideAFace) {
  const TriangleMesh disk = test::make_disk(3, 10, 1.0);
  for (int n = 2; n <= 5; ++n) {
    DmsOptions o;
    o.degree = n;
    const auto fx = build(disk, o);
    const DmsSpace& s = *fx->space;
    int face = -1;
    Vec2 x = Vec2::Zero(), nu = Vec2::Zero();
    for (int f = 0; f < s.n_faces() && face < 0; ++f) {
      if (!interior_face(s, f)) continue;
      const std::vector<Vec2>& k = s.face_knots(f);
      const auto p = s.uv_corners(f);
      // Knot segments are [t, t'] for knot pairs of one V_β (simplex splines break along the
      // segments, not the whole lines): a cloud knot of corner 0 and the vertex knot of corner 2.
      for (int a = 1; a <= n && face < 0; ++a)
        for (double t : {0.5, 0.4, 0.6}) {
          const Vec2 y = (1 - t) * k[a] + t * k[2 * (n + 1)];
          Eigen::Matrix2d m;
          m << p[1] - p[0], p[2] - p[0];
          const Vec2 l = m.inverse() * (y - p[0]);
          const Vec2 d = (k[2 * (n + 1)] - k[a]).normalized();
          if (l.minCoeff() > 1e-3 && l.sum() < 1 - 1e-3) {
            face = f, x = y, nu = Vec2(-d.y(), d.x());
            break;
          }
        }
    }
    ASSERT_GE(face, 0);
    // A quantity continuous across the line jumps by O(h) between x ± hν (ratio ≈ 10 from h
    // to h/10); a discontinuous one by O(1) (ratio ≈ 1).
    const double h = 1e-5 * s.uv_corners(face)[1].norm();
    const std::array<double, 3> j = jumps(s, face, x, nu, h), jt = jumps(s, face, x, nu, h / 10);
    for (int d = 0; d < 3; ++d) {
      if (d < 2 || n >= 3) {  // C^{n−1}: value and gradient always, the Hessian for n ≥ 3
        EXPECT_LT(j[d], 0.1) << "n = " << n << ", derivative order " << d;
        EXPECT_LT(jt[d], 0.2 * j[d] + 1e-12) << "n = " << n << ", derivative order " << d;
      } else {  // n = 2 is only C¹: the Hessian does jump — the segment is a knot segment
        EXPECT_GT(jt[d], 1e-2);
        EXPECT_GT(jt[d], 0.5 * j[d]);
      }
    }
  }
}

//! Worst relative disagreement of basis values and rotated gradients at points of interior edges
//! evaluated from the two faces (barycentrics converted), and at their vertices.
//! worst[0]: points inside edges; worst[1]: the vertices (exactly a knot of every lift, where
//! the gradients are largest, ~1/ρ).
std::array<double, 2> chart_disagreement(const DmsSpace& s, int samples, unsigned seed, int* count) {
  const IntrinsicTriangulation& tri = s.triangulation();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::array<double, 2> worst{0, 0};
  *count = 0;
  BasisRow ra, rb;
  for (int e = 0; e < tri.n_edges() && *count < samples; e += 3) {
    const int h = tri.edge_halfedge(e), t = tri.twin(h);
    if (t < 0 || !s.in_domain(tri.face(h)) || !s.in_domain(tri.face(t))) continue;
    const int fa = tri.face(h), fb = tri.face(t);
    const auto ha = tri.face_halfedges(fa), hb = tri.face_halfedges(fb);
    const int ca = static_cast<int>(std::find(ha.begin(), ha.end(), h) - ha.begin());
    const int cb = static_cast<int>(std::find(hb.begin(), hb.end(), t) - hb.begin());
    const auto pa = s.uv_corners(fa), pb = s.uv_corners(fb);
    const Vec2 ea = pa[(ca + 1) % 3] - pa[ca], eb = pb[cb] - pb[(cb + 1) % 3];  // tail(h) → head(h)
    const double angle = std::atan2(eb.y(), eb.x()) - std::atan2(ea.y(), ea.x());
    Eigen::Matrix2d r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    for (double sp : {u(rng), 0.0}) {  // a point of the edge, then its tail vertex
      Eigen::Vector3d ba = Eigen::Vector3d::Zero(), bb = Eigen::Vector3d::Zero();
      ba[ca] = 1 - sp, ba[(ca + 1) % 3] = sp;
      bb[(cb + 1) % 3] = 1 - sp, bb[cb] = sp;  // tail(h) = head(t) = corner cb + 1 of fb
      s.basis(fa, ba, ra);
      s.basis(fb, bb, rb);
      std::map<int, std::array<double, 3>> ma, mb;
      double scale = 0;
      for (std::size_t m = 0; m < ra.size(); ++m) {
        auto& a = ma[ra.control[m]];
        const Vec2 g = r * Vec2(ra.du[m], ra.dv[m]);
        a[0] += ra.value[m], a[1] += g.x(), a[2] += g.y();
        scale = std::max({scale, std::abs(ra.value[m]), g.norm() * pa[1].norm()});
      }
      for (std::size_t m = 0; m < rb.size(); ++m) {
        auto& b = mb[rb.control[m]];
        b[0] += rb.value[m], b[1] += rb.du[m], b[2] += rb.dv[m];
      }
      for (auto& [c, a] : ma) {
        const auto& b = mb[c];
        double& w = worst[sp == 0.0 ? 1 : 0];
        w = std::max({w, std::abs(a[0] - b[0]) / scale, std::abs(a[1] - b[1]) * pa[1].norm() / scale,
                          std::abs(a[2] - b[2]) * pa[1].norm() / scale});
      }
      for (auto& [c, b] : mb)
        if (!ma.count(c)) worst[sp == 0.0 ? 1 : 0] = std::max(worst[sp == 0.0 ? 1 : 0], std::abs(b[0]) / scale);
      ++*count;
    }
  }
  return worst;
}

TEST(DmsSpace, ChartIndependenceAndUnityOnATorus) {
  const auto fx = build(test::make_torus(16, 8));
  const DmsSpace& s = *fx->space;
  int count = 0;
  const std::array<double, 2> worst = chart_disagreement(s, 200, 3, &count);
  const UnityStats st = measure_unity(s, 3, 5);
  EXPECT_GT(count, 50);
  EXPECT_LT(worst[0], 1e-12);
  EXPECT_LT(worst[1], 1e-13);
  EXPECT_EQ(st.worst_band, 0.0);  // a torus has no domain boundary
  EXPECT_LT(st.worst_interior, 1e-12);
  EXPECT_GE(st.most_negative, -1e-14);
}

TEST(DmsSpace, ChartIndependenceOnGenusTwo) {
  const auto fx = build(read_mesh(test::data_path("eight.off")).mesh);
  const DmsSpace& s = *fx->space;
  EXPECT_LT(s.n_domain_faces(), s.n_faces());  // the singular star is excluded
  int count = 0;
  const std::array<double, 2> worst = chart_disagreement(s, 200, 7, &count);
  const UnityStats st = measure_unity(s, 2, 9);
  EXPECT_GT(count, 50);
  // A rounding floor, not a bound from theory: 1.25e-12 measured since the coordinates are read
  // exactly (the floor moves with the input's last digits; below 1e-12 with float-rounded ones).
  EXPECT_LT(worst[0], 2e-12);
  EXPECT_LT(worst[1], 1e-13);
  // Outside the boundary band (interior_face) the partition of unity holds to rounding.
  EXPECT_LT(st.worst_interior, 1e-12);
}

// On the face boundary — where the tessellation, the hole fill's seam, the continuity
// measurement and the STEP interpolation nodes evaluate — the partition of unity holds as in
// the interior. A domain vertex seen through a neighbour's motion lands within rounding of that
// neighbour's vertex knot; before the evaluator snapped it there, up to 0.9 of the sum was lost.
TEST(DmsSpace, UnityAtVerticesAndOnEdges) {
  for (const char* mesh : {"torus.obj", "eight.off"}) {
    const auto fx = build(read_mesh(test::data_path(mesh)).mesh);
    const DmsSpace& s = *fx->space;
    const std::vector<Vec3> one(static_cast<std::size_t>(s.n_control_points()), Vec3(1, 0, 0));
    double at_vertex = 0, on_edge = 0;
    int faces = 0;
    for (int f = 0; f < s.n_faces(); ++f) {
      if (!s.in_domain(f) || !interior_face(s, f)) continue;
      ++faces;
      for (int c = 0; c < 3; ++c) {
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        b[c] = 1;
        at_vertex = std::max(at_vertex, std::abs(s.evaluate(one, f, b).position.x() - 1));
        b[c] = 0.3, b[(c + 1) % 3] = 0.7;
        on_edge = std::max(on_edge, std::abs(s.evaluate(one, f, b).position.x() - 1));
      }
    }
    EXPECT_GT(faces, 100);
    EXPECT_LT(at_vertex, 1e-10);
    EXPECT_LT(on_edge, 1e-10);
  }
}

// The evaluator (dense table of the DMS sets in the lift's own frame, pruned by boxes and edge
// slabs) against the plain simplex-spline recurrence on the lift's knots in the face frame
// (spline/simplex_spline.h, the same top-level W): values, gradients and Hessians agree to
// rounding, and nothing the evaluator skips is non-zero.
TEST(DmsSpace, EvaluatorMatchesTheSimplexSplineRecurrence) {
  for (int n : {2, 3, 5}) {
    DmsOptions o;
    o.degree = n;
    const auto fx = build(test::make_torus(12, 6), o);
    const DmsSpace& s = *fx->space;
    std::mt19937 rng(21 + n);
    std::vector<DmsBasisValue> values;
    double worst = 0;
    int compared = 0;
    for (int f = 0; f < s.n_faces(); f += 3) {
      const Eigen::Vector3d b = random_barycentric(rng);
      const auto p = s.uv_corners(f);
      const Vec2 x = b[0] * p[0] + b[1] * p[1] + b[2] * p[2];
      s.basis_values(f, b, 2, values);
      std::map<std::pair<int, int>, SimplexSplineValue> got;
      for (const DmsBasisValue& v : values) got[{v.lift, v.beta}] = v.n;
      for (int li = 0; li < static_cast<int>(s.lifts(f).size()); ++li) {
        const std::vector<Vec2> k = s.lift_knots(f, li);
        for (int bi = 0; bi < s.n_beta(); ++bi) {
          const std::array<int, 3>& beta = s.multi_indices()[bi];
          std::vector<Vec2> v;
          std::array<int, 3> w{};
          for (int c = 0; c < 3; ++c) {
            for (int r = 0; r <= beta[c]; ++r) v.push_back(k[c * (n + 1) + r]);
            w[c] = static_cast<int>(v.size()) - 1;
          }
          SimplexSplineValue e = simplex_spline(v, x, 2, w);
          const double d = s.knot_determinant(s.lifts(f)[li].face, bi);
          const auto it = got.find({li, bi});
          const SimplexSplineValue a = it == got.end() ? SimplexSplineValue{} : it->second;
          const double scale = 1 + std::abs(d * e.value) + std::abs(d) * e.gradient.norm() + std::abs(d) * e.hessian.norm();
          worst = std::max({worst, std::abs(a.value - d * e.value) / scale, (a.gradient - d * e.gradient).norm() / scale,
                            (a.hessian - d * e.hessian).norm() / scale});
          ++compared;
        }
      }
    }
    EXPECT_GT(compared, 100);
    EXPECT_LT(worst, 1e-11) << "n = " << n;
  }
}

TEST(DmsSpace, FairingNodesAndInitialControls) {
  const TriangleMesh disk = test::make_disk(3, 10, 1.0);
  DmsOptions grid_options;
  grid_options.graded_fairing = false;
  const auto fx = build(disk, grid_options);
  const DmsSpace& s = *fx->space;
  const IntrinsicTriangulation& tri = s.triangulation();
  const auto graded_fx = build(disk);  // the default grades
  ASSERT_TRUE(DmsOptions{}.graded_fairing);
  const int k = DmsOptions{}.fairing_grid;
  for (const DmsSpace* space : {&s, static_cast<const DmsSpace*>(graded_fx->space.get())}) {
    const bool graded = space != &s;
    for (int f = 0; f < space->n_faces(); ++f) {
      const std::vector<FairingNode> nodes = space->fairing_nodes(f);
      // The k × k grid; graded, with its corner cells split towards the corners down to ρ / 2.
      if (graded) {
        ASSERT_GT(nodes.size(), static_cast<std::size_t>(k * k));
      } else {
        ASSERT_EQ(nodes.size(), static_cast<std::size_t>(k * k));
      }
      double w = 0, smallest = tri.face_area(f);
      for (const FairingNode& n : nodes) {
        w += n.weight;
        smallest = std::min(smallest, n.weight);
        if (interior_face(*space, f)) {  // Σ N = 1 ⇒ Σ of the second derivatives vanishes
          double uu = 0, uv = 0, vv = 0, scale = 1;
          for (std::size_t m = 0; m < n.control.size(); ++m) uu += n.uu[m], uv += n.uv[m], vv += n.vv[m], scale = std::max(scale, std::abs(n.uu[m]));
          EXPECT_LT((std::abs(uu) + std::abs(uv) + std::abs(vv)) / scale, 1e-10);
        }
      }
      EXPECT_NEAR(w, tri.face_area(f), 1e-12 * tri.face_area(f));
      double rho = 0;
      for (int h : tri.face_halfedges(f)) rho = std::max(rho, space->cloud_radius(tri.tail(h)));
      if (graded) {
        EXPECT_LT(smallest, rho * rho) << "face " << f;  // a cell at most ρ/2 across has area < ρ²/8
      }
    }
  }
  std::vector<Vec3> points(static_cast<std::size_t>(tri.n_vertices()), Vec3(1, 2, 3));
  const std::vector<Vec3> c = s.initial_controls(points);
  ASSERT_EQ(static_cast<int>(c.size()), s.n_control_points());
  for (const Vec3& p : c) EXPECT_LT((p - Vec3(1, 2, 3)).norm(), 1e-14);
  EXPECT_THROW(s.initial_controls({}), InvalidInput);
}

// eight.hole.off (genus 2, one boundary loop): the open boundary carries curvature 2πχ = −6π, and
// the free-boundary metric leaves boundary vertices with domain angles above 2π. Their stars
// overlap themselves in the plane, where the clouds live: refused, naming the vertex, rather
// than a broken basis (C¹ jumps of 0.07–0.7 when it was built).
TEST(DmsSpace, RefusesABoundaryVertexOfAngleTwoPiOrMore) {
  const TriangleMesh mesh = read_mesh(test::data_path("eight.hole.off")).mesh;
  const FlatAtlasResult atlas = compute_flat_atlas(mesh);
  ASSERT_TRUE(atlas.ok) << atlas.message;
  try {
    DmsSpace s(atlas.metric.flow.triangulation, atlas.atlas);
    FAIL() << "built";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("boundary vertex"), std::string::npos) << m;
    EXPECT_NE(m.find("at least 2π"), std::string::npos) << m;
  }
}

TEST(DmsSpace, RejectsInvalidOptions) {
  const FlatAtlasResult a = compute_flat_atlas(test::make_disk(2, 8, 1.0));
  const IntrinsicTriangulation& tri = a.metric.flow.triangulation;
  for (auto set : {+[](DmsOptions& o) { o.degree = 0; }, +[](DmsOptions& o) { o.degree = 6; },
                   +[](DmsOptions& o) { o.cloud_fraction = 0; }, +[](DmsOptions& o) { o.cloud_fraction = 0.9; },
                   +[](DmsOptions& o) { o.fairing_grid = 0; }}) {
    DmsOptions o;
    set(o);
    EXPECT_FALSE(o.is_valid());
    EXPECT_THROW(DmsSpace(tri, a.atlas, o), InvalidInput);
  }
  EXPECT_TRUE(DmsOptions{}.is_valid());
}

}  // namespace
}  // namespace msp
