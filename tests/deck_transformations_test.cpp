// Tests of atlas/flat/deck_transformations: the least-squares rigid fit recovers a known motion; a
// flat torus has two translation generators spanning a lattice of covolume = area; the genus-2
// one-cone metric (eight.off) has rigid generators along each loop whose product around the base
// vertex (in the order the cut's boundary word gives) is the identity.
#include "msp/atlas/flat/deck_transformations.h"
#include "msp/atlas/charts/rigid_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "msp/atlas/metric/flat_metric.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

std::string word_string(const std::vector<int>& w) {
  std::string s;
  for (int x : w) s += (x > 0 ? "g" : "g^-") + std::to_string(std::abs(x) - 1) + " ";
  return s;
}

void print(const char* what, const DeckTransformations& d) {
  std::printf("[%s] %zu loops, diameter %.6g, max residual %.3g, all translations %d\n", what, d.loops.size(),
              d.diameter, d.max_residual, d.all_translations ? 1 : 0);
  for (const DeckTransformation& g : d.loops)
    std::printf(
        "  loop %d: angle %+.15f rad (%+.6f deg), translation (%+.9f, %+.9f), %d edges fitted, residual %.3g; "
        "count-1 edges %d residual %.3g\n",
        g.loop, g.angle, g.angle * 180 / std::numbers::pi, g.translation.x(), g.translation.y(), g.fitted_edges,
        g.residual, g.loop_count_one_edges, g.loop_count_one_residual);
  std::printf("  boundary word: %s\n", word_string(d.boundary_word).c_str());
  if (d.relation_checked)
    std::printf("  relation %s= id: angle %.3g, residual %.3g; base cone angle %.12f (= %.12f pi)\n",
                word_string(d.relation_word).c_str(), d.relation_angle, d.relation_residual, d.base_cone_angle,
                d.base_cone_angle / std::numbers::pi);
  else
    std::printf("  relation not checked: %s\n", d.relation_message.c_str());
}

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
  std::printf("  layout edge error %.3g, flipped %d\n", L.max_relative_edge_error, L.flipped_triangles);
  const DeckTransformations d = compute_deck_transformations(tri, cut, L);
  print("torus 40x20", d);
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
  std::printf("  |det[t1 t2]| %.12f, area %.12f, ratio - 1 = %.3g\n", std::abs(det), area, std::abs(det) / area - 1);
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
  std::printf("  layout edge error %.3g, flipped %d, canonical word %d\n", L.max_relative_edge_error,
              L.flipped_triangles, cut.check.canonical ? 1 : 0);
  const DeckTransformations d = compute_deck_transformations(tri, cut, L);
  print("eight.off", d);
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
