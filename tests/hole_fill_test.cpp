// Hole fill of the singular vertex's star: the hole boundary for genus 2 (excluded star) and
// genus 0 (removed star), G¹ with the spline along the seam, C⁰ between patches, the apex, the
// analytic derivatives, and no hole on a torus or an open surface.
#include "msp/spline/hole_fill.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <set>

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

//! min over seam samples of (spline normal · N): below 0 where the spline itself folds.
double min_seam_normal(const Setup& s, const HoleFill& fill) {
  double worst = 1;
  for (const HolePatch& p : fill.patches)
    for (int k = 0; k <= 16; ++k) {
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      b[(p.edge.corner + 1) % 3] = 1 - k / 16.0;
      b[p.edge.corner] = k / 16.0;
      worst = std::min(worst, s.space->evaluate(s.control, p.edge.face, b).normal.dot(fill.apex_normal));
    }
  return worst;
}

Vec2 left_normal(const Vec2& e) { return Vec2(-e.y(), e.x()).normalized(); }

//! The measurements of the task, the bisector rule for D, the apex and the analytic derivatives.
HoleFill expect_good_fill(const Setup& s, const HoleBoundary& hole, const char* name,
                          const HoleFillOptions& options = {}) {
  const HoleFill fill = build_hole_fill(*s.space, s.control, hole, options);
  EXPECT_EQ(fill.n_patches(), static_cast<int>(hole.edges.size()));
  EXPECT_LT(fill.hole_gap, 1e-12) << name;
  EXPECT_LT(fill.hole_normal_jump_deg, 1e-6) << name;
  EXPECT_EQ(fill.flipped, 0) << name;
  EXPECT_LT(fill.internal_gap, 1e-12) << name;
  EXPECT_GT(fill.internal_normal_jump_deg, 0.01) << name;  // only C⁰ between patches
  EXPECT_EQ(fill.samples_against_apex_normal, 0) << name;  // no fold inside the patches

  // D_a against the brief's rule: the bisector of the two hole edges' perpendiculars into the hole.
  const int n = fill.n_patches();
  double worst_bisector = 0;
  for (int i = 0; i < n; ++i) {
    if (fill.domain_angle[i] >= 2 * std::numbers::pi - 1e-3) continue;
    const HoleEdge& e = hole.edges[i];
    const HoleEdge& p = hole.edges[(i + n - 1) % n];
    const auto uv = s.space->corner_uv(e.face, fill.home_chart[i]);
    const auto uvp = s.space->corner_uv(p.face, fill.home_chart[i]);
    const Vec2 out = uv[e.corner] - uv[(e.corner + 1) % 3];   // a → b
    const Vec2 in = uvp[p.corner] - uvp[(p.corner + 1) % 3];  // p → a
    const Vec2 bisector = (left_normal(out) + left_normal(in)).normalized();
    worst_bisector = std::max(worst_bisector, (fill.home_direction[i].normalized() - bisector).norm());
  }
  EXPECT_LT(worst_bisector, 1e-9) << name;

  // Apex: S(t, 1) = P*, ∂S/∂r(t, 1) ⊥ N; analytic derivatives against central differences.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  double apex_gap = 0, apex_tangent = 0, worst_dt = 0, worst_dr = 0;
  const double step = 1e-6;
  for (int i = 0; i < n; ++i) {
    Vec3 dt, dr;
    const Vec3 a = fill.evaluate(i, u(rng), 1.0, &dt, &dr);
    apex_gap = std::max(apex_gap, (a - fill.apex).norm());
    apex_tangent = std::max(apex_tangent, std::abs(dr.dot(fill.apex_normal)) / dr.norm());
    for (int k = 0; k < 4; ++k) {
      double t = u(rng);
      const double r = u(rng);
      if (std::abs(t - fill.patches[i].split_t) < 2 * step) t += 0.01;  // ∂S/∂t has a kink at R
      fill.evaluate(i, t, r, &dt, &dr);
      const Vec3 fdt = (fill.evaluate(i, t + step, r) - fill.evaluate(i, t - step, r)) / (2 * step);
      const Vec3 fdr = (fill.evaluate(i, t, r + step) - fill.evaluate(i, t, r - step)) / (2 * step);
      worst_dt = std::max(worst_dt, (dt - fdt).norm() / dt.norm());
      worst_dr = std::max(worst_dr, (dr - fdr).norm() / dr.norm());
    }
  }
  EXPECT_LT(apex_gap, 1e-13) << name;
  EXPECT_LT(apex_tangent, 1e-12) << name;
  EXPECT_LT(worst_dt, 1e-7) << name;
  EXPECT_LT(worst_dr, 1e-7) << name;
  return fill;
}

TEST(HoleFill, GenusTwoFillsTheExcludedStar) {
  const auto s = build(read_mesh(test::data_path("eight.off")).mesh);
  const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
  const int sv = s->atlas.atlas.singular_vertex;
  ASSERT_GE(sv, 0);
  EXPECT_FALSE(hole.star_removed);
  EXPECT_EQ(hole.singular_vertex, sv);
  EXPECT_EQ(hole.apex, s->atlas.metric.mesh.points[sv]);
  const IntrinsicTriangulation& tri = s->space->triangulation();
  // Every seam edge borders an excluded face, i.e. a face at v*; the seam misses v* itself.
  for (const HoleEdge& e : hole.edges) {
    const int g = tri.face(tri.twin(e.halfedge));
    EXPECT_TRUE(s->atlas.atlas.excluded_face[g]);
    EXPECT_NE(e.vertex_a, sv);
  }
  EXPECT_EQ(static_cast<int>(hole.edges.size()), s->atlas.atlas.stats.excluded_faces);  // a simple star
  const HoleFill fill = expect_good_fill(*s, hole, "eight.off");
  EXPECT_GT(min_seam_normal(*s, fill), 0.9);  // the spline is not folded at the seam
  // The chart-linear d(t) (HoleDirection) folds here, next to the cone of angle 6π.
  HoleFillOptions chart_linear;
  chart_linear.direction = HoleDirection::chart_linear;
  const HoleFill folded = build_hole_fill(*s->space, s->control, hole, chart_linear);
  EXPECT_LT(folded.hole_gap, 1e-12);
  EXPECT_LT(folded.hole_normal_jump_deg, 1e-6);  // still G¹ with the spline along the seam
  EXPECT_GT(folded.samples_against_apex_normal, 0);
}

void expect_genus_zero(TriangleMesh mesh, const char* name, const HoleFillOptions& options = {}) {
  const auto s = build(std::move(mesh));
  ASSERT_EQ(s->atlas.metric.singular_vertices.size(), 1u);
  const SingularVertexReport& sv = s->atlas.metric.singular_vertices.front();
  ASSERT_TRUE(sv.star_removed);
  const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
  EXPECT_TRUE(hole.star_removed);
  EXPECT_EQ(hole.apex, s->input.points[sv.vertex]);
  // The loop is v*'s link in the input: as many edges as v* has faces, each neighbour once.
  EXPECT_EQ(static_cast<int>(hole.edges.size()), sv.valence_before);
  std::set<int> seen;
  for (const HoleEdge& e : hole.edges) seen.insert(s->atlas.metric.input_vertex[e.vertex_a]);
  EXPECT_EQ(seen.size(), hole.edges.size());
  const HoleFill fill = expect_good_fill(*s, hole, name, options);
}

TEST(HoleFill, GenusZeroFillsTheRemovedStarOfASphere) {
  expect_genus_zero(test::make_sphere(24, 12), "sphere");
}

// The tangent-plane spline of spot folds along one seam edge (the flattened sphere is most
// distorted at the hole). tangent_projection follows ℝ³ and reports flipped seam samples there; chart_linear follows the chart and stays
// consistently oriented with the spline, so spot is filled with it.
TEST(HoleFill, GenusZeroFillsTheRemovedStarOfSpot) {
  HoleFillOptions options;
  options.direction = HoleDirection::chart_linear;
  expect_genus_zero(read_mesh(test::data_path("spot.obj")).mesh, "spot.obj", options);
}

TEST(HoleFill, TorusAndOpenSurfaceHaveNoHole) {
  for (const TriangleMesh& mesh : {test::make_torus(24, 12), test::make_cylinder(24, 8)}) {
    const auto s = build(mesh);
    const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
    EXPECT_TRUE(hole.empty());
    EXPECT_EQ(build_hole_fill(*s->space, s->control, hole).n_patches(), 0);
    EXPECT_THROW(default_hole_apex(s->atlas, s->input), InvalidInput);
  }
}

TEST(HoleFill, RefusesBadInput) {
  const auto s = build(test::make_sphere(16, 8));
  const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
  ASSERT_GT(hole.edges.size(), 3u);
  std::vector<Vec3> short_control = s->control;
  short_control.pop_back();
  EXPECT_THROW(build_hole_fill(*s->space, short_control, hole), InvalidInput);
  HoleBoundary open = hole;
  open.edges.erase(open.edges.begin() + 1);
  EXPECT_THROW(build_hole_fill(*s->space, s->control, open), InvalidInput);
  HoleBoundary wrong_corner = hole;
  wrong_corner.edges[0].corner = (wrong_corner.edges[0].corner + 1) % 3;
  EXPECT_THROW(build_hole_fill(*s->space, s->control, wrong_corner), InvalidInput);
  HoleBoundary on_seam = hole;
  on_seam.apex =
      s->space->evaluate(s->control, hole.edges[0].face, Eigen::Vector3d::Unit((hole.edges[0].corner + 1) % 3))
          .position;
  EXPECT_THROW(build_hole_fill(*s->space, s->control, on_seam), InvalidInput);
  HoleFillOptions bad;
  bad.samples = 1;
  EXPECT_THROW(build_hole_fill(*s->space, s->control, hole, bad), InvalidInput);
  const HoleFill fill = build_hole_fill(*s->space, s->control, hole);
  EXPECT_THROW(fill.evaluate(fill.n_patches(), 0.5, 0.5), InvalidInput);
  // A mesh that does not hold v* (not the mesh the atlas was computed from).
  EXPECT_THROW(find_hole_boundary(s->atlas, test::make_disk(1, 3)), InvalidInput);
}

}  // namespace
}  // namespace msp
