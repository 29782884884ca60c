#pragma once
//! Loading the input surface the way every algorithm subcommand does: read (a file, or standard
//! input for "-" with --format), warn when polygons were triangulated, optionally repair, then
//! refuse (InvalidInput, naming each defect) anything that is not one clean surface.
#include "apps/repair_options.h"
#include "msp/core/repair.h"
#include "msp/core/triangle_mesh.h"
#include "msp/io/read_mesh.h"

#include <optional>
#include <string>
#include <vector>

namespace msp {
class Progress;
namespace cli {

struct LoadedSurface {
  TriangleMesh mesh;
  std::optional<RepairResult> repair;  //!< set with --repair (the report's "repairs")
};

class RunContext;

//! read_mesh for a path or "-" (standard input, copied to a private temporary file with the
//! extension of `format`, which is then required; messages name "-", never the temporary file).
//! Warns through ctx (when given) if polygons were triangulated.
//! \throw UsageError for "-" without a format; IOError for a folder, a missing file and
//!        whatever read_mesh throws.
MeshFile read_input_mesh(const std::string& path, const std::string& format, Progress* progress, RunContext* ctx);

//! The repair and refusal, for a mesh already in memory (name: how the messages call it;
//! source_face: triangle -> face of the file, or empty; command: the caller in messages). Every
//! caller needs one connected surface, so more than one component is refused (with --repair
//! --components largest as the way forward).
//! \throw InvalidInput listing the defects.
LoadedSurface check_surface(TriangleMesh mesh, const std::string& name, const RepairChoice& repair,
                            const std::vector<int>& source_face, Progress* progress, const std::string& command);

//! read_input_mesh, then check_surface. \throw IOError if the file cannot be read; InvalidInput
//! listing the defects otherwise.
LoadedSurface load_surface(const std::string& path, const std::string& format, const RepairChoice& repair,
                           RunContext& ctx, const std::string& command);
LoadedSurface load_surface(const std::string& path, const RepairChoice& repair, Progress* progress,
                           const std::string& command);

}  // namespace cli
}  // namespace msp
