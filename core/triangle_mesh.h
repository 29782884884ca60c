#pragma once
//! msp's one mesh type: an indexed triangle set with double-precision points.
//!
//! Decision (see README, "Design"): msp does not use OpenMesh's TriMesh as its mesh type.
//! Input meshes must be inspected *before* they are known to be manifold (OpenMesh refuses
//! faces on non-manifold edges at insertion), and the intrinsic triangulations of the Ricci
//! flow (after Delaunay flips) may contain loops and multi-edges that no OpenMesh kernel can
//! hold. So every algorithm takes this plain type and derives the connectivity it needs;
//! OpenMesh stays inside io/ (reading, writing).
#include <Eigen/Dense>

#include <array>
#include <cstddef>
#include <vector>

namespace msp {

using Vec3 = Eigen::Vector3d;
using Triangle = std::array<int, 3>;  //!< vertex indices, counter-clockwise seen from outside

struct TriangleMesh {
  std::vector<Vec3> points;         //!< one per vertex; unreferenced vertices are allowed here
  std::vector<Triangle> triangles;  //!< indices into points

  std::size_t n_vertices() const { return points.size(); }
  std::size_t n_faces() const { return triangles.size(); }
};

//! Length of the diagonal of the axis-aligned bounding box of the finite points (0 if none).
double bounding_box_diagonal(const TriangleMesh& mesh);
//! The same for a point set.
double bounding_box_diagonal(const std::vector<Vec3>& points);

}  // namespace msp
