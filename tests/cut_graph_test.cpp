// Cut graphs by tree–cotree: 2g loops through the base on closed surfaces, a disk after
// cutting (χ = 1, one boundary loop), a valid one-vertex polygonal schema (each handle letter
// once each way, one vertex class, intersection rank 2g), on generated meshes, data meshes,
// a Δ-complex (the glued octagon) and the flipped triangulation of a flat-metric flow; the
// first loop checked against a brute-force shortest non-separating loop through the base.
#include "msp/atlas/topology/cut_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <queue>
#include <random>
#include <string>

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/metric/flat_metric.h"
#include "atlas_test_meshes.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

std::size_t at(int i) { return static_cast<std::size_t>(i); }

TriangleMesh data_mesh(const std::string& name) { return read_mesh(test::data_path(name)).mesh; }

//! Everything a cut graph of a connected surface must satisfy, checked here independently of
//! check_cut_graph where that is cheap.
void expect_valid_cut(const IntrinsicTriangulation& tri, const CutGraph& cut, int genus, int n_boundary) {
  EXPECT_EQ(cut.genus, genus);
  EXPECT_EQ(cut.n_boundary_loops, n_boundary);
  ASSERT_EQ(cut.loops.size(), at(2 * genus + n_boundary));
  int handles = 0;
  for (std::size_t k = 0; k < cut.loops.size(); ++k) {
    const std::vector<int>& loop = cut.loops[k];
    ASSERT_FALSE(loop.empty()) << "loop " << k;  // it contains at least its closing side
    EXPECT_EQ(side_tail(tri, loop.front()), cut.base_vertex) << "loop " << k;
    EXPECT_EQ(side_head(tri, loop.back()), cut.base_vertex) << "loop " << k;
    double len = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      len += tri.length(side_edge(tri, loop[i]));
      if (i + 1 < loop.size()) {
        ASSERT_EQ(side_head(tri, loop[i]), side_tail(tri, loop[i + 1])) << "loop " << k << " side " << i;
      }
    }
    EXPECT_NEAR(len, cut.loop_length[k], 1e-9 * (1 + len));
    if (cut.loop_kind[k] == CutLoopKind::handle) ++handles;
  }
  EXPECT_EQ(handles, 2 * genus);
  // Closed surfaces: plain halfedges only.
  if (n_boundary == 0) {
    for (const auto& loop : cut.loops)
      for (int s : loop) EXPECT_GE(s, 0);
  }
  // Cutting along is_cut_edge gives one disk.
  const CutSurface s = cut_open(tri, cut.is_cut_edge);
  EXPECT_EQ(s.euler_characteristic, 1);
  EXPECT_EQ(s.boundary.size(), 1u);
  EXPECT_EQ(s.n_components, 1);
  EXPECT_TRUE(s.is_disk);
  for (int h = 0; h < tri.n_halfedges(); ++h) ASSERT_EQ(s.original_vertex[at(s.corner_vertex[at(h)])], tri.tail(h));
  // The disk boundary runs every cut edge twice and every original boundary edge once.
  if (!s.boundary.empty()) {
    double boundary_length = 0, original_boundary = 0;
    for (int h : s.boundary[0]) boundary_length += tri.length(tri.edge(h));
    for (int e = 0; e < tri.n_edges(); ++e)
      if (tri.is_boundary_edge(e)) original_boundary += tri.length(e);
    EXPECT_NEAR(boundary_length, 2 * cut.total_cut_length + original_boundary, 1e-9 * boundary_length);
  }
  const CutGraphCheck& c = cut.check;
  EXPECT_TRUE(c.ok) << c.message;
  EXPECT_TRUE(c.paths_closed);
  EXPECT_TRUE(c.cut_edges_match);
  EXPECT_TRUE(c.is_disk);
  EXPECT_TRUE(c.letters_paired);
  EXPECT_EQ(c.boundary_word.size(), at(4 * genus + n_boundary));
  EXPECT_EQ(c.schema_vertices, 1);
  EXPECT_EQ(c.intersection_rank, 2 * genus);
}

//! Length of the shortest non-separating loop through `base` made of two shortest paths and an
//! edge (Erickson & Whittlesey 2005, Lemma 3.1: the shortest non-separating loop through a
//! point has this form), by brute force over all edges. Closed surfaces only.
double shortest_nonseparating_loop(const IntrinsicTriangulation& tri, int base) {
  const int nv = tri.n_vertices(), ne = tri.n_edges();
  std::vector<double> d(at(nv), std::numeric_limits<double>::infinity());
  std::vector<int> parent(at(nv), -1);  // edge to parent
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  d[at(base)] = 0;
  q.push({0, base});
  std::vector<std::vector<std::pair<int, int>>> adj(at(nv));
  for (int e = 0; e < ne; ++e) {
    const int h = tri.edge_halfedge(e);
    adj[at(tri.tail(h))].push_back({tri.head(h), e});
    adj[at(tri.head(h))].push_back({tri.tail(h), e});
  }
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[at(v)]) continue;
    for (auto [w, e] : adj[at(v)])
      if (dv + tri.length(e) < d[at(w)]) {
        d[at(w)] = dv + tri.length(e);
        parent[at(w)] = e;
        q.push({d[at(w)], w});
      }
  }
  std::vector<char> tree(at(ne), 0);
  for (int v = 0; v < nv; ++v)
    if (parent[at(v)] >= 0) tree[at(parent[at(v)])] = 1;
  std::vector<int> order;
  for (int e = 0; e < ne; ++e)
    if (!tree[at(e)]) order.push_back(e);
  auto sigma = [&](int e) {
    const int h = tri.edge_halfedge(e);
    return d[at(tri.tail(h))] + tri.length(e) + d[at(tri.head(h))];
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return sigma(a) < sigma(b); });
  for (int e : order) {
    std::vector<char> on(at(ne), 0);
    on[at(e)] = 1;
    const int h = tri.edge_halfedge(e);
    for (int v : {tri.tail(h), tri.head(h)})
      for (int w = v; w != base;) {
        const int pe = parent[at(w)];
        on[at(pe)] = 1;
        const int ph = tri.edge_halfedge(pe);
        w = tri.tail(ph) == w ? tri.head(ph) : tri.tail(ph);
      }
    // Non-separating iff the faces stay connected across the edges off the loop.
    std::vector<int> comp(at(tri.n_faces()));
    std::iota(comp.begin(), comp.end(), 0);
    std::function<int(int)> find = [&](int x) { return comp[at(x)] == x ? x : comp[at(x)] = find(comp[at(x)]); };
    int n = tri.n_faces();
    for (int f = 0; f < ne; ++f) {
      if (on[at(f)]) continue;
      const int g = tri.edge_halfedge(f);
      const int a = find(tri.face(g)), b = find(tri.face(tri.twin(g)));
      if (a != b) {
        comp[at(a)] = b;
        --n;
      }
    }
    if (n == 1) return sigma(e);
  }
  return -1;
}

CutGraph cut_of(const IntrinsicTriangulation& tri, int base = -1) {
  CutGraphOptions o;
  o.base_vertex = base;
  return compute_cut_graph(tri, o);
}

TEST(CutGraph, ClosedGeneratedSurfaces) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
    int genus;
  };
  const Case cases[] = {{"torus", test::make_torus(20, 10), 1},
                        {"genus 2", test::make_genus_surface(2), 2},
                        {"genus 3", test::make_genus_surface(3), 3},
                        {"genus 5", test::make_genus_surface(5), 5},
                        {"eight.off", data_mesh("eight.off"), 2}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(c.mesh);
    const CutGraph cut = cut_of(tri);
    expect_valid_cut(tri, cut, c.genus, 0);
    // Automatic base: a vertex of largest degree.
    int max_degree = 0;
    for (int v = 0; v < tri.n_vertices(); ++v) max_degree = std::max(max_degree, tri.degree(v));
    EXPECT_EQ(tri.degree(cut.base_vertex), max_degree);
    if (c.genus == 1) {
      EXPECT_TRUE(cut.check.canonical) << "a one-vertex torus schema is always x y x^-1 y^-1";
    }
    // Handle loops are sorted by length and the first is the shortest non-separating loop
    // through the base (Erickson-Whittlesey greedy).
    for (std::size_t k = 1; k < cut.loops.size(); ++k) EXPECT_LE(cut.loop_length[k - 1], cut.loop_length[k]);
    EXPECT_NEAR(cut.loop_length[0], shortest_nonseparating_loop(tri, cut.base_vertex), 1e-9);
  }
}

TEST(CutGraph, TorusLoopsAreShort) {
  // make_torus: R = 2, r = 0.7. The meridian (polygon with m sides) is the shortest
  // non-contractible loop; any base lies on one.
  const int n = 40, m = 20;
  const double R = 2.0, r = 0.7;
  const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(test::make_torus(n, m, R, r));
  for (int base : {0, 7, 133}) {
    const CutGraph cut = cut_of(tri, base);
    expect_valid_cut(tri, cut, 1, 0);
    const double meridian = 2 * m * r * std::sin(std::numbers::pi / m);
    EXPECT_NEAR(cut.loop_length[0], meridian, 1e-9) << "base " << base;
    // The second loop goes around the axis: no longer than the outer equator (polygon).
    EXPECT_LE(cut.loop_length[1], 2 * n * (R + r) * std::sin(std::numbers::pi / n) + 1e-9) << "base " << base;
  }
}

TEST(CutGraph, DeltaComplexOctagon) {
  // One-vertex-class octagon with opposite sides glued: all four sides are loops at vertex 1.
  const IntrinsicTriangulation tri = test::glued_octagon();
  for (int base : {0, 1}) {
    SCOPED_TRACE(base);
    const CutGraph cut = cut_of(tri, base);
    expect_valid_cut(tri, cut, 2, 0);
  }
  const CutGraph cut = cut_of(tri, 1);
  // From the cone vertex, the four sides (length 2 sin(π/8)) are the shortest loops.
  for (double l : cut.loop_length) EXPECT_NEAR(l, 2 * std::sin(std::numbers::pi / 8), 1e-12);
  // Opposite sides glued: the schema is a b c d a^-1 b^-1 c^-1 d^-1, not canonical.
  EXPECT_FALSE(cut.check.canonical);
}

TEST(CutGraph, FlippedFlowTriangulationOfEight) {
  const FlatMetricResult flat = compute_flat_metric(data_mesh("eight.off"), FlatMetricOptions{});
  ASSERT_TRUE(flat.ok) << flat.message;
  ASSERT_EQ(flat.singular_vertices.size(), 1u);
  const IntrinsicTriangulation& tri = flat.flow.triangulation;
  const int base = flat.singular_vertices[0].vertex;
  const CutGraph cut = cut_of(tri, base);
  EXPECT_EQ(cut.base_vertex, base);
  expect_valid_cut(tri, cut, 2, 0);
}

TEST(CutGraph, RandomlyFlippedDeltaComplex) {
  // Random Ptolemy flips of eight.off create multi-edges and self-loops.
  IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(data_mesh("eight.off"));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, tri.n_edges() - 1);
  for (int i = 0; i < 3000; ++i) tri.flip(pick(rng), FlipKind::ptolemy);
  ASSERT_EQ(tri.check_invariants(), "");
  int multi = 0;
  std::vector<std::pair<int, int>> ends;
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e);
    ends.push_back({std::min(tri.tail(h), tri.head(h)), std::max(tri.tail(h), tri.head(h))});
  }
  std::sort(ends.begin(), ends.end());
  for (std::size_t i = 1; i < ends.size(); ++i) multi += ends[i] == ends[i - 1] ? 1 : 0;
  EXPECT_GT(multi, 0);
  for (int base : {0, 100, 500}) {
    SCOPED_TRACE(base);
    const CutGraph cut = cut_of(tri, base);
    expect_valid_cut(tri, cut, 2, 0);
    EXPECT_NEAR(cut.loop_length[0], shortest_nonseparating_loop(tri, base), 1e-12 * cut.loop_length[0]);
  }
}

TEST(CutGraph, OpenSurfaces) {
  {
    SCOPED_TRACE("cylinder");
    const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(test::make_cylinder(24, 8));
    const CutGraph cut = cut_of(tri);
    expect_valid_cut(tri, cut, 0, 2);
    for (std::size_t k = 0; k < cut.loops.size(); ++k) EXPECT_EQ(cut.loop_kind[k], CutLoopKind::boundary);
    // Both boundary loops are covered, one each.
    std::vector<int> idx = cut.loop_boundary_index;
    std::sort(idx.begin(), idx.end());
    EXPECT_EQ(idx, (std::vector<int>{0, 1}));
  }
  {
    SCOPED_TRACE("disk");
    const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(test::make_disk(5, 12));
    const CutGraph cut = cut_of(tri);
    expect_valid_cut(tri, cut, 0, 1);
    int n_cut = 0;
    for (char c : cut.is_cut_edge) n_cut += c;
    EXPECT_EQ(n_cut, 5) << "one path from the centre to the boundary";
  }
  for (auto [name, genus, holes] : {std::tuple{"eight.hole.off", 2, 1}, std::tuple{"demosthenes-low-res.obj", 0, 1},
                                    std::tuple{"plane_holes.obj", 0, 27}}) {
    SCOPED_TRACE(name);
    const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(data_mesh(name));
    const CutGraph cut = cut_of(tri);
    expect_valid_cut(tri, cut, genus, holes);
    // Boundary loops go once around their boundary: every boundary edge of loop l is on it.
    const std::vector<BoundaryLoopSides> bl = boundary_loops(tri);
    for (std::size_t k = 0; k < cut.loops.size(); ++k) {
      if (cut.loop_kind[k] != CutLoopKind::boundary) continue;
      std::vector<char> on(at(tri.n_edges()), 0);
      for (int s : cut.loops[k]) on[at(side_edge(tri, s))] = 1;
      for (int h : bl[at(cut.loop_boundary_index[k])].halfedges) EXPECT_TRUE(on[at(tri.edge(h))]);
    }
  }
}

TEST(CutGraph, BaseOnTheBoundary) {
  const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(data_mesh("eight.hole.off"));
  int base = 0;
  while (!tri.is_boundary_vertex(base)) ++base;
  expect_valid_cut(tri, cut_of(tri, base), 2, 1);
}

TEST(CutGraph, CutOpenCountsAndErrors) {
  const IntrinsicTriangulation torus = IntrinsicTriangulation::from_mesh(test::make_torus(8, 6));
  const CutSurface none = cut_open(torus, std::vector<char>(at(torus.n_edges()), 0));
  EXPECT_EQ(none.euler_characteristic, 0);
  EXPECT_TRUE(none.boundary.empty());
  EXPECT_FALSE(none.is_disk);
  const CutSurface all = cut_open(torus, std::vector<char>(at(torus.n_edges()), 1));
  EXPECT_EQ(all.n_components, torus.n_faces());
  EXPECT_EQ(all.n_vertices, 3 * torus.n_faces());
  EXPECT_FALSE(all.is_disk);

  CutGraphOptions bad;
  bad.base_vertex = -2;
  EXPECT_FALSE(bad.is_valid());
  EXPECT_THROW(compute_cut_graph(torus, bad), InvalidInput);
  bad.base_vertex = torus.n_vertices();
  EXPECT_THROW(compute_cut_graph(torus, bad), InvalidInput);
  // Two disjoint tori: not connected.
  TriangleMesh two = test::make_torus(8, 6);
  const TriangleMesh other = test::make_torus(8, 6);
  const int off = static_cast<int>(two.points.size());
  for (const auto& p : other.points) two.points.push_back(p);
  for (const auto& t : other.triangles) two.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  EXPECT_THROW(compute_cut_graph(IntrinsicTriangulation::from_mesh(two)), InvalidInput);
}

// The timing fields are filled (verification on by default, off on request); their values are
// measured by msp_bench_atlas, not asserted here.
TEST(CutGraph, Timings) {
  for (const char* name : {"kitten.nf20k.off", "skull_low_resolution.obj"}) {
    const IntrinsicTriangulation tri = IntrinsicTriangulation::from_mesh(data_mesh(name));
    const CutGraph cut = cut_of(tri);
    expect_valid_cut(tri, cut, name[0] == 'k' ? 1 : 2, 0);
    EXPECT_GT(cut.seconds, 0.0);
    EXPECT_GT(cut.verify_seconds, 0.0);
    CutGraphOptions unverified;
    unverified.verify = false;
    const CutGraph quick = compute_cut_graph(tri, unverified);
    EXPECT_GT(quick.seconds, 0.0);
    EXPECT_EQ(quick.verify_seconds, 0.0);
  }
}

}  // namespace
}  // namespace msp
