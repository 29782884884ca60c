#include "msp/core/repair.h"

#include "msp/core/degenerate_repair.h"
#include "msp/core/errors.h"
#include "msp/core/hole_filling.h"
#include "msp/core/manifold_repair.h"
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

namespace {

double face_area(const TriangleMesh& m, const Triangle& t) {
  const Vec3& a = m.points[static_cast<std::size_t>(t[0])];
  return 0.5 * (m.points[static_cast<std::size_t>(t[1])] - a).cross(m.points[static_cast<std::size_t>(t[2])] - a).norm();
}

double total_area(const TriangleMesh& m) {
  double sum = 0;
  for (const Triangle& t : m.triangles)
    if (const double a = face_area(m, t); std::isfinite(a)) sum += a;
  return sum;
}

//! Weld: faces rewritten to representatives; points unchanged (compacted at the end).
RepairStep weld_step(TriangleMesh& work, const std::vector<int>& map, RepairResult& r) {
  RepairStep s{"weld"};
  for (std::size_t i = 0; i < map.size(); ++i)
    if (map[i] != static_cast<int>(i)) {
      ++r.welded_vertices;
      s.max_displacement = std::max(s.max_displacement, (work.points[i] - work.points[static_cast<std::size_t>(map[i])]).norm());
    }
  std::vector<Triangle> tris;
  tris.reserve(work.n_faces());
  double removed = 0;
  for (const Triangle& t : work.triangles) {
    const Triangle w{map[static_cast<std::size_t>(t[0])], map[static_cast<std::size_t>(t[1])], map[static_cast<std::size_t>(t[2])]};
    const bool collapsed_now = w[0] == w[1] || w[1] == w[2] || w[0] == w[2];
    const bool was_degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (collapsed_now && !was_degenerate) {
      ++r.collapsed_faces_removed;
      if (const double a = face_area(work, t); std::isfinite(a)) removed += a;
      continue;
    }
    tris.push_back(w);
  }
  work.triangles = std::move(tris);
  s.count = r.welded_vertices;
  s.faces_removed = r.collapsed_faces_removed;
  s.vertices_removed = r.welded_vertices;
  s.removed_area_fraction = removed;  // divided by the input area by the caller
  return s;
}

RepairStep duplicate_faces_step(TriangleMesh& work, RepairResult& r) {
  RepairStep s{"duplicate_faces"};
  std::vector<std::pair<Triangle, std::size_t>> sorted;
  sorted.reserve(work.n_faces());
  for (std::size_t f = 0; f < work.n_faces(); ++f) {
    Triangle t = work.triangles[f];
    std::sort(t.begin(), t.end());
    sorted.emplace_back(t, f);
  }
  std::sort(sorted.begin(), sorted.end());
  std::vector<char> drop(work.n_faces(), 0);
  for (std::size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].first == sorted[k - 1].first && sorted[k].first[0] != sorted[k].first[1] &&
        sorted[k].first[1] != sorted[k].first[2])
      drop[sorted[k].second] = 1;  // the later face in file order goes
  std::vector<Triangle> kept;
  for (std::size_t f = 0; f < work.n_faces(); ++f) {
    if (!drop[f]) {
      kept.push_back(work.triangles[f]);
      continue;
    }
    ++s.faces_removed;
    if (const double a = face_area(work, work.triangles[f]); std::isfinite(a)) s.removed_area_fraction += a;
  }
  work.triangles = std::move(kept);
  s.count = r.duplicate_faces_removed = s.faces_removed;
  return s;
}

RepairStep orientation_step(TriangleMesh& work, RepairResult& r) {
  RepairStep s{"orientation"};
  const Topology topo = compute_topology(work);
  for (std::size_t f = 0; f < work.n_faces(); ++f)
    if (topo.face_orientation[f] < 0) {
      std::swap(work.triangles[f][1], work.triangles[f][2]);
      ++r.flipped_faces;
    }
  s.count = r.flipped_faces;
  s.unresolved = topo.non_orientable_components.count;
  return s;
}

RepairStep components_step(TriangleMesh& work, RepairResult& r) {
  RepairStep s{"components"};
  const Topology topo = compute_topology(work);
  if (topo.components.size() <= 1) return s;
  std::vector<double> area(topo.components.size(), 0.0);
  for (std::size_t f = 0; f < work.n_faces(); ++f)
    if (const double a = face_area(work, work.triangles[f]); std::isfinite(a))
      area[static_cast<std::size_t>(topo.face_component[f])] += a;
  const auto keep = static_cast<int>(std::max_element(area.begin(), area.end()) - area.begin());
  std::vector<Triangle> kept;
  for (std::size_t f = 0; f < work.n_faces(); ++f) {
    if (topo.face_component[f] == keep) kept.push_back(work.triangles[f]);
    else ++s.faces_removed;
  }
  for (std::size_t c = 0; c < area.size(); ++c)
    if (static_cast<int>(c) != keep) s.removed_area_fraction += area[c];
  for (std::size_t v = 0; v < work.n_vertices(); ++v)
    if (topo.vertex_component[v] >= 0 && topo.vertex_component[v] != keep) ++s.vertices_removed;
  work.triangles = std::move(kept);
  s.count = r.components_removed = topo.components.size() - 1;
  return s;
}

//! Drop unreferenced vertices; vertex_map from the input through the weld representatives.
void compact(const TriangleMesh& work, const std::vector<int>& weld, const std::vector<char>& isolated_in_input,
             bool remove_isolated, RepairResult& r) {
  const std::size_t n = work.n_vertices();
  std::vector<char> used(n, 0);
  for (const Triangle& t : work.triangles)
    for (int v : t) used[static_cast<std::size_t>(v)] = 1;
  std::vector<int> index(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const bool representative = i >= weld.size() || weld[i] == static_cast<int>(i);
    if (!representative) continue;
    if (!used[i] && remove_isolated) {
      if (i < weld.size() && isolated_in_input[i]) ++r.removed_isolated_vertices;
      continue;
    }
    index[i] = static_cast<int>(r.mesh.points.size());
    r.mesh.points.push_back(work.points[i]);
  }
  r.vertex_map.resize(weld.size());
  for (std::size_t i = 0; i < weld.size(); ++i) r.vertex_map[i] = index[static_cast<std::size_t>(weld[i])];
  r.mesh.triangles = work.triangles;
  for (Triangle& t : r.mesh.triangles)
    for (int& v : t) v = index[static_cast<std::size_t>(v)];
}

}  // namespace

RepairResult repair_mesh(const TriangleMesh& mesh, const RepairOptions& options) {
  if (!(options.weld_tolerance >= 0.0) || !std::isfinite(options.weld_tolerance))
    throw InvalidInput("weld tolerance must be a finite non-negative number, got " +
                       format_g(options.weld_tolerance));
  if (options.fill_holes < 0 || options.fill_holes > HoleFillingOptions::max_hole_edges)
    throw InvalidInput("hole size must be between 0 and " + std::to_string(HoleFillingOptions::max_hole_edges) +
                       " edges, got " + std::to_string(options.fill_holes));
  RepairResult r;
  TriangleMesh work = mesh;
  r.input_area = total_area(mesh);
  const std::size_t n = mesh.n_vertices();
  std::vector<char> isolated_in_input(n, 1);
  for (const Triangle& t : mesh.triangles)
    for (int v : t) isolated_in_input[static_cast<std::size_t>(v)] = 0;
  std::vector<int> map(n);
  std::iota(map.begin(), map.end(), 0);
  if (options.weld) map = weld_map(mesh.points, options.weld_tolerance);
  if (options.weld) r.steps.push_back(weld_step(work, map, r));
  if (options.duplicate_faces) r.steps.push_back(duplicate_faces_step(work, r));
  if (options.manifold) {
    const FanSplitResult v = split_non_manifold_vertices(work);
    r.non_manifold_vertices_split = v.vertices_split;
    r.steps.push_back(RepairStep{"non_manifold_vertices", v.vertices_split, 0, 0, v.vertices_added});
    const EdgeDetachResult e = detach_non_manifold_edges(work);
    const FanSplitResult again = split_non_manifold_vertices(work);  // a detached face may leave a pinched fan
    r.non_manifold_edges_resolved = e.edges_resolved;
    r.faces_detached = e.faces_detached;
    RepairStep s{"non_manifold_edges", e.edges_resolved, 0, 0, e.vertices_added + again.vertices_added};
    r.steps.push_back(s);
  }
  if (options.orient) r.steps.push_back(orientation_step(work, r));
  if (options.degenerate) {
    const DegenerateRepairResult d = remove_degenerate_faces(work);
    r.degenerate_flips = d.flips;
    r.degenerate_collapses = d.collapses;
    r.degenerate_faces_remaining = d.remaining;
    RepairStep s{"degenerate_faces", d.flips + d.collapses, d.faces_removed};
    s.unresolved = d.remaining;
    s.removed_area_fraction = d.removed_area;
    s.max_displacement = d.max_displacement;
    r.steps.push_back(s);
  }
  if (options.components == ComponentChoice::largest) r.steps.push_back(components_step(work, r));
  if (options.fill_holes > 0) {
    HoleFillingOptions ho;
    ho.max_edges = options.fill_holes;
    const HoleFillingResult h = fill_holes(work, ho);
    r.holes_filled = h.holes_filled;
    RepairStep s{"holes", h.holes_filled, 0, h.faces_added, h.vertices_added};
    s.unresolved = h.holes_left;
    s.added_area_fraction = h.added_area;
    r.steps.push_back(s);
  }
  compact(work, map, isolated_in_input, options.remove_isolated, r);
  for (RepairStep& s : r.steps) {  // areas to fractions of the input's
    s.removed_area_fraction = r.input_area > 0 ? s.removed_area_fraction / r.input_area : 0.0;
    s.added_area_fraction = r.input_area > 0 ? s.added_area_fraction / r.input_area : 0.0;
    r.removed_area_fraction += s.removed_area_fraction;
    r.added_area_fraction += s.added_area_fraction;
    r.max_displacement = std::max(r.max_displacement, s.max_displacement);
  }
  if (options.remove_isolated) r.steps.push_back(RepairStep{"isolated_vertices", r.removed_isolated_vertices, 0, 0, 0,
                                                            r.removed_isolated_vertices});
  return r;
}

}  // namespace msp
