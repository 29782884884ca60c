#include "apps/load_mesh.h"

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"

namespace msp::cli {

TriangleMesh check_surface(TriangleMesh mesh, const std::string& name, bool repair, const std::vector<int>& source_face) {
  if (repair) mesh = repair_mesh(mesh).mesh;
  const ValidationReport v = validate_mesh(mesh, compute_topology(mesh));
  if (v.has_errors() || v.has_repairable()) {
    std::string why;
    for (const std::string& m : v.messages(name, repair ? std::vector<int>{} : source_face)) why += "\n  " + m;
    if (!v.has_errors()) why += "\n  (run with --repair to fix these)";
    throw InvalidInput(name + ": the mesh is not a clean surface:" + why);
  }
  return mesh;
}

TriangleMesh load_surface(const std::string& path, bool repair, Progress* progress) {
  MeshFile file = read_mesh(path, {progress});
  return check_surface(std::move(file.mesh), path, repair, file.source_face);
}

}  // namespace msp::cli
