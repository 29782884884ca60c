#pragma once
//! The double of a surface with boundary: the surface and its mirror image glued along the
//! boundary, a closed surface of genus 2g + r − 1 (χ doubled) with an orientation-reversing
//! involution that fixes the boundary curves. The papers' double-cover construction (Jin, Zeng,
//! Luo, Gu, "Computing Teichmüller shape space", TVCG 2009, §4: a surface with boundary is
//! uniformized through its double). Its hyperbolic metric restricts, by symmetry, to the metric
//! of the surface with geodesic boundary, and its length spectrum is a marking-independent
//! descriptor of the bordered surface in which every boundary curve is a closed geodesic.
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

struct SurfaceDouble {
  //! Vertices, edges and faces of the input keep their ids; the mirror copies follow them.
  IntrinsicTriangulation triangulation;
  std::vector<int> mirror_vertex;  //!< per input vertex: its mirror image (itself on the boundary)
  std::vector<int> mirror_edge;    //!< per input edge: its mirror image (itself on the boundary)
  //! per input face f: the mirror face (input faces are 0..F−1, face f's mirror is F + f)
  int n_input_faces = 0;
};

//! The mirror copy of each face has the reversed orientation, so the double is oriented.
//! \throw InvalidInput if tri has no boundary.
SurfaceDouble double_along_boundary(const IntrinsicTriangulation& tri);

}  // namespace msp
