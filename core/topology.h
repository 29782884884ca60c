#pragma once
//! Combinatorial topology of a triangle set: components, boundary loops, Euler characteristic,
//! genus, orientability and manifoldness. Works on defective input and says where it is
//! defective; genus is reported only where it means something (manifold and orientable).
#include "msp/core/defect_sample.h"
#include "msp/core/edge_table.h"
#include "msp/core/triangle_mesh.h"

#include <optional>
#include <vector>

namespace msp {

struct BoundaryLoop {
  std::vector<int> vertices;  //!< in order along the loop (not repeated at the end)
  double length = 0.0;        //!< sum of its edge lengths, model units
  int component = 0;
};

struct ComponentTopology {
  std::size_t vertices = 0, edges = 0, faces = 0, boundary_loops = 0;
  long euler_characteristic = 0;  //!< V - E + F
  bool manifold = true;           //!< no non-manifold edge or vertex in this component
  bool orientable = true;
  std::optional<int> genus;       //!< (2 - chi - b) / 2, only if manifold and orientable
};

struct Topology {
  std::size_t stored_vertices = 0;  //!< as in the file, including unreferenced ones
  std::size_t used_vertices = 0;    //!< vertices of at least one face
  std::size_t edges = 0, faces = 0;
  long euler_characteristic = 0;    //!< over used vertices
  std::vector<ComponentTopology> components;  //!< faces joined through shared vertices
  std::vector<BoundaryLoop> boundary_loops;
  bool manifold = true;
  bool orientable = true;
  std::optional<int> genus;         //!< null unless exactly one component with a genus

  // Per-element data.
  std::vector<int> face_component;       //!< component index of every face
  std::vector<int> vertex_component;     //!< -1 for unreferenced vertices
  //! +1 / -1 per face: flipping the faces with -1 orients every orientable component
  //! consistently, with as few flips as possible. All +1 when already consistent.
  std::vector<signed char> face_orientation;

  // Structural defects, with examples.
  DefectSample non_manifold_edges;     //!< {a, b, number of faces}
  DefectSample non_manifold_vertices;  //!< {v, number of face fans}
  DefectSample inconsistent_edges;     //!< {a, b}: two faces traverse the edge the same way
  DefectSample non_orientable_components;  //!< {component}
};

Topology compute_topology(const TriangleMesh& mesh, const EdgeTable& edges);
inline Topology compute_topology(const TriangleMesh& mesh) { return compute_topology(mesh, build_edge_table(mesh)); }

}  // namespace msp
