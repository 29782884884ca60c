#pragma once
// A Powell–Sabin spline on a mesh's own flat atlas, with control points on the mesh's tangent
// planes (spline/spline_fit.h's tangent_plane_controls): a smooth surface near the mesh without
// any fitting. Shared by the hole-fill and tessellation tests.
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/spline/powell_sabin.h"
#include "msp/spline/spline_fit.h"

namespace msp::test {

struct SplineFixture {
  TriangleMesh input;
  FlatAtlasResult atlas;
  std::unique_ptr<PowellSabinSpace> space;
  std::vector<Vec3> control;
};

inline std::unique_ptr<SplineFixture> build_spline_fixture(TriangleMesh mesh) {
  auto s = std::make_unique<SplineFixture>();
  s->input = std::move(mesh);
  s->atlas = compute_flat_atlas(s->input);
  EXPECT_TRUE(s->atlas.ok) << s->atlas.message;
  s->space = std::make_unique<PowellSabinSpace>(s->atlas.metric.flow.triangulation, s->atlas.atlas);
  EXPECT_EQ(s->atlas.metric.mesh.n_vertices(), static_cast<std::size_t>(s->space->triangulation().n_vertices()));
  s->control = tangent_plane_controls(*s->space, s->atlas.metric.mesh.points);
  return s;
}

}  // namespace msp::test
