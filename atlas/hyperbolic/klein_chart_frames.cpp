#include "msp/atlas/hyperbolic/klein_chart_frames.h"

#include "msp/core/stopwatch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/hyperbolic_placement.h"
#include "msp/atlas/charts/rigid_motion.h"
#include "msp/core/errors.h"

namespace msp {
namespace {

using ld = long double;
std::size_t at(int i) { return static_cast<std::size_t>(i); }

Eigen::Vector3d to_double(const HyperbolicPoint& p) {
  return {static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.t)};
}

//! The boost taking the hyperboloid point c to the origin (0, 0, 1), applied to p:
//! B = [[I + v vᵀ/(1 + t), −v], [−vᵀ, t]] with c = (v, t).
HyperbolicPoint boost_to_origin(const HyperbolicPoint& c, const HyperbolicPoint& p) {
  const ld vp = c.x * p.x + c.y * p.y, k = vp / (1 + c.t) - p.t;
  HyperbolicPoint q;
  q.x = p.x + c.x * k;
  q.y = p.y + c.y * k;
  q.t = std::sqrt(1 + q.x * q.x + q.y * q.y);  // = c.t p.t − vp, without its cancellation
  return q;
}

//! One chart re-developed: per local face, the hyperboloid points of its corners (corner k at
//! the tail of the k-th halfedge from face_halfedge).
using ChartPoints = std::vector<std::array<HyperbolicPoint, 3>>;

ChartPoints develop_chart(const IntrinsicTriangulation& tri, const ChartAtlas& atlas, int chart_index,
                          const std::vector<double>& len, const std::vector<double>& angle, double& max_mismatch) {
  const AtlasChart& chart = atlas.charts[at(chart_index)];
  const std::size_t n = chart.faces.size();
  ChartPoints p(n);
  std::vector<char> placed(n, 0);
  auto l = [&](int h) -> ld { return len[at(tri.edge(h))]; };
  {  // the anchor: corner 0 at the origin, corner 1 on the positive x axis
    const int h = tri.face_halfedge(chart.faces[0]);
    p[0][1].x = std::sinh(l(h));
    p[0][1].t = std::cosh(l(h));
    p[0][2] = place_third(angle[at(h)], angle[at(tri.next(h))], l(tri.prev(h)), l(tri.next(h)), p[0][0], p[0][1]);
    placed[0] = 1;
  }
  std::deque<std::size_t> queue{0};
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const std::array<int, 3> hs = tri.face_halfedges(chart.faces[i]);
    for (int k = 0; k < 3; ++k) {
      if (!chart.interior_edge[i][at(k)]) continue;
      const int t = tri.twin(hs[at(k)]), g = tri.face(t);
      const int j = atlas.local_face(chart_index, g), kt = tri.face_slot(t);
      // corner kt of g (tail t) is corner k+1 of f, corner kt+1 (head t) is corner k
      const HyperbolicPoint& a = p[i][at((k + 1) % 3)];
      const HyperbolicPoint& b = p[i][at(k)];
      const HyperbolicPoint c = place_third(angle[at(t)], angle[at(tri.next(t))], l(tri.prev(t)), l(tri.next(t)), a, b);
      if (placed[at(j)]) {
        const auto& q = p[at(j)];
        max_mismatch = std::max({max_mismatch, static_cast<double>(hyperbolic_distance(q[at(kt)], a)),
                                 static_cast<double>(hyperbolic_distance(q[at((kt + 1) % 3)], b)),
                                 static_cast<double>(hyperbolic_distance(q[at((kt + 2) % 3)], c))});
        continue;
      }
      p[at(j)][at(kt)] = a;
      p[at(j)][at((kt + 1) % 3)] = b;
      p[at(j)][at((kt + 2) % 3)] = c;
      placed[at(j)] = 1;
      queue.push_back(at(j));
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!placed[i])
      throw InvalidInput("develop_klein_charts_in_own_frames: chart " + std::to_string(chart_index) + " face " +
                         std::to_string(chart.faces[i]) + " is not reached across the chart's interior edges");
  // centre: the Minkowski centre of mass to the origin
  ld sx = 0, sy = 0, st = 0;
  for (const auto& face : p)
    for (const HyperbolicPoint& q : face) {
      sx += q.x;
      sy += q.y;
      st += q.t;
    }
  const ld norm = std::sqrt((st - std::hypot(sx, sy)) * (st + std::hypot(sx, sy)));
  HyperbolicPoint centre;
  centre.x = sx / norm;
  centre.y = sy / norm;
  centre.t = std::sqrt(1 + centre.x * centre.x + centre.y * centre.y);
  for (auto& face : p)
    for (HyperbolicPoint& q : face) q = boost_to_origin(centre, q);
  return p;
}


}  // namespace

KleinChartFrames develop_klein_charts_in_own_frames(const IntrinsicTriangulation& tri,
                                                    const std::vector<double>& edge_lengths,
                                                    const HyperbolicLayout& layout, const ChartAtlas& atlas) {
  const auto t0 = Clock::now();
  const std::string who = "develop_klein_charts_in_own_frames";
  if (atlas.model != MotionModel::projective) throw InvalidInput(who + ": the atlas is not projective");
  if (static_cast<int>(edge_lengths.size()) != tri.n_edges() ||
      static_cast<int>(layout.corner_copy.size()) != tri.n_halfedges() ||
      static_cast<int>(atlas.face_charts.size()) != tri.n_faces())
    throw InvalidInput(who + ": the edge lengths, layout or atlas do not belong to the triangulation");
  const std::vector<double> angle = hyperbolic_corner_angles(tri, edge_lengths, who);
  KleinChartFrames out;
  out.atlas = atlas;
  ChartAtlas& A = out.atlas;

  // Per chart, per local face: corner points on the hyperboloid in the chart's coordinates.
  std::vector<std::vector<std::array<Eigen::Vector3d, 3>>> points(A.charts.size());
  for (std::size_t ci = 0; ci < A.charts.size(); ++ci) {
    AtlasChart& chart = A.charts[ci];
    if (chart.faces.empty()) continue;
    auto& pts = points[ci];
    pts.resize(chart.faces.size());
    if (chart.kind == ChartKind::central) {  // the fundamental domain itself (T = I)
      for (std::size_t i = 0; i < chart.faces.size(); ++i) {
        const std::array<int, 3> hs = tri.face_halfedges(chart.faces[i]);
        for (int k = 0; k < 3; ++k) pts[i][at(k)] = layout.copy_point[at(layout.corner_copy[at(hs[at(k)])])];
      }
      continue;
    }
    const ChartPoints p =
        develop_chart(tri, A, static_cast<int>(ci), edge_lengths, angle, out.stats.max_closure_mismatch);
    ++out.stats.redeveloped_charts;
    for (std::size_t i = 0; i < chart.faces.size(); ++i) {
      const std::array<int, 3> hs = tri.face_halfedges(chart.faces[i]);
      std::array<Eigen::Vector3d, 3> domain;
      for (int k = 0; k < 3; ++k) {
        const HyperbolicPoint& q = p[i][at(k)];
        pts[i][at(k)] = to_double(q);
        chart.corner_uv[i][at(k)] = Eigen::Vector2d(static_cast<double>(q.x / q.t), static_cast<double>(q.y / q.t));
        out.stats.max_chart_radius = std::max(out.stats.max_chart_radius, static_cast<double>(std::acosh(q.t)));
        domain[at(k)] = layout.copy_point[at(layout.corner_copy[at(hs[at(k)])])];
      }
      chart.face_motion[i] = isometry_from_two_points(domain[0], domain[1], pts[i][0], pts[i][1]);
    }
    chart.diameter = chart_bounding_box_diagonal(chart);
  }

  // Transitions, aligned on two corners of the overlap far apart.
  for (AtlasTransition& t : A.transitions) {
    const int a = t.chart_a, b = t.chart_b;
    auto point = [&](int chart, int face, int k) -> const Eigen::Vector3d& {
      return points[at(chart)][at(A.local_face(chart, face))][at(k)];
    };
    const Eigen::Vector3d& pa = point(a, t.faces[0], 0);
    int far_face = t.faces[0], far_k = 1;
    double far = -1;
    for (int f : t.faces)
      for (int k = 0; k < 3; ++k) {
        const double d = hyperbolic_distance(pa, point(a, f, k));
        if (d > far) {
          far = d;
          far_face = f;
          far_k = k;
        }
      }
    t.matrix = normalize_homography(
        isometry_from_two_points(pa, point(a, far_face, far_k), point(b, t.faces[0], 0), point(b, far_face, far_k)));
    t.kind = classify_transition(t.matrix, std::max(A.charts[at(a)].diameter, A.charts[at(b)].diameter));
  }
  out.stats.seconds = seconds_since(t0);
  return out;
}

}  // namespace msp
