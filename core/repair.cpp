#include "msp/core/repair.h"

#include "msp/core/errors.h"
#include "msp/core/topology.h"
#include "msp/core/union_find.h"
#include "msp/core/stopwatch.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace msp {

std::vector<int> weld_map(const std::vector<Vec3>& points, double tolerance) {
  const std::size_t n = points.size();
  UnionFind sets(n);
  if (tolerance == 0.0) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    auto key = [&](int i) { return std::array<double, 3>{points[i].x(), points[i].y(), points[i].z()}; };
    std::sort(order.begin(), order.end(), [&](int i, int j) { return key(i) < key(j); });
    for (std::size_t k = 1; k < n; ++k)
      if (points[order[k]] == points[order[k - 1]] && points[order[k]].allFinite())
        sets.unite(static_cast<std::size_t>(order[k]), static_cast<std::size_t>(order[k - 1]));
  } else {
    // Uniform grid with cell size = tolerance: close points are in the same or adjacent cells.
    struct CellHash {
      std::size_t operator()(const std::array<long long, 3>& c) const {
        return static_cast<std::size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
      }
    };
    std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid;
    auto cell = [&](const Vec3& p) {
      return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / tolerance)),
                                      static_cast<long long>(std::floor(p.y() / tolerance)),
                                      static_cast<long long>(std::floor(p.z() / tolerance))};
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (!points[i].allFinite()) continue;
      const auto c = cell(points[i]);
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int j : it->second)
              if ((points[i] - points[static_cast<std::size_t>(j)]).norm() <= tolerance) sets.unite(i, static_cast<std::size_t>(j));
          }
      grid[c].push_back(static_cast<int>(i));
    }
  }
  std::vector<int> rep(n, -1), map(n);
  for (std::size_t i = 0; i < n; ++i) {  // lowest index of each cluster represents it
    int& r = rep[sets.find(i)];
    if (r < 0) r = static_cast<int>(i);
    map[i] = r;
  }
  return map;
}

RepairResult repair_mesh(const TriangleMesh& mesh, const RepairOptions& options) {
  if (!(options.weld_tolerance >= 0.0) || !std::isfinite(options.weld_tolerance))
    throw InvalidInput("weld tolerance must be a finite non-negative number, got " +
                       format_g(options.weld_tolerance));
  RepairResult r;
  const std::size_t n = mesh.n_vertices();
  std::vector<int> map(n);
  std::iota(map.begin(), map.end(), 0);
  if (options.weld) map = weld_map(mesh.points, options.weld_tolerance);
  for (std::size_t i = 0; i < n; ++i)
    if (map[i] != static_cast<int>(i)) ++r.welded_vertices;

  std::vector<Triangle> tris;
  tris.reserve(mesh.n_faces());
  for (const Triangle& t : mesh.triangles) {
    const Triangle w{map[t[0]], map[t[1]], map[t[2]]};
    const bool collapsed_now = w[0] == w[1] || w[1] == w[2] || w[0] == w[2];
    const bool was_degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (collapsed_now && !was_degenerate) {
      ++r.collapsed_faces_removed;
      continue;
    }
    tris.push_back(w);
  }

  // Compact: keep representatives that some face uses (or all of them if not removing).
  std::vector<char> used(n, 0);
  for (const Triangle& t : tris)
    for (int v : t) used[static_cast<std::size_t>(v)] = 1;
  std::vector<int> compact(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (map[i] != static_cast<int>(i)) continue;
    if (!used[i] && options.remove_isolated) {
      ++r.removed_isolated_vertices;
      continue;
    }
    compact[i] = static_cast<int>(r.mesh.points.size());
    r.mesh.points.push_back(mesh.points[i]);
  }
  r.vertex_map.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.vertex_map[i] = compact[static_cast<std::size_t>(map[i])];
  for (Triangle& t : tris)
    for (int& v : t) v = compact[static_cast<std::size_t>(v)];
  r.mesh.triangles = std::move(tris);

  if (options.orient) {
    const Topology topo = compute_topology(r.mesh);
    for (std::size_t f = 0; f < r.mesh.n_faces(); ++f)
      if (topo.face_orientation[f] < 0) {
        std::swap(r.mesh.triangles[f][1], r.mesh.triangles[f][2]);
        ++r.flipped_faces;
      }
  }
  return r;
}

}  // namespace msp
