#pragma once
//! Making a triangle set manifold without removing a face or moving a point: each vertex is
//! split into one vertex per face fan (CGAL PMP's duplicate_non_manifold_vertices), and each
//! edge with more than two faces keeps one pair of faces joined while the other faces get
//! their own copy of the edge (the vertex split then separates them).
//!
//! Pair rule on an edge with k > 2 faces: among all pairs, the one that (1) is consistently
//! oriented (the two faces traverse the edge in opposite directions), then (2) makes the
//! smallest dihedral turn (its two wings, the faces' third corners seen perpendicular to the
//! edge, are closest to opposite: a flat continuation beats a fold), then (3) has the lowest
//! face indices. Where a detached face is still joined to the kept pair around both edge
//! ends (its fan reaches the edge twice), the vertex split cannot separate it: such a face is
//! detached alone (fresh copies of its corners on the edge), leaving it joined to nothing
//! across those corners; `faces_isolated` counts them.
#include "msp/core/triangle_mesh.h"

#include <cstddef>

namespace msp {

struct FanSplitResult {
  std::size_t vertices_split = 0;  //!< vertices that had several fans
  std::size_t vertices_added = 0;  //!< new vertices (one per extra fan), appended to points
};

struct EdgeDetachResult {
  std::size_t edges_resolved = 0;   //!< edges that had more than two faces
  std::size_t faces_detached = 0;   //!< faces given their own copy of such an edge
  std::size_t faces_isolated = 0;   //!< of those, faces detached alone at their edge corners
  std::size_t vertices_added = 0;   //!< new vertices of the detachment and the split after it
};

//! Split every vertex whose faces form several fans (corners joined across shared edges, all
//! the faces of a non-manifold edge counted as joined, as core/topology.h does). In place.
FanSplitResult split_non_manifold_vertices(TriangleMesh& mesh);

//! Resolve every edge with more than two faces by the pair rule above, then split vertices
//! into fans. In place; afterwards no edge has more than two faces.
EdgeDetachResult detach_non_manifold_edges(TriangleMesh& mesh);

}  // namespace msp
