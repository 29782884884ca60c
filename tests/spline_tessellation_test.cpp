// Uniform tessellation of Powell–Sabin splines: exact vertex and triangle counts, watertightness
// (closed surfaces, genus 2 and 0 with the hole filled), boundary edges of an open surface,
// exact unit normals against the triangles' own normals, corner UVs continuous off the cut.
#include "msp/spline/spline_tessellation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "spline_fixture.h"
#include "test_support.h"

namespace msp {
namespace {

using Vec2 = Eigen::Vector2d;

using Setup = test::SplineFixture;
const auto build = test::build_spline_fixture;

struct DomainCounts {
  int vertices = 0, edges = 0, faces = 0, boundary_edges = 0;
};
DomainCounts domain_counts(const PowellSabinSpace& s) {
  const IntrinsicTriangulation& tri = s.triangulation();
  DomainCounts c;
  c.vertices = s.n_domain_vertices();
  c.faces = s.n_domain_faces();
  for (int e = 0; e < tri.n_edges(); ++e) {
    const int h = tri.edge_halfedge(e), t = tri.twin(h);
    const bool a = s.in_domain(tri.face(h)), b = t >= 0 && s.in_domain(tri.face(t));
    if (a || b) ++c.edges;
    if (a != b) ++c.boundary_edges;
  }
  return c;
}

//! V + (K−1)E + F(K−1)(K−2)/2 and F·K² for a triangulation with those counts.
void expect_counts(const SplineTessellation& t, int v, int e, int f) {
  const int K = t.subdivisions;
  EXPECT_EQ(static_cast<int>(t.mesh.n_vertices()), v + (K - 1) * e + f * (K - 1) * (K - 2) / 2);
  EXPECT_EQ(static_cast<int>(t.mesh.n_faces()), f * K * K);
  EXPECT_EQ(t.normals.size(), t.mesh.n_vertices());
  EXPECT_EQ(t.source.size(), t.mesh.n_vertices());
  EXPECT_EQ(t.corner_uv.size(), t.mesh.n_faces());
  EXPECT_EQ(t.degenerate_triangles, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_EQ(t.misoriented_edges, 0);
  EXPECT_EQ(t.zero_normals, 0);
}

int euler_characteristic(const SplineTessellation& t) {
  // V − E + F with E = (3F + boundary edges) / 2.
  const int f = static_cast<int>(t.mesh.n_faces());
  return static_cast<int>(t.mesh.n_vertices()) - (3 * f + t.boundary_edges) / 2 + f;
}

//! Max angle (degrees) between the exact normal and the area-weighted mean of the incident
//! triangles' normals, over the vertices that pass `use`; also the max | |n| − 1 |.
template <class Use>
std::pair<double, double> normal_agreement(const SplineTessellation& t, Use use) {
  std::vector<Vec3> sum(t.mesh.n_vertices(), Vec3::Zero());
  for (const Triangle& tr : t.mesh.triangles) {
    const Vec3 n = (t.mesh.points[tr[1]] - t.mesh.points[tr[0]]).cross(t.mesh.points[tr[2]] - t.mesh.points[tr[0]]);
    for (int v : tr) sum[v] += n;
  }
  double worst = 0, unit = 0;
  for (std::size_t v = 0; v < sum.size(); ++v) {
    unit = std::max(unit, std::abs(t.normals[v].norm() - 1));
    if (!use(v)) continue;
    const Vec3& n = t.normals[v];
    const double a = std::atan2(n.cross(sum[v]).norm(), n.dot(sum[v])) * 180 / std::numbers::pi;
    worst = std::max(worst, a);
  }
  return {worst, unit};
}

bool vertex_on_cut(const Setup& s, int v) {
  const IntrinsicTriangulation& tri = s.space->triangulation();
  for (int h = 0; h < tri.n_halfedges(); ++h)
    if (tri.tail(h) == v && s.atlas.cut.is_cut_edge[tri.edge(h)]) return true;
  return false;
}

//! Whether an output vertex may carry several UVs: it lies on a cut edge (interior or end), is a
//! ray vertex of a hole-loop vertex on the cut, or is the apex (a cone point of the UVs).
bool may_split_uv(const Setup& s, const HoleFill* fill, const TessellationVertexSource& src) {
  const IntrinsicTriangulation& tri = s.space->triangulation();
  if (src.patch >= 0) {
    if (src.r == 1) return true;
    return src.t == 0 && vertex_on_cut(s, fill->patches[src.patch].edge.vertex_a);
  }
  const auto hs = tri.face_halfedges(src.face);
  const Eigen::Vector3d& b = src.barycentric;
  for (int c = 0; c < 3; ++c)
    if (b[c] == 1) return vertex_on_cut(s, tri.tail(hs[c]));
  for (int c = 0; c < 3; ++c)
    if (b[(c + 2) % 3] == 0) return s.atlas.cut.is_cut_edge[tri.edge(hs[c])] != 0;  // side c
  return false;
}

struct UvSpread {
  double fixed = 0, split = 0;  //!< max spread of a vertex's corner UVs, off / on the cut
  int split_vertices = 0;
};
UvSpread uv_spread(const Setup& s, const HoleFill* fill, const SplineTessellation& t) {
  std::vector<std::vector<Vec2>> uvs(t.mesh.n_vertices());
  for (std::size_t f = 0; f < t.mesh.n_faces(); ++f)
    for (int c = 0; c < 3; ++c) uvs[t.mesh.triangles[f][c]].push_back(t.corner_uv[f][c]);
  UvSpread r;
  for (std::size_t v = 0; v < uvs.size(); ++v) {
    double spread = 0;
    for (const Vec2& q : uvs[v]) spread = std::max(spread, (q - uvs[v].front()).norm());
    if (may_split_uv(s, fill, t.source[v]))
      ++r.split_vertices, r.split = std::max(r.split, spread);
    else
      r.fixed = std::max(r.fixed, spread);
  }
  return r;
}

TEST(SplineTessellation, TorusIsWatertightWithExactCounts) {
  const auto s = build(test::make_torus(24, 12));
  const IntrinsicTriangulation& tri = s->space->triangulation();
  SplineTessellationOptions options;
  options.subdivisions = 8;
  const SplineTessellation t = tessellate_spline(*s->space, s->control, nullptr, options);
  expect_counts(t, tri.n_vertices(), tri.n_edges(), tri.n_faces());
  EXPECT_TRUE(t.watertight);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(euler_characteristic(t), 0);
  EXPECT_LT(t.max_shared_gap, 1e-12);

  const auto [angle, unit] = normal_agreement(t, [](std::size_t) { return true; });
  EXPECT_LT(angle, 1.0);
  EXPECT_LT(unit, 1e-14);

  // Corner UVs: one value per vertex off the cut, several on it.
  const UvSpread uv = uv_spread(*s, nullptr, t);
  const double diameter = s->atlas.atlas.charts[0].diameter;
  EXPECT_LT(uv.fixed, 1e-12 * diameter);
  EXPECT_GT(uv.split_vertices, 0);
  EXPECT_GT(uv.split, 0.1 * diameter);  // a torus's cut copies differ by a period
}

TEST(SplineTessellation, OpenCylinderHasKBoundaryEdgesPerDomainBoundaryEdge) {
  const auto s = build(test::make_cylinder(24, 8));
  const DomainCounts d = domain_counts(*s->space);
  EXPECT_EQ(d.boundary_edges, 48);  // two rings of 24
  SplineTessellationOptions options;
  options.subdivisions = 5;
  const SplineTessellation t = tessellate_spline(*s->space, s->control, nullptr, options);
  expect_counts(t, d.vertices, d.edges, d.faces);
  EXPECT_EQ(t.boundary_edges, options.subdivisions * d.boundary_edges);
  EXPECT_FALSE(t.watertight);
  EXPECT_EQ(euler_characteristic(t), 0);
  EXPECT_LT(t.max_shared_gap, 1e-12);
}

void expect_filled(const TriangleMesh& mesh, int euler, const char* name) {
  const auto s = build(mesh);
  const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
  ASSERT_FALSE(hole.empty());
  const HoleFill fill = build_hole_fill(*s->space, s->control, hole);
  const DomainCounts d = domain_counts(*s->space);
  const int n = fill.n_patches();
  SplineTessellationOptions options;
  options.subdivisions = 6;
  const int K = options.subdivisions;

  // The spline alone: the hole's K·n edges are the only boundary.
  const SplineTessellation open = tessellate_spline(*s->space, s->control, nullptr, options);
  EXPECT_EQ(open.boundary_edges, K * n) << name;

  // With the fill: the domain plus the cone (a_i, a_{i+1}, P*) over the hole, closed.
  const SplineTessellation t = tessellate_spline(*s->space, s->control, &fill, options);
  expect_counts(t, d.vertices + 1, d.edges + n, d.faces + n);
  EXPECT_TRUE(t.watertight) << name;
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(euler_characteristic(t), euler);
  EXPECT_EQ(t.hole_triangles, n * K * K);
  // Seam and rays evaluated from both sides; cut edges of eight.off glue to ~1e-14.
  EXPECT_LT(t.max_shared_gap, 1e-12) << name;
  EXPECT_LT(normal_agreement(t, [](std::size_t) { return true; }).second, 1e-14);  // unit normals
  const UvSpread uv = uv_spread(*s, &fill, t);
  EXPECT_LT(uv.fixed, 1e-12 * s->atlas.atlas.charts[0].diameter) << name;

  // Exact normals against the triangles' own: the gap must shrink as K grows (the discrete
  // normal is a first-order approximation; the tangent-plane spline curves sharply next to the
  // hole). Checked on spline vertices off the seam (a seam
  // vertex's hole triangles bend away from the tangent plane faster than a coarse K resolves)
  // and, for information, on the seam and in the hole.
  std::array<double, 2> off_seam{}, seam{}, in_hole{};
  for (int pass = 0; pass < 2; ++pass) {
    SplineTessellationOptions o;
    o.subdivisions = pass == 0 ? 8 : 32;
    const SplineTessellation u = tessellate_spline(*s->space, s->control, &fill, o);
    std::vector<char> touches_hole(u.mesh.n_vertices(), 0);
    for (std::size_t f = 0; f < u.mesh.n_faces(); ++f)
      if (u.triangle_patch[f] >= 0)
        for (int v : u.mesh.triangles[f]) touches_hole[v] = 1;
    off_seam[pass] = normal_agreement(u, [&](std::size_t v) { return !touches_hole[v]; }).first;
    seam[pass] = normal_agreement(u, [&](std::size_t v) { return touches_hole[v] && u.source[v].patch < 0; }).first;
    in_hole[pass] = normal_agreement(u, [&](std::size_t v) { return u.source[v].patch >= 0; }).first;
  }
  EXPECT_LT(off_seam[1], off_seam[0] / 2) << name;
}

TEST(SplineTessellation, GenusTwoWithTheHoleFilledIsWatertight) {
  expect_filled(read_mesh(test::data_path("eight.off")).mesh, -2, "eight.off");
}
TEST(SplineTessellation, GenusZeroWithTheHoleFilledIsWatertight) {
  expect_filled(test::make_sphere(24, 12), 2, "sphere");
}

TEST(SplineTessellation, RefusesBadInput) {
  const auto s = build(test::make_torus(12, 8));
  SplineTessellationOptions bad;
  bad.subdivisions = 0;
  EXPECT_THROW(tessellate_spline(*s->space, s->control, nullptr, bad), InvalidInput);
  std::vector<Vec3> short_control = s->control;
  short_control.pop_back();
  EXPECT_THROW(tessellate_spline(*s->space, short_control), InvalidInput);
}

}  // namespace
}  // namespace msp
