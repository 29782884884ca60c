#pragma once
//! Loading the input surface the way every algorithm subcommand does: read, optionally repair,
//! then refuse (InvalidInput, naming each defect) anything that is not a clean surface.
#include "apps/repair_options.h"
#include "msp/core/repair.h"
#include "msp/core/triangle_mesh.h"

#include <optional>
#include <string>

namespace msp {
class Progress;
namespace cli {

struct LoadedSurface {
  TriangleMesh mesh;
  std::optional<RepairResult> repair;  //!< set with --repair (the report's "repairs")
};

//! `command` names the caller in messages; every caller needs one connected surface, so more
//! than one component is refused (with --repair --components largest as the way forward).
//! \throw IOError if the file cannot be read; InvalidInput listing the defects otherwise.
LoadedSurface load_surface(const std::string& path, const RepairChoice& repair, Progress* progress,
                           const std::string& command);

}  // namespace cli
}  // namespace msp
