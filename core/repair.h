#pragma once
//! Repairs that do not change the geometry: weld duplicate vertices, drop vertices no face
//! uses, orient every component consistently. Anything else (non-manifold, degenerate,
//! non-orientable) is refused by validation, never "fixed" by deleting faces silently.
#include "msp/core/triangle_mesh.h"

#include <cstddef>
#include <vector>

namespace msp {

struct RepairOptions {
  //! Weld vertices closer than this (model units). 0 welds exact duplicates only; a positive
  //! value welds clusters transitively (so it may merge more than a pair) and drops faces
  //! that collapse, which *does* change the geometry: it is opt-in (--weld-tolerance).
  double weld_tolerance = 0.0;
  bool weld = true;
  bool remove_isolated = true;
  bool orient = true;
};

struct RepairResult {
  TriangleMesh mesh;
  std::vector<int> vertex_map;                 //!< input vertex -> output vertex (-1: removed)
  std::size_t welded_vertices = 0;             //!< vertices merged into another
  std::size_t collapsed_faces_removed = 0;     //!< faces that lost a vertex to welding
  std::size_t removed_isolated_vertices = 0;
  std::size_t flipped_faces = 0;
  bool changed() const {
    return welded_vertices + collapsed_faces_removed + removed_isolated_vertices + flipped_faces > 0;
  }
};

//! \throw InvalidInput if weld_tolerance is negative or not finite.
RepairResult repair_mesh(const TriangleMesh& mesh, const RepairOptions& options = {});

//! The weld step alone: maps each vertex to its representative (the lowest index in its
//! cluster). Exact duplicates for tolerance 0.
std::vector<int> weld_map(const std::vector<Vec3>& points, double tolerance);

}  // namespace msp
