#include "msp/atlas/topology/cut_disk_development.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <tuple>

#include "msp/core/errors.h"
#include "msp/core/union_find.h"

namespace msp {
namespace {

bool cut(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge, int e) {
  return is_cut_edge[static_cast<std::size_t>(e)] != 0 || tri.is_boundary_edge(e);
}

}  // namespace

CutDiskSlices slice_cut_surface(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge) {
  CutDiskSlices s;
  const int nh = tri.n_halfedges();
  UnionFind uf(nh);
  int n_cut_interior = 0, n_boundary = 0, n_glued = 0;
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e), o = tri.twin(h);
    if (o < 0) {
      ++n_boundary;
    } else if (is_cut_edge[static_cast<std::size_t>(e)] != 0) {
      ++n_cut_interior;
    } else {
      ++n_glued;
      uf.unite(h, tri.next(o));  // tail(h) = head(o)
      uf.unite(tri.next(h), o);  // head(h) = tail(o)
    }
  }
  s.corner_copy.assign(static_cast<std::size_t>(nh), -1);
  std::vector<int> root_of(static_cast<std::size_t>(nh), -1);
  for (int h = 0; h < nh; ++h) {
    const auto r = static_cast<std::size_t>(uf.find(h));
    if (root_of[r] < 0) {
      root_of[r] = static_cast<int>(s.copy_vertex.size());
      s.copy_vertex.push_back(tri.tail(h));
    }
    s.corner_copy[static_cast<std::size_t>(h)] = root_of[r];
  }
  s.euler_characteristic =
      static_cast<int>(s.copy_vertex.size()) - (n_glued + 2 * n_cut_interior + n_boundary) + tri.n_faces();
  return s;
}

int face_farthest_from_cut(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge) {
  const int nf = tri.n_faces();
  std::vector<int> dist(static_cast<std::size_t>(nf), -1), queue;
  queue.reserve(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    int h = tri.face_halfedge(f);
    for (int k = 0; k < 3; ++k, h = tri.next(h))
      if (cut(tri, is_cut_edge, tri.edge(h))) {
        dist[static_cast<std::size_t>(f)] = 0;
        queue.push_back(f);
        break;
      }
  }
  if (queue.empty()) {  // nothing is cut (not a disk): any face will do
    dist[0] = 0;
    queue.push_back(0);
  }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int f = queue[q];
    int h = tri.face_halfedge(f);
    for (int k = 0; k < 3; ++k, h = tri.next(h)) {
      if (cut(tri, is_cut_edge, tri.edge(h))) continue;
      const int g = tri.face(tri.twin(h));
      if (dist[static_cast<std::size_t>(g)] < 0) {
        dist[static_cast<std::size_t>(g)] = dist[static_cast<std::size_t>(f)] + 1;
        queue.push_back(g);
      }
    }
  }
  return static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
}

std::vector<GluingStep> gluing_order(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge,
                                     const std::vector<double>& edge_length, int root_face, const std::string& who) {
  const int nf = tri.n_faces();
  std::vector<GluingStep> order;
  order.reserve(static_cast<std::size_t>(nf));
  std::vector<char> placed(static_cast<std::size_t>(nf), 0);
  using Item = std::tuple<double, int, int>;  // key, face, entering halfedge (in that face)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> front;
  auto len = [&](int h) { return edge_length[static_cast<std::size_t>(tri.edge(h))]; };
  auto push_neighbours = [&](int f, double key) {
    int h = tri.face_halfedge(f);
    for (int k = 0; k < 3; ++k, h = tri.next(h)) {
      if (cut(tri, is_cut_edge, tri.edge(h))) continue;
      const int o = tri.twin(h), g = tri.face(o);
      if (placed[static_cast<std::size_t>(g)]) continue;
      const double arm = std::max(len(tri.next(o)), len(tri.prev(o)));
      front.emplace(key + arm / len(o), g, o);
    }
  };
  placed[static_cast<std::size_t>(root_face)] = 1;
  order.push_back({root_face, -1});
  push_neighbours(root_face, 0.0);
  while (!front.empty()) {
    const auto [key, f, h] = front.top();
    front.pop();
    if (placed[static_cast<std::size_t>(f)]) continue;
    placed[static_cast<std::size_t>(f)] = 1;
    order.push_back({f, h});
    push_neighbours(f, key);
  }
  if (static_cast<int>(order.size()) != nf) {
    const int missing = static_cast<int>(std::find(placed.begin(), placed.end(), 0) - placed.begin());
    throw InvalidInput(who + ": the cut does not leave one piece: face " + std::to_string(missing) +
                       " cannot be reached from face " + std::to_string(root_face) + " across non-cut edges (" +
                       std::to_string(order.size()) + " of " + std::to_string(nf) + " faces reached)");
  }
  return order;
}

}  // namespace msp
