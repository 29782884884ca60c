#include "msp/atlas/flat/fundamental_polygon.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "msp/core/errors.h"

namespace msp {
namespace {

using Complex = std::complex<double>;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

//! A rigid motion z ↦ a z + b of the plane, |a| = 1.
struct Motion {
  Complex a = 1, b = 0;
  Complex operator()(Complex z) const { return a * z + b; }
};
Motion compose(const Motion& m, const Motion& t) { return {m.a * t.a, m.a * t.b + m.b}; }  // m ∘ t

//! The rigid motion carrying segment p0 p1 onto q0 q1 (of equal length up to the metric's
//! accuracy): the rotation between the directions, the translation matching the midpoints.
Motion glue(Complex p0, Complex p1, Complex q0, Complex q1) {
  const Complex d = (q1 - q0) / (p1 - p0);
  const Complex a = d / std::abs(d);
  return {a, (q0 + q1) / 2.0 - a * (p0 + p1) / 2.0};
}

//! Develops edge paths of the triangulation into the universal cover of the flat surface, starting
//! from a corner of the layout. State: the current vertex as an outgoing halfedge `corner` (its
//! tail, in face(corner)), and the motion that places face(corner)'s layout copy in the picture.
class PathDeveloper {
 public:
  PathDeveloper(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge, const PlanarLayout& layout)
      : tri_(tri), is_cut_(is_cut_edge), layout_(layout) {}

  //! The developed position of the end of `path` (sides, see side_tail), started at corner h
  //! (tail(h) in face(h)) with the identity motion. \pre side_tail(path[0]) == tail(h).
  Complex develop(int h, const std::vector<int>& path) {
    corner_ = h;
    motion_ = Motion{};
    for (int s : path) {
      turn_to(s >= 0 ? s : tri_.next(~s));
      corner_ = s >= 0 ? tri_.next(s) : ~s;
    }
    return motion_(uv(corner_));
  }

 private:
  Complex uv(int h) const { return {layout_.corner_uv[at(h)].x(), layout_.corner_uv[at(h)].y()}; }
  bool is_cut(int e) const { return is_cut_[at(e)] != 0; }

  //! One face counterclockwise around the current vertex; false at the boundary.
  bool step_ccw() {
    const int p = tri_.prev(corner_), t = tri_.twin(p);
    if (t < 0) return false;
    if (is_cut(tri_.edge(p))) motion_ = compose(motion_, glue(uv(t), uv(tri_.next(t)), uv(corner_), uv(p)));
    corner_ = t;
    return true;
  }
  //! One face clockwise; false at the boundary.
  bool step_cw() {
    const int t = tri_.twin(corner_);
    if (t < 0) return false;
    const int n = tri_.next(t);
    if (is_cut(tri_.edge(corner_))) motion_ = compose(motion_, glue(uv(n), uv(t), uv(corner_), uv(tri_.next(corner_))));
    corner_ = n;
    return true;
  }
  //! Turn around the current vertex until the corner is `target` (an outgoing halfedge of it):
  //! counterclockwise, or clockwise where the boundary is in the way. At an interior vertex the
  //! two ways differ by the vertex's holonomy, trivial for the metrics this is used on.
  void turn_to(int target) {
    const int start = corner_;
    const Motion start_motion = motion_;
    const int limit = tri_.n_halfedges();
    for (int i = 0; i <= limit && corner_ != target; ++i)
      if (!step_ccw() || corner_ == start) break;
    if (corner_ == target) return;
    corner_ = start;
    motion_ = start_motion;
    for (int i = 0; i <= limit && corner_ != target; ++i)
      if (!step_cw() || corner_ == start) break;
    if (corner_ != target)
      throw InvalidInput("fundamental_polygon: halfedge " + std::to_string(target) + " is not around vertex " +
                         std::to_string(tri_.tail(start)));
  }

  const IntrinsicTriangulation& tri_;
  const std::vector<char>& is_cut_;
  const PlanarLayout& layout_;
  int corner_ = -1;
  Motion motion_;
};

double wrap_angle(double a) {  // into [0, 2π)
  constexpr double two_pi = 2 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  return a < 0 ? a + two_pi : a;
}

}  // namespace

FundamentalPolygon fundamental_polygon(const IntrinsicTriangulation& tri, const CutGraph& cut,
                                       const PlanarLayout& layout) {
  if (layout.corner_uv.size() != at(tri.n_halfedges()) || cut.is_cut_edge.size() != at(tri.n_edges()) ||
      cut.loop_closing_side.size() != cut.loops.size())
    throw InvalidInput("fundamental_polygon: the cut graph or the layout does not match the triangulation");
  const CutSurface surface = cut_open(tri, cut.is_cut_edge);
  if (!surface.is_disk) throw InvalidInput("fundamental_polygon: the cut graph does not cut the surface into a disk");

  // Per loop: the tree paths from the closing side's tail and head back to the base.
  const int n_loops = static_cast<int>(cut.loops.size());
  std::vector<std::vector<int>> from_tail(at(n_loops)), from_head(at(n_loops));
  std::vector<int> letter_of_edge(at(tri.n_edges()), 0);
  for (int k = 0; k < n_loops; ++k) {
    const std::vector<int>& sides = cut.loops[at(k)];
    const auto c = std::find(sides.begin(), sides.end(), cut.loop_closing_side[at(k)]);
    if (c == sides.end())
      throw InvalidInput("fundamental_polygon: loop " + std::to_string(k) + " misses its closing side");
    for (auto it = c; it != sides.begin();) from_tail[at(k)].push_back(reverse_side(tri, *--it));
    from_head[at(k)].assign(c + 1, sides.end());
    letter_of_edge[at(side_edge(tri, *c))] = k + 1;
  }

  const double diameter = layout.diameter > 0 ? layout.diameter : 1.0;
  PathDeveloper developer(tri, cut.is_cut_edge, layout);
  FundamentalPolygon out;
  for (int h : surface.boundary[0]) {
    const int l = letter_of_edge[at(tri.edge(h))];
    if (l == 0) continue;  // a tree side: contracted into a corner
    const int k = l - 1;
    const bool along = h == cut.loop_closing_side[at(k)];  // h runs the way loop k does
    PolygonSide side;
    side.letter = along ? l : -l;
    side.start = developer.develop(h, along ? from_tail[at(k)] : from_head[at(k)]);
    side.end = developer.develop(tri.next(h), along ? from_head[at(k)] : from_tail[at(k)]);
    side.length = std::abs(side.end - side.start);
    side.angle = std::arg(side.end - side.start);
    out.sides.push_back(side);
  }

  const std::size_t n = out.sides.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PolygonSide& in = out.sides[(i + n - 1) % n];
    const PolygonSide& here = out.sides[i];
    out.closure_residual = std::max(out.closure_residual, std::abs(in.end - here.start) / diameter);
    out.corner_angles.push_back(wrap_angle(std::arg(-(in.end - in.start) / (here.end - here.start))));
    out.angle_sum += out.corner_angles.back();
  }
  for (const PolygonSide& a : out.sides)
    for (const PolygonSide& b : out.sides)
      if (a.letter > 0 && b.letter == -a.letter) {
        const double longer = std::max(a.length, b.length);
        if (longer > 0)
          out.pair_length_mismatch = std::max(out.pair_length_mismatch, std::abs(a.length - b.length) / longer);
      }
  return out;
}

}  // namespace msp
