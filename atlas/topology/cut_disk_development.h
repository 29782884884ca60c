#pragma once
//! The combinatorial half of developing a cut surface face by face, shared by the Euclidean
//! layout (atlas/charts/planar_layout.h) and the hyperbolic one (atlas/hyperbolic/hyperbolic_layout.h): slicing
//! into vertex copies, the root face and the gluing order. Neither depends on positions, so both
//! layouts place the same faces in the same order from the same neighbours.
#include <string>
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

//! The surface sliced along the cut (boundary edges are always cut): corners glued across
//! non-cut edges are one vertex copy (union–find over halfedge corners).
struct CutDiskSlices {
  std::vector<int> corner_copy;  //!< per halfedge: the copy of tail(h) in face(h)
  std::vector<int> copy_vertex;  //!< per copy: the vertex it copies
  //! copies − (non-cut + 2·cut interior + boundary edges) + faces; 1 for a disk.
  int euler_characteristic = 0;
};

//! \pre is_cut_edge.size() == tri.n_edges() (checked by the callers).
CutDiskSlices slice_cut_surface(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge);

//! The face farthest from the cut in dual-graph steps (multi-source BFS from the faces with a cut
//! or boundary edge; the smallest index on ties; face 0 if nothing is cut).
int face_farthest_from_cut(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge);

//! Faces in gluing order: entry 0 is the root (halfedge −1), every other entry a face and the
//! halfedge of that face it is glued across (its tail and head copies are placed by then).
struct GluingStep {
  int face = -1;
  int halfedge = -1;
};

//! Dijkstra front from root_face over non-cut edges, keyed by the accumulated lever arm
//! Σ max(ℓ_ac, ℓ_bc)/ℓ_ab of the placements (ℓ = edge_length, one entry per edge), so chains of
//! placements stay short and avoid crossing thin triangles. Ties are broken by (face, halfedge).
//! \throw InvalidInput, prefixed with `who`, if a face cannot be reached across non-cut edges
//!        (naming it).
std::vector<GluingStep> gluing_order(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge,
                                     const std::vector<double>& edge_length, int root_face, const std::string& who);

}  // namespace msp
