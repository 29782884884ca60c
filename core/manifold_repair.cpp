#include "msp/core/manifold_repair.h"

#include "msp/core/edge_table.h"
#include "msp/core/union_find.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace msp {

namespace {

//! Corner (3 f + k) at the endpoint `which` (0: vertices[0], 1: vertices[1]) of an edge use.
std::size_t endpoint_corner(const EdgeUse& u, int which) {
  const bool at_tail = (which == 0) == u.forward;
  return 3 * static_cast<std::size_t>(u.face) + static_cast<std::size_t>(at_tail ? u.corner : (u.corner + 1) % 3);
}

void join(UnionFind& fans, const EdgeUse& a, const EdgeUse& b) {
  for (int which = 0; which < 2; ++which) fans.unite(endpoint_corner(a, which), endpoint_corner(b, which));
}

//! Give every fan (class of corners at one vertex) but the first its own vertex.
FanSplitResult split_by_fans(TriangleMesh& mesh, UnionFind& fans) {
  FanSplitResult r;
  const std::size_t n_corners = 3 * mesh.n_faces();
  std::vector<std::pair<int, std::size_t>> vertex_fan;  // (vertex, fan root) per corner
  vertex_fan.reserve(n_corners);
  for (std::size_t c = 0; c < n_corners; ++c) vertex_fan.emplace_back(mesh.triangles[c / 3][c % 3], fans.find(c));
  std::vector<std::size_t> order(n_corners);
  for (std::size_t c = 0; c < n_corners; ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return vertex_fan[x] < vertex_fan[y]; });
  std::vector<int> new_vertex(n_corners, -1);  // per fan root
  for (std::size_t i = 0; i < order.size();) {
    const int v = vertex_fan[order[i]].first;
    std::size_t j = i;
    std::vector<std::size_t> roots;
    while (j < order.size() && vertex_fan[order[j]].first == v) {
      const std::size_t root = vertex_fan[order[j]].second;
      if (roots.empty() || roots.back() != root) roots.push_back(root);
      ++j;
    }
    if (roots.size() > 1) {
      ++r.vertices_split;
      // The fan holding the vertex's first corner in file order keeps the index.
      std::size_t keep = roots[0], first = n_corners;
      for (std::size_t k = i; k < j; ++k) first = std::min(first, order[k]);
      keep = vertex_fan[first].second;
      for (std::size_t root : roots) {
        if (root == keep) continue;
        new_vertex[root] = static_cast<int>(mesh.points.size());
        mesh.points.push_back(mesh.points[static_cast<std::size_t>(v)]);
        ++r.vertices_added;
      }
    }
    i = j;
  }
  for (std::size_t c = 0; c < n_corners; ++c)
    if (const int w = new_vertex[vertex_fan[c].second]; w >= 0) mesh.triangles[c / 3][c % 3] = w;
  return r;
}

//! Corners joined across shared edges; all the uses of a degenerate face's repeated vertex too.
void join_degenerate_corners(const TriangleMesh& mesh, UnionFind& fans) {
  for (std::size_t f = 0; f < mesh.n_faces(); ++f)
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t j = k + 1; j < 3; ++j)
        if (mesh.triangles[f][k] == mesh.triangles[f][j]) fans.unite(3 * f + k, 3 * f + j);
}

//! Unit wing of a face use: its third corner's direction perpendicular to the edge.
Vec3 wing(const TriangleMesh& mesh, const EdgeUse& u, const Vec3& a, const Vec3& axis) {
  const Triangle& t = mesh.triangles[static_cast<std::size_t>(u.face)];
  const Vec3 d = mesh.points[static_cast<std::size_t>(t[static_cast<std::size_t>((u.corner + 2) % 3)])] - a;
  const Vec3 w = d - d.dot(axis) * axis;
  const double n = w.norm();
  return n > 0 ? Vec3(w / n) : Vec3::Zero();
}

//! The kept pair of an edge with more than two uses (the pair rule of the header).
std::pair<std::size_t, std::size_t> kept_pair(const TriangleMesh& mesh, const EdgeTable& edges, std::size_t e) {
  const EdgeUse* u = edges.uses_begin(e);
  const std::size_t k = edges.n_uses(e);
  const Vec3& a = mesh.points[static_cast<std::size_t>(edges.vertices[e][0])];
  Vec3 axis = mesh.points[static_cast<std::size_t>(edges.vertices[e][1])] - a;
  if (axis.norm() > 0) axis.normalize();
  std::vector<Vec3> wings(k);
  for (std::size_t i = 0; i < k; ++i) wings[i] = wing(mesh, u[i], a, axis);
  std::pair<std::size_t, std::size_t> best{0, 1};
  int best_consistent = -1;
  double best_cos = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j) {
      const int consistent = u[i].forward != u[j].forward ? 1 : 0;
      const double cos_wings = wings[i].dot(wings[j]);  // -1: flat continuation, +1: folded onto itself
      if (consistent > best_consistent || (consistent == best_consistent && cos_wings < best_cos)) {
        best = {i, j};
        best_consistent = consistent;
        best_cos = cos_wings;
      }
    }
  return best;
}

}  // namespace

FanSplitResult split_non_manifold_vertices(TriangleMesh& mesh) {
  const EdgeTable edges = build_edge_table(mesh);
  UnionFind fans(3 * mesh.n_faces());
  for (std::size_t e = 0; e < edges.n_edges(); ++e)
    for (const EdgeUse* u = edges.uses_begin(e) + 1; u < edges.uses_end(e); ++u) join(fans, *edges.uses_begin(e), *u);
  join_degenerate_corners(mesh, fans);
  return split_by_fans(mesh, fans);
}

EdgeDetachResult detach_non_manifold_edges(TriangleMesh& mesh) {
  EdgeDetachResult r;
  const EdgeTable edges = build_edge_table(mesh);
  UnionFind fans(3 * mesh.n_faces());
  for (std::size_t e = 0; e < edges.n_edges(); ++e) {
    const EdgeUse* u = edges.uses_begin(e);
    if (edges.n_uses(e) == 2) join(fans, u[0], u[1]);
    if (edges.n_uses(e) <= 2) continue;
    const auto [i, j] = kept_pair(mesh, edges, e);
    join(fans, u[i], u[j]);
    ++r.edges_resolved;
    r.faces_detached += edges.n_uses(e) - 2;
  }
  join_degenerate_corners(mesh, fans);
  r.vertices_added += split_by_fans(mesh, fans).vertices_added;
  // A detached face whose fan reaches the edge twice still shares it: detach it alone.
  const EdgeTable after = build_edge_table(mesh);
  for (std::size_t e = 0; e < after.n_edges(); ++e) {
    if (after.n_uses(e) <= 2) continue;
    std::vector<int> faces;
    for (const EdgeUse* u = after.uses_begin(e); u < after.uses_end(e); ++u) faces.push_back(u->face);
    const auto [i, j] = kept_pair(mesh, after, e);
    for (std::size_t k = 0; k < faces.size(); ++k) {
      if (k == i || k == j) continue;
      Triangle& t = mesh.triangles[static_cast<std::size_t>(faces[k])];
      for (int& v : t)
        if (v == after.vertices[e][0] || v == after.vertices[e][1]) {
          mesh.points.push_back(mesh.points[static_cast<std::size_t>(v)]);
          v = static_cast<int>(mesh.points.size() - 1);
          ++r.vertices_added;
        }
      ++r.faces_isolated;
    }
  }
  return r;
}

}  // namespace msp
