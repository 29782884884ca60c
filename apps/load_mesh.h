#pragma once
//! Loading the input surface the way every algorithm subcommand does: read (a file, or standard
//! input for "-" with --format), warn when polygons were triangulated, optionally repair, then
//! refuse (InvalidInput, naming each defect) anything that is not a clean surface.
#include "msp/core/triangle_mesh.h"
#include "msp/io/read_mesh.h"

#include <string>
#include <vector>

namespace msp {
class Progress;
namespace cli {

class RunContext;

//! read_mesh for a path or "-" (standard input, copied to a private temporary file with the
//! extension of `format`, which is then required; messages name "-", never the temporary file).
//! Warns through ctx (when given) if polygons were triangulated.
//! \throw UsageError for "-" without a format; IOError for a folder, a missing file and
//!        whatever read_mesh throws.
MeshFile read_input_mesh(const std::string& path, const std::string& format, Progress* progress, RunContext* ctx);

//! The refusal alone, for a mesh already in memory (name: how the messages call it; source_face:
//! triangle -> face of the file, or empty). repair: repair_mesh first.
//! \throw InvalidInput listing the defects.
TriangleMesh check_surface(TriangleMesh mesh, const std::string& name, bool repair, const std::vector<int>& source_face);

//! \throw IOError if the file cannot be read; InvalidInput listing the defects otherwise.
TriangleMesh load_surface(const std::string& path, const std::string& format, bool repair, RunContext& ctx);
TriangleMesh load_surface(const std::string& path, bool repair, Progress* progress);

}  // namespace cli
}  // namespace msp
