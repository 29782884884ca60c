#pragma once
//! Repairs, each a step that says what it changed (RepairResult::steps): weld duplicate
//! vertices; remove duplicate faces; split non-manifold vertices into one vertex per fan;
//! resolve non-manifold edges by detaching the extra faces (core/manifold_repair.h); orient
//! every component consistently; remove degenerate faces by flips and collapses that keep the
//! surface (core/degenerate_repair.h); keep the largest component by area, if asked; close
//! small holes with a fair patch (core/hole_filling.h); drop vertices no face uses. Only the
//! weld with a tolerance, the degenerate-face operations (by at most the altitude or the short
//! edge), the component choice and the hole patches move, remove or add surface points, and
//! each step reports how far and how much (area fractions of the input's total face area).
//! Validation still refuses what no step could fix.
#include "msp/core/triangle_mesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace msp {

enum class ComponentChoice {
  all,      //!< keep every component
  largest,  //!< keep the component of largest area (the first of equals), drop the others
};

struct RepairOptions {
  //! Weld vertices closer than this (model units). 0 welds exact duplicates only; a positive
  //! value welds clusters transitively (so it may merge more than a pair) and drops faces
  //! that collapse, which *does* change the geometry: it is opt-in (--weld-tolerance).
  double weld_tolerance = 0.0;
  bool weld = true;
  bool remove_isolated = true;
  bool orient = true;
  bool duplicate_faces = true;  //!< remove faces with the same three vertices as an earlier face
  bool manifold = true;         //!< split non-manifold vertices, detach non-manifold edges
  bool degenerate = true;       //!< flip caps, collapse needles
  ComponentChoice components = ComponentChoice::all;
  int fill_holes = 0;           //!< close boundary loops with at most this many edges (0: none)
};

//! One step of the repair: what it did, in counts, area and distance.
struct RepairStep {
  std::string name;               //!< weld, duplicate_faces, non_manifold_vertices, ...
  std::size_t count = 0;          //!< the step's own unit (vertices welded, faces flipped, edges resolved, ...)
  std::size_t faces_removed = 0;
  std::size_t faces_added = 0;
  std::size_t vertices_added = 0;
  std::size_t vertices_removed = 0;
  std::size_t unresolved = 0;     //!< defects of this kind the step could not remove
  double removed_area_fraction = 0.0;  //!< area of the removed faces / the input's total face area
  double added_area_fraction = 0.0;    //!< area of the added faces / the input's total face area
  double max_displacement = 0.0;       //!< farthest any kept surface point moved, model units
};

struct RepairResult {
  TriangleMesh mesh;
  std::vector<int> vertex_map;                 //!< input vertex -> output vertex (-1: removed; a split vertex maps to its first copy)
  std::size_t welded_vertices = 0;             //!< vertices merged into another
  std::size_t collapsed_faces_removed = 0;     //!< faces that lost a vertex to welding
  std::size_t removed_isolated_vertices = 0;   //!< vertices no face of the input used
  std::size_t flipped_faces = 0;               //!< faces reversed to orient their component
  std::size_t duplicate_faces_removed = 0;
  std::size_t non_manifold_vertices_split = 0; //!< vertices with several fans (before edges were resolved)
  std::size_t non_manifold_edges_resolved = 0;
  std::size_t faces_detached = 0;              //!< faces given their own copy of a non-manifold edge
  std::size_t degenerate_flips = 0, degenerate_collapses = 0, degenerate_faces_remaining = 0;
  std::size_t components_removed = 0;
  std::size_t holes_filled = 0;
  double input_area = 0.0;                     //!< total face area of the input, model units²
  double removed_area_fraction = 0.0;          //!< all steps together
  double added_area_fraction = 0.0;
  double max_displacement = 0.0;               //!< the largest of the steps'
  std::vector<RepairStep> steps;               //!< in the order they ran (only those that ran)
  bool changed() const {
    for (const RepairStep& s : steps)
      if (s.count + s.faces_removed + s.faces_added + s.vertices_added + s.vertices_removed > 0) return true;
    return false;
  }
};

//! \throw InvalidInput if weld_tolerance is negative or not finite.
RepairResult repair_mesh(const TriangleMesh& mesh, const RepairOptions& options = {});

//! The weld step alone: maps each vertex to its representative (the lowest index in its
//! cluster). Exact duplicates for tolerance 0.
std::vector<int> weld_map(const std::vector<Vec3>& points, double tolerance);

}  // namespace msp
