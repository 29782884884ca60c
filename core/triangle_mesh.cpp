#include "msp/core/triangle_mesh.h"

#include <limits>

namespace msp {

double bounding_box_diagonal(const TriangleMesh& mesh) { return bounding_box_diagonal(mesh.points); }

double bounding_box_diagonal(const std::vector<Vec3>& points) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  bool any = false;
  for (const Vec3& p : points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    any = true;
  }
  return any ? (hi - lo).norm() : 0.0;
}

}  // namespace msp
