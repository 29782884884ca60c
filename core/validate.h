#pragma once
//! Mesh validation: every defect counted, with the first few offending elements, and sorted
//! into what blocks msp's algorithms, what `repair_mesh` can fix without changing the
//! geometry, and what is only worth a warning.
#include "msp/core/defect_sample.h"
#include "msp/core/topology.h"
#include "msp/core/triangle_mesh.h"

#include <string>
#include <vector>

namespace msp {

struct ValidationReport {
  // Geometric defects (found here).
  DefectSample non_finite_vertices;  //!< {v}: NaN or Inf coordinates
  DefectSample degenerate_faces;     //!< {f}: by shape (is_degenerate_triangle), never by size
  DefectSample duplicate_vertices;   //!< {v, earlier v}: exactly the same coordinates
  DefectSample isolated_vertices;    //!< {v}: referenced by no face
  // Structural defects (from the topology).
  DefectSample non_manifold_edges;
  DefectSample non_manifold_vertices;
  DefectSample inconsistent_edges;
  DefectSample non_orientable_components;
  std::size_t components = 0;

  //! Defects no repair can fix without changing the geometry: non-finite coordinates,
  //! degenerate faces, non-manifold edges or vertices, non-orientable components.
  bool has_errors() const;
  //! Defects repair_mesh fixes: duplicate vertices, isolated vertices, inconsistent orientation.
  bool has_repairable() const;
  bool clean() const { return !has_errors() && !has_repairable(); }
  //! One line per defect kind, naming the file, the count and the first elements;
  //! `source_face` maps triangle indices back to the file's faces (may be empty).
  std::vector<std::string> messages(const std::string& path, const std::vector<int>& source_face = {}) const;
};

ValidationReport validate_mesh(const TriangleMesh& mesh, const Topology& topology);

//! Shape-based degeneracy of a triangle with finite corners: true when two corners coincide or
//! all three are collinear up to the relative tolerance, i.e. when its altitude h onto its
//! longest edge L satisfies h <= tolerance::degenerate_face_altitude * L. Computed as
//! |u x v| with u, v the two edges from the corner opposite L divided by L (|u x v| = h / L, no
//! over- or underflow at any scale). Scale-invariant: a tiny well-shaped triangle is not
//! degenerate, whatever its area. False when a corner is not finite (reported separately).
bool is_degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace msp
