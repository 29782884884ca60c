#pragma once
//! Writing a triangle mesh through OpenMesh's writers (format from the extension: .obj, .off,
//! .ply, .stl), with 17 significant digits and atomically (temporary file, then rename).
#include "msp/core/triangle_mesh.h"

#include <string>

namespace msp {

//! \pre the mesh is manifold (OpenMesh's kernel cannot hold anything else).
//! \throw IOError naming the file; InvalidInput if OpenMesh refuses a face (non-manifold).
void write_mesh(const TriangleMesh& mesh, const std::string& path);

}  // namespace msp
