#include "msp/atlas/topology/user_cut_graph.h"

#include <cstddef>

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/core/errors.h"

namespace msp {

namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

std::string where(std::size_t loop, std::size_t position) {
  return "cut loop " + std::to_string(loop) + ", position " + std::to_string(position);
}

//! The side from a to b: an interior halfedge if there is one, else a boundary edge (either way).
int side_between(const IntrinsicTriangulation& tri, const std::vector<std::vector<int>>& out, int a, int b) {
  int boundary_side = 0;
  bool have_boundary = false;
  for (int h : out[at(a)]) {
    if (tri.head(h) != b) continue;
    if (tri.twin(h) >= 0) return h;
    boundary_side = h;
    have_boundary = true;
  }
  if (have_boundary) return boundary_side;
  for (int h : out[at(b)])  // a boundary edge from b to a, traversed backwards
    if (tri.head(h) == a && tri.twin(h) < 0) return ~h;
  return -1 - tri.n_halfedges();  // none
}

}  // namespace

CutGraph cut_graph_from_loops(const IntrinsicTriangulation& tri, const std::vector<std::vector<int>>& loops,
                              const std::vector<std::string>& kinds) {
  if (!kinds.empty() && kinds.size() != loops.size())
    throw InvalidInput("cut graph: " + std::to_string(kinds.size()) + " kinds for " + std::to_string(loops.size()) + " loops");
  if (loops.empty()) throw InvalidInput("cut graph: no loops given");
  std::vector<std::vector<int>> out(at(tri.n_vertices()));
  for (int h = 0; h < tri.n_halfedges(); ++h) out[at(tri.tail(h))].push_back(h);
  CutGraph cut;
  cut.base_vertex = loops.front().empty() ? -1 : loops.front().front();
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const std::vector<int>& v = loops[k];
    if (v.size() < 3) throw InvalidInput(where(k, 0) + ": a loop needs at least two edges");
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] < 0 || v[i] >= tri.n_vertices())
        throw InvalidInput(where(k, i) + ": vertex " + std::to_string(v[i]) + " is out of range [0, " +
                           std::to_string(tri.n_vertices()) + ")");
    if (v.front() != cut.base_vertex || v.back() != cut.base_vertex)
      throw InvalidInput(where(k, 0) + ": the loop must start and end at the base vertex " +
                         std::to_string(cut.base_vertex));
    std::vector<int> sides;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      const int side = side_between(tri, out, v[i], v[i + 1]);
      if (side == -1 - tri.n_halfedges())
        throw InvalidInput(where(k, i) + ": vertices " + std::to_string(v[i]) + " and " + std::to_string(v[i + 1]) +
                           " are not joined by an edge of the flat metric's triangulation");
      sides.push_back(side);
    }
    cut.loops.push_back(std::move(sides));
    cut.loop_kind.push_back(CutLoopKind::handle);
    cut.loop_boundary_index.push_back(-1);
  }
  index_cut_edges(tri, cut);
  const std::vector<BoundaryLoopSides> bloops = boundary_loops(tri);
  std::vector<int> component_of_edge(at(tri.n_edges()), -1);
  for (std::size_t l = 0; l < bloops.size(); ++l)
    for (int h : bloops[l].halfedges) component_of_edge[at(tri.edge(h))] = static_cast<int>(l);
  for (std::size_t k = 0; k < cut.loops.size(); ++k) {
    const std::string kind = kinds.empty() ? std::string() : kinds[k];
    int component = -1;
    for (int side : cut.loops[k]) {
      const int e = side_edge(tri, side);
      if (component_of_edge[at(e)] >= 0 && (kind == "boundary" || cut.loop_count_of_edge[at(e)] == 1)) {
        component = component_of_edge[at(e)];
        break;
      }
    }
    if (kind == "handle" || component < 0) {
      if (kind == "boundary") throw InvalidInput("cut loop " + std::to_string(k) + ": a boundary loop that meets no boundary");
      continue;
    }
    cut.loop_kind[k] = CutLoopKind::boundary;
    cut.loop_boundary_index[k] = component;
    // Its own boundary edges must be run in the boundary's direction (faces on the left).
    for (int side : cut.loops[k])
      if (component_of_edge[at(side_edge(tri, side))] == component && cut.loop_count_of_edge[at(side_edge(tri, side))] == 1) {
        if (side < 0) {
          std::vector<int> reversed;
          for (auto it = cut.loops[k].rbegin(); it != cut.loops[k].rend(); ++it) reversed.push_back(reverse_side(tri, *it));
          cut.loops[k] = std::move(reversed);
        }
        break;
      }
  }
  // Closing sides: the middle of each loop's longest run of edges of its own — interior edges
  // for handle loops, edges of its boundary component (run forwards) for boundary loops.
  for (std::size_t k = 0; k < cut.loops.size(); ++k) {
    const std::vector<int>& sides = cut.loops[k];
    const bool boundary = cut.loop_kind[k] == CutLoopKind::boundary;
    std::size_t best_start = 0, best_len = 0, start = 0, len = 0;
    for (std::size_t i = 0; i < sides.size(); ++i) {
      const int e = side_edge(tri, sides[i]);
      const bool own = cut.loop_count_of_edge[at(e)] == 1 &&
                       (boundary ? component_of_edge[at(e)] == cut.loop_boundary_index[k] && sides[i] >= 0
                                 : !tri.is_boundary_edge(e));
      if (own) {
        if (len == 0) start = i;
        if (++len > best_len) {
          best_len = len;
          best_start = start;
        }
      } else {
        len = 0;
      }
    }
    if (best_len == 0)
      throw InvalidInput("cut loop " + std::to_string(k) + ": no edge of its own (every edge is shared with another loop" +
                         std::string(boundary ? " or not on its boundary)" : " or on a boundary)"));
    cut.loop_closing_side.push_back(sides[best_start + best_len / 2]);
    double length = 0;
    for (int side : sides) length += tri.length(side_edge(tri, side));
    cut.loop_length.push_back(length);
  }
  cut.n_boundary_loops = static_cast<int>(bloops.size());
  cut.genus = (2 - tri.euler_characteristic() - cut.n_boundary_loops) / 2;
  cut.distance.assign(at(tri.n_vertices()), 0.0);
  cut.check = check_cut_graph(tri, cut);
  return cut;
}

}  // namespace msp
