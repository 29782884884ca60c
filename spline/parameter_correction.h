#pragma once
//! Parameter correction: moving each scan point's parameter to its foot point
//! on the current spline, so that the next least-squares fit measures distances rather than
//! parametric offsets (Hoschek 1988, "Intrinsic parametrization for approximation"; the
//! standard point-projection step of Wang–Pottmann–Liu 2006). Gauss–Newton on |s(u) − p|² in
//! the frame of the current face (SplineSpace::uv_corners); a step that leaves the face is
//! traced straight across the domain: at an edge the rest of the step is carried into the
//! neighbour by the rotation that takes the shared edge in one face's frame onto the same edge
//! in the other's (both frames are isometric copies of the metric, so a straight line of the
//! unfolded pair stays straight), and it stops at the boundary of the spline domain. A step is kept only if it brings the
//! spline point closer (halved up to four times otherwise).
#include <Eigen/Core>
#include <vector>

#include "msp/spline/spline_space.h"

namespace msp {

//! A scan point and its parameter in the spline domain.
struct SplineSample {
  int face = -1;  //!< triangulation face (in the spline domain), −1: unplaced
  Eigen::Vector3d barycentric = Eigen::Vector3d::Constant(1.0 / 3);
  Vec3 target = Vec3::Zero();  //!< the scan point
  Vec3 normal = Vec3::Zero();  //!< the scan normal (FitDistance::tangent); may be zero
};

struct ParameterCorrectionOptions {
  int iterations = 4;       //!< Gauss–Newton steps per sample
  int max_face_steps = 32;  //!< edges a single step may cross
  int threads = 1;          //!< samples are corrected independently, in this many slices
};

struct ParameterCorrectionReport {
  int moved = 0;              //!< samples whose parameter changed
  int changed_face = 0;       //!< of which now in another face
  int stopped_at_boundary = 0;  //!< a step ended on the domain boundary
  double mean_distance_before = 0, mean_distance_after = 0;  //!< |s(u) − p|, scan units
  double seconds = 0;
};

//! \pre every sample's face is −1 or in the domain; samples with face −1 are left alone.
ParameterCorrectionReport correct_parameters(const SplineSpace& space, const std::vector<Vec3>& control,
                                             std::vector<SplineSample>& samples,
                                             const ParameterCorrectionOptions& options = {});

//! Trace the straight displacement `delta` (barycentric, summing to 0) from (face, barycentric)
//! across the domain; returns false if it stopped on the domain boundary. Updates both in place.
bool trace_in_domain(const SplineSpace& space, int& face, Eigen::Vector3d& barycentric, Eigen::Vector3d delta,
                     int max_face_steps = 32);

}  // namespace msp
