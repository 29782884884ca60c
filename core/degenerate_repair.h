#pragma once
//! Removing degenerate faces (core/face_shape.h: collinear or coincident corners) by local
//! operations that keep the surface, after CGAL PMP's remove_almost_degenerate_faces:
//!  - a cap (three distinct corners, one of them on the longest edge's line) is removed by
//!    flipping its longest edge a-b to c-d, d the far corner of the face across a-b: where c is
//!    on the segment a-b the two new faces tile the old neighbour exactly, so no point of the
//!    surface moves (the displacement is the distance of c from a-b). A cap on the boundary
//!    (no face across a-b) is removed; its area is counted as removed.
//!  - a needle (shortest edge at most tolerance::degenerate_face_altitude times the longest) is
//!    removed by collapsing the shortest edge p-q into one end (the boundary end, if one is on
//!    the boundary), when the link condition holds (the common neighbours of p and q are the
//!    far corners of the faces on p-q) and no remaining face turns over; the displacement is
//!    |p - q|.
//! Faces that repeat a vertex index are dropped (they cover no area). Runs on a manifold,
//! consistently oriented mesh; what no operation can remove is counted in `remaining`.
#include "msp/core/triangle_mesh.h"

#include <cstddef>

namespace msp {

struct DegenerateRepairResult {
  std::size_t flips = 0;            //!< caps removed by an edge flip
  std::size_t collapses = 0;        //!< needles removed by an edge collapse
  std::size_t faces_removed = 0;    //!< faces deleted (collapse faces, boundary caps, repeated indices)
  std::size_t remaining = 0;        //!< degenerate faces left (no valid flip or collapse)
  double removed_area = 0.0;        //!< area of the deleted faces, model units²
  double max_displacement = 0.0;    //!< farthest any surface point moved, model units
};

//! In place; vertices may become unreferenced (the caller drops them).
DegenerateRepairResult remove_degenerate_faces(TriangleMesh& mesh);

}  // namespace msp
