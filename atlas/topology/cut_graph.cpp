#include "msp/atlas/topology/cut_graph.h"

#include "msp/core/stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/core/errors.h"
#include "msp/core/union_find.h"

namespace msp {
namespace {


std::size_t at(int i) { return static_cast<std::size_t>(i); }

//! GF(2) rank of a small dense matrix (rows as bit vectors in vector<char>).
int gf2_rank(std::vector<std::vector<char>> m) {
  int rank = 0;
  const int rows = static_cast<int>(m.size());
  const int cols = rows == 0 ? 0 : static_cast<int>(m[0].size());
  for (int c = 0; c < cols && rank < rows; ++c) {
    int pivot = -1;
    for (int r = rank; r < rows; ++r)
      if (m[at(r)][at(c)]) {
        pivot = r;
        break;
      }
    if (pivot < 0) continue;
    std::swap(m[at(pivot)], m[at(rank)]);
    for (int r = 0; r < rows; ++r)
      if (r != rank && m[at(r)][at(c)])
        for (int k = 0; k < cols; ++k) m[at(r)][at(k)] ^= m[at(rank)][at(k)];
    ++rank;
  }
  return rank;
}

}  // namespace

int side_tail(const IntrinsicTriangulation& tri, int side) { return side >= 0 ? tri.tail(side) : tri.head(~side); }
int side_head(const IntrinsicTriangulation& tri, int side) { return side >= 0 ? tri.head(side) : tri.tail(~side); }
int reverse_side(const IntrinsicTriangulation& tri, int side) {
  if (side < 0) return ~side;
  const int t = tri.twin(side);
  return t >= 0 ? t : ~side;
}

bool CutGraphOptions::is_valid(std::string* why) const {
  if (base_vertex < -1) {
    if (why) *why = "cut graph: base_vertex " + std::to_string(base_vertex) + " is negative (use -1 for automatic)";
    return false;
  }
  return true;
}

namespace {

//! Vertex → side adjacency in compressed rows: the sides leaving v are side[offset[v] .. offset[v+1]),
//! every edge in both directions.
struct SideAdjacency {
  std::vector<int> offset, side;
  int degree(int v) const { return offset[at(v) + 1] - offset[at(v)]; }
};

SideAdjacency side_adjacency(const IntrinsicTriangulation& tri) {
  const int nv = tri.n_vertices(), ne = tri.n_edges();
  SideAdjacency a;
  a.offset.assign(at(nv) + 1, 0);
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e);
    ++a.offset[at(tri.tail(h)) + 1];
    ++a.offset[at(tri.head(h)) + 1];
  }
  for (int v = 0; v < nv; ++v) a.offset[at(v) + 1] += a.offset[at(v)];
  a.side.resize(at(a.offset[at(nv)]));
  std::vector<int> fill(a.offset.begin(), a.offset.end() - 1);
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e);
    a.side[at(fill[at(tri.tail(h))]++)] = h;
    a.side[at(fill[at(tri.head(h))]++)] = reverse_side(tri, h);
  }
  return a;
}

//! Shortest-path tree from base (Dijkstra): per vertex the side from its parent (−1 at base).
//! The first vertex reached on a boundary loop pulls the whole loop into the tree along its
//! sides at no cost, so each boundary loop misses exactly one side of T; a vertex on several
//! loops belongs to the first. \throw InvalidInput if some vertex cannot be reached.
std::vector<int> shortest_path_tree(const IntrinsicTriangulation& tri, const SideAdjacency& adj, int base,
                                    const std::vector<BoundaryLoopSides>& bloops) {
  const int nv = tri.n_vertices();
  std::vector<int> bloop_of(at(nv), -1), bpos_of(at(nv), -1);  // per vertex its (loop, position)
  for (std::size_t l = 0; l < bloops.size(); ++l)
    for (std::size_t k = 0; k < bloops[l].vertices.size(); ++k) {
      const int v = bloops[l].vertices[k];
      if (bloop_of[at(v)] < 0) {
        bloop_of[at(v)] = static_cast<int>(l);
        bpos_of[at(v)] = static_cast<int>(k);
      }
    }
  std::vector<char> bloop_done(bloops.size(), 0);
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> key(at(nv), inf);
  std::vector<int> parent_side(at(nv), -1);
  std::vector<char> done(at(nv), 0), claimed(at(nv), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  key[at(base)] = 0.0;
  heap.push({0.0, base});
  int n_done = 0;
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (done[at(v)] || d > key[at(v)]) continue;
    done[at(v)] = 1;
    ++n_done;
    const int l = bloop_of[at(v)];
    if (l >= 0 && !bloop_done[at(l)]) {
      bloop_done[at(l)] = 1;
      const BoundaryLoopSides& bl = bloops[at(l)];
      const int n = static_cast<int>(bl.halfedges.size());
      const int k0 = bpos_of[at(v)];
      for (int j = 1; j < n; ++j) {
        const int w = bl.vertices[at((k0 + j) % n)];
        if (done[at(w)] || claimed[at(w)]) continue;
        claimed[at(w)] = 1;
        key[at(w)] = d;
        parent_side[at(w)] = bl.halfedges[at((k0 + j - 1) % n)];
        heap.push({d, w});
      }
    }
    for (int a = adj.offset[at(v)]; a < adj.offset[at(v) + 1]; ++a) {
      const int s = adj.side[at(a)];
      const int w = side_head(tri, s);
      if (done[at(w)] || claimed[at(w)]) continue;
      const double dw = d + tri.length(side_edge(tri, s));
      if (dw < key[at(w)]) {
        key[at(w)] = dw;
        parent_side[at(w)] = s;
        heap.push({dw, w});
      }
    }
  }
  if (n_done != nv) {
    int missing = 0;
    while (done[at(missing)]) ++missing;
    throw InvalidInput("cut graph: the triangulation is not connected (vertex " + std::to_string(missing) +
                       " cannot be reached from base vertex " + std::to_string(base) + ")");
  }
  return parent_side;
}

//! Marks the tree's edges in in_tree and returns the true tree distances (metric lengths along
//! T), computed in an order where parents come first.
std::vector<double> tree_distances(const IntrinsicTriangulation& tri, const std::vector<int>& parent_side, int base,
                                   std::vector<char>& in_tree) {
  const int nv = tri.n_vertices();
  in_tree.assign(at(tri.n_edges()), 0);
  std::vector<std::vector<int>> children(at(nv));
  for (int v = 0; v < nv; ++v)
    if (v != base) {
      in_tree[at(side_edge(tri, parent_side[at(v)]))] = 1;
      children[at(side_tail(tri, parent_side[at(v)]))].push_back(v);
    }
  std::vector<double> distance(at(nv), 0.0);
  std::vector<int> stack{base};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int w : children[at(v)]) {
      distance[at(w)] = distance[at(v)] + tri.length(side_edge(tri, parent_side[at(w)]));
      stack.push_back(w);
    }
  }
  return distance;
}

//! Cotree: maximum spanning tree of the dual graph (interior edges not in T), by σ.
std::vector<char> cotree(const IntrinsicTriangulation& tri, const std::vector<char>& in_tree, const std::vector<double>& sig) {
  const int ne = tri.n_edges();
  std::vector<int> candidates;
  for (int e = 0; e < ne; ++e)
    if (!in_tree[at(e)] && !tri.is_boundary_edge(e)) candidates.push_back(e);
  std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) { return sig[at(a)] > sig[at(b)]; });
  std::vector<char> in_cotree(at(ne), 0);
  UnionFind faces(at(tri.n_faces()));
  for (int e : candidates) {
    const int h = tri.edge_halfedge(e);
    if (faces.unite(at(tri.face(h)), at(tri.face(tri.twin(h))))) in_cotree[at(e)] = 1;
  }
  return in_cotree;
}

//! Appends to cut the loop closed by edge e: the tree path from the base to tail(e), e, and the
//! path back from head(e).
void add_loop(const IntrinsicTriangulation& tri, const std::vector<int>& parent_side, int e, CutLoopKind kind,
              int boundary_index, CutGraph& cut) {
  auto path_from_base = [&](int v) {
    std::vector<int> path;
    while (v != cut.base_vertex) {
      path.push_back(parent_side[at(v)]);
      v = side_tail(tri, parent_side[at(v)]);
    }
    std::reverse(path.begin(), path.end());
    return path;
  };
  const int h = tri.edge_halfedge(e);
  std::vector<int> loop = path_from_base(tri.tail(h));
  loop.push_back(h);
  std::vector<int> back = path_from_base(tri.head(h));
  for (auto it = back.rbegin(); it != back.rend(); ++it) loop.push_back(reverse_side(tri, *it));
  double len = 0.0;
  for (int s : loop) len += tri.length(side_edge(tri, s));
  cut.loops.push_back(std::move(loop));
  cut.loop_kind.push_back(kind);
  cut.loop_closing_side.push_back(h);
  cut.loop_boundary_index.push_back(boundary_index);
  cut.loop_length.push_back(len);
}

}  // namespace

CutGraph compute_cut_graph(const IntrinsicTriangulation& tri, const CutGraphOptions& options) {
  const auto t0 = Clock::now();
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  const int nv = tri.n_vertices(), ne = tri.n_edges(), nf = tri.n_faces();
  if (nv == 0 || nf == 0) throw InvalidInput("cut graph: the triangulation has no faces");
  if (options.base_vertex >= nv)
    throw InvalidInput("cut graph: base vertex " + std::to_string(options.base_vertex) + " out of range [0, " +
                       std::to_string(nv) + ")");

  const SideAdjacency adj = side_adjacency(tri);
  CutGraph cut;
  if (options.base_vertex >= 0) {
    cut.base_vertex = options.base_vertex;
  } else {  // the vertex of highest degree, the first of them
    cut.base_vertex = 0;
    for (int v = 1; v < nv; ++v)
      if (adj.degree(v) > adj.degree(cut.base_vertex)) cut.base_vertex = v;
  }
  const std::vector<BoundaryLoopSides> bloops = boundary_loops(tri);
  cut.n_boundary_loops = static_cast<int>(bloops.size());
  const std::vector<int> parent_side = shortest_path_tree(tri, adj, cut.base_vertex, bloops);
  std::vector<char> in_tree;
  cut.distance = tree_distances(tri, parent_side, cut.base_vertex, in_tree);
  std::vector<double> sig(at(ne), 0.0);  // σ(e) = d(tail) + ℓ_e + d(head)
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e);
    sig[at(e)] = cut.distance[at(tri.tail(h))] + tri.length(e) + cut.distance[at(tri.head(h))];
  }
  const std::vector<char> in_cotree = cotree(tri, in_tree, sig);

  // Leftover edges close the loops.
  std::vector<int> handle_edges, boundary_edges;
  for (int e = 0; e < ne; ++e)
    if (!in_tree[at(e)] && !in_cotree[at(e)]) (tri.is_boundary_edge(e) ? boundary_edges : handle_edges).push_back(e);
  std::stable_sort(handle_edges.begin(), handle_edges.end(), [&](int a, int b) { return sig[at(a)] < sig[at(b)]; });
  std::vector<int> boundary_index_of_edge(at(ne), -1);
  for (std::size_t l = 0; l < bloops.size(); ++l)
    for (int h : bloops[l].halfedges) boundary_index_of_edge[at(tri.edge(h))] = static_cast<int>(l);
  std::stable_sort(boundary_edges.begin(), boundary_edges.end(),
                   [&](int a, int b) { return boundary_index_of_edge[at(a)] < boundary_index_of_edge[at(b)]; });

  const int chi = tri.euler_characteristic();
  cut.genus = (2 - chi - cut.n_boundary_loops) / 2;
  for (int e : handle_edges) add_loop(tri, parent_side, e, CutLoopKind::handle, -1, cut);
  for (int e : boundary_edges) add_loop(tri, parent_side, e, CutLoopKind::boundary, boundary_index_of_edge[at(e)], cut);

  index_cut_edges(tri, cut);
  cut.seconds = seconds_since(t0);

  if (options.verify) {
    const auto t1 = Clock::now();
    cut.check = check_cut_graph(tri, cut);
    cut.verify_seconds = seconds_since(t1);
  }
  return cut;
}

void index_cut_edges(const IntrinsicTriangulation& tri, CutGraph& cut) {
  const int ne = tri.n_edges();
  cut.is_cut_edge.assign(at(ne), 0);
  cut.loop_of_edge.assign(at(ne), -1);
  cut.loop_count_of_edge.assign(at(ne), 0);
  cut.total_cut_length = 0;
  std::vector<int> last(at(ne), -1);  // last loop counted on each edge
  for (int k = 0; k < static_cast<int>(cut.loops.size()); ++k)
    for (int s : cut.loops[at(k)]) {
      const int e = side_edge(tri, s);
      if (last[at(e)] == k) continue;  // a loop may run an edge twice (shared tree path)
      last[at(e)] = k;
      if (cut.loop_of_edge[at(e)] < 0) cut.loop_of_edge[at(e)] = k;
      ++cut.loop_count_of_edge[at(e)];
      if (!tri.is_boundary_edge(e)) cut.is_cut_edge[at(e)] = 1;
    }
  for (int e = 0; e < ne; ++e)
    if (cut.is_cut_edge[at(e)]) cut.total_cut_length += tri.length(e);
}

CutSurface cut_open(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge) {
  const int nh = tri.n_halfedges(), ne = tri.n_edges(), nf = tri.n_faces();
  auto cut_at = [&](int h) { return tri.twin(h) < 0 || is_cut_edge[at(tri.edge(h))]; };
  CutSurface s;
  s.n_faces = nf;
  // Corners glue across every uncut interior side: corner h ~ corner next(twin h) (both at
  // tail h), corner next(h) ~ corner twin(h) (both at head h).
  UnionFind corners(at(nh));
  UnionFind faces(at(nf));
  int n_cut = 0;
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e), t = tri.twin(h);
    if (t < 0) continue;
    if (is_cut_edge[at(e)]) {
      ++n_cut;
      continue;
    }
    corners.unite(at(h), at(tri.next(t)));
    corners.unite(at(tri.next(h)), at(t));
    faces.unite(at(tri.face(h)), at(tri.face(t)));
  }
  s.corner_vertex.assign(at(nh), -1);
  std::vector<int> id(at(nh), -1);
  for (int h = 0; h < nh; ++h) {
    const std::size_t r = corners.find(at(h));
    if (id[r] < 0) {
      id[r] = s.n_vertices++;
      s.original_vertex.push_back(tri.tail(h));
    }
    s.corner_vertex[at(h)] = id[r];
  }
  s.n_edges = ne + n_cut;
  s.euler_characteristic = s.n_vertices - s.n_edges + s.n_faces;
  for (int f = 0; f < nf; ++f)
    if (faces.find(at(f)) == at(f)) ++s.n_components;
  // Boundary loops of the cut surface: from a boundary side h, the next one leaves head(h);
  // rotate around it through the uncut sides.
  std::vector<char> seen(at(nh), 0);
  for (int h0 = 0; h0 < nh; ++h0) {
    if (!cut_at(h0) || seen[at(h0)]) continue;
    std::vector<int> loop;
    for (int h = h0; !seen[at(h)];) {
      seen[at(h)] = 1;
      loop.push_back(h);
      int g = tri.next(h);
      while (!cut_at(g)) g = tri.next(tri.twin(g));
      h = g;
    }
    s.boundary.push_back(std::move(loop));
  }
  s.is_disk = s.n_components == 1 && s.euler_characteristic == 1 && s.boundary.size() == 1;
  return s;
}

namespace {

//! Records m as the check's message unless an earlier check failed.
void fail(CutGraphCheck& c, const std::string& m) {
  if (c.message.empty()) c.message = m;
}

//! Loops are closed paths through the base.
void check_paths_closed(const IntrinsicTriangulation& tri, const CutGraph& cut, CutGraphCheck& c) {
  c.paths_closed = true;
  for (int k = 0; k < static_cast<int>(cut.loops.size()) && c.paths_closed; ++k) {
    const std::vector<int>& loop = cut.loops[at(k)];
    if (loop.empty() || side_tail(tri, loop.front()) != cut.base_vertex ||
        side_head(tri, loop.back()) != cut.base_vertex) {
      c.paths_closed = false;
      fail(c, "loop " + std::to_string(k) + " does not start and end at the base vertex");
    }
    for (std::size_t i = 0; i + 1 < loop.size() && c.paths_closed; ++i)
      if (side_head(tri, loop[i]) != side_tail(tri, loop[i + 1])) {
        c.paths_closed = false;
        fail(c, "loop " + std::to_string(k) + " breaks after side " + std::to_string(i));
      }
  }
}

//! Per-edge data agree with the loops.
void check_cut_edges(const IntrinsicTriangulation& tri, const CutGraph& cut, CutGraphCheck& c) {
  const int ne = tri.n_edges();
  c.cut_edges_match = static_cast<int>(cut.is_cut_edge.size()) == ne && static_cast<int>(cut.loop_of_edge.size()) == ne;
  if (!c.cut_edges_match) {
    fail(c, "per-edge cut data have the wrong size");
    return;
  }
  std::vector<int> first(at(ne), -1);
  for (int k = static_cast<int>(cut.loops.size()) - 1; k >= 0; --k)
    for (int s : cut.loops[at(k)]) first[at(side_edge(tri, s))] = k;
  for (int e = 0; e < ne && c.cut_edges_match; ++e) {
    const bool on_loop = first[at(e)] >= 0;
    if (cut.loop_of_edge[at(e)] != first[at(e)] ||
        (cut.is_cut_edge[at(e)] != 0) != (on_loop && !tri.is_boundary_edge(e))) {
      c.cut_edges_match = false;
      fail(c, "per-edge cut data disagree with the loops at edge " + std::to_string(e));
    }
  }
}

//! Handle letters once each way, boundary letters once (+); fills the (last) position of each
//! loop's + and − letter.
void check_letter_pairing(const CutGraph& cut, CutGraphCheck& c, std::vector<int>& pos_plus, std::vector<int>& pos_minus) {
  const int n_loops = static_cast<int>(cut.loops.size());
  std::vector<int> plus(at(n_loops), 0), minus(at(n_loops), 0);
  pos_plus.assign(at(n_loops), -1);
  pos_minus.assign(at(n_loops), -1);
  for (std::size_t i = 0; i < c.boundary_word.size(); ++i) {
    const int l = c.boundary_word[i];
    const int k = std::abs(l) - 1;
    if (l > 0) {
      ++plus[at(k)];
      pos_plus[at(k)] = static_cast<int>(i);
    } else {
      ++minus[at(k)];
      pos_minus[at(k)] = static_cast<int>(i);
    }
  }
  c.letters_paired = true;
  for (int k = 0; k < n_loops; ++k) {
    const bool handle = cut.loop_kind[at(k)] == CutLoopKind::handle;
    if (plus[at(k)] != 1 || minus[at(k)] != (handle ? 1 : 0)) {
      c.letters_paired = false;
      fail(c, "loop " + std::to_string(k) + " appears " + std::to_string(plus[at(k)]) + " times forward and " +
                  std::to_string(minus[at(k)]) + " times backward in the boundary word");
    }
  }
}

//! Vertex classes of the glued polygon: side i runs from corner i to corner i+1; a handle
//! letter's two tail corners (and two head corners) are identified, a boundary letter's tail
//! and head.
int schema_vertex_classes(const CutGraph& cut, const std::vector<int>& word) {
  const int n = static_cast<int>(word.size());
  if (n == 0) return 1;  // genus 0, one boundary at the base: the empty word
  const int n_loops = static_cast<int>(cut.loops.size());
  UnionFind pc(at(n));
  std::vector<int> tail_corner(at(n_loops), -1), head_corner(at(n_loops), -1);
  for (int i = 0; i < n; ++i) {
    const int l = word[at(i)];
    const int k = std::abs(l) - 1;
    const int tc = l > 0 ? i : (i + 1) % n, hc = l > 0 ? (i + 1) % n : i;
    if (cut.loop_kind[at(k)] == CutLoopKind::boundary) {
      pc.unite(at(tc), at(hc));  // a boundary letter is a loop at its boundary vertex
    } else if (tail_corner[at(k)] < 0) {
      tail_corner[at(k)] = tc;
      head_corner[at(k)] = hc;
    } else {
      pc.unite(at(tail_corner[at(k)]), at(tc));
      pc.unite(at(head_corner[at(k)]), at(hc));
    }
  }
  int classes = 0;
  for (int i = 0; i < n; ++i)
    if (pc.find(at(i)) == at(i)) ++classes;
  return classes;
}

//! GF(2) rank of the interleaving of handle letters: x and y cross iff exactly one occurrence
//! of y lies between the two of x.
int handle_intersection_rank(const CutGraph& cut, const std::vector<int>& pos_plus, const std::vector<int>& pos_minus) {
  std::vector<int> handles;
  for (int k = 0; k < static_cast<int>(cut.loops.size()); ++k)
    if (cut.loop_kind[at(k)] == CutLoopKind::handle) handles.push_back(k);
  const std::size_t m = handles.size();
  std::vector<std::vector<char>> inter(m, std::vector<char>(m, 0));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      if (i == j) continue;
      const int a0 = std::min(pos_plus[at(handles[i])], pos_minus[at(handles[i])]);
      const int a1 = std::max(pos_plus[at(handles[i])], pos_minus[at(handles[i])]);
      auto inside = [&](int p) { return p > a0 && p < a1; };
      inter[i][j] = inside(pos_plus[at(handles[j])]) != inside(pos_minus[at(handles[j])]) ? 1 : 0;
    }
  return gf2_rank(inter);
}

//! Canonical: the handle word, cyclically, splits into blocks x y x⁻¹ y⁻¹.
bool is_canonical_word(const CutGraph& cut, const std::vector<int>& word) {
  std::vector<int> hw;
  for (int l : word)
    if (cut.loop_kind[at(std::abs(l) - 1)] == CutLoopKind::handle) hw.push_back(l);
  const std::size_t q = hw.size();
  bool canonical = q == 0;
  for (std::size_t r = 0; r < 4 && q > 0 && q % 4 == 0 && !canonical; ++r) {
    bool all = true;
    for (std::size_t b = 0; b < q && all; b += 4) {
      const int x = hw[(r + b) % q], y = hw[(r + b + 1) % q];
      all = std::abs(x) != std::abs(y) && hw[(r + b + 2) % q] == -x && hw[(r + b + 3) % q] == -y;
    }
    canonical = all;
  }
  return canonical;
}

}  // namespace

std::vector<int> cut_boundary_word(const IntrinsicTriangulation& tri, const CutGraph& cut, const std::vector<int>& boundary) {
  const int n_loops = static_cast<int>(cut.loops.size());
  std::vector<int> letter_of_edge(at(tri.n_edges()), 0);
  for (int k = 0; k < n_loops; ++k) letter_of_edge[at(side_edge(tri, cut.loop_closing_side[at(k)]))] = k + 1;
  std::vector<int> word;
  for (int h : boundary) {
    const int l = letter_of_edge[at(tri.edge(h))];
    if (l == 0) continue;
    word.push_back(h == cut.loop_closing_side[at(l - 1)] ? l : -l);
  }
  return word;
}

CutGraphCheck check_cut_graph(const IntrinsicTriangulation& tri, const CutGraph& cut) {
  CutGraphCheck c;
  check_paths_closed(tri, cut, c);
  check_cut_edges(tri, cut, c);
  if (!c.cut_edges_match) return c;

  const CutSurface s = cut_open(tri, cut.is_cut_edge);
  c.euler_characteristic = s.euler_characteristic;
  c.n_boundary_loops = static_cast<int>(s.boundary.size());
  c.n_components = s.n_components;
  c.is_disk = s.is_disk;
  if (!c.is_disk) {
    fail(c, "cutting does not give a disk: chi = " + std::to_string(s.euler_characteristic) + ", " +
                std::to_string(s.boundary.size()) + " boundary loops, " + std::to_string(s.n_components) + " components");
  } else {
    c.boundary_word = cut_boundary_word(tri, cut, s.boundary[0]);
    std::vector<int> pos_plus, pos_minus;
    check_letter_pairing(cut, c, pos_plus, pos_minus);
    if (c.letters_paired) {
      c.schema_vertices = schema_vertex_classes(cut, c.boundary_word);
      c.intersection_rank = handle_intersection_rank(cut, pos_plus, pos_minus);
      c.canonical = is_canonical_word(cut, c.boundary_word);
      if (c.schema_vertices != 1)
        fail(c, "the boundary word glues to " + std::to_string(c.schema_vertices) + " vertices, not 1");
      if (c.intersection_rank != 2 * cut.genus)
        fail(c, "intersection rank " + std::to_string(c.intersection_rank) + " != 2g = " + std::to_string(2 * cut.genus));
    }
  }
  c.ok = c.message.empty();
  return c;
}

}  // namespace msp
