#include "msp/spline/star_frames.h"

#include <algorithm>
#include <cmath>

#include "msp/core/errors.h"

namespace msp {

using Vec2 = Eigen::Vector2d;

Vec2 triangle_apex(double l, double da, double db, double sign) {
  const double x = (l * l + da * da - db * db) / (2 * l);
  return {x, sign * std::sqrt(std::max(0.0, da * da - x * x))};
}

std::vector<std::array<Vec2, 3>> face_frames(const IntrinsicTriangulation& tri) {
  std::vector<std::array<Vec2, 3>> frame(static_cast<std::size_t>(tri.n_faces()));
  for (int f = 0; f < tri.n_faces(); ++f) {
    const std::array<int, 3> hs = tri.face_halfedges(f);
    const double l0 = tri.length(tri.edge(hs[0])), l1 = tri.length(tri.edge(hs[1])), l2 = tri.length(tri.edge(hs[2]));
    frame[static_cast<std::size_t>(f)] = {Vec2(0, 0), Vec2(l0, 0), triangle_apex(l0, l2, l1)};
  }
  return frame;
}

StarFrames develop_stars(const IntrinsicTriangulation& tri, const std::vector<char>& in_domain,
                         const std::vector<std::array<Vec2, 3>>& face_frame, const std::vector<std::vector<int>>& out,
                         const std::string& who, const std::function<void(int, bool, double)>& check) {
  const int nv = tri.n_vertices();
  StarFrames s;
  s.motion.assign(static_cast<std::size_t>(tri.n_halfedges()), StarMotion{});
  s.boundary.assign(static_cast<std::size_t>(nv), 0);
  s.fan_angle.assign(static_cast<std::size_t>(nv), 0.0);
  auto usable = [&](int h) { return h >= 0 && in_domain[static_cast<std::size_t>(tri.face(h))]; };
  for (int v = 0; v < nv; ++v) {
    int total = 0, h0 = -1;
    for (int h : out[static_cast<std::size_t>(v)])
      if (usable(h)) ++total, h0 = h;
    if (total == 0) continue;
    // Counter-clockwise around v: h → twin(prev(h)); clockwise: h → next(twin(h)).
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
      const std::array<Vec2, 3>& p = face_frame[static_cast<std::size_t>(tri.face(h))];
      const Vec2 e1 = p[(c + 1) % 3] - p[c], e2 = p[(c + 2) % 3] - p[c];
      const double rot = phi - std::atan2(e1.y(), e1.x());
      StarMotion& m = s.motion[static_cast<std::size_t>(h)];
      m.rotation << std::cos(rot), -std::sin(rot), std::sin(rot), std::cos(rot);
      m.translation = -(m.rotation * p[c]);
      m.valid = true;
      ++reached;
      phi += std::atan2(e1.x() * e2.y() - e1.y() * e2.x(), e1.dot(e2));  // corner angle at v
      const int t = tri.twin(tri.prev(h));
      if (t == first) closed = true;
      if (t < 0 || t == first) break;
      h = t;
    }
    if (reached != total)
      throw InvalidInput(who + ": vertex " + std::to_string(v) + ": its domain faces form more than one fan (" +
                         std::to_string(reached) + " of " + std::to_string(total) + " reached going around it)");
    s.boundary[static_cast<std::size_t>(v)] = closed ? 0 : 1;
    s.fan_angle[static_cast<std::size_t>(v)] = phi;
    if (check) check(v, closed, phi);
  }
  return s;
}

}  // namespace msp
