#include "msp/atlas/mesh/cone_refinement.h"

#include "msp/core/errors.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>

namespace msp {

namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

void check_vertex(const TriangleMesh& mesh, int v) {
  if (v < 0 || static_cast<std::size_t>(v) >= mesh.n_vertices())
    throw InvalidInput("vertex " + std::to_string(v) + " does not exist (the mesh has " +
                       std::to_string(mesh.n_vertices()) + " vertices)");
}

//! One round: split every edge opposite v in its star.
TriangleMesh split_link_edges(const TriangleMesh& mesh, int v) {
  std::unordered_map<std::uint64_t, int> midpoint;
  TriangleMesh out;
  out.points = mesh.points;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] == v) {
        const int a = t[(k + 1) % 3], b = t[(k + 2) % 3];
        if (midpoint.emplace(edge_key(a, b), static_cast<int>(out.points.size())).second)
          out.points.push_back(0.5 * (mesh.points[static_cast<std::size_t>(a)] + mesh.points[static_cast<std::size_t>(b)]));
      }
  out.triangles.reserve(mesh.n_faces() + 4 * midpoint.size());
  for (const Triangle& t : mesh.triangles) {
    // The face's corners with the midpoints of its split sides, in order around the face.
    int poly[6], n = 0, first_mid = -1;
    for (int k = 0; k < 3; ++k) {
      poly[n++] = t[k];
      const auto it = midpoint.find(edge_key(t[k], t[(k + 1) % 3]));
      if (it != midpoint.end()) {
        if (first_mid < 0) first_mid = n;
        poly[n++] = it->second;
      }
    }
    if (n == 3) {
      out.triangles.push_back(t);
      continue;
    }
    if (n == 6) {  // all three sides split: the 1-to-4 split
      out.triangles.push_back({poly[0], poly[1], poly[5]});
      out.triangles.push_back({poly[1], poly[2], poly[3]});
      out.triangles.push_back({poly[3], poly[4], poly[5]});
      out.triangles.push_back({poly[1], poly[3], poly[5]});
      continue;
    }
    // Fan from the first midpoint: no triangle has three points on one side of the face.
    for (int k = 1; k + 1 < n; ++k)
      out.triangles.push_back({poly[first_mid], poly[(first_mid + k) % n], poly[(first_mid + k + 1) % n]});
  }
  return out;
}

}  // namespace

int vertex_face_count(const TriangleMesh& mesh, int v) {
  int n = 0;
  for (const Triangle& t : mesh.triangles) n += (t[0] == v) + (t[1] == v) + (t[2] == v);
  return n;
}

StarRefinement refine_vertex_star(const TriangleMesh& mesh, int v, int min_valence) {
  check_vertex(mesh, v);
  // On a closed manifold the valence equals the number of incident faces; an interior vertex
  // is one whose link edges all have two faces, checked through the edge uses.
  std::unordered_map<std::uint64_t, int> uses;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++uses[edge_key(t[k], t[(k + 1) % 3])];
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] == v && (uses[edge_key(v, t[(k + 1) % 3])] != 2 || uses[edge_key(v, t[(k + 2) % 3])] != 2))
        throw InvalidInput("vertex " + std::to_string(v) + " is on the boundary: a cone's star cannot be refined there");
  StarRefinement r;
  r.mesh = mesh;
  r.valence_before = vertex_face_count(mesh, v);
  if (r.valence_before == 0) throw InvalidInput("vertex " + std::to_string(v) + " belongs to no face");
  r.valence_after = r.valence_before;
  while (r.valence_after < min_valence) {
    r.mesh = split_link_edges(r.mesh, v);
    r.valence_after = vertex_face_count(r.mesh, v);
    ++r.rounds;
  }
  r.vertices_added = r.mesh.n_vertices() - mesh.n_vertices();
  return r;
}

StarRemoval remove_vertex_star(const TriangleMesh& mesh, int v) {
  check_vertex(mesh, v);
  StarRemoval r;
  r.vertex_map.assign(mesh.n_vertices(), -1);
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    if (static_cast<int>(i) == v) continue;
    r.vertex_map[i] = static_cast<int>(r.new_to_old.size());
    r.new_to_old.push_back(static_cast<int>(i));
    r.mesh.points.push_back(mesh.points[i]);
  }
  std::size_t removed = 0;
  for (const Triangle& t : mesh.triangles) {
    if (t[0] == v || t[1] == v || t[2] == v) {
      ++removed;
      continue;
    }
    r.mesh.triangles.push_back({r.vertex_map[static_cast<std::size_t>(t[0])], r.vertex_map[static_cast<std::size_t>(t[1])],
                                r.vertex_map[static_cast<std::size_t>(t[2])]});
  }
  if (removed == 0) throw InvalidInput("vertex " + std::to_string(v) + " belongs to no face");
  return r;
}

}  // namespace msp
