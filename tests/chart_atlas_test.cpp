// Tests of atlas/charts/chart_atlas and atlas/charts/atlas_verification (through atlas/flat/flat_atlas): a flat
// torus has translation transitions that lie in the lattice of its deck translations; the
// genus-2 one-cone metric of eight.off has rigid transitions that are words in its deck
// generators; an open surface has rigid transitions; the cover, seams and cocycle hold to 1e-9;
// a perturbed layout is caught; the lookup API agrees with the transition maps.
#include "msp/atlas/charts/chart_atlas.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "msp/atlas/charts/atlas_verification.h"
#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

FlatAtlasOptions tight() {
  FlatAtlasOptions o;
  o.metric.flow.tolerance = 1e-12;
  return o;
}

void expect_verified(const FlatAtlasResult& r) {
  EXPECT_TRUE(r.ok) << r.message;
  const AtlasVerification& v = r.verification;
  EXPECT_LT(v.max_transition_residual, 1e-9);
  EXPECT_LT(v.max_orthogonality_residual, 1e-9);
  EXPECT_LT(v.max_cocycle_residual, 1e-9);
  EXPECT_LT(v.max_chart_seam, 1e-9);
  EXPECT_EQ(v.uncovered_vertices, 0);
  EXPECT_EQ(v.uncovered_edges, 0);
  EXPECT_EQ(r.layout.flipped_triangles, 0);
  EXPECT_EQ(v.transitions.size(), r.atlas.transitions.size());
}

//! Random faces in two charts: transition ∘ coordinates(a) = coordinates(b).
void expect_lookup_consistent(const ChartAtlas& atlas) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int tested = 0;
  for (int f = 0; f < static_cast<int>(atlas.face_charts.size()) && tested < 500; f += 3) {
    const std::vector<int> charts = atlas.charts_of_face(f);
    if (charts.size() < 2) continue;
    ++tested;
    double b0 = u(rng), b1 = u(rng) * (1 - b0);
    const Eigen::Vector3d bary(b0, b1, 1 - b0 - b1);
    const Eigen::Vector2d pa = atlas.coordinates(charts.front(), f, bary), pb = atlas.coordinates(charts.back(), f, bary);
    const Eigen::Matrix3d m = atlas.transition(charts.front(), charts.back(), f);
    EXPECT_LT((m.topLeftCorner<2, 2>() * pa + m.topRightCorner<2, 1>() - pb).norm(), 1e-12 * atlas.layout_diameter);
    const Eigen::Matrix3d back = atlas.transition(charts.back(), charts.front(), f);
    EXPECT_LT((back * m - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_GT(tested, 0);
  EXPECT_THROW(atlas.coordinates(0, -1, Eigen::Vector3d(1, 0, 0)), InvalidInput);
}

TEST(ChartAtlas, FlatTorusTransitionsAreLatticeTranslations) {
  const FlatAtlasResult r = compute_flat_atlas(test::make_torus(48, 20), tight());
  expect_verified(r);
  EXPECT_EQ(r.verification.transition_group, "translation");
  ASSERT_TRUE(r.deck.all_translations);
  ASSERT_EQ(r.deck.loops.size(), 2u);
  // Every transition is n1 ω1 + n2 ω2 with integers n1, n2: the deck group, fitted independently.
  Eigen::Matrix2d basis;
  basis.col(0) = r.deck.loops[0].translation;
  basis.col(1) = r.deck.loops[1].translation;
  int non_identity = 0;
  for (const AtlasTransition& t : r.atlas.transitions) {
    const Eigen::Vector2d n = basis.fullPivLu().solve(Eigen::Vector2d(t.matrix.topRightCorner<2, 1>()));
    EXPECT_NEAR(n.x(), std::round(n.x()), 1e-9);
    EXPECT_NEAR(n.y(), std::round(n.y()), 1e-9);
    if (t.kind != TransitionKind::identity) ++non_identity;
  }
  EXPECT_GT(non_identity, 0);
  EXPECT_GE(r.atlas.charts.size(), 3u);
  expect_lookup_consistent(r.atlas);
}

//! Is m (within tol) a word of length ≤ 3 in the generators and their inverses?
bool is_short_word(const Eigen::Matrix3d& m, const std::vector<Eigen::Matrix3d>& gens, double scale) {
  std::vector<Eigen::Matrix3d> letters;
  for (const Eigen::Matrix3d& g : gens) {
    letters.push_back(g);
    letters.push_back(rigid_inverse(g));
  }
  auto close = [&](const Eigen::Matrix3d& a) {
    return (a.topLeftCorner<2, 2>() - m.topLeftCorner<2, 2>()).cwiseAbs().maxCoeff() < 1e-9 &&
           (a.topRightCorner<2, 1>() - m.topRightCorner<2, 1>()).norm() < 1e-9 * scale;
  };
  if (close(Eigen::Matrix3d::Identity())) return true;
  for (const auto& a : letters) {
    if (close(a)) return true;
    for (const auto& b : letters) {
      if (close(a * b)) return true;
      for (const auto& c : letters)
        if (close(a * b * c)) return true;
    }
  }
  return false;
}

TEST(ChartAtlas, GenusTwoOneConeTransitionsAreRigidWordsInTheDeckGroup) {
  const FlatAtlasResult r = compute_flat_atlas(read_mesh(test::data_path("eight.off")).mesh, tight());
  expect_verified(r);
  EXPECT_EQ(r.verification.transition_group, "rigid");
  EXPECT_EQ(r.atlas.singular_vertex, r.base_vertex);
  EXPECT_GT(r.atlas.stats.excluded_faces, 0);
  for (int f = 0; f < static_cast<int>(r.atlas.excluded_face.size()); ++f)
    if (r.atlas.excluded_face[static_cast<std::size_t>(f)]) {
      EXPECT_TRUE(r.atlas.charts_of_face(f).empty());
    }
  std::vector<Eigen::Matrix3d> gens;
  for (const DeckTransformation& g : r.deck.loops) gens.push_back(g.matrix);
  ASSERT_EQ(gens.size(), 4u);
  int rotations = 0;
  for (const AtlasTransition& t : r.atlas.transitions) {
    EXPECT_TRUE(is_short_word(t.matrix, gens, r.atlas.layout_diameter)) << "transition " << t.chart_a << "→" << t.chart_b;
    if (t.kind == TransitionKind::rigid) ++rotations;
  }
  EXPECT_GT(rotations, 0);
  expect_lookup_consistent(r.atlas);
}

TEST(ChartAtlas, OpenSurfaceHasRigidTransitions) {
  // Cylinder (two boundary loops), free boundary: the cut joins the two boundaries.
  const FlatAtlasResult r = compute_flat_atlas(test::make_cylinder(40, 12), tight());
  expect_verified(r);
  EXPECT_NE(r.verification.transition_group, "affine");
  EXPECT_GE(r.atlas.charts.size(), 2u);
}

TEST(ChartAtlas, PerturbedLayoutIsCaught) {
  FlatAtlasResult r = compute_flat_atlas(test::make_torus(32, 16), tight());
  ASSERT_TRUE(r.ok) << r.message;
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  // Move every corner of one vertex copy on the cut (a chain chart's centre) by 1e-6.
  int moved = -1;
  for (int h = 0; h < tri.n_halfedges() && moved < 0; ++h)
    if (r.cut.is_cut_edge[static_cast<std::size_t>(tri.edge(h))] && tri.tail(h) != r.base_vertex)
      moved = r.layout.corner_copy[static_cast<std::size_t>(h)];
  ASSERT_GE(moved, 0);
  PlanarLayout bad = r.layout;
  for (std::size_t h = 0; h < bad.corner_uv.size(); ++h)
    if (bad.corner_copy[h] == moved) bad.corner_uv[h] += Eigen::Vector2d(1e-6, -2e-6) * bad.diameter;
  const ChartAtlas atlas = build_chart_atlas(tri, r.cut, bad, {});
  const AtlasVerification v = verify_chart_atlas(tri, atlas);
  EXPECT_FALSE(v.ok);
  EXPECT_GT(std::max(v.max_transition_residual, v.max_chart_seam), 1e-7);
}

TEST(ChartAtlas, RejectsMismatchedInput) {
  const FlatAtlasResult r = compute_flat_atlas(test::make_torus(16, 8), tight());
  ASSERT_TRUE(r.ok) << r.message;
  PlanarLayout bad = r.layout;
  bad.corner_uv.pop_back();
  EXPECT_THROW(build_chart_atlas(r.metric.flow.triangulation, r.cut, bad), InvalidInput);
  ChartAtlasOptions o;
  o.singular_vertex = 1 << 30;
  EXPECT_THROW(build_chart_atlas(r.metric.flow.triangulation, r.cut, r.layout, o), InvalidInput);
}

TEST(ChartAtlas, ClassifiesTransitions) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  EXPECT_EQ(classify_transition(m, 1), TransitionKind::identity);
  m(0, 2) = 0.5;
  EXPECT_EQ(classify_transition(m, 1), TransitionKind::translation);
  m.topLeftCorner<2, 2>() << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
  EXPECT_EQ(classify_transition(m, 1), TransitionKind::rigid);
  EXPECT_LT((rigid_inverse(m) * m - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  m(0, 1) += 1e-6;
  EXPECT_EQ(classify_transition(m, 1), TransitionKind::affine);
  const std::vector<Eigen::Vector2d> p{{0, 0}, {1, 0}, {0, 1}, {2, 3}};
  std::vector<Eigen::Vector2d> q;
  for (const auto& x : p) q.push_back(m.topLeftCorner<2, 2>() * x + m.topRightCorner<2, 1>());
  EXPECT_LT((fit_affine_map(p, q) - m).norm(), 1e-13);
}

}  // namespace
}  // namespace msp
