#pragma once
//! Every tolerance msp uses (io/ and atlas/), in one place, with its meaning and unit.
namespace msp::tolerance {

//! A face is degenerate when its area is at most this times the squared bounding-box
//! diagonal (scale-free; the same rule as the shared mesh manifest's checker).
inline constexpr double degenerate_face_area = 1e-12;

//! Shape rule of repair (core/face_shape.h): a face is degenerate when its smallest altitude is
//! at most this times its longest edge (dimensionless; size plays no part). A degenerate face
//! whose shortest edge is at most this times its longest is a needle, otherwise a cap.
inline constexpr double degenerate_altitude = 1e-10;

//! |Σ K̄ − 2πχ| above this (radians) makes a target curvature vector invalid.
inline constexpr double gauss_bonnet = 1e-9;

//! An edge is flipped to Delaunay only when cos α + cos β < −this (dimensionless); the slack
//! keeps the flip loop finite when opposite angles sum to π up to rounding (cyclic diamonds).
inline constexpr double delaunay_flip = 1e-12;

}  // namespace msp::tolerance
