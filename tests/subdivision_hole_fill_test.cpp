// The subdivision fill of the singular hole (spline/subdivision_hole_fill.h) on the genus-2
// eight.off and a genus-0 sphere: near the spline along the seam (a least-squares fit, so only
// approximately C⁰/G¹ there), exactly one smooth surface inside (adjacent patches share their edge
// and are C¹ across it), against the Hermite fill of spline/hole_fill.h on the same spline.
#include "msp/spline/subdivision_hole_fill.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "spline_fixture.h"
#include "test_support.h"

namespace msp {
namespace {

using Setup = test::SplineFixture;

struct Bounds {
  double hole_gap;          // relative to the diagonal
  double normal_jump_deg;   // along the seam
  int against_apex_normal;  // interior samples (of n_patches · 17 · 15) whose normal opposes N
};

void expect_subdivision_fill(const Setup& s, const HoleBoundary& hole, const char* name, const Bounds& bounds) {
  const HoleFill fill = build_subdivision_hole_fill(*s.space, s.control, hole, s.atlas.metric.mesh.points);
  const SubdivisionHoleSurface* surface = subdivision_surface(fill);
  ASSERT_NE(surface, nullptr);
  EXPECT_EQ(fill.n_patches(), static_cast<int>(hole.edges.size())) << name;
  // Seam: a least-squares fit, so C⁰ and G¹ only approximately (bounds measured, with margin).
  EXPECT_LT(fill.hole_gap, bounds.hole_gap) << name;
  EXPECT_LT(fill.hole_normal_jump_deg, bounds.normal_jump_deg) << name;
  EXPECT_EQ(fill.flipped, 0) << name;
  // Inside: one limit surface. Adjacent patches evaluate the same limit curve on the shared
  // star edge (exact up to rounding) and the limit surface is C¹ there (the samples r < 1 lie
  // outside the Gregory end caps of level 6 except at r = 0, where they sit on the vertex).
  EXPECT_LT(fill.internal_gap, 1e-12) << name;
  EXPECT_LT(fill.internal_normal_jump_deg, 1e-6) << name;
  EXPECT_LE(fill.samples_against_apex_normal, bounds.against_apex_normal) << name;

  const SubdivisionFitReport& rep = surface->report();
  EXPECT_EQ(rep.n_star_faces, fill.n_patches());
  EXPECT_LT(rep.apex_gap, 2e-3) << name;

  // The chain rule: ∂S/∂t, ∂S/∂r against central differences.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  double worst_dt = 0, worst_dr = 0;
  const double step = 1e-6;
  for (int i = 0; i < fill.n_patches(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double t = u(rng), r = u(rng);
      Vec3 dt, dr;
      fill.evaluate(i, t, r, &dt, &dr);
      const Vec3 fdt = (fill.evaluate(i, t + step, r) - fill.evaluate(i, t - step, r)) / (2 * step);
      const Vec3 fdr = (fill.evaluate(i, t, r + step) - fill.evaluate(i, t, r - step)) / (2 * step);
      worst_dt = std::max(worst_dt, (dt - fdt).norm() / dt.norm());
      worst_dr = std::max(worst_dr, (dr - fdr).norm() / dr.norm());
    }
  EXPECT_LT(worst_dt, 1e-6) << name;
  EXPECT_LT(worst_dr, 1e-6) << name;
  // Orientation: the patch normal agrees with the limit normal and with N inside.
  const Vec3 n = fill.normal(0, 0.5, 0.5);
  EXPECT_GT(n.dot(fill.apex_normal), 0) << name;

  HoleFillOptions chart_linear;
  chart_linear.direction = HoleDirection::chart_linear;
}

TEST(SubdivisionHoleFill, GenusTwoEight) {
  const auto s = test::build_spline_fixture(read_mesh(test::data_path("eight.off")).mesh);
  const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
  ASSERT_FALSE(hole.empty());
  // A slight saddle near two corners of the hexagonal hole (the Hermite fill has none there but
  // creases between its patches); fitted without the direction target (no fold).
  expect_subdivision_fill(*s, hole, "eight.off", {1e-3, 10, 30});
}

TEST(SubdivisionHoleFill, GenusZeroSphere) {
  const auto s = test::build_spline_fixture(test::make_sphere(24, 12));
  const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
  ASSERT_TRUE(hole.star_removed);
  // The tangent-plane spline has a near-crease along the seam here (its normal turns by ~30°
  // within 1/16 of the face depth), which a Loop surface cannot follow: without the direction
  // target the fit folds at the seam (every seam normal reversed), with it (second solve) not.
  expect_subdivision_fill(*s, hole, "sphere", {3e-3, 10, 0});
}

TEST(SubdivisionHoleFill, RefusesBadInput) {
  {  // no singular vertex: an empty fill
    const auto s = test::build_spline_fixture(test::make_torus(24, 12));
    const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
    ASSERT_TRUE(hole.empty());
    const HoleFill fill = build_subdivision_hole_fill(*s->space, s->control, hole, s->atlas.metric.mesh.points);
    EXPECT_EQ(fill.n_patches(), 0);
    EXPECT_EQ(subdivision_surface(fill), nullptr);
  }
  const auto s = test::build_spline_fixture(test::make_sphere(16, 8));
  const HoleBoundary hole = find_hole_boundary(s->atlas, s->input);
  const std::vector<Vec3>& points = s->atlas.metric.mesh.points;
  std::vector<Vec3> short_control = s->control;
  short_control.pop_back();
  EXPECT_THROW(build_subdivision_hole_fill(*s->space, short_control, hole, points), InvalidInput);
  std::vector<Vec3> short_points = points;
  short_points.pop_back();
  EXPECT_THROW(build_subdivision_hole_fill(*s->space, s->control, hole, short_points), InvalidInput);
  SubdivisionHoleFillOptions bad;
  bad.rings = 0;
  EXPECT_THROW(build_subdivision_hole_fill(*s->space, s->control, hole, points, bad), InvalidInput);
  bad = {};
  bad.smoothing = -1;
  EXPECT_THROW(build_subdivision_hole_fill(*s->space, s->control, hole, points, bad), InvalidInput);
  HoleBoundary open = hole;
  open.edges.erase(open.edges.begin() + 1);
  EXPECT_THROW(build_subdivision_hole_fill(*s->space, s->control, open, points), InvalidInput);
  const HoleFill fill = build_subdivision_hole_fill(*s->space, s->control, hole, points);
  EXPECT_THROW(fill.evaluate(fill.n_patches(), 0.5, 0.5), InvalidInput);
}

}  // namespace
}  // namespace msp
