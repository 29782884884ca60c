// Batch evaluation and (chart, u, v) evaluation of Powell–Sabin splines.
#include "msp/spline/spline_evaluation.h"

#include <gtest/gtest.h>

#include <random>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/spline/spline_fit.h"
#include "test_support.h"

namespace msp {
namespace {

TEST(SplineEvaluation, ChartPointsRoundTripAndBatchAgrees) {
  const FlatAtlasResult a = compute_flat_atlas(read_mesh(test::data_path("eight.off")).mesh);
  ASSERT_TRUE(a.metric.ok);
  const PowellSabinSpace s(a.metric.flow.triangulation, a.atlas);
  const std::vector<Vec3> control = tangent_plane_controls(s, a.metric.mesh.points);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<SplineParameter> params;
  for (int f = 0; f < s.n_faces(); ++f) {
    if (!s.in_domain(f)) continue;
    double x = u(rng), y = u(rng);
    if (x + y > 1) x = 1 - x, y = 1 - y;
    params.push_back({f, Eigen::Vector3d(1 - x - y, x, y)});
  }
  const std::vector<SplinePoint> batch = evaluate_batch(s, control, params, 2);
  double batch_diff = 0, located_diff = 0;
  int located = 0;
  for (int chart = 0; chart < static_cast<int>(a.atlas.charts.size()); chart += 5) {
    const ChartLocator loc(s, chart);
    for (std::size_t i = 0; i < params.size(); ++i) {
      const int f = params[i].face;
      if (a.atlas.local_face(chart, f) < 0) continue;
      const Eigen::Vector2d uv = a.atlas.coordinates(chart, f, params[i].barycentric);
      const std::optional<SplinePoint> p = evaluate_at(s, control, loc, uv);
      ASSERT_TRUE(p.has_value()) << "chart " << chart << " face " << f;
      located_diff = std::max(located_diff, (p->position - batch[i].position).norm());
      ++located;
    }
    EXPECT_FALSE(loc.locate(Eigen::Vector2d(1e9, 1e9)).has_value());
  }
  for (std::size_t i = 0; i < params.size(); ++i)
    batch_diff = std::max(batch_diff, (batch[i].position - s.evaluate(control, params[i].face, params[i].barycentric).position).norm());
  EXPECT_GE(located, s.n_domain_faces());  // chart 0 holds every domain face
  EXPECT_EQ(batch_diff, 0.0);
  EXPECT_LT(located_diff, 1e-11);  // the same point through the atlas's coordinates (layout error ~4e-12)
  EXPECT_THROW(evaluate_batch(s, control, {{-1, Eigen::Vector3d(1, 0, 0)}}), InvalidInput);
}

}  // namespace
}  // namespace msp
