#pragma once
//! Undirected edges of a triangle set with every face corner that uses them. Works on any
//! input (non-manifold, inconsistently oriented), which is why validation is built on it
//! rather than on a halfedge structure that would have to reject such meshes first.
#include "msp/core/triangle_mesh.h"

#include <array>
#include <cstddef>
#include <vector>

namespace msp {

struct EdgeUse {
  int face;      //!< triangle index
  int corner;    //!< the edge runs from triangles[face][corner] to triangles[face][(corner+1)%3]
  bool forward;  //!< true if that direction is from edge.vertices[0] to edge.vertices[1]
};

struct EdgeTable {
  std::vector<std::array<int, 2>> vertices;  //!< per edge, sorted: vertices[e][0] < vertices[e][1]
  std::vector<std::size_t> first_use;        //!< uses of edge e are uses[first_use[e] .. first_use[e+1])
  std::vector<EdgeUse> uses;
  std::vector<int> face_edge;                //!< 3 per face: edge of corner k at [3 f + k]; -1 if degenerate

  std::size_t n_edges() const { return vertices.size(); }
  std::size_t n_uses(std::size_t e) const { return first_use[e + 1] - first_use[e]; }
  const EdgeUse* uses_begin(std::size_t e) const { return uses.data() + first_use[e]; }
  const EdgeUse* uses_end(std::size_t e) const { return uses.data() + first_use[e + 1]; }
};

//! Build the edge table; face sides that repeat a vertex (a degenerate face) get no edge.
EdgeTable build_edge_table(const TriangleMesh& mesh);

}  // namespace msp
