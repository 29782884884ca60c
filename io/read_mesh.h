#pragma once
//! Reading OBJ, OFF, PLY (ASCII and binary, either byte order) and STL (ASCII and binary) with
//! msp's own parsers, without any repair: the result is the file as stored, so that validation
//! can count every defect. Text coordinates are parsed in double and correctly rounded (the
//! nearest double to the decimal in the file, std::from_chars); binary PLY keeps its float or
//! double values exactly. Binary STL and binary OFF store float32: that is all they hold.
//! STL stores no connectivity: its corners are welded at exact coordinate equality here,
//! which is how an STL becomes a mesh at all.
#include "msp/core/triangle_mesh.h"

#include <array>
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
  //! OBJ `vt` at each triangle corner: corner_uv[3 t + k] for corner k of mesh.triangles[t]
  //! (NaN where a face gives no texture coordinate); empty when no face refers to any.
  std::vector<std::array<double, 2>> corner_uv;
};

//! Read a mesh file; the format comes from the extension (case-insensitive).
//! \throw IOError naming the file, the element (and line, in text files) and the problem:
//!        missing or unreadable, unsupported extension, empty, truncated (fewer elements than
//!        the header declares, or a binary size that does not match), a count the file cannot
//!        hold, unparsable, a coordinate that is not a finite number (NaN, infinite, out of
//!        range; text formats), a face with fewer than 3 vertices, a face index out of range,
//!        no faces at all.
MeshFile read_mesh(const std::string& path, const ReadOptions& options = {});

}  // namespace msp
