// Tests of atlas/flat/flat_atlas (flat metric, cut graph, layout, deck transformations, charts,
// verification) on every corpus mesh of genus ≥ 1 and every open one: transitions rigid to 1e-9,
// cocycle 1e-9, no flipped triangles, deck relation 1e-8, in the precision the estimate chose
// (core/precision.h). Where double cannot hold 1e-9 on the metric's dynamic range the layout and
// charts are escalated to double-double or MPFR (fertility, genus 4, then verifies). Two meshes
// still fail, and must say so: botijo (genus 5, one cone), whose layout edge error is the metric's
// closure error after the polish (not the arithmetic: its precision floor is ~1e-22), and
// lionstatue (genus 3, all curvature on its one boundary, edges over 20 orders of magnitude).
// The FlatAtlasPrecision tests hold the escalation to account on a generated genus-6 surface.
#include "msp/atlas/flat/flat_atlas.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "msp/io/read_mesh.h"
#include "msp/core/repair.h"
#include "msp/core/precision.h"
#include "msp/core/topology.h"
#include "tests/atlas_test_meshes.h"
#include "tests/test_support.h"

namespace msp {
namespace {

TEST(FlatAtlasCorpus, EverySharedMeshOfGenusAtLeastOneAndEveryOpenMesh) {
  const auto dir = test::corpus_dir();
  int verified = 0, not_verified = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".md" || name == "beetle.obj") continue;
    const TriangleMesh mesh = repair_mesh(read_mesh(entry.path().string()).mesh).mesh;
    const Topology topo = compute_topology(mesh);
    if (topo.boundary_loops.empty() && topo.genus.value_or(0) < 1) continue;
    SCOPED_TRACE(name);
    const FlatAtlasResult r = compute_flat_atlas(mesh);
    ASSERT_TRUE(r.metric.ok) << r.metric.message;
    const AtlasVerification& v = r.verification;
    EXPECT_EQ(v.uncovered_vertices, 0);
    EXPECT_EQ(v.uncovered_edges, 0);
    if (r.ok) {
      EXPECT_LT(v.max_transition_residual, 1e-9);
      EXPECT_LT(v.max_orthogonality_residual, 1e-9);
      EXPECT_LT(v.max_cocycle_residual, 1e-9);
      EXPECT_EQ(r.layout.flipped_triangles, 0);
      if (r.deck.relation_checked) {
        EXPECT_LT(r.deck.relation_residual, 1e-8);
        ASSERT_TRUE(r.canonical.ok) << r.canonical.message;
        EXPECT_EQ(static_cast<int>(r.canonical_a.size()), r.metric.genus);
        EXPECT_LT(r.canonical_relation_residual, 1e-8);
        EXPECT_LT(r.holonomies.consistency_residual, 1e-8);
      }
      EXPECT_NE(v.transition_group, "affine");
      // The floor of the arithmetic chosen is below the tolerance by the estimate's margin.
      EXPECT_LT(v.precision_floor, 1e-10);
      if (name == "fertility.off") {
        EXPECT_EQ(to_string(r.precision), "double-double") << r.precision.reason;
      }
      ++verified;
    } else {
      ++not_verified;
      EXPECT_TRUE(name == "botijo.off" || name == "lionstatue.obj") << r.message;
      EXPECT_FALSE(r.message.empty());
      EXPECT_NE(r.precision.precision, Precision::double_) << r.precision.reason;  // escalated, and still short
    }
  }
  EXPECT_EQ(verified, 15);
  EXPECT_EQ(not_verified, 2);
}

//! A genus-6 voxel plate (13 × 3 unit cubes, 6 holes, 4 × 4 squares per unit face: 3904 faces)
//! with one cone: its layout spans ~2e9 of its smallest edges, and single-face overlaps of the
//! small charts sit far from the origin, where a double holds only ~7 of their digits.
TriangleMesh genus_six_plate() {
  std::vector<std::array<int, 2>> holes;
  for (int i = 0; i < 6; ++i) holes.push_back({2 * i + 1, 1});
  return test::voxel_plate(13, 3, holes, 4);
}

FlatAtlasResult atlas_in(const TriangleMesh& mesh, const std::string& precision) {
  FlatAtlasOptions o;
  o.precision = parse_precision_policy(precision);
  return compute_flat_atlas(mesh, o);
}

// The escalation is held to account: in double the atlas misses 1e-9 (the transitions' linear
// parts, fitted on single faces whose coordinates carry ε·diameter, are not orthogonal); the
// estimate asks for double-double, and there every check passes. Same metric, same cut graph.
TEST(FlatAtlasPrecision, ForcedDoubleFailsWhereTheEstimateEscalatesAndTheEscalatedAtlasVerifies) {
  const TriangleMesh mesh = genus_six_plate();
  const FlatAtlasResult d = atlas_in(mesh, "double");
  ASSERT_TRUE(d.metric.ok) << d.metric.message;
  EXPECT_EQ(to_string(d.precision), "double");
  EXPECT_NE(d.precision.reason.find("forced"), std::string::npos) << d.precision.reason;
  EXPECT_FALSE(d.ok);
  EXPECT_GT(d.verification.max_orthogonality_residual, 1e-8);
  EXPECT_NE(d.message.find("not orthogonal"), std::string::npos) << d.message;

  const FlatAtlasResult a = atlas_in(mesh, "auto");
  EXPECT_EQ(to_string(a.precision), "double-double") << a.precision.reason;
  EXPECT_NE(a.precision.reason.find("more than double's 53"), std::string::npos) << a.precision.reason;
  EXPECT_GT(a.layout.dynamic_range, 1e7);
  EXPECT_TRUE(a.atlas.extended);
  EXPECT_TRUE(a.ok) << a.message;
  EXPECT_LT(a.verification.max_orthogonality_residual, 1e-9);
  EXPECT_LT(a.verification.max_transition_residual, 1e-9);
  EXPECT_LT(a.verification.max_cocycle_residual, 1e-9);
  EXPECT_LT(a.verification.max_chart_seam, 1e-9);
  EXPECT_LT(a.layout.max_relative_edge_error, 1e-9);
  EXPECT_EQ(a.layout.flipped_triangles, 0);
  EXPECT_LT(a.verification.precision_floor, 1e-20);
  // The same charts: the extended atlas changes the arithmetic, not the construction.
  EXPECT_EQ(a.atlas.charts.size(), d.atlas.charts.size());
  EXPECT_EQ(a.atlas.transitions.size(), d.atlas.transitions.size());
}

// MPFR for the development (the chart coordinates then in double-double): the same verdict.
TEST(FlatAtlasPrecision, MpfrDevelopmentVerifiesToo) {
  const FlatAtlasResult m = atlas_in(genus_six_plate(), "mpfr-160");
  EXPECT_EQ(to_string(m.precision), "mpfr-160");
  EXPECT_TRUE(m.ok) << m.message;
  EXPECT_LT(m.verification.max_orthogonality_residual, 1e-9);
}

// A mesh double suffices for stays on the double path: no low parts anywhere.
TEST(FlatAtlasPrecision, SmallDynamicRangeStaysDouble) {
  std::vector<std::array<int, 2>> holes{{1, 1}, {3, 1}};
  const FlatAtlasResult r = atlas_in(test::voxel_plate(5, 3, holes, 2), "auto");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(to_string(r.precision), "double") << r.precision.reason;
  EXPECT_NE(r.precision.reason.find("double suffices"), std::string::npos);
  EXPECT_FALSE(r.atlas.extended);
  EXPECT_TRUE(r.layout.copy_uv_lo.empty());
}

}  // namespace
}  // namespace msp
