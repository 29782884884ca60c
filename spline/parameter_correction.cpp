#include "msp/spline/parameter_correction.h"

#include <algorithm>
#include <cmath>

#include "msp/core/parallel_slices.h"
#include "msp/core/stopwatch.h"

namespace msp {

bool trace_in_domain(const SplineSpace& space, int& face, Eigen::Vector3d& b, Eigen::Vector3d delta,
                     int max_face_steps) {
  const IntrinsicTriangulation& tri = space.triangulation();
  for (int step = 0; step <= max_face_steps; ++step) {
    // First barycentric coordinate to reach zero along b + t·delta.
    double t_exit = 1;
    int corner = -1;
    for (int a = 0; a < 3; ++a)
      if (delta[a] < 0 && b[a] + t_exit * delta[a] < 0) {
        t_exit = b[a] / -delta[a];
        corner = a;
      }
    if (corner < 0) {
      b += delta;
      b = b.cwiseMax(0.0);
      b /= b.sum();
      return true;
    }
    b += t_exit * delta;
    b[corner] = 0;
    b = b.cwiseMax(0.0);
    b /= b.sum();
    // The side opposite `corner` runs from corner+1 to corner+2: halfedge hs[corner+1].
    const std::array<int, 3> hs = tri.face_halfedges(face);
    const int h = hs[(corner + 1) % 3], twin = tri.twin(h);
    if (twin < 0 || !space.in_domain(tri.face(twin))) return false;
    const int g = tri.face(twin);
    // The rest of the displacement as a vector of f's frame, rotated into g's frame by the
    // rotation taking the shared edge tail(h) → head(h) of f's frame onto g's.
    const Eigen::Vector3d rest = (1 - t_exit) * delta;
    const std::array<Eigen::Vector2d, 3> pf = space.uv_corners(face);
    const std::array<Eigen::Vector2d, 3> pg = space.uv_corners(g);
    const Eigen::Vector2d d = rest[0] * pf[0] + rest[1] * pf[1] + rest[2] * pf[2];
    const std::array<int, 3> hg = tri.face_halfedges(g);
    const int j = static_cast<int>(std::find(hg.begin(), hg.end(), twin) - hg.begin());
    const Eigen::Vector2d ef = pf[(corner + 2) % 3] - pf[(corner + 1) % 3];  // tail(h) → head(h) in f
    const Eigen::Vector2d eg = pg[j] - pg[(j + 1) % 3];                       // the same edge in g
    const double angle = std::atan2(eg.y(), eg.x()) - std::atan2(ef.y(), ef.x());
    const Eigen::Vector2d dg(std::cos(angle) * d.x() - std::sin(angle) * d.y(),
                             std::sin(angle) * d.x() + std::cos(angle) * d.y());
    Eigen::Vector3d bg = Eigen::Vector3d::Zero();
    bg[j] = b[(corner + 2) % 3];        // tail(twin) = head(h)
    bg[(j + 1) % 3] = b[(corner + 1) % 3];  // head(twin) = tail(h)
    face = g;
    b = bg;
    delta = barycentric_gradients(pg) * dg;
  }
  return true;
}

namespace {

//! Gauss–Newton on |s(u) − p|² from the sample's parameter, each step traced across faces and
//! halved until it decreases the distance (at most 5 halvings); returns the final distance and
//! sets `before` to the first.
double foot_point(const SplineSpace& space, const std::vector<Vec3>& control, const ParameterCorrectionOptions& options,
                  SplineSample& s, bool& boundary, double& before) {
  SplinePoint p = space.evaluate(control, s.face, s.barycentric);
  double dist = (p.position - s.target).norm();
  before = dist;
  for (int it = 0; it < options.iterations; ++it) {
    Eigen::Matrix<double, 3, 2> j;
    j << p.du, p.dv;
    const Eigen::Matrix2d jtj = j.transpose() * j;
    if (!(std::abs(jtj.determinant()) > 0)) break;
    const Eigen::Vector2d step = jtj.ldlt().solve(j.transpose() * (s.target - p.position));
    const Eigen::Vector3d delta = barycentric_gradients(space.uv_corners(s.face)) * step;
    bool improved = false;
    for (double scale = 1; scale > 1.0 / 32; scale /= 2) {
      int f = s.face;
      Eigen::Vector3d b = s.barycentric;
      const bool inside = trace_in_domain(space, f, b, scale * delta, options.max_face_steps);
      const SplinePoint q = space.evaluate(control, f, b);
      const double d = (q.position - s.target).norm();
      if (d < dist) {
        s.face = f, s.barycentric = b, p = q, dist = d;
        boundary = !inside;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  return dist;
}

}  // namespace

ParameterCorrectionReport correct_parameters(const SplineSpace& space, const std::vector<Vec3>& control,
                                             std::vector<SplineSample>& samples,
                                             const ParameterCorrectionOptions& options) {
  const auto start = Clock::now();
  // Every sample on its own, so slices of them in parallel; the reports summed in slice order.
  std::vector<ParameterCorrectionReport> part(static_cast<std::size_t>(slice_count(samples.size(), options.threads, 2048)));
  std::vector<int> counted(part.size(), 0);
  parallel_slices(samples.size(), options.threads, 2048, [&](int slice, std::size_t begin, std::size_t end) {
    ParameterCorrectionReport& r = part[static_cast<std::size_t>(slice)];
    for (std::size_t k = begin; k < end; ++k) {
      SplineSample& s = samples[k];
      if (s.face < 0) continue;
      const int face0 = s.face;
      const Eigen::Vector3d b0 = s.barycentric;
      bool boundary = false;
      double before = 0;
      const double after = foot_point(space, control, options, s, boundary, before);
      r.mean_distance_before += before;
      r.mean_distance_after += after;
      ++counted[static_cast<std::size_t>(slice)];
      if (s.face != face0 || (s.barycentric - b0).norm() > 0) ++r.moved;
      if (s.face != face0) ++r.changed_face;
      if (boundary) ++r.stopped_at_boundary;
    }
  });
  ParameterCorrectionReport r;
  int total = 0;
  for (std::size_t t = 0; t < part.size(); ++t) {
    r.moved += part[t].moved;
    r.changed_face += part[t].changed_face;
    r.stopped_at_boundary += part[t].stopped_at_boundary;
    r.mean_distance_before += part[t].mean_distance_before;
    r.mean_distance_after += part[t].mean_distance_after;
    total += counted[t];
  }
  if (total > 0) {
    r.mean_distance_before /= total;
    r.mean_distance_after /= total;
  }
  r.seconds = seconds_since(start);
  return r;
}

}  // namespace msp
