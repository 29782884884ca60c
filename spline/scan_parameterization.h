#pragma once
//! Parameterise a scan over its spline domain: every scan vertex gets a domain face and
//! barycentric coordinates, by a projection that is robust where plain closest-point projection
//! is not.
//!
//! 1. Closest point on the domain (TriangleBvh) among the faces that pass the normal test: the
//!    angle between the scan vertex's area-weighted normal and the face normal is below
//!    max_normal_angle_deg. So a point of a thin part is not put on the opposite sheet, which is
//!    nearer than its own for noise above half the thickness. Only faces within
//!    max_distance_factor × the domain's mean edge length count.
//! 2. Neighbourhood consistency: a placed scan vertex whose face is more than max_ring_distance
//!    face rings (faces sharing a vertex) away from the faces of the majority of its placed scan
//!    neighbours is projected again, onto the faces within max_ring_distance rings of those
//!    neighbours' faces only (same tests), using the first pass's faces of the neighbours.
//! 3. A vertex that finds no face is unplaced, with the reason.
//!
//! Degenerate domain faces (a repeated vertex, or degenerate by shape: is_degenerate_triangle in
//! core/validate.h; never because they are small) are never chosen. Faces marked in excluded_face may be chosen; the point is flagged.
//!
//! Not guaranteed: the map from scan to domain need not be injective or continuous (it is a
//! projection); the consistency pass repairs isolated outliers, not a cluster of vertices larger
//! than half of every member's neighbourhood that sits on the wrong part.
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "msp/core/triangle_mesh.h"

namespace msp {

struct ScanProjectionOptions {
  //! Normal test: a face is a candidate for a scan vertex only if the angle between their normals
  //! is below this (degrees, in (0, 180]; 180 turns the test off). Vertices without a normal (no
  //! incident face of positive area) are projected without the test.
  double max_normal_angle_deg = 75.0;
  //! Consistency pass: "far" means more than this many face rings (≥ 0) apart.
  int max_ring_distance = 3;
  //! Only faces within this × the mean edge length of the domain's usable faces count (> 0).
  double max_distance_factor = 2.0;
  bool consistency_pass = true;
  //! Empty, or one entry per domain face: nonzero marks a face to be skipped later (a hole to be
  //! filled). Points may still land on it; ScanPoint::in_excluded_face says so.
  std::vector<char> excluded_face;
  bool is_valid(std::string* why = nullptr) const;
};

enum class ScanPointStatus : unsigned char {
  placed,              //!< by the first pass
  reprojected,         //!< moved by the consistency pass to a face near its neighbours'
  too_far,             //!< unplaced: no usable domain face within the distance limit
  normal_test_failed,  //!< unplaced: faces within the limit exist, none passes the normal test
  inconsistent,        //!< unplaced: far from its neighbours, and nothing near theirs fits
};
const char* to_string(ScanPointStatus status);

struct ScanPoint {
  int face = -1;                                              //!< domain face; −1 when unplaced
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();      //!< of the face's corners (≥ 0, sum 1)
  double distance = std::numeric_limits<double>::infinity();  //!< to the domain point; +inf when unplaced
  bool in_excluded_face = false;
  ScanPointStatus status = ScanPointStatus::too_far;
  bool is_placed() const { return face >= 0; }
};

struct ScanProjectionTimings {  //!< seconds, wall clock
  double setup = 0, first_pass = 0, consistency = 0, total = 0;
};

struct ScanParameterization {
  std::vector<ScanPoint> points;  //!< one per scan vertex
  std::size_t placed = 0, unplaced = 0;
  std::size_t reprojected = 0;  //!< placed by the consistency pass (included in placed)
  std::size_t flagged = 0;      //!< found inconsistent by the consistency pass (reprojected or unplaced)
  std::size_t in_excluded = 0;  //!< placed on an excluded face
  std::size_t too_far = 0, normal_test_failed = 0, inconsistent = 0;  //!< unplaced, by reason
  std::size_t without_normal = 0;        //!< scan vertices projected without the normal test
  std::size_t skipped_domain_faces = 0;  //!< degenerate domain faces (by shape)
  double mean_edge_length = 0;           //!< of the usable domain faces, model units
  double max_distance = 0;               //!< the limit used: factor × mean edge length
  //! Over the placed points, relative to the domain's bounding-box diagonal (0 if none placed).
  double max_relative_distance = 0, rms_relative_distance = 0;
  ScanProjectionTimings timings;
};

//! Project every vertex of `scan` onto `domain` (see the file comment).
//! \pre scan and domain are oriented alike (a domain from decimate_to_domain is).
//! \throw InvalidInput if the options are invalid, excluded_face has neither 0 nor
//!        domain.n_faces() entries, a face of either mesh has an index out of range, a point is
//!        not finite, or the domain has no usable face (naming the element).
ScanParameterization project_scan_onto_domain(const TriangleMesh& scan, const TriangleMesh& domain,
                                              const ScanProjectionOptions& options = {});

}  // namespace msp
