#pragma once
//! Every tolerance msp uses (io/ and atlas/), in one place, with its meaning and unit.
namespace msp::tolerance {

//! A face is degenerate when its altitude onto its longest edge is at most this times that
//! edge's length (dimensionless: a shape test, never a size test; is_degenerate_triangle in
//! core/validate.h, docs/method/input.md "Degenerate faces"). 1e-12 is far above the rounding of
//! the test itself (a few 1e-16) and far below any triangle a mesher makes on purpose.
inline constexpr double degenerate_face_altitude = 1e-12;

//! |Σ K̄ − 2πχ| above this (radians) makes a target curvature vector invalid.
inline constexpr double gauss_bonnet = 1e-9;

//! An edge is flipped to Delaunay only when cos α + cos β < −this (dimensionless); the slack
//! keeps the flip loop finite when opposite angles sum to π up to rounding (cyclic diamonds).
inline constexpr double delaunay_flip = 1e-12;

}  // namespace msp::tolerance
