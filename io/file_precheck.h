#pragma once
//! Checks made on a mesh file before OpenMesh's reader sees it, and against what it read.
//! OpenMesh trusts headers (it reserves whatever count a header declares), keeps reading past
//! the end of a truncated ASCII OFF, and silently drops lines it cannot parse (a vertex with
//! "nan", a face with two indices). These checks make each of those a clear error. They scan
//! structure (headers, line counts, coordinate tokens); the parsing itself stays OpenMesh's.
#include <cstdint>
#include <optional>
#include <string>

namespace msp::detail {

struct FileExpectations {
  bool binary = false;
  std::optional<std::uint64_t> vertices;  //!< exact number of vertices the file holds
  std::optional<std::uint64_t> faces;     //!< exact number of faces the file holds
};

//! Each throws IOError naming the file and what is wrong. `size` is the file size in bytes.
FileExpectations precheck_obj(const std::string& path);
FileExpectations precheck_off(const std::string& path, std::uint64_t size);
FileExpectations precheck_ply(const std::string& path, std::uint64_t size);
FileExpectations precheck_stl(const std::string& path, std::uint64_t size);

}  // namespace msp::detail
