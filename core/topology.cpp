#include "msp/core/topology.h"

#include "msp/core/union_find.h"

#include <algorithm>
#include <cstdint>
#include <deque>

namespace msp {

namespace {

//! Corner (3 f + k) of the edge use's endpoint `which` (0: vertices[0], 1: vertices[1]).
std::size_t endpoint_corner(const EdgeUse& u, int which) {
  const bool at_tail = (which == 0) == u.forward;  // tail of the face's traversal is triangles[f][corner]
  return 3 * static_cast<std::size_t>(u.face) + static_cast<std::size_t>(at_tail ? u.corner : (u.corner + 1) % 3);
}

void label_components(const TriangleMesh& mesh, Topology& topo) {
  UnionFind sets(mesh.n_vertices());
  for (const Triangle& t : mesh.triangles) {
    sets.unite(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]));
    sets.unite(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[2]));
  }
  std::vector<int> label_of_root(mesh.n_vertices(), -1);
  topo.face_component.resize(mesh.n_faces());
  topo.vertex_component.assign(mesh.n_vertices(), -1);
  int n = 0;
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    int& label = label_of_root[sets.find(static_cast<std::size_t>(mesh.triangles[f][0]))];
    if (label < 0) label = n++;
    topo.face_component[f] = label;
    for (int v : mesh.triangles[f]) topo.vertex_component[static_cast<std::size_t>(v)] = label;
  }
  topo.components.resize(static_cast<std::size_t>(n));
}

void find_non_manifold(const TriangleMesh& mesh, const EdgeTable& edges, Topology& topo) {
  // Edges with more than two faces.
  for (std::size_t e = 0; e < edges.n_edges(); ++e)
    if (edges.n_uses(e) > 2) {
      topo.non_manifold_edges.add({edges.vertices[e][0], edges.vertices[e][1], static_cast<int>(edges.n_uses(e))});
      topo.components[static_cast<std::size_t>(topo.face_component[static_cast<std::size_t>(edges.uses_begin(e)->face)])]
          .manifold = false;
    }
  // Vertices whose faces form more than one fan: corners are joined across every edge they
  // share (non-manifold edges included, so those are not counted twice).
  UnionFind fans(3 * mesh.n_faces());
  for (std::size_t e = 0; e < edges.n_edges(); ++e) {
    const EdgeUse* first = edges.uses_begin(e);
    for (const EdgeUse* u = first + 1; u != edges.uses_end(e); ++u)
      for (int which = 0; which < 2; ++which) fans.unite(endpoint_corner(*first, which), endpoint_corner(*u, which));
  }
  for (std::size_t f = 0; f < mesh.n_faces(); ++f)  // a degenerate face's repeated vertex is one corner
    for (int k = 0; k < 3; ++k)
      for (int j = k + 1; j < 3; ++j)
        if (mesh.triangles[f][k] == mesh.triangles[f][j]) fans.unite(3 * f + k, 3 * f + j);
  std::vector<std::pair<int, std::size_t>> vertex_fan;
  vertex_fan.reserve(3 * mesh.n_faces());
  for (std::size_t c = 0; c < 3 * mesh.n_faces(); ++c)
    vertex_fan.emplace_back(mesh.triangles[c / 3][c % 3], fans.find(c));
  std::sort(vertex_fan.begin(), vertex_fan.end());
  vertex_fan.erase(std::unique(vertex_fan.begin(), vertex_fan.end()), vertex_fan.end());
  for (std::size_t i = 0; i < vertex_fan.size();) {
    std::size_t j = i;
    while (j < vertex_fan.size() && vertex_fan[j].first == vertex_fan[i].first) ++j;
    if (j - i > 1) {
      const int v = vertex_fan[i].first;
      topo.non_manifold_vertices.add({v, static_cast<int>(j - i)});
      topo.components[static_cast<std::size_t>(topo.vertex_component[static_cast<std::size_t>(v)])].manifold = false;
    }
    i = j;
  }
}

//! Breadth-first propagation of a consistent orientation across two-face edges.
void orient(const TriangleMesh& mesh, const EdgeTable& edges, Topology& topo) {
  std::vector<signed char>& sign = topo.face_orientation;
  sign.assign(mesh.n_faces(), 0);
  std::vector<bool> conflict(topo.components.size(), false);
  for (std::size_t e = 0; e < edges.n_edges(); ++e)
    if (edges.n_uses(e) == 2) {
      const EdgeUse& a = edges.uses_begin(e)[0];
      const EdgeUse& b = edges.uses_begin(e)[1];
      if (a.face != b.face && a.forward == b.forward) topo.inconsistent_edges.add({edges.vertices[e][0], edges.vertices[e][1]});
    }
  std::deque<int> queue;
  for (std::size_t seed = 0; seed < mesh.n_faces(); ++seed) {
    if (sign[seed] != 0) continue;
    sign[seed] = 1;
    queue.push_back(static_cast<int>(seed));
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      for (int k = 0; k < 3; ++k) {
        const int e = edges.face_edge[3 * static_cast<std::size_t>(f) + static_cast<std::size_t>(k)];
        if (e < 0 || edges.n_uses(static_cast<std::size_t>(e)) != 2) continue;
        const EdgeUse* u = edges.uses_begin(static_cast<std::size_t>(e));
        const EdgeUse& mine = u[0].face == f && u[0].corner == k ? u[0] : u[1];
        const EdgeUse& other = &mine == &u[0] ? u[1] : u[0];
        if (other.face == f) continue;
        // Consistent iff the two faces traverse the edge in opposite directions after flipping.
        const signed char want = static_cast<signed char>(mine.forward == other.forward ? -sign[f] : sign[f]);
        signed char& s = sign[static_cast<std::size_t>(other.face)];
        if (s == 0) {
          s = want;
          queue.push_back(other.face);
        } else if (s != want) {
          conflict[static_cast<std::size_t>(topo.face_component[static_cast<std::size_t>(f)])] = true;
        }
      }
    }
  }
  // Fewest flips: per orientable component, keep the majority orientation.
  std::vector<long> balance(topo.components.size(), 0);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) balance[static_cast<std::size_t>(topo.face_component[f])] += sign[f];
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const auto c = static_cast<std::size_t>(topo.face_component[f]);
    if (conflict[c]) sign[f] = 1;  // nothing consistent to offer
    else if (balance[c] < 0) sign[f] = static_cast<signed char>(-sign[f]);
  }
  for (std::size_t c = 0; c < conflict.size(); ++c)
    if (conflict[c]) {
      topo.components[c].orientable = false;
      topo.non_orientable_components.add({static_cast<int>(c)});
    }
}

//! Boundary halfedges are face sides without a twin: the side a->b (in the corrected
//! orientation) of an edge no face traverses b->a. On a manifold that is exactly the edges
//! with one face; on a non-manifold edge it is the unpaired direction, if any. Loops follow
//! the sides' direction, take the first unused side (in file order) at a junction, and close
//! when they return to their first vertex.
void trace_boundary_loops(const TriangleMesh& mesh, const EdgeTable& edges, Topology& topo) {
  struct Side {
    std::size_t order;  // smallest 3 f + corner among the uses, i.e. file order
    int from, to;
  };
  std::vector<Side> boundary;
  for (std::size_t e = 0; e < edges.n_edges(); ++e) {
    const std::size_t n = edges.n_uses(e);
    if (n == 2) continue;
    std::size_t forward = 0, backward = 0, first = SIZE_MAX;
    for (const EdgeUse* u = edges.uses_begin(e); u != edges.uses_end(e); ++u) {
      const bool fwd = u->forward == (topo.face_orientation[static_cast<std::size_t>(u->face)] > 0);
      (fwd ? forward : backward) += 1;
      first = std::min(first, 3 * static_cast<std::size_t>(u->face) + static_cast<std::size_t>(u->corner));
    }
    const auto [a, b] = edges.vertices[e];
    if (backward == 0) boundary.push_back({first, a, b});
    else if (forward == 0) boundary.push_back({first, b, a});
  }
  std::sort(boundary.begin(), boundary.end(), [](const Side& x, const Side& y) { return x.order < y.order; });

  // Per vertex: outgoing sides first (in file order), then incoming ones (used only where the
  // orientation cannot be made consistent, e.g. along a Moebius strip's boundary).
  std::vector<std::size_t> start(mesh.n_vertices() + 1, 0);
  for (const Side& d : boundary) {
    ++start[static_cast<std::size_t>(d.from) + 1];
    ++start[static_cast<std::size_t>(d.to) + 1];
  }
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) start[v + 1] += start[v];
  std::vector<std::size_t> incident(start.back()), fill(start.begin(), start.end() - 1);
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      const int v = pass == 0 ? boundary[i].from : boundary[i].to;
      incident[fill[static_cast<std::size_t>(v)]++] = i;
    }
  std::vector<bool> used(boundary.size(), false);
  auto next_side = [&](int v) -> long {
    for (std::size_t k = start[static_cast<std::size_t>(v)]; k < start[static_cast<std::size_t>(v) + 1]; ++k)
      if (!used[incident[k]]) return static_cast<long>(incident[k]);
    return -1;
  };
  for (std::size_t i0 = 0; i0 < boundary.size(); ++i0) {
    if (used[i0]) continue;
    BoundaryLoop loop;
    loop.component = topo.vertex_component[static_cast<std::size_t>(boundary[i0].from)];
    const int first = boundary[i0].from;
    int at = first;
    for (long i = static_cast<long>(i0); i >= 0; i = at == first ? -1 : next_side(at)) {
      used[static_cast<std::size_t>(i)] = true;
      const Side& d = boundary[static_cast<std::size_t>(i)];
      const int to = d.from == at ? d.to : d.from;
      loop.vertices.push_back(at);
      loop.length += (mesh.points[static_cast<std::size_t>(to)] - mesh.points[static_cast<std::size_t>(at)]).norm();
      at = to;
    }
    topo.boundary_loops.push_back(std::move(loop));
  }
}

}  // namespace

Topology compute_topology(const TriangleMesh& mesh, const EdgeTable& edges) {
  Topology topo;
  topo.stored_vertices = mesh.n_vertices();
  topo.faces = mesh.n_faces();
  topo.edges = edges.n_edges();
  label_components(mesh, topo);
  find_non_manifold(mesh, edges, topo);
  orient(mesh, edges, topo);
  trace_boundary_loops(mesh, edges, topo);

  for (int c : topo.vertex_component)
    if (c >= 0) {
      ++topo.used_vertices;
      ++topo.components[static_cast<std::size_t>(c)].vertices;
    }
  for (int c : topo.face_component) ++topo.components[static_cast<std::size_t>(c)].faces;
  for (std::size_t e = 0; e < edges.n_edges(); ++e)
    ++topo.components[static_cast<std::size_t>(topo.face_component[static_cast<std::size_t>(edges.uses_begin(e)->face)])].edges;
  for (const BoundaryLoop& loop : topo.boundary_loops) ++topo.components[static_cast<std::size_t>(loop.component)].boundary_loops;
  for (ComponentTopology& c : topo.components) {
    c.euler_characteristic = static_cast<long>(c.vertices) - static_cast<long>(c.edges) + static_cast<long>(c.faces);
    const long twice_genus = 2 - c.euler_characteristic - static_cast<long>(c.boundary_loops);
    if (c.manifold && c.orientable && twice_genus >= 0 && twice_genus % 2 == 0) c.genus = static_cast<int>(twice_genus / 2);
    topo.manifold = topo.manifold && c.manifold;
    topo.orientable = topo.orientable && c.orientable;
  }
  topo.euler_characteristic =
      static_cast<long>(topo.used_vertices) - static_cast<long>(topo.edges) + static_cast<long>(topo.faces);
  if (topo.components.size() == 1) topo.genus = topo.components[0].genus;
  return topo;
}

}  // namespace msp
