#pragma once
//! Boundary loops of an intrinsic triangulation as sequences of boundary sides (halfedges
//! without a twin). Boundary edges are never flipped, so these loops are the same on the
//! input and on every flipped triangulation of it.
#include "msp/atlas/mesh/intrinsic_triangulation.h"

#include <vector>

namespace msp {

struct BoundaryLoopSides {
  std::vector<int> halfedges;  //!< consecutive boundary sides; tail(h[k+1]) == head(h[k])
  std::vector<int> vertices;   //!< tail of each side
};

//! All boundary loops, each starting at its side of smallest halfedge id; loops are ordered
//! by that id.
std::vector<BoundaryLoopSides> boundary_loops(const IntrinsicTriangulation& tri);

//! Sum of the current lengths of a loop's sides.
double loop_length(const IntrinsicTriangulation& tri, const BoundaryLoopSides& loop);

}  // namespace msp
