// Tests of atlas/hyperbolic/fuchsian_group on the uniformization metrics of the genus ≥ 2 meshes
// (hyperbolic_flow to 1e-12, Poincaré-disk layout). Ground truth from mathematics: every
// element of a closed surface's Fuchsian group is hyperbolic (|tr| > 2); the side pairing maps
// every vertex of its side onto the other copy, not only the two end points it was fitted on;
// Π [α_i, β_i] = I in SO⁺(2,1) and = +I in SL(2,R) (even Euler class); the closed geodesic is
// the shortest curve in its free homotopy class, so the translation length of a cut loop's
// holonomy is at most the loop's hyperbolic length; and the uniformization metric is
// independent of rotation and scale of the input, so are the translation lengths.
#include "msp/atlas/hyperbolic/fuchsian_group.h"
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>

#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/hyperbolic/hyperbolic_layout.h"
#include "msp/atlas/hyperbolic/hyperbolic_metric.h"
#include "atlas_test_meshes.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

struct Pipeline {
  IntrinsicTriangulation tri;
  HyperbolicFlowResult flow;
  CutGraph cut;
  HyperbolicLayout layout;
  FuchsianGroup group;
};

Pipeline run(const TriangleMesh& mesh) {
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(mesh);
  const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, uniformization_length_scale(T));
  HyperbolicFlowOptions opt;
  opt.tolerance = 1e-12;
  HyperbolicFlowResult flow = hyperbolic_flow(T, m, std::vector<double>(T.n_vertices(), 0.0), opt);
  Pipeline p{std::move(T), std::move(flow), {}, {}, {}};
  if (!p.flow.ok) return p;
  p.cut = compute_cut_graph(p.tri);
  p.layout = layout_hyperbolic_disk(p.tri, p.flow.edge_lengths, p.cut.is_cut_edge);
  p.group = compute_fuchsian_group(p.tri, p.flow.edge_lengths, p.cut, p.layout);
  return p;
}

//! Hyperbolic length of cut loop k under the flow's metric.
double loop_length(const Pipeline& p, int k) {
  double l = 0;
  for (int s : p.cut.loops[static_cast<std::size_t>(k)]) l += p.flow.edge_lengths[static_cast<std::size_t>(side_edge(p.tri, s))];
  return l;
}

// What holds to double precision. NOT asserted: the relation Π [α_i, β_i] = I multiplied out
// from the canonical generators (sl2r_relation_residual): the canonical words are products of
// up to 16 loops whose axes lie far from the base point (entries ~1e7 on 3holes), and the
// commutators lose the fourth power of that to rounding even in long double. The relation holds exactly in the free group; what is
// asserted is H_W = ±I for the cut-disk word in the loop holonomies developed along the loops
// (developed_relation_residual), and the two sides' developments agreeing.
void expect_verified(const Pipeline& p) {
  ASSERT_TRUE(p.flow.ok) << p.flow.message;
  ASSERT_TRUE(p.layout.ok) << p.layout.message;
  const FuchsianGroup& G = p.group;
  ASSERT_TRUE(G.applicable) << G.message;
  ASSERT_EQ(static_cast<int>(G.generators.size()), 2 * p.cut.genus);
  for (const FuchsianGenerator& g : G.generators) {
    EXPECT_GT(g.element.trace, 2.0) << "loop " << g.loop;
    EXPECT_LT(g.side_residual, 1e-8) << "loop " << g.loop;
    EXPECT_LT(lorentz_defect(g.element.lorentz), 1e-8 * g.element.lorentz.squaredNorm());
  }
  ASSERT_TRUE(G.canonical.ok) << G.canonical.message;
  ASSERT_TRUE(G.holonomies.ok);
  EXPECT_EQ(static_cast<int>(G.alpha.size()), p.cut.genus);
  if (G.sl2r_relation_residual < 0.1) {
    EXPECT_EQ(G.sl2r_relation_sign, 1);  // +I, not −I
  }
  EXPECT_LT(G.developed_relation_residual, 1e-8);
  ASSERT_EQ(G.developed.loop.size(), G.generators.size());
  ASSERT_EQ(G.developed_right.loop.size(), G.generators.size());
  for (std::size_t k = 0; k < G.developed.loop.size(); ++k) {
    const Matrix2ld &l = G.developed.loop[k], &r = G.developed_right.loop[k];
    const long double d = std::min((l - r).cwiseAbs().maxCoeff(), (l + r).cwiseAbs().maxCoeff());
    EXPECT_LT(static_cast<double>(d / l.cwiseAbs().maxCoeff()), 1e-12) << "loop " << k;
  }
  for (std::size_t i = 0; i < G.alpha.size(); ++i) {
    EXPECT_TRUE(G.alpha[i].hyperbolic);
    EXPECT_TRUE(G.beta[i].hyperbolic);
  }
  // The geodesic is no longer than the loop it is homotopic to.
  for (int k = 0; k < static_cast<int>(G.holonomies.loop.size()); ++k) {
    const FuchsianElement e = fuchsian_element(G.holonomies.loop[static_cast<std::size_t>(k)]);
    EXPECT_TRUE(e.hyperbolic) << "loop " << k;
    EXPECT_LE(e.translation_length, loop_length(p, k) * (1 + 1e-12)) << "loop " << k;
  }
}

TEST(FuchsianGroup, CommittedGenusTwo) {
  for (const char* name : {"eight.off", "skull_low_resolution.obj"}) {
    SCOPED_TRACE(name);
    expect_verified(run(read_mesh(test::data_path(name)).mesh));
  }
}

TEST(FuchsianGroupCorpus, GenusThree) {
  expect_verified(run(read_mesh(test::corpus_mesh("3holes.off").string()).mesh));
}

TEST(FuchsianGroup, TranslationLengthsInvariantUnderRotationAndScale) {
  const TriangleMesh mesh = read_mesh((std::filesystem::path(MSP_DATA_DIR) / "eight.off").string()).mesh;
  TriangleMesh moved = mesh;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  for (auto& q : moved.points) q = 3.7 * (R * q) + Eigen::Vector3d(5, -2, 1);
  const Pipeline a = run(mesh), b = run(moved);
  ASSERT_TRUE(a.group.applicable) << a.group.message;
  ASSERT_TRUE(b.group.applicable) << b.group.message;
  ASSERT_EQ(a.cut.loops, b.cut.loops) << "the cut graph changed (the test compares loop by loop)";
  double worst = 0;
  for (std::size_t k = 0; k < a.group.generators.size(); ++k) {
    const double la = a.group.generators[k].element.translation_length, lb = b.group.generators[k].element.translation_length;
    worst = std::max(worst, std::abs(la / lb - 1));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(FuchsianGroup, RejectsSurfacesWithoutHyperbolicStructureAndReportsBoundary) {
  // Torus (χ = 0): InvalidInput.
  const IntrinsicTriangulation torus = IntrinsicTriangulation::from_mesh(test::torus_mesh(3, 1, 12, 8));
  const CutGraph tc = compute_cut_graph(torus);
  const HyperbolicLayout tl = layout_hyperbolic_disk(torus, torus.edge_lengths(), tc.is_cut_edge);
  EXPECT_THROW(compute_fuchsian_group(torus, torus.edge_lengths(), tc, tl), InvalidInput);
  // A surface with boundary: not done, and said so.
  const std::filesystem::path f = std::filesystem::path(MSP_DATA_DIR) / "eight.hole.off";
  ASSERT_TRUE(std::filesystem::exists(f));
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(read_mesh(f.string()).mesh);
  ASSERT_TRUE(T.has_boundary());
  const CutGraph c = compute_cut_graph(T);
  const HyperbolicLayout L = layout_hyperbolic_disk(T, T.edge_lengths(), c.is_cut_edge);
  const FuchsianGroup G = compute_fuchsian_group(T, T.edge_lengths(), c, L);
  EXPECT_FALSE(G.applicable);
  EXPECT_FALSE(G.ok);
  EXPECT_FALSE(G.message.empty());
  // Mismatched sizes.
  EXPECT_THROW(compute_fuchsian_group(T, T.edge_lengths(), tc, L), InvalidInput);
}

// fertility (genus 4), botijo (genus 5): where double precision ends.
// Side pairings composed chart to chart in double-double (not fitted on the domain's points in
// the disk): on generated closed surfaces of genus 4 and 5, whose domains reach r ≈ 9 and more, every
// side closes to 1e-8 and the vertex-cycle relation is ±I to 1e-8 (fitted on the layout's double
// points the genus-6 plate had side residual 9.2e-6 and relation 8e-5).
TEST(FuchsianGroup, GeneratedGenusFourAndFiveCloseChartToChart) {
  for (int genus : {4, 5}) {
    SCOPED_TRACE(genus);
    const HyperbolicAtlasResult r = compute_hyperbolic_atlas(test::make_genus_surface(genus));
    ASSERT_TRUE(r.flow.ok) << r.flow.message;
    ASSERT_TRUE(r.group.applicable) << r.group.message;
    EXPECT_EQ(r.group.generators.size(), static_cast<std::size_t>(2 * genus));
    EXPECT_GT(r.layout.max_distance_from_origin, 8.0);  // far into the disk (8.9 and more)
    EXPECT_LE(r.group.max_side_residual, 1e-8);
    EXPECT_LE(r.group.relation_residual, 1e-8);
    EXPECT_LE(r.group.developed_relation_residual, 1e-8);
    EXPECT_TRUE(r.group.ok) << r.group.message;
    for (std::size_t k = 0; k < r.group.generators.size(); ++k) {
      SCOPED_TRACE(k);
      EXPECT_TRUE(r.group.generators[k].element.hyperbolic);
    }
  }
}

TEST(FuchsianGroupCorpus, HighGenusPrecision) {
  for (const char* name : {"fertility.off", "botijo.off"}) {
    const std::filesystem::path f = test::corpus_mesh(name);
    SCOPED_TRACE(name);
    const Pipeline p = run(read_mesh(f.string()).mesh);
    ASSERT_TRUE(p.flow.ok) << p.flow.message;
    ASSERT_TRUE(p.group.applicable) << p.group.message;
    EXPECT_TRUE(p.group.all_hyperbolic);
  }
}

}  // namespace
}  // namespace msp
