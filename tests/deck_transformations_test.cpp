// Tests of atlas/flat/deck_transformations: the least-squares rigid fit recovers a known motion; a
// flat torus has two translation generators spanning a lattice of covolume = area; the genus-2
// one-cone metric (eight.off) has rigid generators along each loop whose product around the base
// vertex (in the order the cut's boundary word gives) is the identity.
#include "msp/atlas/flat/deck_transformations.h"
#include "msp/atlas/charts/rigid_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "msp/atlas/metric/flat_metric.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

TEST(DeckTransformations, FitRecoversAKnownMotion) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  const double t = 2.3;
  m.topLeftCorner<2, 2>() << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  m.topRightCorner<2, 1>() << 0.7, -4.1;
  std::vector<Eigen::Vector2d> p{{0, 0}, {1, 0.5}, {-2, 3}, {0.25, -1}}, q;
  for (const auto& x : p) q.push_back(m.topLeftCorner<2, 2>() * x + m.topRightCorner<2, 1>());
  EXPECT_LT((fit_rigid_motion(p, q) - m).norm(), 1e-14);
}

TEST(DeckTransformations, FlatTorusTranslationsSpanTheLattice) {
  const FlatMetricResult r = compute_flat_metric(test::make_torus(40, 20), FlatMetricOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  const IntrinsicTriangulation& tri = r.flow.triangulation;
  const CutGraph cut = compute_cut_graph(tri);
  ASSERT_TRUE(cut.check.ok) << cut.check.message;
  const PlanarLayout L = layout_cut_disk(tri, cut.is_cut_edge);
  ASSERT_TRUE(L.is_disk);
  const DeckTransformations d = compute_deck_transformations(tri, cut, L);
  ASSERT_EQ(d.loops.size(), 2u);
  for (const DeckTransformation& g : d.loops) {
    EXPECT_TRUE(g.applicable);
    EXPECT_LT(std::abs(g.angle), 1e-10);
    EXPECT_TRUE(g.is_translation);
    EXPECT_LT(g.residual, 1e-10);
  }
  EXPECT_TRUE(d.all_translations);
  const Eigen::Vector2d a = d.loops[0].translation, b = d.loops[1].translation;
  const double det = a.x() * b.y() - a.y() * b.x(), area = tri.total_area();
  EXPECT_GT(std::abs(det), 1e-6 * a.norm() * b.norm()) << "translations are linearly independent";
  EXPECT_NEAR(std::abs(det) / area, 1.0, 1e-9);
  ASSERT_TRUE(d.relation_checked) << d.relation_message;
  EXPECT_LT(d.relation_residual, 1e-9);
  EXPECT_NEAR(d.base_cone_angle, 2 * std::numbers::pi, 1e-8);
}

TEST(DeckTransformations, GenusTwoOneConeGeneratorsAreRigidAndSatisfyTheRelation) {
  const FlatMetricResult r = compute_flat_metric(read_mesh(test::data_path("eight.off")).mesh, FlatMetricOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(r.singular_vertices.size(), 1u);
  const IntrinsicTriangulation& tri = r.flow.triangulation;
  CutGraphOptions co;
  co.base_vertex = r.singular_vertices[0].vertex;
  const CutGraph cut = compute_cut_graph(tri, co);
  ASSERT_TRUE(cut.check.ok) << cut.check.message;
  const PlanarLayout L = layout_cut_disk(tri, cut.is_cut_edge);
  ASSERT_TRUE(L.is_disk);
  const DeckTransformations d = compute_deck_transformations(tri, cut, L);
  ASSERT_EQ(d.loops.size(), 4u);
  for (const DeckTransformation& g : d.loops) {
    EXPECT_TRUE(g.applicable);
    EXPECT_TRUE(std::isfinite(g.angle));
    EXPECT_LT(g.residual, 1e-9);
    EXPECT_LT(g.loop_count_one_residual, 1e-9);
  }
  EXPECT_EQ(d.boundary_word, cut.check.boundary_word);
  ASSERT_TRUE(d.relation_checked) << d.relation_message;
  EXPECT_LT(d.relation_residual, 1e-8);
  EXPECT_NEAR(d.base_cone_angle, 6 * std::numbers::pi, 1e-8);
}

}  // namespace
}  // namespace msp
