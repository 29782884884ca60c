#include "msp/atlas/hyperbolic/hyperbolic_layout.h"

#include "msp/core/stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>

#include "msp/atlas/topology/cut_disk_development.h"
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/hyperbolic_placement.h"
#include "msp/core/errors.h"

namespace msp {
namespace {

using ld = long double;
using HPoint = HyperbolicPoint;

ld distance(const HPoint& p, const HPoint& q) { return hyperbolic_distance(p, q); }

//! \throw InvalidInput as layout_hyperbolic_disk documents.
void check_layout_input(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                        const std::vector<char>& is_cut_edge, const HyperbolicLayoutOptions& options,
                        const std::string& who) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(who + ": invalid options: " + why);
  if (static_cast<int>(is_cut_edge.size()) != tri.n_edges())
    throw InvalidInput(who + ": is_cut_edge has " + std::to_string(is_cut_edge.size()) + " entries, the triangulation has " +
                       std::to_string(tri.n_edges()) + " edges");
  if (static_cast<int>(edge_lengths.size()) != tri.n_edges())
    throw InvalidInput(who + ": edge_lengths has " + std::to_string(edge_lengths.size()) +
                       " entries, the triangulation has " + std::to_string(tri.n_edges()) + " edges");
  if (tri.n_faces() == 0) throw InvalidInput(who + ": the triangulation has no faces");
  if (options.root_face >= tri.n_faces())
    throw InvalidInput(who + ": root_face " + std::to_string(options.root_face) + " is not a face (" +
                       std::to_string(tri.n_faces()) + " faces)");
  for (int e = 0; e < tri.n_edges(); ++e)
    if (!(edge_lengths[static_cast<std::size_t>(e)] > 0) || !std::isfinite(edge_lengths[static_cast<std::size_t>(e)]))
      throw InvalidInput(who + ": edge " + std::to_string(e) + " has length " +
                         format_g(edge_lengths[static_cast<std::size_t>(e)]) + " (must be positive and finite)");
}

//! Places every copy by gluing the faces in `order` (R.corner_copy set); fills R.parent_halfedge,
//! R.face_order and R.max_closure_mismatch, and returns the copies' points.
std::vector<HPoint> glue_faces(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                               const std::vector<double>& corner_angle, const std::vector<GluingStep>& order,
                               HyperbolicLayout& R) {
  auto len = [&](int h) { return edge_lengths[static_cast<std::size_t>(tri.edge(h))]; };
  auto copy_of = [&](int h) { return R.corner_copy[static_cast<std::size_t>(h)]; };
  auto angle = [&](int h) -> ld { return corner_angle[static_cast<std::size_t>(h)]; };
  const std::size_t n_copies = R.copy_vertex.size(), nf = static_cast<std::size_t>(tri.n_faces());
  std::vector<HPoint> x(n_copies);
  std::vector<char> placed(n_copies, 0);
  R.parent_halfedge.assign(nf, -1);
  R.face_order.reserve(nf);
  ld max_mismatch = 0;
  for (const GluingStep& step : order) {
    int h = step.halfedge;
    if (h < 0) {  // the root: tail at the origin, head on the positive real axis (§4.2.2)
      h = tri.face_halfedge(step.face);
      const ld l = len(h);
      HPoint& b = x[static_cast<std::size_t>(copy_of(tri.next(h)))];
      b.x = std::sinh(l);
      b.y = 0;
      b.t = std::cosh(l);
      placed[static_cast<std::size_t>(copy_of(h))] = placed[static_cast<std::size_t>(copy_of(tri.next(h)))] = 1;
    }
    const int ca = copy_of(h), cb = copy_of(tri.next(h)), cc = copy_of(tri.prev(h));
    const HPoint c = place_third(angle(h), angle(tri.next(h)), len(tri.prev(h)), len(tri.next(h)),
                                 x[static_cast<std::size_t>(ca)], x[static_cast<std::size_t>(cb)]);
    if (placed[static_cast<std::size_t>(cc)]) {
      max_mismatch = std::max(max_mismatch, distance(c, x[static_cast<std::size_t>(cc)]));
    } else {
      x[static_cast<std::size_t>(cc)] = c;
      placed[static_cast<std::size_t>(cc)] = 1;
    }
    if (step.halfedge >= 0) R.parent_halfedge[static_cast<std::size_t>(step.face)] = h;
    R.face_order.push_back(step.face);
  }
  R.max_closure_mismatch = static_cast<double>(max_mismatch);
  return x;
}

//! Edge errors, flipped faces, the copies in the three models and their reach towards the
//! circle at infinity.
void measure_and_export(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                        const std::vector<HPoint>& x, HyperbolicLayout& R) {
  auto len = [&](int h) { return edge_lengths[static_cast<std::size_t>(tri.edge(h))]; };
  auto point = [&](int h) -> const HPoint& { return x[static_cast<std::size_t>(R.corner_copy[static_cast<std::size_t>(h)])]; };
  for (int h = 0; h < tri.n_halfedges(); ++h) {
    const ld d = distance(point(tri.next(h)), point(h));
    R.max_relative_edge_error = std::max(R.max_relative_edge_error, static_cast<double>(std::abs(d / len(h) - 1)));
  }
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h = tri.face_halfedge(f);
    if (!counterclockwise(point(h), point(tri.next(h)), point(tri.prev(h)))) ++R.flipped_triangles;
  }
  const std::size_t n_copies = x.size();
  R.copy_point.resize(n_copies);
  R.copy_poincare.resize(n_copies);
  R.copy_klein.resize(n_copies);
  for (std::size_t c = 0; c < n_copies; ++c) {
    const HPoint& p = x[c];
    const Eigen::Vector3d q(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.t));
    R.copy_point[c] = q;
    R.copy_poincare[c] = hyperboloid_to_poincare(q);
    R.copy_klein[c] = hyperboloid_to_klein(q);
    R.max_distance_from_origin = std::max(R.max_distance_from_origin, static_cast<double>(std::acosh(p.t)));
    // 1 − |z| = (1 + t − |xy|)/(1 + t) with t − |xy| = 1/(t + |xy|).
    const ld r = std::hypot(p.x, p.y);
    R.min_one_minus_radius = std::min(R.min_one_minus_radius, static_cast<double>((1 + 1 / (p.t + r)) / (1 + p.t)));
  }
}

}  // namespace

bool HyperbolicLayoutOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (root_face < -1) return fail("root_face must be -1 or a face index");
  if (!(edge_tolerance >= 0.0) || !std::isfinite(edge_tolerance)) return fail("edge_tolerance must be >= 0 and finite");
  return true;
}

HyperbolicLayout layout_hyperbolic_disk(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                        const std::vector<char>& is_cut_edge, const HyperbolicLayoutOptions& options) {
  const auto t_total = Clock::now();
  const std::string who = "layout_hyperbolic_disk";
  check_layout_input(tri, edge_lengths, is_cut_edge, options, who);
  const std::vector<double> corner_angle = hyperbolic_corner_angles(tri, edge_lengths, who);

  HyperbolicLayout R;
  auto t = Clock::now();
  CutDiskSlices slices = slice_cut_surface(tri, is_cut_edge);
  R.corner_copy = std::move(slices.corner_copy);
  R.copy_vertex = std::move(slices.copy_vertex);
  R.euler_characteristic = slices.euler_characteristic;
  R.is_disk = R.euler_characteristic == 1;
  R.timings.slice = seconds_since(t);

  t = Clock::now();
  R.root_face = options.root_face >= 0 ? options.root_face : face_farthest_from_cut(tri, is_cut_edge);
  const std::vector<GluingStep> order = gluing_order(tri, is_cut_edge, edge_lengths, R.root_face, who);
  R.timings.order = seconds_since(t);

  t = Clock::now();
  const std::vector<HPoint> x = glue_faces(tri, edge_lengths, corner_angle, order, R);
  R.timings.glue = seconds_since(t);

  t = Clock::now();
  measure_and_export(tri, edge_lengths, x, R);
  R.ok = R.flipped_triangles == 0 && R.max_relative_edge_error <= options.edge_tolerance;
  if (!R.ok)
    R.message = std::to_string(R.flipped_triangles) + " flipped triangles, max relative edge error " +
                format_g(R.max_relative_edge_error) + " (tolerance " + format_g(options.edge_tolerance) + ")";
  if (!R.is_disk)
    R.message += (R.message.empty() ? "" : "; ") + std::string("the sliced surface is not a disk (Euler characteristic ") +
                 std::to_string(R.euler_characteristic) + ")";
  R.timings.measure = seconds_since(t);
  R.timings.total = seconds_since(t_total);
  return R;
}

}  // namespace msp
