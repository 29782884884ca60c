#pragma once
//! Tolerances of atlas/ (the io/ ones are in io/tolerances.h), with meaning and unit.
namespace msp::tolerance {

//! |Σ K̄ − 2πχ| above this (radians) makes a target curvature vector invalid.
inline constexpr double gauss_bonnet = 1e-9;

//! An edge is flipped to Delaunay only when cos α + cos β < −this (dimensionless); the slack
//! keeps the flip loop finite when opposite angles sum to π up to rounding (cyclic diamonds).
inline constexpr double delaunay_flip = 1e-12;

}  // namespace msp::tolerance
