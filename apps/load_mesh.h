#pragma once
//! Loading the input surface the way every algorithm subcommand does: read, optionally repair,
//! then refuse (InvalidInput, naming each defect) anything that is not a clean surface.
#include "msp/core/triangle_mesh.h"

#include <string>

namespace msp {
class Progress;
namespace cli {

//! \throw IOError if the file cannot be read; InvalidInput listing the defects otherwise.
TriangleMesh load_surface(const std::string& path, bool repair, Progress* progress);

}  // namespace cli
}  // namespace msp
