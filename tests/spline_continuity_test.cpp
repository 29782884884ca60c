// C¹ continuity of Powell–Sabin splines across every domain edge, cut edges included, measured
// with random control points (C¹ is a property of the space, not of the data).
#include "msp/spline/spline_continuity.h"

#include <gtest/gtest.h>

#include <random>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/io/read_mesh.h"
#include "test_support.h"

namespace msp {
namespace {

void expect_c1(const TriangleMesh& mesh) {
  const FlatAtlasResult a = compute_flat_atlas(mesh);
  ASSERT_TRUE(a.ok) << a.message;
  const PowellSabinSpace s(a.metric.flow.triangulation, a.atlas);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> control(static_cast<std::size_t>(s.n_control_points()));
  for (Vec3& p : control) p = Vec3(u(rng), u(rng), u(rng));
  const ContinuityReport r = measure_continuity(s, control, a.cut.is_cut_edge);
  EXPECT_GT(r.edges, 0);
  EXPECT_GT(r.cut_edges, 0);
  // Both faces' copies of a cut edge differ by the atlas's gluing residual (the deck fit, ~1e-11
  // of the diameter on eight.off's single-cone layout), which is the floor of the position jump.
  EXPECT_LT(r.max_position_jump, 1e-10);
  EXPECT_LT(r.max_jacobian_jump, 1e-9) << "worst edge " << r.worst_edge;
  EXPECT_LT(r.max_normal_jump_deg, 1e-6);
}

TEST(SplineContinuity, TorusIsC1AcrossEveryEdge) { expect_c1(test::make_torus(24, 12)); }
TEST(SplineContinuity, GenusTwoIsC1AcrossEveryEdge) { expect_c1(read_mesh(test::data_path("eight.off")).mesh); }
TEST(SplineContinuity, OpenSurfaceIsC1AcrossEveryEdge) { expect_c1(test::make_cylinder(24, 8)); }

}  // namespace
}  // namespace msp
