#pragma once
//! Long-double placement primitives shared by the developments of a hyperbolic metric into H²
//! (the fundamental domain, atlas/hyperbolic/hyperbolic_layout.h, and the projective atlas's charts in their
//! own frames, atlas/hyperbolic/klein_chart_frames.h). A point is kept on the hyperboloid (x, y, t),
//! t = sqrt(1 + x² + y²), and read in the Poincaré disk as z = (x + i y)/(1 + t) with
//! 1 − |z|² = 2/(1 + t) carried exactly (no cancellation near the circle at infinity).
//! A third vertex is placed from the corner angles of the hyperbolic cosine law
//! (atlas/hyperbolic/hyperbolic_triangle.h): with τ_a(z) = (z − a)/(1 − ā z) moving a to the origin,
//!   c = τ_a⁻¹( tanh(ℓ_ac/2) · e^{iθ_a} · τ_a(b)/|τ_a(b)| ),
//! using 1 − |τ⁻¹(ζ)|² = (1 − |ζ|²)(1 − |a|²)/|1 + ā ζ|², so that each placement adds ε_ld e^r
//! at distance r from the origin (ε_ld ≈ 1.1e-19).
#include <complex>
#include <string>
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

struct HyperbolicPoint {
  long double x = 0, y = 0, t = 1;
  std::complex<long double> z() const { return std::complex<long double>(x, y) / (1 + t); }  //!< Poincaré
  long double s() const { return 2 / (1 + t); }  //!< 1 − |z|², without cancellation
};

//! The hyperboloid point of the disk point z with 1 − |z|² = s given (exactly) separately.
HyperbolicPoint hyperbolic_point_from_disk(std::complex<long double> z, long double s);

//! τ_a(q) = (q − a)/(1 − ā q) in the Poincaré disk, formed as w/((1 − |a|²) − ā w), w = q − a.
std::complex<long double> move_to_origin(const HyperbolicPoint& a, const HyperbolicPoint& q);

//! The point at distance l from a in the direction that makes the angle `turn`
//! (counterclockwise) with the direction from a to b.
HyperbolicPoint shoot(const HyperbolicPoint& a, const HyperbolicPoint& b, long double l, long double turn);

//! Third vertex c of a counterclockwise triangle a, b, c with corner angles θ_a, θ_b and sides
//! ℓ_ac, ℓ_bc: the mean of the placement from a (θ_a left of a → b) and from b (θ_b right of b → a).
HyperbolicPoint place_third(long double theta_a, long double theta_b, long double l_ac, long double l_bc,
                            const HyperbolicPoint& a, const HyperbolicPoint& b);

//! Seen from a moved to the origin, c lies strictly left of the ray to b.
bool counterclockwise(const HyperbolicPoint& a, const HyperbolicPoint& b, const HyperbolicPoint& c);

long double hyperbolic_distance(const HyperbolicPoint& p, const HyperbolicPoint& q);

//! Per halfedge h, the corner angle at tail(h) inside face(h) of the hyperbolic triangles with
//! the given per-edge lengths. \throw InvalidInput (prefixed with who) naming the first face
//! that violates the triangle inequality.
std::vector<double> hyperbolic_corner_angles(const IntrinsicTriangulation& tri, const std::vector<double>& edge_lengths,
                                             const std::string& who);

}  // namespace msp
