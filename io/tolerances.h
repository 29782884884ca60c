#pragma once
//! Every tolerance msp uses, in one place, with its meaning and unit.
namespace msp::tolerance {

//! A face is degenerate when its area is at most this times the squared bounding-box
//! diagonal (scale-free; the same rule as the shared mesh manifest's checker).
inline constexpr double degenerate_face_area = 1e-12;

}  // namespace msp::tolerance
