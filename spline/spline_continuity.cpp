#include "msp/spline/spline_continuity.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace msp {
namespace {

//! The jumps between the two sides' evaluations at a point of edge e, jg g's Jacobian carried
//! into f's frame; diag: the control points' bounding-box diagonal.
void record_jumps(const SplinePoint& sf, const SplinePoint& sg, const Eigen::Matrix<double, 3, 2>& jg, double diag,
                  int e, ContinuityReport& r) {
  r.max_position_jump = std::max(r.max_position_jump, (sf.position - sg.position).norm() / diag);
  Eigen::Matrix<double, 3, 2> jf;
  jf << sf.du, sf.dv;
  const double scale = std::max(jf.norm(), jg.norm());
  const double jump = scale > 0 ? (jf - jg).norm() / scale : 0.0;
  if (jump > r.max_jacobian_jump) r.max_jacobian_jump = jump, r.worst_edge = e;
  const double cosine = std::clamp(sf.normal.dot(sg.normal), -1.0, 1.0);
  const double angle = std::atan2(sf.normal.cross(sg.normal).norm(), cosine) * 180 / std::numbers::pi;
  r.max_normal_jump_deg = std::max(r.max_normal_jump_deg, angle);
}

}  // namespace

ContinuityReport measure_continuity(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                    const std::vector<char>& is_cut_edge, const ContinuityOptions& options) {
  const IntrinsicTriangulation& tri = space.triangulation();
  ContinuityReport r;
  const double diag = control.empty() ? 1.0 : std::max(bounding_box_diagonal(control), 1e-300);
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e), t = tri.twin(h);
    if (t < 0) continue;
    const int f = tri.face(h), g = tri.face(t);
    if (!space.in_domain(f) || !space.in_domain(g)) continue;
    // The star frame of an end point holds both faces glued across e: h and next(twin h) leave a.
    const int a = tri.tail(h);
    const bool at_a = space.vertex_slot(a) >= 0;
    const int hf = at_a ? h : tri.next(h), hg = at_a ? tri.next(t) : t;  // both leave a (or both leave head(h))
    const std::array<int, 3> sides_f = tri.face_halfedges(f), sides_g = tri.face_halfedges(g);
    const int i = static_cast<int>(std::find(sides_f.begin(), sides_f.end(), h) - sides_f.begin());
    const int j = static_cast<int>(std::find(sides_g.begin(), sides_g.end(), t) - sides_g.begin());
    const double s = space.split_parameter(f, i);
    std::vector<double> params;
    for (int k = 1; k <= options.samples_per_edge; ++k) params.push_back(static_cast<double>(k) / (options.samples_per_edge + 1));
    params.push_back(std::max(0.0, s - 1e-3));
    params.push_back(std::min(1.0, s + 1e-3));
    ++r.edges;
    if (!is_cut_edge.empty() && is_cut_edge[static_cast<std::size_t>(e)]) ++r.cut_edges;
    for (double p : params) {
      Eigen::Vector3d bf = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
      bf[i] = 1 - p, bf[(i + 1) % 3] = p;  // (1−p) tail(h) + p head(h)
      bg[j] = p, bg[(j + 1) % 3] = 1 - p;  // tail(t) = head(h)
      const SplinePoint sf = space.evaluate_in_star(control, hf, bf);
      const SplinePoint sg = space.evaluate_in_star(control, hg, bg);
      Eigen::Matrix<double, 3, 2> jg;
      jg << sg.du, sg.dv;
      record_jumps(sf, sg, jg, diag, e, r);
    }
  }
  return r;
}

ContinuityReport measure_continuity(const SplineSpace& space, const std::vector<Vec3>& control,
                                    const std::vector<char>& is_cut_edge, const ContinuityOptions& options) {
  const IntrinsicTriangulation& tri = space.triangulation();
  ContinuityReport r;
  const double diag = control.empty() ? 1.0 : std::max(bounding_box_diagonal(control), 1e-300);
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e), t = tri.twin(h);
    if (t < 0) continue;
    const int f = tri.face(h), g = tri.face(t);
    if (!space.in_domain(f) || !space.in_domain(g)) continue;
    const std::array<int, 3> sides_f = tri.face_halfedges(f), sides_g = tri.face_halfedges(g);
    const int i = static_cast<int>(std::find(sides_f.begin(), sides_f.end(), h) - sides_f.begin());
    const int j = static_cast<int>(std::find(sides_g.begin(), sides_g.end(), t) - sides_g.begin());
    const std::array<Eigen::Vector2d, 3> pf = space.uv_corners(f), pg = space.uv_corners(g);
    const Eigen::Vector2d ef = pf[(i + 1) % 3] - pf[i];  // tail(h) → head(h) in f
    const Eigen::Vector2d eg = pg[j] - pg[(j + 1) % 3];  // the same in g
    const double angle = std::atan2(eg.y(), eg.x()) - std::atan2(ef.y(), ef.x());
    Eigen::Matrix2d rot;  // f-frame vectors → g-frame vectors
    rot << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    ++r.edges;
    if (!is_cut_edge.empty() && is_cut_edge[static_cast<std::size_t>(e)]) ++r.cut_edges;
    for (int k = 1; k <= options.samples_per_edge; ++k) {
      const double p = static_cast<double>(k) / (options.samples_per_edge + 1);
      Eigen::Vector3d bf = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
      bf[i] = 1 - p, bf[(i + 1) % 3] = p;
      bg[j] = p, bg[(j + 1) % 3] = 1 - p;
      const SplinePoint sf = space.evaluate(control, f, bf);
      const SplinePoint sg = space.evaluate(control, g, bg);
      Eigen::Matrix<double, 3, 2> jg;
      jg << sg.du, sg.dv;
      jg = jg * rot;  // ds = J_g (R d_f)
      record_jumps(sf, sg, jg, diag, e, r);
    }
  }
  return r;
}

}  // namespace msp
