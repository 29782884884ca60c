#pragma once
//! Reading OBJ, OFF, PLY (ASCII and binary) and STL (ASCII and binary) through OpenMesh's
//! readers, without any repair: the result is the file as stored, so that validation can
//! count every defect (OpenMesh's own mesh kernels would drop faces on non-manifold edges).
//!
//! Limits, stated plainly: OpenMesh 9's readers parse coordinates as 32-bit floats, so
//! coordinates carry ~7 significant digits whatever the file holds (msp computes in double
//! from there). STL stores no connectivity: its corners are welded at exact coordinate
//! equality here, which is how an STL becomes a mesh at all.
#include "msp/core/triangle_mesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace msp {

class Progress;

enum class MeshFormat { obj, off, ply, stl };
const char* to_string(MeshFormat format);

struct ReadOptions {
  Progress* progress = nullptr;  //!< optional progress display (nullptr: silent)
};

struct MeshFile {
  std::string path;
  MeshFormat format = MeshFormat::obj;
  bool binary = false;
  TriangleMesh mesh;                       //!< as stored; polygons fan-triangulated
  std::vector<int> source_face;            //!< triangle -> face index in the file
  std::size_t file_faces = 0;              //!< faces (polygons) in the file
  std::size_t polygons_triangulated = 0;   //!< faces with more than 3 vertices
};

//! Read a mesh file; the format comes from the extension (case-insensitive).
//! \throw IOError naming the file and the problem: missing or unreadable, unsupported
//!        extension, empty, truncated (fewer elements than the header declares, or a binary
//!        size that does not match), unparsable, a face with fewer than 3 vertices, a face
//!        index out of range, no faces at all.
MeshFile read_mesh(const std::string& path, const ReadOptions& options = {});

}  // namespace msp
