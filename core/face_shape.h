#pragma once
//! The shape of one triangle, scale-free: degenerate means collinear or coincident corners,
//! never small. Used by repair (core/degenerate_repair.h) to decide what to flip or collapse.
#include "msp/core/triangle_mesh.h"
#include "msp/core/validate.h"

#include <algorithm>

namespace msp {

//! Smallest altitude over longest edge (0 for collinear corners, √3/2 for an equilateral face);
//! 0 if all corners coincide. Scale-free: a triangle 1e-9 across has the ratio of its shape.
inline double face_altitude_ratio(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  if (!(longest > 0.0)) return 0.0;
  return (b - a).cross(c - a).norm() / longest;  // 2 area / longest² = altitude / longest
}

//! Collinear or coincident corners: validation's rule (is_degenerate_triangle, core/validate.h),
//! so that repair removes exactly the faces validation refuses.
inline bool face_is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c) { return is_degenerate_triangle(a, b, c); }

}  // namespace msp
