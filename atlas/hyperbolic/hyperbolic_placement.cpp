#include "msp/atlas/hyperbolic/hyperbolic_placement.h"

#include "msp/core/stopwatch.h"
#include <cmath>

#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"
#include "msp/core/errors.h"

namespace msp {

using ld = long double;
using cld = std::complex<ld>;

HyperbolicPoint hyperbolic_point_from_disk(cld z, ld s) {
  HyperbolicPoint p;
  p.x = 2 * z.real() / s;
  p.y = 2 * z.imag() / s;
  p.t = std::sqrt(1 + p.x * p.x + p.y * p.y);
  return p;
}

cld move_to_origin(const HyperbolicPoint& a, const HyperbolicPoint& q) {
  const cld za = a.z(), w = q.z() - za;
  return w / (a.s() - std::conj(za) * w);
}

HyperbolicPoint shoot(const HyperbolicPoint& a, const HyperbolicPoint& b, ld l, ld turn) {
  const cld d = move_to_origin(a, b);
  const cld zeta = std::tanh(l / 2) * (d / std::abs(d)) * std::polar(ld(1), turn);
  const cld za = a.z(), den = ld(1) + std::conj(za) * zeta;
  const ld c = std::cosh(l / 2);
  const ld s = a.s() / (c * c * std::norm(den));  // (1 − |ζ|²)(1 − |a|²)/|1 + ā ζ|², 1 − |ζ|² = 1/cosh²(l/2)
  return hyperbolic_point_from_disk((zeta + za) / den, s);
}

HyperbolicPoint place_third(ld theta_a, ld theta_b, ld l_ac, ld l_bc, const HyperbolicPoint& a,
                            const HyperbolicPoint& b) {
  const HyperbolicPoint ca = shoot(a, b, l_ac, theta_a), cb = shoot(b, a, l_bc, -theta_b);
  HyperbolicPoint c;
  c.x = (ca.x + cb.x) / 2;
  c.y = (ca.y + cb.y) / 2;
  c.t = std::sqrt(1 + c.x * c.x + c.y * c.y);
  return c;
}

bool counterclockwise(const HyperbolicPoint& a, const HyperbolicPoint& b, const HyperbolicPoint& c) {
  return (std::conj(move_to_origin(a, b)) * move_to_origin(a, c)).imag() > 0;
}

ld hyperbolic_distance(const HyperbolicPoint& p, const HyperbolicPoint& q) {
  return hyperbolic_distance_ld(Vector3ld(p.x, p.y, p.t), Vector3ld(q.x, q.y, q.t));
}

std::vector<double> hyperbolic_corner_angles(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                             const std::string& who) {
  auto len = [&](int h) { return edge_lengths[static_cast<std::size_t>(tri.edge(h))]; };
  std::vector<double> corner_angle(static_cast<std::size_t>(tri.n_halfedges()));
  for (int f = 0; f < tri.n_faces(); ++f) {
    const int h0 = tri.face_halfedge(f), h1 = tri.next(h0), h2 = tri.next(h1);
    // Side k opposite corner k: corner tail(h0) is opposite h1, tail(h1) opposite h2, tail(h2) opposite h0.
    const HyperbolicTriangleAngles A = hyperbolic_triangle_angles(len(h1), len(h2), len(h0));
    if (!A.valid)
      throw InvalidInput(who + ": face " + std::to_string(f) + " violates the triangle inequality (lengths " +
                         format_g(len(h0)) + ", " + format_g(len(h1)) + ", " + format_g(len(h2)) + ")");
    corner_angle[static_cast<std::size_t>(h0)] = A.angle[0];
    corner_angle[static_cast<std::size_t>(h1)] = A.angle[1];
    corner_angle[static_cast<std::size_t>(h2)] = A.angle[2];
  }
  return corner_angle;
}

}  // namespace msp
