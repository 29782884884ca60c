// Tests of atlas/hyperbolic/klein_chart_frames: the projective atlas's charts re-developed in their own
// frames. Checked against the metric itself (every chart edge has its hyperbolic length), the
// input atlas (same charts, faces and overlaps; face motions carry the fundamental domain's copy
// onto the chart), the isometry group (transitions are Lorentz matrices carrying one chart's
// corners onto the other's), and the atlas verification (homography fits to 1e-9), on the
// genus-2 "eight" and — where the shared corpus is present — the genus-3 3holes.off, whose
// charts in the domain's frame miss 1e-9 (README, "Where double precision ends").
#include <gtest/gtest.h>

#include <filesystem>

#include "msp/atlas/charts/atlas_verification.h"
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/klein_chart_frames.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

struct Case {
  HyperbolicAtlasResult r;
  ChartAtlas global;  //!< build_chart_atlas on the domain's Klein coordinates
  KleinChartFrames frames;
};

Case make_case(const std::filesystem::path& mesh) {
  Case c;
  c.r = compute_hyperbolic_atlas(read_mesh(mesh.string()).mesh);
  ChartAtlasOptions o;
  o.model = MotionModel::projective;
  o.chain_motion_fitter = fit_klein_isometry;
  c.global = build_chart_atlas(c.r.triangulation, c.r.cut, c.r.klein, o);
  c.frames = develop_klein_charts_in_own_frames(c.r.triangulation, c.r.flow.edge_lengths, c.r.layout, c.global);
  return c;
}

void expect_charts_in_own_frames(const Case& c, const char* name) {
  SCOPED_TRACE(name);
  const IntrinsicTriangulation& tri = c.r.triangulation;
  const ChartAtlas& a = c.frames.atlas;
  ASSERT_EQ(a.charts.size(), c.global.charts.size());
  ASSERT_EQ(a.transitions.size(), c.global.transitions.size());
  double edge = 0, motion = 0, transition = 0, lorentz = 0;
  for (std::size_t ci = 0; ci < a.charts.size(); ++ci) {
    const AtlasChart &ch = a.charts[ci], &g = c.global.charts[ci];
    ASSERT_EQ(ch.faces, g.faces);
    ASSERT_EQ(ch.interior_edge, g.interior_edge);
    if (ch.kind == ChartKind::central) continue;  // the domain's own coordinates (tests/hyperbolic_layout_test)
    for (std::size_t i = 0; i < ch.faces.size(); ++i) {
      const std::array<int, 3> hs = tri.face_halfedges(ch.faces[i]);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = klein_to_hyperboloid(ch.corner_uv[i][k]);
        const Eigen::Vector3d q = klein_to_hyperboloid(ch.corner_uv[i][(k + 1) % 3]);
        const double l = c.r.flow.edge_lengths[static_cast<std::size_t>(tri.edge(hs[k]))];
        edge = std::max(edge, std::abs(hyperbolic_distance(p, q) / l - 1));
        const Eigen::Vector3d& domain = c.r.layout.copy_point[static_cast<std::size_t>(c.r.layout.corner_copy[static_cast<std::size_t>(hs[k])])];
        const Eigen::Vector3d moved = ch.face_motion[i] * domain;
        motion = std::max(motion, hyperbolic_distance(hyperboloid_point(moved.x(), moved.y()), p));
      }
    }
  }
  for (const AtlasTransition& t : a.transitions) {
    // An isometry: Lᵀ η L = η, relative to |L|² (entries ~cosh of the distance it moves).
    lorentz = std::max(lorentz, lorentz_defect(t.matrix) / t.matrix.squaredNorm());
    for (int f : t.faces)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d pa = a.coordinates(t.chart_a, f, Eigen::Vector3d::Unit(k));
        const Eigen::Vector2d pb = a.coordinates(t.chart_b, f, Eigen::Vector3d::Unit(k));
        const Eigen::Vector3d moved = t.matrix * klein_to_hyperboloid(pa);
        transition = std::max(transition, hyperbolic_distance(hyperboloid_point(moved.x(), moved.y()), klein_to_hyperboloid(pb)));
      }
  }
  const AtlasVerification v = verify_chart_atlas(tri, a);
  const AtlasVerification vg = verify_chart_atlas(tri, c.global);
  EXPECT_EQ(c.frames.stats.redeveloped_charts, static_cast<int>(a.charts.size()) - 1);
  EXPECT_LT(c.frames.stats.max_chart_radius, 3.0);  // around the origin, wherever the chart lies
  EXPECT_LT(c.frames.stats.max_closure_mismatch, 1e-11);
  EXPECT_LT(edge, 1e-11);
  EXPECT_LT(motion, 1e-9);
  EXPECT_LT(transition, 1e-11);
  EXPECT_LT(lorentz, 1e-12);
  EXPECT_TRUE(v.ok) << v.message;
  EXPECT_EQ(v.transition_group, "projective");
  EXPECT_LT(v.max_transition_residual, 1e-10);
  EXPECT_LT(v.max_cocycle_residual, 1e-10);
  EXPECT_LT(v.max_chart_seam, 1e-12);
  EXPECT_GT(v.max_affine_fit_residual, 1e-3);
  EXPECT_EQ(v.uncovered_vertices, 0);
  EXPECT_EQ(v.uncovered_edges, 0);
}

TEST(KleinChartFrames, GenusTwoChartsAreIsometricDevelopmentsAroundTheOrigin) {
  expect_charts_in_own_frames(make_case(test::data_path("eight.off")), "eight.off");
}

TEST(KleinChartFramesCorpus, GenusThreeMeetsTheTolerance) {
  const auto mesh = test::corpus_mesh("3holes.off");
  expect_charts_in_own_frames(make_case(mesh), "3holes.off");
}

TEST(KleinChartFrames, RejectsARigidAtlasAndMismatchedSizes) {
  const Case c = make_case(test::data_path("eight.off"));
  ChartAtlas rigid = c.global;
  rigid.model = MotionModel::rigid;
  EXPECT_THROW(develop_klein_charts_in_own_frames(c.r.triangulation, c.r.flow.edge_lengths, c.r.layout, rigid),
               InvalidInput);
  std::vector<double> short_lengths = c.r.flow.edge_lengths;
  short_lengths.pop_back();
  EXPECT_THROW(develop_klein_charts_in_own_frames(c.r.triangulation, short_lengths, c.r.layout, c.global), InvalidInput);
}

}  // namespace
}  // namespace msp
