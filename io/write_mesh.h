#pragma once
//! Writing a triangle mesh as OBJ, OFF, ASCII PLY (`property double`) or ASCII STL (format from
//! the extension, case-insensitive), atomically (temporary file, then rename). Every coordinate
//! is written as the shortest decimal that reads back to the same double (std::to_chars; at
//! most 17 significant digits), so msp's readers return the mesh bit for bit. STL is written as
//! ASCII because binary STL holds float32 only.
#include "msp/core/triangle_mesh.h"

#include <string>

namespace msp {

//! Writes the triangles as stored (any triangle set: manifold or not, several components).
//! \throw IOError naming the file: unsupported extension, or the file cannot be written.
void write_mesh(const TriangleMesh& mesh, const std::string& path);

}  // namespace msp
