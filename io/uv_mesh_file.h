#pragma once
//! Reading a triangle mesh together with its texture (UV) coordinates, for checking a UV layout
//! a user brings (msp check-atlas):
//!   * OBJ: `v x y z`, `vt u v`, `f a/ta[/na] ...` (every face corner must name a `vt`); indices
//!     may be negative (relative); polygons are fan-triangulated. Coordinates are parsed with
//!     std::from_chars, i.e. correctly rounded to double (no 32-bit detour), so a layout written
//!     with 17 significant digits reads back bit-exactly.
//!   * glTF 2.0 (.gltf, .glb) through tinygltf: every triangle primitive's POSITION, TEXCOORD_0
//!     and indices (line and point primitives are skipped), in the mesh's own coordinates (node transforms are not
//!     applied). glTF splits vertices along UV seams; vertices with bit-identical positions are welded back into one,
//!     so a seam shares its mesh vertices and differs only in the corners' UVs.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "msp/core/triangle_mesh.h"

namespace msp {

struct UvMeshFile {
  std::string path;
  TriangleMesh mesh;                      //!< positions and triangles (position indices)
  std::vector<Eigen::Vector2d> uvs;       //!< the distinct texture coordinates of the file
  std::vector<int> corner_uv;             //!< 3 per triangle: index into uvs of each corner
  std::size_t polygons_triangulated = 0;  //!< OBJ faces with more than 3 corners
  std::size_t welded_vertices = 0;        //!< vertices merged into others (glTF; OBJ with weld)
};

struct UvMeshReadOptions {
  //! OBJ: merge vertices with bit-identical positions first (for files that write one `v` per
  //! `vt`, where the seams would otherwise be boundaries). glTF is always welded.
  bool weld = false;
};

//! Read an OBJ, glTF or GLB mesh with texture coordinates (format from the extension).
//! \throw IOError naming the file (and for OBJ the line) and the problem: missing file,
//!        unknown extension, an unparsable or non-finite number, an index out of range, a face
//!        corner without a texture coordinate, a face with fewer than 3 corners, no faces,
//!        a glTF triangle primitive without TEXCOORD_0, a glTF without triangles.
UvMeshFile read_uv_mesh(const std::string& path, const UvMeshReadOptions& options = {});

}  // namespace msp
