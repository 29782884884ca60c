#include "msp/atlas/charts/atlas_verification.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>

#include "msp/atlas/charts/homography_fit.h"
#include "msp/atlas/charts/rigid_motion.h"
#include "msp/core/errors.h"
#include "msp/core/extended_real.h"
#include "msp/core/stopwatch.h"

namespace msp {

namespace {

using ::dd_real;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

int rank(TransitionKind k) { return static_cast<int>(k); }

TransitionCheck check_transition_double(const ChartAtlas& atlas, int index) {
  const AtlasTransition& t = atlas.transitions[at(index)];
  const AtlasChart &ca = atlas.charts[at(t.chart_a)], &cb = atlas.charts[at(t.chart_b)];
  std::vector<Eigen::Vector2d> p, q;
  for (int f : t.faces) {
    const auto& ua = ca.corner_uv[at(atlas.local_face(t.chart_a, f))];
    const auto& ub = cb.corner_uv[at(atlas.local_face(t.chart_b, f))];
    for (int k = 0; k < 3; ++k) {
      p.push_back(ua[at(k)]);
      q.push_back(ub[at(k)]);
    }
  }
  TransitionCheck c;
  c.transition = index;
  c.shared_points = static_cast<int>(p.size());
  const Eigen::Matrix3d affine = fit_affine_map(p, q);
  if (atlas.model == MotionModel::rigid) {
    c.fitted = affine;
  } else {
    try {
      c.fitted = fit_homography(p, q).matrix;
    } catch (const InvalidInput&) {  // the shared corners do not determine a homography
      c.fitted = t.matrix;
      c.fit_determined = false;
    }
  }
  const double diam = std::max({ca.diameter, cb.diameter, 1e-300});
  for (std::size_t i = 0; i < p.size(); ++i) {
    c.fit_residual = std::max(c.fit_residual, (apply_motion(c.fitted, p[i]) - q[i]).norm() / diam);
    c.matrix_residual = std::max(c.matrix_residual, (apply_motion(t.matrix, p[i]) - q[i]).norm() / diam);
    c.affine_fit_residual = std::max(c.affine_fit_residual, (apply_motion(affine, p[i]) - q[i]).norm() / diam);
  }
  if (atlas.model == MotionModel::rigid) {
    const Eigen::Matrix2d l = c.fitted.topLeftCorner<2, 2>();
    c.orthogonality_residual = (l.transpose() * l - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff();
  }
  return c;
}

//! Corner coordinates of chart face i in double-double (hi + lo of an extended atlas).
std::array<xr::DD2, 3> dd_corners(const AtlasChart& chart, std::size_t i) {
  return {xr::dd2(chart.corner_uv[i][0], chart.corner_uv_lo[i][0]), xr::dd2(chart.corner_uv[i][1], chart.corner_uv_lo[i][1]),
          xr::dd2(chart.corner_uv[i][2], chart.corner_uv_lo[i][2])};
}

//! The rigid-model check of an extended atlas: the affine fit on the double-double-centred
//! corners (so a one-face overlap far from the origin is fitted from its own digits), the
//! residuals of the fit and of the atlas's matrix (with its translation's low part) in
//! double-double. fitted_dd: the fit with its translation in double-double (for the cocycle).
TransitionCheck check_transition_extended(const ChartAtlas& atlas, int index, xr::DdRigid& fitted_dd) {
  const AtlasTransition& t = atlas.transitions[at(index)];
  const AtlasChart &ca = atlas.charts[at(t.chart_a)], &cb = atlas.charts[at(t.chart_b)];
  std::vector<xr::DD2> p, q;
  for (int f : t.faces) {
    const auto ua = dd_corners(ca, at(atlas.local_face(t.chart_a, f)));
    const auto ub = dd_corners(cb, at(atlas.local_face(t.chart_b, f)));
    p.insert(p.end(), ua.begin(), ua.end());
    q.insert(q.end(), ub.begin(), ub.end());
  }
  TransitionCheck c;
  c.transition = index;
  c.shared_points = static_cast<int>(p.size());
  const xr::DD2 pc = xr::centroid(p), qc = xr::centroid(q);
  const std::vector<Eigen::Vector2d> pt = xr::centred(p, pc), qt = xr::centred(q, qc);
  const Eigen::Matrix3d local = fit_affine_map(pt, qt);  // centred frame → centred frame
  fitted_dd.r = local.topLeftCorner<2, 2>();
  const xr::DD2 ap = xr::apply(xr::DdRigid{fitted_dd.r, {dd_real(0.0), dd_real(0.0)}}, pc);
  fitted_dd.b = {qc.x - ap.x + local(0, 2), qc.y - ap.y + local(1, 2)};
  c.fitted = xr::hi_matrix(fitted_dd);
  const xr::DdRigid matrix = xr::dd_rigid(t.matrix, t.translation_lo);
  const double diam = std::max({ca.diameter, cb.diameter, 1e-300});
  for (std::size_t i = 0; i < p.size(); ++i) {
    c.fit_residual = std::max(c.fit_residual, (apply_motion(local, pt[i]) - qt[i]).norm() / diam);
    c.matrix_residual = std::max(c.matrix_residual, xr::hi(xr::apply(matrix, p[i]) - q[i]).norm() / diam);
  }
  c.affine_fit_residual = c.fit_residual;
  const Eigen::Matrix2d l = fitted_dd.r;
  c.orthogonality_residual = (l.transpose() * l - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff();
  return c;
}

//! Max seam of one chart: coordinates of an interior edge's end points from its two faces.
double chart_seam(const IntrinsicTriangulation& tri, const ChartAtlas& atlas, int chart_index) {
  const AtlasChart& chart = atlas.charts[at(chart_index)];
  double seam = 0;
  for (std::size_t i = 0; i < chart.faces.size(); ++i) {
    const std::array<int, 3> hs = tri.face_halfedges(chart.faces[i]);
    for (int k = 0; k < 3; ++k) {
      if (!chart.interior_edge[i][at(k)]) continue;
      const int t = tri.twin(hs[at(k)]), g = tri.face(t);
      const int j = atlas.local_face(chart_index, g);
      const std::array<int, 3> gs = tri.face_halfedges(g);
      const int kt = static_cast<int>(std::find(gs.begin(), gs.end(), t) - gs.begin());
      // tail(h) = head(t) = tail(next t); head(h) = tail(t).
      const Eigen::Vector2d& tail_f = chart.corner_uv[i][at(k)];
      const Eigen::Vector2d& head_f = chart.corner_uv[i][at((k + 1) % 3)];
      const Eigen::Vector2d& head_g = chart.corner_uv[at(j)][at(kt)];
      const Eigen::Vector2d& tail_g = chart.corner_uv[at(j)][at((kt + 1) % 3)];
      Eigen::Vector2d d_tail = tail_f - tail_g, d_head = head_f - head_g;
      if (!chart.corner_uv_lo.empty()) {  // extended: the low parts' difference too
        d_tail += chart.corner_uv_lo[i][at(k)] - chart.corner_uv_lo[at(j)][at((kt + 1) % 3)];
        d_head += chart.corner_uv_lo[i][at((k + 1) % 3)] - chart.corner_uv_lo[at(j)][at(kt)];
      }
      seam = std::max({seam, d_tail.norm(), d_head.norm()});
    }
  }
  return seam / std::max(chart.diameter, 1e-300);
}

//! Cover: a vertex is interior to a chart that holds its whole (non-excluded) star with every
//! edge at the vertex that has two non-excluded faces interior; an edge likewise.
void check_cover(const IntrinsicTriangulation& tri, const ChartAtlas& atlas, AtlasVerification& v) {
  const int n_charts = static_cast<int>(atlas.charts.size());
  // For each (halfedge, chart): is the edge of h interior to the chart (both faces in it)?
  auto interior_in = [&](int h, int chart) {
    const int f = tri.face(h);
    const int i = atlas.local_face(chart, f);
    if (i < 0) return false;
    return atlas.charts[at(chart)].interior_edge[at(i)][at(tri.face_slot(h))] != 0;
  };
  auto needs = [&](int h) {  // an edge with two faces off the singular star must be interior
    const int t = tri.twin(h);
    return t >= 0 && !atlas.excluded_face[at(tri.face(h))] && !atlas.excluded_face[at(tri.face(t))];
  };
  std::vector<std::vector<int>> out(at(tri.n_vertices()));
  for (int h = 0; h < tri.n_halfedges(); ++h) out[at(tri.tail(h))].push_back(h);
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e);
    if (!needs(h)) continue;
    bool covered = false;
    for (int c = 0; c < n_charts && !covered; ++c) covered = interior_in(h, c);
    if (!covered) ++v.uncovered_edges;
  }
  for (int vert = 0; vert < tri.n_vertices(); ++vert) {
    if (vert == atlas.singular_vertex) continue;
    std::vector<int> candidates;
    for (int h : out[at(vert)])
      if (!atlas.excluded_face[at(tri.face(h))]) {
        candidates = atlas.charts_of_face(tri.face(h));
        break;
      }
    if (candidates.empty()) continue;  // every face at the vertex is excluded (the singular star's rim)
    bool covered = false;
    for (int c : candidates) {
      bool all = true;
      for (int h : out[at(vert)]) {
        if (atlas.excluded_face[at(tri.face(h))]) continue;
        if (atlas.local_face(c, tri.face(h)) < 0 || (needs(h) && !interior_in(h, c))) {
          all = false;
          break;
        }
      }
      if (all) {
        covered = true;
        break;
      }
    }
    if (!covered) ++v.uncovered_vertices;
  }
}

}  // namespace

Eigen::Matrix3d fit_affine_map(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q) {
  if (p.empty() || p.size() != q.size()) throw InvalidInput("fit_affine_map: point lists are empty or differ in size");
  Eigen::Vector2d pc, qc;
  centroids(p, q, pc, qc);
  Eigen::MatrixX2d a(static_cast<Eigen::Index>(p.size()), 2), b(static_cast<Eigen::Index>(p.size()), 2);
  for (std::size_t i = 0; i < p.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) = (p[i] - pc).transpose();
    b.row(static_cast<Eigen::Index>(i)) = (q[i] - qc).transpose();
  }
  // Centred least squares a·Lᵀ = b, by complete orthogonal decomposition (minimum norm if rank-deficient).
  const Eigen::Matrix2d lt = a.completeOrthogonalDecomposition().solve(b);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = lt.transpose();
  m.topRightCorner<2, 1>() = qc - lt.transpose() * pc;
  return m;
}

AtlasVerification verify_chart_atlas(const IntrinsicTriangulation& tri, const ChartAtlas& atlas,
                                      const AtlasVerificationOptions& options) {
  const auto start = Clock::now();
  if (atlas.face_charts.size() != at(tri.n_faces()))
    throw InvalidInput("verify_chart_atlas: the atlas does not belong to this triangulation");
  AtlasVerification v;
  v.model = atlas.model;
  int group = rank(TransitionKind::translation);
  const bool extended = atlas.extended && atlas.model == MotionModel::rigid;
  std::vector<xr::DdRigid> fitted_dd(extended ? atlas.transitions.size() : 0);
  for (int t = 0; t < static_cast<int>(atlas.transitions.size()); ++t) {
    TransitionCheck c = extended ? check_transition_extended(atlas, t, fitted_dd[at(t)]) : check_transition_double(atlas, t);
    const AtlasChart& cb = atlas.charts[at(atlas.transitions[at(t)].chart_b)];
    c.fitted_kind = classify_transition(c.fitted, cb.diameter, options.tolerance);
    group = std::max(group, rank(c.fitted_kind));
    v.max_transition_residual = std::max({v.max_transition_residual, c.fit_residual, c.matrix_residual});
    v.max_orthogonality_residual = std::max(v.max_orthogonality_residual, c.orthogonality_residual);
    v.max_affine_fit_residual = std::max(v.max_affine_fit_residual, c.affine_fit_residual);
    if (!c.fit_determined) ++v.underdetermined_fits;
    v.transitions.push_back(c);
  }
  v.transition_group = to_string(static_cast<TransitionKind>(group));
  // Cocycle on triple overlaps, with the fitted maps.
  auto fitted = [&](int a, int b, int f) -> Eigen::Matrix3d {  // chart a → chart b near f, a < b
    return v.transitions[at(atlas.transition_index(a, b, f))].fitted;
  };
  for (int f = 0; f < tri.n_faces(); ++f) {
    const auto& fc = atlas.face_charts[at(f)];
    if (fc.size() < 3) continue;
    ++v.triple_overlap_faces;
    for (std::size_t i = 0; i < fc.size(); ++i)
      for (std::size_t j = i + 1; j < fc.size(); ++j)
        for (std::size_t k = j + 1; k < fc.size(); ++k) {
          const int a = fc[i][0], b = fc[j][0], c = fc[k][0];
          if (extended) {
            auto dd = [&](int x, int y) { return fitted_dd[at(atlas.transition_index(x, y, f))]; };
            const xr::DdRigid lhs = xr::compose(dd(b, c), dd(a, b)), rhs = dd(a, c);
            const double diam = std::max(atlas.charts[at(a)].diameter, 1e-300);
            for (const xr::DD2& p : dd_corners(atlas.charts[at(a)], at(fc[i][1])))
              v.max_cocycle_residual =
                  std::max(v.max_cocycle_residual, xr::hi(xr::apply(lhs, p) - xr::apply(rhs, p)).norm() / diam);
            continue;
          }
          const Eigen::Matrix3d lhs = fitted(b, c, f) * fitted(a, b, f), rhs = fitted(a, c, f);
          const double diam = std::max(atlas.charts[at(a)].diameter, 1e-300);
          for (const Eigen::Vector2d& p : atlas.charts[at(a)].corner_uv[at(fc[i][1])])
            v.max_cocycle_residual = std::max(v.max_cocycle_residual, (apply_motion(lhs, p) - apply_motion(rhs, p)).norm() / diam);
        }
  }
  double smallest_chart = atlas.layout_diameter;
  for (int c = 0; c < static_cast<int>(atlas.charts.size()); ++c) {
    v.max_chart_seam = std::max(v.max_chart_seam, chart_seam(tri, atlas, c));
    if (atlas.charts[at(c)].diameter > 0) smallest_chart = std::min(smallest_chart, atlas.charts[at(c)].diameter);
  }
  // ε of the arithmetic the chart coordinates are held in: double, or double-double (2^-104).
  const double eps = extended ? std::ldexp(1.0, -104) : std::numeric_limits<double>::epsilon();
  v.precision_floor = eps * atlas.layout_diameter / std::max(smallest_chart, 1e-300);
  check_cover(tri, atlas, v);
  const double tol = options.tolerance;
  auto g = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  if (v.max_transition_residual > tol)
    v.message = "transition residual " + g(v.max_transition_residual) + " exceeds tolerance";
  else if (v.max_orthogonality_residual > tol)
    v.message = "transition linear part not orthogonal (" + g(v.max_orthogonality_residual) + ")";
  else if (v.max_cocycle_residual > tol)
    v.message = "cocycle residual " + g(v.max_cocycle_residual) + " exceeds tolerance";
  else if (v.max_chart_seam > tol)
    v.message = "a chart does not close up (seam " + g(v.max_chart_seam) + ")";
  else if (v.uncovered_vertices > 0 || v.uncovered_edges > 0)
    v.message = std::to_string(v.uncovered_vertices) + " vertices and " + std::to_string(v.uncovered_edges) +
                " edges are not interior to any chart";
  if (!v.message.empty() && v.precision_floor > 1e-10)
    v.message += std::string(" (") + (extended ? "double-double" : "double") + " precision floor " + g(v.precision_floor) +
                 " on this metric's dynamic range)";
  v.ok = v.message.empty();
  v.seconds = seconds_since(start);
  return v;
}

}  // namespace msp
