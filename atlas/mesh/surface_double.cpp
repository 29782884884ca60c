#include "msp/atlas/mesh/surface_double.h"

#include "msp/core/errors.h"

namespace msp {

SurfaceDouble double_along_boundary(const IntrinsicTriangulation& tri) {
  if (!tri.has_boundary()) throw InvalidInput("double_along_boundary: the surface has no boundary");
  const int nv = tri.n_vertices(), ne = tri.n_edges(), nf = tri.n_faces();
  SurfaceDouble d;
  d.n_input_faces = nf;
  d.mirror_vertex.resize(static_cast<std::size_t>(nv));
  d.mirror_edge.resize(static_cast<std::size_t>(ne));
  int vertices = nv, edges = ne;
  for (int v = 0; v < nv; ++v) d.mirror_vertex[static_cast<std::size_t>(v)] = tri.is_boundary_vertex(v) ? v : vertices++;
  for (int e = 0; e < ne; ++e) d.mirror_edge[static_cast<std::size_t>(e)] = tri.is_boundary_edge(e) ? e : edges++;
  std::vector<double> lengths(static_cast<std::size_t>(edges));
  for (int e = 0; e < ne; ++e)
    lengths[static_cast<std::size_t>(e)] = lengths[static_cast<std::size_t>(d.mirror_edge[static_cast<std::size_t>(e)])] =
        tri.length(e);
  std::vector<Triangle> face_vertices(static_cast<std::size_t>(2 * nf)), face_edges(face_vertices.size());
  auto mv = [&](int v) { return d.mirror_vertex[static_cast<std::size_t>(v)]; };
  auto me = [&](int e) { return d.mirror_edge[static_cast<std::size_t>(e)]; };
  for (int f = 0; f < nf; ++f) {
    const std::array<int, 3> hs = tri.face_halfedges(f);
    const Triangle v{tri.tail(hs[0]), tri.tail(hs[1]), tri.tail(hs[2])};
    const Triangle e{tri.edge(hs[0]), tri.edge(hs[1]), tri.edge(hs[2])};
    face_vertices[static_cast<std::size_t>(f)] = v;
    face_edges[static_cast<std::size_t>(f)] = e;
    // reversed: sides v0'→v2' (mirror of side 2), v2'→v1' (side 1), v1'→v0' (side 0)
    face_vertices[static_cast<std::size_t>(nf + f)] = {mv(v[0]), mv(v[2]), mv(v[1])};
    face_edges[static_cast<std::size_t>(nf + f)] = {me(e[2]), me(e[1]), me(e[0])};
  }
  d.triangulation = IntrinsicTriangulation::from_gluing(vertices, face_vertices, face_edges, lengths);
  return d;
}

}  // namespace msp
