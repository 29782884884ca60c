#include "apps/load_mesh.h"

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"

namespace msp::cli {

TriangleMesh load_surface(const std::string& path, bool repair, Progress* progress) {
  MeshFile file = read_mesh(path, {progress});
  TriangleMesh mesh = repair ? repair_mesh(file.mesh).mesh : std::move(file.mesh);
  const ValidationReport v = validate_mesh(mesh, compute_topology(mesh));
  if (v.has_errors() || v.has_repairable()) {
    std::string why;
    for (const std::string& m : v.messages(path, repair ? std::vector<int>{} : file.source_face)) why += "\n  " + m;
    if (!v.has_errors()) why += "\n  (run with --repair to fix these)";
    throw InvalidInput(path + ": the mesh is not a clean surface:" + why);
  }
  return mesh;
}

}  // namespace msp::cli
