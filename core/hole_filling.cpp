#include "msp/core/hole_filling.h"

#include "msp/core/errors.h"
#include "msp/core/face_shape.h"
#include "msp/core/topology.h"

#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <unordered_map>

namespace msp {

namespace {

using DirectedEdges = std::unordered_map<long long, int>;  // (a, b) -> face that traverses a -> b

long long key(int a, int b) { return (static_cast<long long>(a) << 32) | static_cast<long long>(static_cast<unsigned>(b)); }

Vec3 normal(const TriangleMesh& m, const Triangle& t) {
  const Vec3& a = m.points[static_cast<std::size_t>(t[0])];
  return (m.points[static_cast<std::size_t>(t[1])] - a).cross(m.points[static_cast<std::size_t>(t[2])] - a);
}

double angle(const Vec3& n1, const Vec3& n2) {
  if (n1.squaredNorm() == 0 || n2.squaredNorm() == 0) return std::numbers::pi;
  return std::atan2(n1.cross(n2).norm(), n1.dot(n2));
}

struct Weight {
  double angle = 0, area = 0;
  bool less(const Weight& o) const {  // Liepa's order: largest dihedral angle, then area
    if (std::abs(angle - o.angle) > 1e-9) return angle < o.angle;
    return area < o.area;
  }
};

//! Step 1: minimum-weight triangulation of polygon P (the patch traverses P[i] -> P[i+1]).
bool triangulate(const TriangleMesh& m, const DirectedEdges& edges, const std::vector<int>& P, std::vector<Triangle>& out) {
  const std::size_t n = P.size();
  std::vector<Vec3> outside(n);  // normal of the mesh face across boundary edge (i, i+1)
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = edges.find(key(P[(i + 1) % n], P[i]));
    outside[i] = it == edges.end() ? Vec3::Zero() : normal(m, m.triangles[static_cast<std::size_t>(it->second)]);
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Weight> W(n * n, Weight{inf, inf});
  std::vector<int> O(n * n, -1);
  auto at = [n](std::size_t i, std::size_t j) { return i * n + j; };
  for (std::size_t i = 0; i + 1 < n; ++i) W[at(i, i + 1)] = {0, 0};
  auto tri = [&](std::size_t i, std::size_t k, std::size_t j) { return Triangle{P[i], P[k], P[j]}; };
  auto side_normal = [&](std::size_t i, std::size_t j) {  // the triangle across chord or side (i, j)
    return j == i + 1 ? outside[i] : normal(m, tri(i, static_cast<std::size_t>(O[at(i, j)]), j));
  };
  for (std::size_t len = 2; len < n; ++len)
    for (std::size_t i = 0; i + len < n; ++i) {
      const std::size_t j = i + len;
      const bool closing = i == 0 && j == n - 1;
      if (!closing && (edges.count(key(P[i], P[j])) || edges.count(key(P[j], P[i])))) continue;
      for (std::size_t k = i + 1; k < j; ++k) {
        const Weight &a = W[at(i, k)], &b = W[at(k, j)];
        if (!std::isfinite(a.area) || !std::isfinite(b.area)) continue;
        const Triangle t = tri(i, k, j);
        const Vec3& pi = m.points[static_cast<std::size_t>(t[0])];
        if (face_is_degenerate(pi, m.points[static_cast<std::size_t>(t[1])], m.points[static_cast<std::size_t>(t[2])]))
          continue;  // a slit (two copies of a cut edge) has no fair patch: it stays open
        const Vec3 nt = normal(m, t);
        double worst = std::max({a.angle, b.angle, angle(nt, side_normal(i, k)), angle(nt, side_normal(k, j))});
        if (closing) worst = std::max(worst, angle(nt, outside[n - 1]));
        const Weight w{worst, a.area + b.area + 0.5 * nt.norm()};
        if (w.less(W[at(i, j)])) {
          W[at(i, j)] = w;
          O[at(i, j)] = static_cast<int>(k);
        }
      }
    }
  if (O[at(0, n - 1)] < 0) return false;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j < i + 2) continue;
    const auto k = static_cast<std::size_t>(O[at(i, j)]);
    out.push_back(tri(i, k, j));
    stack.emplace_back(i, k);
    stack.emplace_back(k, j);
  }
  return true;
}

double corner_angle(const TriangleMesh& m, int at, int a, int b) {
  const Vec3 u = m.points[static_cast<std::size_t>(a)] - m.points[static_cast<std::size_t>(at)];
  const Vec3 v = m.points[static_cast<std::size_t>(b)] - m.points[static_cast<std::size_t>(at)];
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

//! Delaunay flips of the patch's interior edges; never creates an edge the mesh or patch has.
void relax(const TriangleMesh& m, const DirectedEdges& edges, std::vector<Triangle>& patch) {
  for (int pass = 0; pass < 100; ++pass) {
    std::map<std::pair<int, int>, int> side;  // directed patch side -> patch triangle
    for (std::size_t t = 0; t < patch.size(); ++t)
      for (std::size_t k = 0; k < 3; ++k) side[{patch[t][k], patch[t][(k + 1) % 3]}] = static_cast<int>(t);
    bool flipped = false;
    for (const auto& [uv, t1] : side) {
      const auto [u, v] = uv;
      const auto it = side.find({v, u});
      if (u > v || it == side.end()) continue;
      const int t2 = it->second;
      auto third = [&](int t) {
        for (int w : patch[static_cast<std::size_t>(t)]) if (w != u && w != v) return w;
        return -1;
      };
      const int p = third(t1), q = third(t2);
      if (p == q || side.count({p, q}) || side.count({q, p}) || edges.count(key(p, q)) || edges.count(key(q, p)))
        continue;
      if (corner_angle(m, p, u, v) + corner_angle(m, q, u, v) <= std::numbers::pi + 1e-12) continue;
      patch[static_cast<std::size_t>(t1)] = {u, q, p};
      patch[static_cast<std::size_t>(t2)] = {q, v, p};
      flipped = true;
      break;  // the side map is stale now
    }
    if (!flipped) return;
  }
}

//! Step 2: centroid splits by Liepa's density rule, each round followed by relaxation.
void refine(TriangleMesh& m, const DirectedEdges& edges, std::vector<Triangle>& patch, std::vector<double>& sigma) {
  const double alpha = std::sqrt(2.0);
  for (int round = 0; round < 50; ++round) {
    std::vector<Triangle> next;
    bool split = false;
    for (const Triangle& t : patch) {
      Vec3 c = Vec3::Zero();
      double sc = 0;
      for (int v : t) {
        c += m.points[static_cast<std::size_t>(v)] / 3.0;
        sc += sigma[static_cast<std::size_t>(v)] / 3.0;
      }
      bool dense = true;
      for (int v : t) {
        const double d = alpha * (c - m.points[static_cast<std::size_t>(v)]).norm();
        if (!(d > sc && d > sigma[static_cast<std::size_t>(v)])) dense = false;
      }
      if (!dense) {
        next.push_back(t);
        continue;
      }
      const int ci = static_cast<int>(m.points.size());
      m.points.push_back(c);
      sigma.push_back(sc);
      next.push_back({t[0], t[1], ci});
      next.push_back({t[1], t[2], ci});
      next.push_back({t[2], t[0], ci});
      split = true;
    }
    patch = std::move(next);
    if (!split) return;
    relax(m, edges, patch);
  }
}

//! Step 3: the inserted vertices (index >= first_new) solve the uniform umbrella equation.
void fair(TriangleMesh& m, const std::vector<Triangle>& patch, std::size_t first_new) {
  const std::size_t n = m.n_vertices() - first_new;
  if (n == 0) return;
  std::vector<std::vector<int>> nbr(n);
  for (const Triangle& t : patch)
    for (std::size_t k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (static_cast<std::size_t>(a) >= first_new) nbr[static_cast<std::size_t>(a) - first_new].push_back(b);
      if (static_cast<std::size_t>(b) >= first_new) nbr[static_cast<std::size_t>(b) - first_new].push_back(a);
    }
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    auto& list = nbr[i];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    const auto row = static_cast<Eigen::Index>(i);
    entries.emplace_back(row, row, static_cast<double>(list.size()));
    for (int j : list) {
      if (static_cast<std::size_t>(j) >= first_new) entries.emplace_back(row, static_cast<Eigen::Index>(static_cast<std::size_t>(j) - first_new), -1.0);
      else rhs.row(row) += m.points[static_cast<std::size_t>(j)].transpose();
    }
  }
  Eigen::SparseMatrix<double> L(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  L.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
  if (solver.info() != Eigen::Success) return;  // keep the refined positions
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) return;
  for (std::size_t i = 0; i < n; ++i) m.points[first_new + i] = x.row(static_cast<Eigen::Index>(i)).transpose();
}

}  // namespace

HoleFillingResult fill_holes(TriangleMesh& mesh, const HoleFillingOptions& options) {
  if (options.max_edges < 0 || options.max_edges > HoleFillingOptions::max_hole_edges)
    throw InvalidInput("hole size must be between 0 and " + std::to_string(HoleFillingOptions::max_hole_edges) +
                       " edges, got " + std::to_string(options.max_edges));
  HoleFillingResult r;
  const Topology topo = compute_topology(mesh);
  std::vector<std::vector<int>> loops;
  for (const BoundaryLoop& b : topo.boundary_loops) {
    if (b.vertices.size() < 3 || b.vertices.size() > static_cast<std::size_t>(options.max_edges)) ++r.holes_left;
    else loops.push_back(b.vertices);
  }
  if (loops.empty()) return r;
  DirectedEdges edges;
  const std::size_t nv = mesh.n_vertices();
  std::vector<double> sigma(nv, 0.0), degree(nv, 0.0);
  for (std::size_t f = 0; f < mesh.n_faces(); ++f)
    for (std::size_t k = 0; k < 3; ++k) {
      const int a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
      edges[key(a, b)] = static_cast<int>(f);
      const double l = (mesh.points[static_cast<std::size_t>(a)] - mesh.points[static_cast<std::size_t>(b)]).norm();
      if (!edges.count(key(b, a))) {  // count each undirected edge once per end
        sigma[static_cast<std::size_t>(a)] += l, sigma[static_cast<std::size_t>(b)] += l;
        degree[static_cast<std::size_t>(a)] += 1, degree[static_cast<std::size_t>(b)] += 1;
      }
    }
  for (std::size_t v = 0; v < nv; ++v) sigma[v] = degree[v] > 0 ? sigma[v] / degree[v] : 0.0;
  for (std::vector<int> P : loops) {
    // The patch traverses each side opposite to the mesh face on it.
    if (edges.count(key(P[0], P[1]))) std::reverse(P.begin(), P.end());
    std::vector<Triangle> patch;
    if (!triangulate(mesh, edges, P, patch)) {
      ++r.holes_left;
      continue;
    }
    const std::size_t first_new = mesh.n_vertices();
    if (options.refine) refine(mesh, edges, patch, sigma);
    if (options.fair) fair(mesh, patch, first_new);
    for (const Triangle& t : patch) {
      r.added_area += 0.5 * normal(mesh, t).norm();
      for (std::size_t k = 0; k < 3; ++k) edges[key(t[k], t[(k + 1) % 3])] = static_cast<int>(mesh.n_faces());
      mesh.triangles.push_back(t);
    }
    ++r.holes_filled;
    r.faces_added += patch.size();
    r.vertices_added += mesh.n_vertices() - first_new;
  }
  return r;
}

}  // namespace msp
