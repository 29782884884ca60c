// Tests of atlas/charts/planar_layout: a planar disk is laid out congruently to itself; a flat torus cut
// open lays out without distortion and its cut sides differ by translations of one lattice whose
// covolume is the surface area (the deck group of a flat torus); the genus-2 one-cone metric lays
// out as an immersion without flipped triangles; cuts that leave several pieces are refused.
#include "msp/atlas/charts/planar_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "msp/atlas/metric/flat_metric.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

TriangleMesh data_mesh(const std::string& name) { return read_mesh(test::data_path(name)).mesh; }

IntrinsicTriangulation flat_triangulation(const TriangleMesh& mesh, double tolerance = 0) {
  FlatMetricOptions o;
  if (tolerance > 0) o.flow.tolerance = tolerance;
  const FlatMetricResult r = compute_flat_metric(mesh, o);
  EXPECT_TRUE(r.ok) << r.message;
  return r.flow.triangulation;
}

//! Cut = every edge not in a BFS dual spanning tree (from face 0). On a closed surface of genus g
//! this is a spanning tree of the vertices plus 2g edges, and cutting along it leaves a disk.
std::vector<char> dual_tree_cut(const IntrinsicTriangulation& tri) {
  std::vector<char> cut(tri.n_edges(), 1), seen(tri.n_faces(), 0);
  std::vector<int> queue{0};
  seen[0] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    int h = tri.face_halfedge(queue[q]);
    for (int k = 0; k < 3; ++k, h = tri.next(h)) {
      if (tri.twin(h) < 0) continue;
      const int g = tri.face(tri.twin(h));
      if (seen[g]) continue;
      seen[g] = 1;
      cut[tri.edge(h)] = 0;
      queue.push_back(g);
    }
  }
  return cut;
}

//! Tree–cotree (Eppstein 2003) on a closed surface: BFS vertex tree T from root, dual tree
//! over the edges not in T, the 2g leftover edges; cut = T ∪ leftovers with the dangling
//! branches of T pruned. Leaves vertices off the cut, so the development has closure events.
std::vector<char> tree_cotree_cut(const IntrinsicTriangulation& tri, int root = 0) {
  const int ne = tri.n_edges();
  std::vector<char> in_tree(ne, 0), in_cotree(ne, 0), seen_v(tri.n_vertices(), 0), seen_f(tri.n_faces(), 0);
  std::vector<std::vector<int>> out(tri.n_vertices());
  for (int h = 0; h < tri.n_halfedges(); ++h) out[tri.tail(h)].push_back(h);
  std::vector<int> queue{root};
  seen_v[root] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (int h : out[queue[q]])
      if (!seen_v[tri.head(h)]) {
        seen_v[tri.head(h)] = 1;
        in_tree[tri.edge(h)] = 1;
        queue.push_back(tri.head(h));
      }
  queue.assign(1, 0);
  seen_f[0] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    int h = tri.face_halfedge(queue[q]);
    for (int k = 0; k < 3; ++k, h = tri.next(h)) {
      if (in_tree[tri.edge(h)]) continue;
      const int g = tri.face(tri.twin(h));
      if (seen_f[g]) continue;
      seen_f[g] = 1;
      in_cotree[tri.edge(h)] = 1;
      queue.push_back(g);
    }
  }
  std::vector<char> cut(ne);
  for (int e = 0; e < ne; ++e) cut[e] = in_cotree[e] ? 0 : 1;
  // Prune: remove cut edges at vertices of cut-degree 1 until none is left.
  std::vector<int> degree(tri.n_vertices(), 0);
  for (int e = 0; e < ne; ++e)
    if (cut[e]) {
      ++degree[tri.tail(tri.edge_halfedge(e))];
      ++degree[tri.head(tri.edge_halfedge(e))];
    }
  for (bool changed = true; changed;) {
    changed = false;
    for (int e = 0; e < ne; ++e) {
      if (!cut[e]) continue;
      const int a = tri.tail(tri.edge_halfedge(e)), b = tri.head(tri.edge_halfedge(e));
      if (a != b && (degree[a] == 1 || degree[b] == 1)) {
        cut[e] = 0;
        --degree[a];
        --degree[b];
        changed = true;
      }
    }
  }
  return cut;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

//! Corners of one vertex copy hold one position, independently of how corner_copy was built:
//! rotate around each vertex across non-cut edges and compare neighbouring corners exactly.
void expect_corners_agree(const IntrinsicTriangulation& tri, const std::vector<char>& cut, const PlanarLayout& L) {
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e), o = tri.twin(h);
    if (o < 0 || cut[e]) continue;
    ASSERT_EQ(L.corner_uv[h], L.corner_uv[tri.next(o)]) << "edge " << e;
    ASSERT_EQ(L.corner_uv[tri.next(h)], L.corner_uv[o]) << "edge " << e;
  }
}

TEST(PlanarLayout, PlanarDiskIsCongruentToItself) {
  const TriangleMesh mesh = test::make_disk(12, 40, 1.5);
  const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(mesh);
  const std::vector<char> cut(tri.n_edges(), 0);
  for (bool polish : {false, true}) {
    SCOPED_TRACE(polish ? "polish" : "no polish");
    PlanarLayoutOptions o;
    o.polish = polish;
    const PlanarLayout L = layout_cut_disk(tri, cut, o);
    EXPECT_TRUE(L.ok) << L.message;
    EXPECT_TRUE(L.is_disk);
    EXPECT_EQ(L.copy_uv.size(), mesh.n_vertices()) << "no interior cut: one copy per vertex";
    EXPECT_EQ(L.flipped_triangles, 0);
    EXPECT_LT(L.max_relative_edge_error, 1e-13);
    EXPECT_LT(L.max_corner_mismatch, 1e-12);
    expect_corners_agree(tri, cut, L);
    // All distances from a few vertices to every vertex, layout against input, relative to the diameter.
    std::vector<Eigen::Vector2d> uv(mesh.n_vertices());
    for (int c = 0; c < static_cast<int>(L.copy_uv.size()); ++c) uv[L.copy_vertex[c]] = L.copy_uv[c];
    double worst = 0;
    for (int a : {0, 1, 100, 333, static_cast<int>(mesh.n_vertices()) - 1})
      for (std::size_t b = 0; b < mesh.n_vertices(); ++b) {
        const double d3 = (mesh.points[a] - mesh.points[b]).norm(), d2 = (uv[a] - uv[b]).norm();
        worst = std::max(worst, std::abs(d2 - d3) / 3.0);
      }
    EXPECT_LT(worst, 1e-12);
  }
}

//! Deck translations of a flat torus: across each interior cut edge, the motion carrying side B
//! (face of the twin) onto side A. Checks the linear part is the identity, that the translations
//! fall into few classes, all integer combinations of a basis whose covolume is the area.
void check_torus_lattice(const IntrinsicTriangulation& tri, const std::vector<char>& cut, const PlanarLayout& L,
                         const char* what) {
  const double diam = L.diameter, tol = 1e-6 * diam;
  std::vector<Eigen::Vector2d> classes;
  double rotation_residual = 0, spread = 0;
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e), o = tri.twin(h);
    if (o < 0 || !cut[e]) continue;
    const Eigen::Vector2d t1 = L.corner_uv[h] - L.corner_uv[tri.next(o)];
    const Eigen::Vector2d t2 = L.corner_uv[tri.next(h)] - L.corner_uv[o];
    rotation_residual = std::max(rotation_residual, (t1 - t2).norm() / diam);
    const Eigen::Vector2d t = 0.5 * (t1 + t2);
    auto it =
        std::find_if(classes.begin(), classes.end(), [&](const Eigen::Vector2d& c) { return (c - t).norm() < tol; });
    if (it == classes.end()) {
      classes.push_back(t);
    } else {
      spread = std::max(spread, (*it - t).norm() / diam);
    }
  }
  SCOPED_TRACE(what);
  EXPECT_LT(rotation_residual, 1e-9);
  EXPECT_LT(spread, 1e-9);
  ASSERT_LE(classes.size(), 7u) << "0, ±a, ±b, ±(a±b) at most";
  // Basis: the shortest nonzero class and the shortest one independent of it.
  std::vector<Eigen::Vector2d> nonzero;
  for (const Eigen::Vector2d& c : classes)
    if (c.norm() > tol) nonzero.push_back(c);
  std::sort(nonzero.begin(), nonzero.end(), [](const auto& p, const auto& q) { return p.norm() < q.norm(); });
  ASSERT_FALSE(nonzero.empty());
  const Eigen::Vector2d a = nonzero[0];
  const auto bit =
      std::find_if(nonzero.begin(), nonzero.end(), [&](const auto& c) { return std::abs(cross2(a, c)) > tol * diam; });
  ASSERT_NE(bit, nonzero.end()) << "translations do not span the plane";
  const Eigen::Vector2d b = *bit;
  Eigen::Matrix2d B;
  B << a, b;
  double integer_residual = 0;
  for (const Eigen::Vector2d& c : classes) {
    const Eigen::Vector2d k = B.fullPivLu().solve(c);
    integer_residual = std::max(integer_residual, (k - k.array().round().matrix()).cwiseAbs().maxCoeff());
  }
  const double area = tri.total_area(), covolume = std::abs(cross2(a, b));
  EXPECT_LT(integer_residual, 1e-9);
  EXPECT_NEAR(covolume / area, 1.0, 1e-9);
}

TEST(PlanarLayout, FlatTorusDualTreeCut) {
  const IntrinsicTriangulation tri = flat_triangulation(test::make_torus(40, 20));
  const std::vector<char> cut = dual_tree_cut(tri);
  const PlanarLayout L = layout_cut_disk(tri, cut);
  EXPECT_TRUE(L.ok) << L.message;
  EXPECT_TRUE(L.is_disk);
  EXPECT_EQ(L.flipped_triangles, 0);
  EXPECT_LT(L.max_relative_edge_error, 1e-12);
  expect_corners_agree(tri, cut, L);
  check_torus_lattice(tri, cut, L, "torus 40x20, dual-tree cut");
}

// A cut with vertices off it: the development closes up around them, so the closure error of
// the metric shows. At the flow's default tolerance (1e-10 rad; this mesh stops at ~7e-12) no
// layout can match every edge to 1e-12: the metric itself is not that flat. With the flow run to
// 1e-13 rad it is, and so is the layout.
TEST(PlanarLayout, FlatTorusTreeCotreeCut) {
  const IntrinsicTriangulation tri = flat_triangulation(test::make_torus(40, 20), 1e-13);
  const std::vector<char> cut = tree_cotree_cut(tri);
  const PlanarLayout L = layout_cut_disk(tri, cut);
  EXPECT_TRUE(L.ok) << L.message;
  EXPECT_TRUE(L.is_disk);
  EXPECT_LT(L.copy_uv.size(), static_cast<std::size_t>(tri.n_vertices()) + 100) << "most vertices off the cut";
  EXPECT_EQ(L.flipped_triangles, 0);
  EXPECT_LT(L.max_relative_edge_error, 1e-12);
  EXPECT_LT(L.max_corner_mismatch, 1e-12);
  expect_corners_agree(tri, cut, L);
  check_torus_lattice(tri, cut, L, "torus 40x20, tree-cotree cut");
}

TEST(PlanarLayout, PolishSpreadsTheClosureErrorOfADefaultToleranceMetric) {
  const IntrinsicTriangulation tri = flat_triangulation(test::make_torus(40, 20));
  const std::vector<char> cut = tree_cotree_cut(tri);
  PlanarLayoutOptions o;
  o.polish = false;
  const PlanarLayout glued = layout_cut_disk(tri, cut, o);
  const PlanarLayout polished = layout_cut_disk(tri, cut);
  EXPECT_FALSE(glued.polish_run);
  EXPECT_TRUE(polished.polish_accepted);
  EXPECT_EQ(polished.flipped_triangles, 0);
  EXPECT_LT(polished.max_relative_edge_error, 0.2 * glued.max_relative_edge_error);
  EXPECT_LT(polished.max_relative_edge_error, 1e-10);
  EXPECT_EQ(polished.glue_max_relative_edge_error, glued.max_relative_edge_error);
}

TEST(PlanarLayout, KittenTorus) {
  const IntrinsicTriangulation tri = flat_triangulation(data_mesh("kitten.nf20k.off"));
  for (bool cotree : {false, true}) {
    const std::vector<char> cut = cotree ? tree_cotree_cut(tri) : dual_tree_cut(tri);
    const char* what = cotree ? "kitten, tree-cotree cut" : "kitten, dual-tree cut";
    const PlanarLayout L = layout_cut_disk(tri, cut);
    EXPECT_TRUE(L.ok) << L.message;
    EXPECT_TRUE(L.is_disk);
    EXPECT_EQ(L.flipped_triangles, 0);
    EXPECT_LT(L.max_relative_edge_error, 1e-10);
    check_torus_lattice(tri, cut, L, what);
  }
}

TEST(PlanarLayout, GenusTwoOneConeIsAnImmersion) {
  const FlatMetricResult r = compute_flat_metric(data_mesh("eight.off"), FlatMetricOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(r.singular_vertices.size(), 1u);
  const IntrinsicTriangulation& tri = r.flow.triangulation;
  const std::vector<double> k = tri.curvatures();
  const int cone = static_cast<int>(std::min_element(k.begin(), k.end()) - k.begin());
  ASSERT_NEAR(k[cone], -4 * std::numbers::pi, 1e-9);
  for (bool cotree : {false, true}) {
    // Rooted at the cone: the loops of a tree-cotree cut pass through the root (an interior
    // cone would make the development fail to close by 6π − 2π).
    const std::vector<char> cut = cotree ? tree_cotree_cut(tri, cone) : dual_tree_cut(tri);
    bool cone_on_cut = false;
    for (int h = 0; h < tri.n_halfedges(); ++h) cone_on_cut |= tri.tail(h) == cone && cut[tri.edge(h)] != 0;
    ASSERT_TRUE(cone_on_cut);
    const PlanarLayout L = layout_cut_disk(tri, cut);
    EXPECT_TRUE(L.ok) << L.message;
    EXPECT_TRUE(L.is_disk);
    EXPECT_EQ(L.flipped_triangles, 0);
    EXPECT_LT(L.max_relative_edge_error, 1e-10);
    expect_corners_agree(tri, cut, L);
  }
}

TEST(PlanarLayout, CutThatLeavesSeveralPiecesIsRefused) {
  const IntrinsicTriangulation tri = flat_triangulation(test::make_torus(12, 8));
  EXPECT_THROW(layout_cut_disk(tri, std::vector<char>(tri.n_edges(), 1)), InvalidInput);
  EXPECT_THROW(layout_cut_disk(tri, std::vector<char>(tri.n_edges() - 1, 0)), InvalidInput);
  PlanarLayoutOptions bad;
  bad.root_face = tri.n_faces();
  EXPECT_THROW(layout_cut_disk(tri, dual_tree_cut(tri), bad), InvalidInput);
}

TEST(PlanarLayout, TorusWithoutCutIsNotADisk) {
  // Nothing cut: one piece, Euler characteristic 0; the development cannot close up.
  const IntrinsicTriangulation tri = flat_triangulation(test::make_torus(12, 8));
  const PlanarLayout L = layout_cut_disk(tri, std::vector<char>(tri.n_edges(), 0));
  EXPECT_EQ(L.euler_characteristic, 0);
  EXPECT_FALSE(L.is_disk);
  EXPECT_GT(L.max_corner_mismatch, 1e-3);
}

}  // namespace
}  // namespace msp
