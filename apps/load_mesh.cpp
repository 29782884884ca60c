#include "apps/load_mesh.h"

#include "msp/core/errors.h"
#include "msp/core/progress.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "msp/io/read_mesh.h"

#include <cstdio>

namespace msp::cli {

LoadedSurface load_surface(const std::string& path, const RepairChoice& repair, Progress* progress,
                           const std::string& command) {
  MeshFile file = read_mesh(path, {progress});
  LoadedSurface out;
  if (repair.repair) {
    if (progress) progress->start("repair");
    out.repair = repair_mesh(file.mesh, to_repair_options(repair));
    if (progress) progress->finish();
    out.mesh = out.repair->mesh;
  } else {
    out.mesh = std::move(file.mesh);
  }
  const Topology topology = compute_topology(out.mesh);
  ValidationReport v = validate_mesh(out.mesh, topology);
  if (repair.repair) accept_repair_copies(v);
  if (v.has_errors() || v.has_repairable()) {
    std::string why;
    for (const std::string& m : v.messages(path, repair.repair ? std::vector<int>{} : file.source_face)) why += "\n  " + m;
    if (!v.has_errors()) why += "\n  (run with --repair to fix these)";
    else if (!repair.repair) why += "\n  (--repair may fix these: docs/method/input.md)";
    throw InvalidInput(path + ": the mesh is not a clean surface:" + why);
  }
  if (topology.components.size() > 1)
    throw InvalidInput(path + ": " + std::to_string(topology.components.size()) + " connected components, and msp " +
                       command + " needs one surface" +
                       (repair.repair ? std::string(" (--components all keeps them all; --components largest keeps the largest by area)")
                                      : std::string(" (--repair keeps the largest by area)")));
  return out;
}

}  // namespace msp::cli
