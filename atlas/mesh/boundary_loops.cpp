#include "msp/atlas/mesh/boundary_loops.h"

namespace msp {

std::vector<BoundaryLoopSides> boundary_loops(const IntrinsicTriangulation& tri) {
  std::vector<BoundaryLoopSides> loops;
  std::vector<char> seen(static_cast<std::size_t>(tri.n_halfedges()), 0);
  for (int h0 = 0; h0 < tri.n_halfedges(); ++h0) {
    if (tri.twin(h0) >= 0 || seen[static_cast<std::size_t>(h0)]) continue;
    BoundaryLoopSides loop;
    for (int h = h0; !seen[static_cast<std::size_t>(h)];) {
      seen[static_cast<std::size_t>(h)] = 1;
      loop.halfedges.push_back(h);
      loop.vertices.push_back(tri.tail(h));
      // The next boundary side leaves head(h): rotate around it through the interior sides.
      int g = tri.next(h);
      while (tri.twin(g) >= 0) g = tri.next(tri.twin(g));
      h = g;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

double loop_length(const IntrinsicTriangulation& tri, const BoundaryLoopSides& loop) {
  double s = 0;
  for (int h : loop.halfedges) s += tri.length(tri.edge(h));
  return s;
}

}  // namespace msp
