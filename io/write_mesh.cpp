#include "msp/io/write_mesh.h"

#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace msp {

namespace {
struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;
}  // namespace

void write_mesh(const TriangleMesh& mesh, const std::string& path) {
  OMesh om;
  om.reserve(mesh.n_vertices(), 3 * mesh.n_faces(), mesh.n_faces());
  std::vector<OMesh::VertexHandle> vh;
  vh.reserve(mesh.n_vertices());
  for (const Vec3& p : mesh.points) vh.push_back(om.add_vertex(OMesh::Point(p.x(), p.y(), p.z())));
  const bool log_was_enabled = omerr().is_enabled();
  omerr().disable();  // OpenMesh's complaint about a refused face: msp throws its own error
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (!om.add_face(vh[static_cast<std::size_t>(t[0])], vh[static_cast<std::size_t>(t[1])], vh[static_cast<std::size_t>(t[2])]).is_valid()) {
      if (log_was_enabled) omerr().enable();
      throw InvalidInput(path + ": cannot write face " + std::to_string(f) + ": it makes the mesh non-manifold");
    }
  }
  if (log_was_enabled) omerr().enable();
  AtomicFile out(path);
  OpenMesh::IO::Options opts;
  if (!OpenMesh::IO::write_mesh(om, out.temp_path().string(), opts, 17))
    throw IOError(path + ": writing failed (unsupported extension or disk full?)");
  out.commit();
}

}  // namespace msp
