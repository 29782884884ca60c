// Tests of atlas/topology/user_cut_graph: the computed cut graphs of closed and open surfaces, written as
// vertex lists and read back, give the same boundary word and pass check_cut_graph; loops given
// in the other direction are accepted; malformed loops are refused with the loop and position.
#include "msp/atlas/topology/user_cut_graph.h"

#include <gtest/gtest.h>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

std::vector<std::vector<int>> as_vertex_lists(const IntrinsicTriangulation& tri, const CutGraph& cut) {
  std::vector<std::vector<int>> loops;
  for (const auto& sides : cut.loops) {
    std::vector<int> v;
    for (int s : sides) v.push_back(side_tail(tri, s));
    v.push_back(cut.base_vertex);
    loops.push_back(v);
  }
  return loops;
}

TEST(UserCutGraph, ComputedCutsRoundTrip) {
  for (const char* name : {"eight.off", "eight.hole.off", "torus.obj", "plane_holes.obj"}) {
    SCOPED_TRACE(name);
    const FlatAtlasResult r = compute_flat_atlas(read_mesh(test::data_path(name)).mesh);
    ASSERT_TRUE(r.ok) << r.message;
    const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
    const CutGraph u = cut_graph_from_loops(tri, as_vertex_lists(tri, r.cut));
    ASSERT_TRUE(u.check.ok) << u.check.message;
    EXPECT_EQ(u.check.boundary_word, r.cut.check.boundary_word);
    EXPECT_EQ(u.is_cut_edge, r.cut.is_cut_edge);
    EXPECT_EQ(u.genus, r.metric.genus);
    EXPECT_EQ(u.n_boundary_loops, r.metric.boundary_loops);
    // Every loop reversed: still a valid schema (boundary loops are turned back round).
    std::vector<std::vector<int>> reversed = as_vertex_lists(tri, r.cut);
    for (auto& loop : reversed) std::reverse(loop.begin(), loop.end());
    const CutGraph v = cut_graph_from_loops(tri, reversed);
    EXPECT_TRUE(v.check.ok) << v.check.message;
  }
}

TEST(UserCutGraph, MalformedLoopsAreRefused) {
  const FlatAtlasResult r = compute_flat_atlas(read_mesh(test::data_path("eight.off")).mesh);
  ASSERT_TRUE(r.ok) << r.message;
  const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
  std::vector<std::vector<int>> loops = as_vertex_lists(tri, r.cut);
  auto message_of = [&](const std::vector<std::vector<int>>& l, const std::vector<std::string>& kinds = {}) {
    try {
      (void)cut_graph_from_loops(tri, l, kinds);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message_of({}).find("no loops"), std::string::npos);
  auto bad = loops;
  bad[1][2] = tri.n_vertices();
  EXPECT_NE(message_of(bad).find("cut loop 1, position 2"), std::string::npos) << message_of(bad);
  bad = loops;
  bad[2].back() = bad[2][1];
  EXPECT_NE(message_of(bad).find("base vertex"), std::string::npos);
  EXPECT_NE(message_of(loops, {"handle"}).find("kinds"), std::string::npos);
  EXPECT_NE(message_of(loops, {"handle", "handle", "boundary", "handle"}).find("meets no boundary"), std::string::npos);
  // Half the loops: accepted as loops, refused by the topological check.
  const CutGraph half = cut_graph_from_loops(tri, {loops[0], loops[1]});
  EXPECT_FALSE(half.check.ok);
  EXPECT_FALSE(half.check.message.empty());
}

}  // namespace
}  // namespace msp
