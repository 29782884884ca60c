#include "msp/core/edge_table.h"

#include <algorithm>
#include <cstdint>

namespace msp {

EdgeTable build_edge_table(const TriangleMesh& mesh) {
  struct Side {
    std::uint64_t key;
    int face;
    int corner;
    bool forward;
  };
  std::vector<Side> sides;
  sides.reserve(3 * mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
      sides.push_back({(lo << 32) | hi, static_cast<int>(f), k, a < b});
    }
  }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.key != y.key ? x.key < y.key : (x.face != y.face ? x.face < y.face : x.corner < y.corner);
  });
  EdgeTable table;
  table.face_edge.assign(3 * mesh.triangles.size(), -1);
  table.uses.reserve(sides.size());
  for (std::size_t i = 0; i < sides.size(); ++i) {
    if (i == 0 || sides[i].key != sides[i - 1].key) {
      table.first_use.push_back(table.uses.size());
      table.vertices.push_back({static_cast<int>(sides[i].key >> 32), static_cast<int>(sides[i].key & 0xffffffffu)});
    }
    table.uses.push_back({sides[i].face, sides[i].corner, sides[i].forward});
    table.face_edge[3 * static_cast<std::size_t>(sides[i].face) + static_cast<std::size_t>(sides[i].corner)] =
        static_cast<int>(table.vertices.size() - 1);
  }
  table.first_use.push_back(table.uses.size());
  return table;
}

}  // namespace msp
