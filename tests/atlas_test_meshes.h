#pragma once
// Meshes generated for the atlas tests (no files): tori of revolution, a genus-2 voxel plate,
// the regular octagon with opposite sides glued (a Δ-complex), midpoint subdivision of an
// intrinsic triangulation, and small helpers.
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/mesh/triangle_geometry.h"
#include "msp/core/triangle_mesh.h"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <vector>

namespace msp::test {

//! Torus of revolution: n steps around the axis, m around the tube, each quad split in two.
//! jitter > 0 moves every point by a uniform random offset of at most jitter (per coordinate).
inline TriangleMesh torus_mesh(double R, double r, int n, int m, double jitter = 0.0, unsigned seed = 1) {
  TriangleMesh mesh;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-jitter, jitter);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double phi = 2 * std::numbers::pi * i / n, psi = 2 * std::numbers::pi * j / m;
      Vec3 p((R + r * std::cos(psi)) * std::cos(phi), (R + r * std::cos(psi)) * std::sin(phi), r * std::sin(psi));
      if (jitter > 0) p += Vec3(d(rng), d(rng), d(rng));
      mesh.points.push_back(p);
    }
  }
  auto id = [&](int i, int j) { return ((i % n) * m) + (j % m); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return mesh;
}

//! Boundary of the voxel set {0..nx-1} x {0..ny-1} x {0} minus the given (x, y) holes, every
//! unit square split into s x s squares and each into two triangles, oriented outward.
inline TriangleMesh voxel_plate(int nx, int ny, const std::vector<std::array<int, 2>>& holes, int s) {
  auto solid = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z != 0 || x >= nx || y >= ny) return false;
    for (const auto& h : holes) {
      if (h[0] == x && h[1] == y) return false;
    }
    return true;
  };
  TriangleMesh mesh;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](const std::array<int, 3>& k) {
    auto it = index.find(k);
    if (it != index.end()) return it->second;
    const int id = static_cast<int>(mesh.points.size());
    mesh.points.emplace_back(double(k[0]) / s, double(k[1]) / s, double(k[2]) / s);
    index.emplace(k, id);
    return id;
  };
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      if (!solid(x, y, 0)) continue;
      for (int axis = 0; axis < 3; ++axis) {
        for (int sign = -1; sign <= 1; sign += 2) {
          std::array<int, 3> c{x, y, 0};
          std::array<int, 3> nb = c;
          nb[axis] += sign;
          if (solid(nb[0], nb[1], nb[2])) continue;
          // Face square: coordinate `axis` fixed at c+ (sign>0), spanned by axes a, b with
          // (a, b, axis) right-handed so that a x b points along +axis.
          const int a = (axis + 1) % 3, b = (axis + 2) % 3;
          for (int p = 0; p < s; ++p) {
            for (int q = 0; q < s; ++q) {
              auto corner = [&](int dp, int dq) {
                std::array<int, 3> k{c[0] * s, c[1] * s, c[2] * s};
                k[axis] += sign > 0 ? s : 0;
                k[a] += p + dp;
                k[b] += q + dq;
                return vertex(k);
              };
              const int v00 = corner(0, 0), v10 = corner(1, 0), v11 = corner(1, 1), v01 = corner(0, 1);
              if (sign > 0) {
                mesh.triangles.push_back({v00, v10, v11});
                mesh.triangles.push_back({v00, v11, v01});
              } else {
                mesh.triangles.push_back({v00, v11, v10});
                mesh.triangles.push_back({v00, v01, v11});
              }
            }
          }
        }
      }
    }
  }
  return mesh;
}

//! Planar n x n grid on [0,1]^2 (a disk), quads split in two.
inline TriangleMesh grid_disk(int n) {
  TriangleMesh mesh;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) mesh.points.emplace_back(double(i) / n, double(j) / n + 0.1 * i * i / (n * n), 0.0);
  auto id = [&](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

//! The regular octagon (circumradius 1) with opposite sides glued by translation, triangulated
//! by the fan from its centre: vertex 0 = centre, vertex 1 = the 8 corners (one point after
//! gluing). Edges 0..7 are the spokes (all from vertex 0 to vertex 1), 8..11 the glued sides
//! (loops at vertex 1). Genus 2, flat except a cone of angle 6π at vertex 1.
inline IntrinsicTriangulation glued_octagon() {
  std::vector<Triangle> fv, fe;
  for (int i = 0; i < 8; ++i) {
    fv.push_back({0, 1, 1});
    fe.push_back({i, 8 + i % 4, (i + 1) % 8});  // c→P_i, P_i→P_{i+1}, P_{i+1}→c
  }
  std::vector<double> len(12, 1.0);
  for (int k = 8; k < 12; ++k) len[k] = 2.0 * std::sin(std::numbers::pi / 8.0);
  return IntrinsicTriangulation::from_gluing(2, fv, fe, len);
}

//! 1-to-4 midpoint subdivision of an intrinsic triangulation with its current metric; exact
//! for any Euclidean triangle (mid-segments are half the opposite side). New vertex of edge e
//! is n_vertices + e.
inline IntrinsicTriangulation midpoint_subdivision(const IntrinsicTriangulation& T) {
  const int nv = T.n_vertices(), ne = T.n_edges();
  std::vector<Triangle> fv, fe;
  std::vector<double> len(2 * ne + 3 * T.n_faces());
  for (int e = 0; e < ne; ++e) len[2 * e] = len[2 * e + 1] = 0.5 * T.length(e);
  // first/second part of halfedge h: from tail(h) to the midpoint / from the midpoint to head(h).
  auto first = [&](int h) { return h == T.edge_halfedge(T.edge(h)) ? 2 * T.edge(h) : 2 * T.edge(h) + 1; };
  auto second = [&](int h) { return h == T.edge_halfedge(T.edge(h)) ? 2 * T.edge(h) + 1 : 2 * T.edge(h); };
  int next_edge = 2 * ne;
  for (int f = 0; f < T.n_faces(); ++f) {
    const int h0 = T.face_halfedge(f), h1 = T.next(h0), h2 = T.next(h1);
    const int a = T.tail(h0), b = T.tail(h1), c = T.tail(h2);
    const int m0 = nv + T.edge(h0), m1 = nv + T.edge(h1), m2 = nv + T.edge(h2);
    const int e01 = next_edge++, e12 = next_edge++, e20 = next_edge++;  // m0m1, m1m2, m2m0
    len[e01] = 0.5 * T.length(T.edge(h2));
    len[e12] = 0.5 * T.length(T.edge(h0));
    len[e20] = 0.5 * T.length(T.edge(h1));
    fv.push_back({a, m0, m2});
    fe.push_back({first(h0), e20, second(h2)});
    fv.push_back({m0, b, m1});
    fe.push_back({second(h0), first(h1), e01});
    fv.push_back({c, m2, m1});
    fe.push_back({first(h2), e12, second(h1)});
    fv.push_back({m0, m1, m2});
    fe.push_back({e01, e12, e20});
  }
  return IntrinsicTriangulation::from_gluing(nv + ne, fv, fe, len);
}

inline std::vector<double> random_vector(int n, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amplitude, amplitude);
  std::vector<double> v(n);
  for (double& x : v) x = d(rng);
  return v;
}

}  // namespace msp::test
