#pragma once
//! Closing small holes with a fair triangulated patch, after P. Liepa, "Filling holes in
//! meshes" (Eurographics Symposium on Geometry Processing 2003), as CGAL PMP's
//! triangulate_refine_and_fair_hole does:
//!  1. triangulate: the minimum-weight triangulation of the boundary polygon by dynamic
//!     programming over its chords (Barequet & Sharir 1995), with Liepa's weight: the largest
//!     dihedral angle between adjacent triangles (the surface's faces along the boundary
//!     included) first, the total area second. Chords that are already edges of the mesh are
//!     not allowed (they would make the edge non-manifold).
//!  2. refine: split a patch triangle at its centroid c when, for each corner v,
//!     √2 |c - v| exceeds both σ(c) and σ(v) (Liepa's density rule, α = √2; σ of a boundary
//!     vertex is the mean length of its mesh edges, σ(c) the mean of the corners'), then relax
//!     the patch's interior edges by Delaunay flips (opposite angles summing to more than π);
//!     repeat until nothing splits.
//!  3. fair: the inserted vertices solve the uniform umbrella (membrane) equation Δx = 0 with
//!     the boundary fixed: Liepa's fairing with uniform weights and the first-order operator
//!     (a planar hole gets a planar patch; Liepa's Δ² variant is not implemented).
//! The hole is a boundary loop of a manifold, consistently oriented mesh; the patch takes
//! the loop's orientation. Cost O(n³) in the loop's edges, so at most max_hole_edges.
#include "msp/core/triangle_mesh.h"

#include <cstddef>

namespace msp {

struct HoleFillingOptions {
  static constexpr int max_hole_edges = 2000;
  int max_edges = 0;   //!< close loops with at most this many edges (0: none)
  bool refine = true;
  bool fair = true;
};

struct HoleFillingResult {
  std::size_t holes_filled = 0;
  std::size_t holes_left = 0;       //!< loops longer than max_edges or with no valid triangulation
  std::size_t faces_added = 0;
  std::size_t vertices_added = 0;
  double added_area = 0.0;          //!< model units²
};

//! In place. \throw InvalidInput if max_edges is negative or above max_hole_edges.
HoleFillingResult fill_holes(TriangleMesh& mesh, const HoleFillingOptions& options);

}  // namespace msp
