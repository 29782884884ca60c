// Tests of atlas/mesh/surface_double: the double of a surface with boundary is closed with χ doubled
// (genus 2g + r − 1), every input element keeps its id and meets its mirror image only on the
// boundary, and — the point of it — the hyperbolic metric of the double restricts to the
// metric with geodesic boundary of the input (symmetry), each boundary curve becoming a closed
// geodesic of the double of the same length.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "msp/atlas/mesh/boundary_loops.h"
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/atlas/mesh/surface_double.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

TEST(SurfaceDouble, IsClosedWithTwiceTheEulerCharacteristic) {
  const IntrinsicTriangulation t = IntrinsicTriangulation::from_mesh(read_mesh(test::data_path("eight.hole.off")).mesh);
  const SurfaceDouble d = double_along_boundary(t);
  const IntrinsicTriangulation& D = d.triangulation;
  EXPECT_FALSE(D.has_boundary());
  EXPECT_EQ(D.euler_characteristic(), 2 * t.euler_characteristic());
  EXPECT_EQ(D.n_faces(), 2 * t.n_faces());
  int boundary_vertices = 0;
  for (int v = 0; v < t.n_vertices(); ++v) {
    const int m = d.mirror_vertex[static_cast<std::size_t>(v)];
    EXPECT_EQ(m == v, t.is_boundary_vertex(v));
    boundary_vertices += m == v;
  }
  EXPECT_EQ(D.n_vertices(), 2 * t.n_vertices() - boundary_vertices);
  for (int e = 0; e < t.n_edges(); ++e) {
    EXPECT_DOUBLE_EQ(D.length(e), t.length(e));
    EXPECT_DOUBLE_EQ(D.length(d.mirror_edge[static_cast<std::size_t>(e)]), t.length(e));
  }
  const IntrinsicTriangulation closed = IntrinsicTriangulation::from_mesh(read_mesh(test::data_path("eight.off")).mesh);
  EXPECT_THROW(double_along_boundary(closed), InvalidInput);
}

TEST(SurfaceDouble, HyperbolicMetricRestrictsToTheGeodesicBoundaryMetric) {
  const IntrinsicTriangulation t = IntrinsicTriangulation::from_mesh(read_mesh(test::data_path("eight.hole.off")).mesh);
  const SurfaceDouble d = double_along_boundary(t);
  HyperbolicAtlasOptions o;
  o.start = HyperbolicStart::mesh;  // the same triangles in both
  o.delaunay_flips = false;          // (flips would break the mirror symmetry of the double)
  const HyperbolicAtlasResult whole = compute_hyperbolic_atlas(d.triangulation, o);
  const HyperbolicAtlasResult half = compute_hyperbolic_atlas(t, o);
  ASSERT_TRUE(whole.flow.ok && half.flow.ok);
  EXPECT_EQ(whole.genus, 4);
  double worst = 0, mirror = 0;
  for (int e = 0; e < t.n_edges(); ++e) {
    const double l = half.flow.edge_lengths[static_cast<std::size_t>(e)];
    worst = std::max(worst, std::abs(whole.flow.edge_lengths[static_cast<std::size_t>(e)] / l - 1));
    mirror = std::max(mirror, std::abs(whole.flow.edge_lengths[static_cast<std::size_t>(d.mirror_edge[static_cast<std::size_t>(e)])] / l - 1));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(mirror, 1e-12);
  ASSERT_TRUE(whole.spectrum_ok) << whole.teichmuller_message;
  ASSERT_TRUE(half.open_group.ok);
  const double boundary = half.open_group.boundary_length.at(0);
  double nearest = 1e300;
  for (const ClosedGeodesic& g : whole.spectrum.geodesics) nearest = std::min(nearest, std::abs(g.length - boundary));
  EXPECT_LT(nearest, 1e-9 * boundary);
  // The surface's own length coordinates (6g − 6 + 3r = 9, from its loop holonomies): each is a
  // closed curve in the surface, whose geodesic stays in it (geodesic boundary, convex), so
  // within the certified bound its length is a length of the double's spectrum — computed on
  // another triangulation from other generators. The boundary coordinate is the boundary length.
  ASSERT_TRUE(half.teichmuller_ok) << half.teichmuller_message;
  ASSERT_EQ(half.coordinates.coordinates.size(), 9u);
  int matched = 0;
  for (const LengthCoordinate& c : half.coordinates.coordinates) {
    if (c.word.role == "boundary") {
      EXPECT_NEAR(c.length, boundary, 1e-10 * boundary);
    }
    if (c.length > whole.spectrum.certified_bound) continue;
    double best = 1e300;
    for (const ClosedGeodesic& g : whole.spectrum.geodesics) best = std::min(best, std::abs(g.length - c.length));
    EXPECT_LT(best, 1e-8 * c.length) << c.word.name << " = " << c.length;
    ++matched;
  }
  EXPECT_GE(matched, 5);
}

}  // namespace
}  // namespace msp
