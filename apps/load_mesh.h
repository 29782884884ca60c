#pragma once
//! Loading the input surface the way every algorithm subcommand does: read, optionally repair,
//! then refuse (InvalidInput, naming each defect) anything that is not a clean surface.
#include "msp/core/triangle_mesh.h"

#include <string>
#include <vector>

namespace msp {
class Progress;
namespace cli {

//! The refusal alone, for a mesh already in memory (name: how the messages call it; source_face:
//! triangle -> face of the file, or empty). repair: repair_mesh first.
//! \throw InvalidInput listing the defects.
TriangleMesh check_surface(TriangleMesh mesh, const std::string& name, bool repair, const std::vector<int>& source_face);

//! \throw IOError if the file cannot be read; InvalidInput listing the defects otherwise.
TriangleMesh load_surface(const std::string& path, bool repair, Progress* progress);

}  // namespace cli
}  // namespace msp
