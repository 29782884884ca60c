// The automatic singular vertex: symmetric candidates get equal predictions (an independent
// check of the linear solves), and on a real genus-2 mesh the chosen vertex's *actual* area
// distortion is no worse than the median over the candidates.
#include "msp/atlas/mesh/cone_refinement.h"
#include "msp/atlas/metric/vertex_scaling_flow.h"
#include "msp/atlas/metric/singular_vertex_selection.h"
#include "msp/atlas/metric/target_curvature.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace msp {
namespace {

TEST(SingularVertexSelection, MirrorImagesArePredictedAlike) {
  // The genus-2 plate is symmetric under x -> 5 - x; compare each candidate with its mirror.
  const TriangleMesh mesh = test::make_genus_surface(2);
  std::map<std::array<double, 3>, int> at;
  for (std::size_t v = 0; v < mesh.n_vertices(); ++v) at[{mesh.points[v].x(), mesh.points[v].y(), mesh.points[v].z()}] = static_cast<int>(v);
  const auto tri = IntrinsicTriangulation::from_mesh(mesh);
  const SingularVertexChoice all = choose_singular_vertex(tri, 40);
  std::map<int, double> predicted;
  for (const auto& c : all.candidates) predicted[c.vertex] = c.predicted_log_area_range;
  int pairs = 0;
  for (const auto& [v, range] : predicted) {
    const Vec3& p = mesh.points[static_cast<std::size_t>(v)];
    const auto mirror = at.find({5 - p.x(), p.y(), p.z()});
    ASSERT_NE(mirror, at.end());
    const auto other = predicted.find(mirror->second);
    if (other == predicted.end() || other->first == v) continue;
    EXPECT_NEAR(range, other->second, 1e-9 * range);
    ++pairs;
  }
  EXPECT_GT(pairs, 0);
}

TEST(SingularVertexSelection, ChoiceIsNoWorseThanTheMedianCandidate) {
  const TriangleMesh mesh = read_mesh(test::data_path("eight.off")).mesh;
  const SingularVertexChoice choice = choose_singular_vertex(IntrinsicTriangulation::from_mesh(mesh), 12);
  std::vector<double> actual;
  double chosen = -1;
  for (const auto& c : choice.candidates) {
    const StarRefinement refined = refine_vertex_star(mesh, c.vertex, 8);
    const auto tri = IntrinsicTriangulation::from_mesh(refined.mesh);
    const RicciFlowResult f = vertex_scaling_flow(tri, single_cone_targets(tri, c.vertex));
    ASSERT_TRUE(f.ok) << f.message;
    const auto [lo, hi] = std::minmax_element(f.u.begin(), f.u.end());
    actual.push_back(*hi - *lo);
    if (c.vertex == choice.vertex) chosen = *hi - *lo;
  }
  std::vector<double> sorted = actual;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_LE(chosen, sorted[sorted.size() / 2]);
}

}  // namespace
}  // namespace msp
