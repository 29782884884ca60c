#pragma once
//! The coarse spline domain of a dense scan: the scan decimated by halfedge collapses
//! with OpenMesh's decimater, ordered by Garland–Heckbert error quadrics ("Surface simplification
//! using quadric error metrics", SIGGRAPH 1997; OpenMesh ModQuadricT, face planes weighted by
//! area; a small edge-length term breaks the ties of flat regions), under binary constraints
//! that keep the triangles usable by the discrete conformal flow that follows: no collapse turns
//! a face normal by more than max_normal_deviation_deg (ModNormalFlippingT), none makes the worst
//! aspect ratio of the faces around it worse than max_aspect_ratio (ModAspectRatioT), and boundary
//! vertices move along the boundary only while every scan boundary vertex stays within
//! max_boundary_deviation of the domain's boundary (a bound, where Garland & Heckbert §6.1 add
//! boundary planes as a penalty). The domain's vertices are scan vertices (halfedge collapse, no
//! repositioning), so each carries the index of the scan vertex it is.
//!
//! The topology is kept: the collapse legality test (link condition, OpenMesh is_collapse_ok)
//! preserves it, and the result is checked (Euler characteristic, boundary loops, one component,
//! manifold, consistently oriented) rather than trusted.
//!
//! Not guaranteed: the domain is not an approximation with a bounded Hausdorff distance (the
//! quadric error orders the collapses, it bounds nothing); the target may not be reached when
//! every remaining collapse breaks a constraint (SplineDomain::ok says so).
#include <cstddef>
#include <string>
#include <vector>

#include "msp/core/topology.h"
#include "msp/core/triangle_mesh.h"

namespace msp {

struct DomainOptions {
  //! Stop when the domain has this many vertices (≥ 3, and at least what the topology needs:
  //! see decimate_to_domain).
  int target_vertices = 2000;
  //! Collapse priority = quadric error + length_weight · (edge length)⁴ (dimensionless, ≥ 0): a
  //! tie-break that makes flat regions collapse shortest edge first (where every quadric error is
  //! 0) and is negligible where the surface bends (κ · edge length above ~√length_weight).
  double length_weight = 1e-4;
  //! ModNormalFlippingT: a collapse is illegal if it turns the normal of a face around the removed
  //! vertex by more than this (degrees, in (0, 180]).
  double max_normal_deviation_deg = 60.0;
  //! ModAspectRatioT (binary): a collapse is illegal if the worst aspect ratio (longest edge over
  //! its height; 1.155 for an equilateral triangle) of the faces it changes is above this and worse
  //! than before (> 2/√3).
  double max_aspect_ratio = 5.0;
  //! Boundary collapses (a boundary vertex into its neighbour along the boundary) are illegal if a
  //! scan boundary vertex would end up farther than this from the domain's boundary edge that
  //! replaces it (relative to the scan's bounding-box diagonal; ≥ 0, +inf lifts the constraint).
  //! So every scan boundary vertex is within this of the domain's boundary.
  double max_boundary_deviation = 0.002;
  bool is_valid(std::string* why = nullptr) const;
};

struct DomainStats {
  std::size_t vertices_before = 0, faces_before = 0, vertices_after = 0, faces_after = 0;
  std::size_t collapses = 0;
  //! Largest quadric error of a performed collapse: Σ area · squared distance to the merged face
  //! planes (model units⁴; ModQuadricT's measure). 0 when nothing was collapsed.
  double max_quadric_error = 0;
  double min_angle_deg = 0;     //!< smallest corner angle of the domain
  double max_aspect_ratio = 0;  //!< largest longest-edge / height of a domain face
  double seconds = 0;           //!< wall clock, validation included
};

struct SplineDomain {
  TriangleMesh mesh;               //!< compact (no unused vertex), oriented like the scan
  std::vector<int> scan_vertex;    //!< per domain vertex: the scan vertex it is (same position)
  bool unchanged = false;          //!< the scan had ≤ target_vertices vertices: returned as is
  bool ok = false;                 //!< the target was reached: exactly target_vertices vertices (or unchanged)
  long euler_characteristic = 0;   //!< of the scan and of the domain (checked equal)
  std::size_t boundary_loops = 0;  //!< the same
  std::string message;             //!< why the target was not reached; empty otherwise
  DomainStats stats;
};

//! Fewest vertices of a triangulated surface with this Euler characteristic and number of
//! boundary loops, as used to reject a target: closed surfaces need ⌈(7 + √(49 − 24χ))/2⌉
//! (Heawood's bound, attained for every orientable genus except 2, which needs 10: Jungerman &
//! Ringel 1980); with boundary, 3 per loop (a necessary count only).
int minimum_domain_vertices(long euler_characteristic, std::size_t boundary_loops);

//! A scan checked once against decimate_to_domain's precondition, with what every decimation of
//! it (the spline domain, the linear baseline) and its callers reuse. The scan must outlive it.
struct PreparedScan {
  const TriangleMesh* mesh = nullptr;
  Topology topology;    //!< compute_topology(*mesh)
  double diagonal = 0;  //!< bounding_box_diagonal(*mesh)
};

//! \throw InvalidInput if the scan violates decimate_to_domain's precondition (naming the defects).
PreparedScan prepare_scan(const TriangleMesh& scan);

//! Decimate `scan` to options.target_vertices vertices (see the file comment).
//! \pre scan is a connected, consistently oriented, manifold triangle mesh without degenerate
//!      faces, non-finite coordinates or unused vertices (what core/validate.h calls clean but for
//!      duplicate vertices, which are allowed: they make a seam that counts as boundary).
//! \throw InvalidInput if the options are invalid, the scan violates the precondition (naming the
//!        defects), target_vertices is below minimum_domain_vertices of the scan's topology, or
//!        the result's topology differs from the scan's (naming what changed).
SplineDomain decimate_to_domain(const TriangleMesh& scan, const DomainOptions& options = {});
//! The same on a prepared scan (its check not repeated; stats.seconds then leaves it out).
SplineDomain decimate_to_domain(const PreparedScan& scan, const DomainOptions& options = {});

//! Splits every boundary edge of the domain at its midpoint (its face into two): the boundary
//! gets twice the vertices on the same polygon; the new vertices have scan_vertex −1. A flat
//! metric with all curvature on the boundary has Σ_∂ θ_v = n_∂ π − 2πχ, so a surface of χ < 0
//! needs n_∂ > −2χ boundary vertices before every θ_v can be below 2π (what the DMS scheme
//! needs, spline/dms_space.h); a genus-2 surface with one hexagonal hole has exactly −2χ. Updates the stats'
//! vertex and face counts and min angle. \return the number of edges split.
int split_boundary_edges(SplineDomain& domain);

}  // namespace msp
