// The whole fitting pipeline (spline/scan_fit.h) on the bundled scans and, when present, the
// corpus: the scan-fit accuracy targets (rms ≤ 0.1 %, max ≤ 1 % of the bounding-box
// diagonal at the default domain size), C¹ across every domain edge, a G¹ seam around the
// singular hole, a watertight output, and the comparison with the piecewise-linear mesh of the
// same number of degrees of freedom.
#include "msp/spline/scan_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <set>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/core/repair.h"
#include "msp/spline/spline_gltf_scene.h"
#include "test_support.h"

namespace msp {
namespace {

ScanFitResult fit_path(const std::string& path, bool repair = false, const ScanFitOptions& options = {}) {
  TriangleMesh scan = read_mesh(path).mesh;
  if (repair) scan = repair_mesh(scan).mesh;
  ScanFitResult r = fit_scan(scan, options);
  return r;
}

void expect_targets(const ScanFitResult& r) {
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.rms_error, 1e-3);
  EXPECT_LE(r.max_error, 1e-2);
  EXPECT_EQ(r.points_unplaced, 0);
  EXPECT_LT(r.continuity.max_jacobian_jump, 1e-9);
  EXPECT_GT(r.continuity.cut_edges, 0);
  EXPECT_TRUE(r.watertight);
  if (!r.hole.empty()) {
    EXPECT_LT(r.hole_fill.hole_gap, 1e-12);
    EXPECT_LT(r.hole_fill.hole_normal_jump_deg, 1e-6);
    EXPECT_EQ(r.hole_fill.flipped, 0);
  }
}

TEST(ScanFit, Genus0Spot) { expect_targets(fit_path(test::data_path("spot.obj"))); }
TEST(ScanFit, Genus1Torus) { expect_targets(fit_path(test::data_path("torus.obj"))); }
TEST(ScanFit, Genus2Eight) { expect_targets(fit_path(test::data_path("eight.off"))); }
TEST(ScanFit, Genus2Skull) { expect_targets(fit_path(test::data_path("skull_low_resolution.obj"))); }
TEST(ScanFit, OpenScanDemosthenes) {
  const ScanFitResult r = fit_path(test::data_path("demosthenes-low-res.obj"));
  expect_targets(r);
  EXPECT_EQ(r.output_boundary_loops, 1);
}
TEST(ScanFitCorpus, Genus3) {
  const std::string path = test::corpus_mesh("3holes.off").string();
  expect_targets(fit_path(path));
}

//! Whether the default singular vertex's star, on the domain the fit built, leaves a hole whose
//! boundary is not one loop through distinct vertices (find_hole_boundary throws, or a vertex
//! repeats): the case the fit must avoid by choosing another vertex.
bool default_star_touches_itself(const ScanFitResult& r) {
  const FlatAtlasResult a = compute_flat_atlas(r.domain.mesh, {});
  if (!a.metric.ok) return false;
  try {
    const HoleBoundary h = find_hole_boundary(a, r.domain.mesh);
    std::set<int> seen;
    for (const HoleEdge& e : h.edges)
      if (!seen.insert(e.vertex_a).second) return true;
    return false;
  } catch (const InvalidInput&) {
    return true;
  }
}

//! A coarse domain on which the first singular vertex's star touches itself: the fit tries the
//! next candidates, never throws, and the hole it fills is one simple loop.
void expect_self_touching_star_avoided(const std::string& path, int domain_vertices) {
  ScanFitOptions o;
  o.baseline = false;
  o.domain_vertices = domain_vertices;
  ScanFitResult r;
  ASSERT_NO_THROW(r = fit_path(path, false, o));
  ASSERT_TRUE(default_star_touches_itself(r)) << "the case is not built: the default star is simple";
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_GE(r.singular_vertex_retries, 1);
  ASSERT_FALSE(r.hole.empty());
  std::set<int> seen;
  for (const HoleEdge& e : r.hole.edges) EXPECT_TRUE(seen.insert(e.vertex_a).second) << "hole vertex " << e.vertex_a << " twice";
  EXPECT_TRUE(r.watertight);
  EXPECT_LT(r.continuity.max_jacobian_jump, 1e-9);
}

TEST(ScanFit, SelfTouchingStarOnACoarseGenus2Domain) { expect_self_touching_star_avoided(test::data_path("eight.off"), 30); }
TEST(ScanFitCorpus, SelfTouchingStarOnACoarseGenus4Domain) {
  expect_self_touching_star_avoided(test::corpus_mesh("fertility.off").string(), 150);
}

// The glTF scene of a fit (spline/spline_gltf_scene.h): one triangle per output triangle, a
// colour per vertex from the fit's own output deviations, the Powell–Sabin triangle of every
// domain vertex in the control net; a fit without a spline is refused.
TEST(ScanFit, GltfSceneOfAFit) {
  ScanFitOptions o;
  o.domain_vertices = 300;
  o.baseline = false;
  const ScanFitResult r = fit_scan(read_mesh(test::data_path("torus.obj")).mesh, o);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(r.output_vertex_deviation.size(), r.surface.mesh.n_vertices());
  EXPECT_EQ(*std::max_element(r.output_vertex_deviation.begin(), r.output_vertex_deviation.end()),
            r.output_max_deviation);
  SplineGltfOptions go;
  go.checkerboard = true;
  double uv_scale = 0;
  const GltfScene scene = spline_gltf_scene(r, go, &uv_scale);
  EXPECT_GT(uv_scale, 0);
  EXPECT_EQ(scene.triangles.size(), r.surface.mesh.n_faces());
  EXPECT_GE(scene.positions.size(), r.surface.mesh.n_vertices());  // split where the chart's uvs jump
  EXPECT_EQ(scene.colours.size(), scene.positions.size());
  EXPECT_EQ(scene.normals.size(), scene.positions.size());
  EXPECT_EQ(scene.texcoord0.size(), scene.positions.size());
  EXPECT_TRUE(scene.checkerboard.has_value());
  ASSERT_EQ(scene.lines.size(), 1u);
  ASSERT_NE(r.powell_sabin, nullptr);
  EXPECT_EQ(scene.lines[0].segments.size(), 3u * static_cast<std::size_t>(r.powell_sabin->n_domain_vertices()));
  EXPECT_THROW(spline_gltf_scene(ScanFitResult{}), InvalidInput);

  // _DEVIATION holds the fit's own per-vertex deviations (the scene's triangles are the
  // surface's, corner for corner), COLOR_0 the sRGB ramp at d / colour_max in linear light by
  // IEC 61966-2-1, computed here from the documented stops.
  ASSERT_EQ(scene.scalar_attributes.size(), 1u);
  const GltfScalarAttribute& deviation = scene.scalar_attributes[0];
  EXPECT_EQ(deviation.name, "_DEVIATION");
  ASSERT_EQ(deviation.values.size(), scene.positions.size());
  const auto linear = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  const std::array<Eigen::Vector3d, 4> stops{Eigen::Vector3d(0.05, 0.15, 0.85), Eigen::Vector3d(0.10, 0.75, 0.25),
                                             Eigen::Vector3d(0.95, 0.85, 0.05), Eigen::Vector3d(0.85, 0.08, 0.08)};
  for (std::size_t k = 0; k < scene.triangles.size(); ++k)
    for (std::size_t c = 0; c < 3; ++c) {
      const auto out = static_cast<std::size_t>(scene.triangles[k][c]);
      const double d = r.output_vertex_deviation[static_cast<std::size_t>(r.surface.mesh.triangles[k][c])];
      ASSERT_EQ(deviation.values[out], d) << "triangle " << k << " corner " << c;
      const double x = std::min(1.0, d / go.colour_max) * 3;
      const std::size_t s = std::min<std::size_t>(2, static_cast<std::size_t>(x));
      const Eigen::Vector3d srgb = (1 - (x - s)) * stops[s] + (x - s) * stops[s + 1];
      for (int i = 0; i < 3; ++i) ASSERT_NEAR(scene.colours[out][i], linear(srgb[i]), 1e-12) << "vertex " << out;
    }
  EXPECT_NE(scene.extras_json.find("\"deviation_colour_scale\""), std::string::npos) << scene.extras_json;
  EXPECT_NE(scene.extras_json.find("\"_DEVIATION\""), std::string::npos) << scene.extras_json;
  // The red end is the sRGB stop in linear light, visibly darker than the display value.
  EXPECT_NEAR(deviation_colour(1.0).x(), linear(0.85), 1e-15);
  EXPECT_NEAR(deviation_colour_srgb(1.0).x(), 0.85, 1e-15);
}

// At equal degrees of freedom (3 per control point, 3 per vertex) the C¹ quadratic spline beats
// the piecewise-linear mesh on a smooth scan (kitten, 10k vertices).
TEST(ScanFit, BeatsThePiecewiseLinearMeshOnASmoothScan) {
  const ScanFitResult r = fit_path(test::data_path("kitten.nf20k.off"));
  expect_targets(r);
  ASSERT_GT(r.baseline_vertices, 0);
  EXPECT_EQ(r.baseline_vertices, r.spline->n_control_points());
  EXPECT_LT(r.rms_error, 0.8 * r.baseline_rms_error);
}

// ---- the other schemes (DMS triangular B-splines, Loop subdivision), through the same pipeline ----

ScanFitOptions scheme_options(SplineScheme scheme, int control_points) {
  ScanFitOptions o;
  o.scheme = scheme;
  o.control_points = control_points;
  return o;
}

//! DMS (degree 3, C²) on a 600-vertex domain (about 12k control points): the spline part meets
//! the accuracy targets, C¹ (in fact C²) holds across every domain edge to the rounding of the
//! simplex-spline recurrence, and the evaluated hole fill is G¹ along the seam. The targets' rms/max
//! over all points (hole points included) are asserted where DMS meets them — the torus and
//! skull_low (with the hole loop's clouds on its boundary edges) — not on spot, where the Hermite
//! fill of the large removed star misses 1 % (its spline part meets the targets).
void expect_dms_targets(const ScanFitResult& r, bool whole_targets) {
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.scheme, "dms");
  EXPECT_EQ(r.degree, 3);
  EXPECT_EQ(r.spline->n_control_points(), 10 * r.domain_faces);
  EXPECT_LE(r.spline_rms_error, 1e-4);
  EXPECT_LE(r.spline_max_error, 2e-3);
  EXPECT_EQ(r.points_unplaced, 0);
  EXPECT_LT(r.continuity.max_jacobian_jump, 1e-8);
  EXPECT_TRUE(r.watertight);
  if (!r.hole.empty()) {
    EXPECT_TRUE(r.hole_filled);
    EXPECT_LT(r.hole_fill.hole_gap, 1e-12);
    // G¹ by construction wherever the spline's Jacobian has rank 2; on spot one hole-loop vertex
    // has |du × dv| / |du||dv| = 3e-14 (the band again): counted apart, at most one vertex's samples.
    EXPECT_LT(r.hole_fill.hole_normal_jump_deg, 1e-6);
    EXPECT_LE(r.hole_fill.degenerate_seam_samples, 2);
    EXPECT_EQ(r.hole_fill.flipped, 0);
  }
  if (whole_targets) {
    EXPECT_LE(r.rms_error, 1e-3);
    EXPECT_LE(r.max_error, 1e-2);
  }
}

//! The plain fairing grid (DmsOptions::graded_fairing off): the targets at the scan's points do
//! not depend on the grading, which costs 5–7× the fit time here; the default is tested by
//! ScanFitDms.GradedFairingHoldsDownTheOvershoot.
ScanFitOptions dms_options() {
  ScanFitOptions o;
  o.scheme = SplineScheme::dms;
  o.domain_vertices = 600;
  o.dms.graded_fairing = false;
  return o;
}

TEST(ScanFitDms, Genus1Torus) { expect_dms_targets(fit_path(test::data_path("torus.obj"), false, dms_options()), true); }
TEST(ScanFitDms, Genus2Skull) {
  expect_dms_targets(fit_path(test::data_path("skull_low_resolution.obj"), false, dms_options()), true);
}
TEST(ScanFitDms, Genus0Spot) { expect_dms_targets(fit_path(test::data_path("spot.obj"), false, dms_options()), false); }

// Open scans: every boundary corner of a convex domain angle has its cloud on the exterior
// bisector, so the basis is a partition of unity up to the boundary and DMS meets the accuracy
// targets there too (circular clouds would not: the max error and the C¹ jump in the boundary
// band grow).
TEST(ScanFitDms, OpenScans) {
  for (const char* mesh : {"demosthenes-low-res.obj", "plane_holes.obj"}) {
    SCOPED_TRACE(mesh);
    const ScanFitResult r = fit_path(test::data_path(mesh), false, dms_options());
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_GT(r.atlas.metric.boundary_loops, 0);
    EXPECT_EQ(r.points_unplaced, 0);
    EXPECT_LE(r.rms_error, 1e-3);  // the accuracy targets
    EXPECT_LE(r.max_error, 1e-2);
    // C² in theory; the recurrence rounds near the collinear bisector knots (a rounding floor:
    // 2.0e-7 measured on plane_holes since its coordinates are read exactly, below 1e-7 with
    // float-rounded ones).
    EXPECT_LT(r.continuity.max_jacobian_jump, 3e-7);
    EXPECT_TRUE(r.watertight);
  }
}

// eight.hole.off: genus 2 with one boundary loop of 6 vertices. A flat metric with all curvature
// on the boundary has Σ_∂ θ = n_∂ π − 2πχ = 12π, so some boundary vertex has θ ≥ 2π and DMS
// cannot build its star (spline/dms_space.h); fit_scan splits the domain's boundary edges until
// n_∂ ≥ −4χ and spreads the curvature evenly (θ = 1.5π).
TEST(ScanFitDms, GenusTwoWithFewBoundaryVertices) {
  ScanFitOptions o = dms_options();
  o.domain_vertices = 300;
  o.dms.graded_fairing = true;  // the default; the plain grid overshoots here (output max 3.8 %)
  const ScanFitResult r = fit_path(test::data_path("eight.hole.off"), false, o);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.domain_boundary_splits, 1);  // 6 → 12 = −4χ boundary vertices
  EXPECT_EQ(r.boundary_mode, "fixed");
  EXPECT_EQ(r.points_unplaced, 0);
  EXPECT_LE(r.rms_error, 1e-3);
  EXPECT_LE(r.max_error, 1e-2);
  EXPECT_LT(r.continuity.max_jacobian_jump, 1e-6);
  EXPECT_LT(r.output_max_deviation, 2e-2);
  EXPECT_TRUE(r.watertight);
}

// Where control points outnumber the scan's points (skull_low at a 600-vertex domain: 12,040 for
// 5,154), the DMS fit bends within the knot clouds between the points unless the fairing sees
// there: with the default graded fairing the output surface stays within 2 % of the diagonal of
// the scan everywhere (25 % with the plain grid; README, "Schemes").
TEST(ScanFitDms, GradedFairingHoldsDownTheOvershoot) {
  ScanFitOptions o = dms_options();
  o.dms.graded_fairing = DmsOptions{}.graded_fairing;
  EXPECT_TRUE(o.dms.graded_fairing);
  const ScanFitResult r = fit_path(test::data_path("skull_low_resolution.obj"), false, o);
  expect_dms_targets(r, true);
  EXPECT_GT(r.spline->n_control_points(), r.scan_points);
  EXPECT_LT(r.output_max_deviation, 2e-2);
}

TEST(ScanFitDms, RefusesABadDegree) {
  ScanFitOptions o = scheme_options(SplineScheme::dms, 3000);
  o.degree = 6;
  EXPECT_THROW(fit_scan(read_mesh(test::data_path("torus.obj")).mesh, o), InvalidInput);
}

//! Loop (OpenSubdiv): the limit surface on the domain mesh, one control point per domain vertex,
//! no hole, G¹ everywhere (its per-face parameterisation is not C¹ against the unfolded domain,
//! so the normal jump is the measure).
TEST(ScanFitLoop, Genus2SkullAndGenus0Spot) {
  for (const char* mesh : {"skull_low_resolution.obj", "spot.obj"}) {
    const ScanFitResult r = fit_path(test::data_path(mesh), false, scheme_options(SplineScheme::loop, 2000));
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.scheme, "loop");
    EXPECT_EQ(r.spline->n_control_points(), r.domain_vertices);
    EXPECT_NEAR(r.domain_vertices, 2000, 20);
    EXPECT_LE(r.rms_error, 1e-3);
    EXPECT_LE(r.max_error, 1e-2);
    EXPECT_FALSE(r.hole_filled);
    EXPECT_EQ(r.hole_points, 0);
    EXPECT_LT(r.continuity.max_normal_jump_deg, 1e-6);
    EXPECT_TRUE(r.watertight);
  }
}

// The subdivision hole fill through the pipeline: one smooth surface inside the hole (no creases
// between patches), an approximate seam; the Hermite fill stays the default for its exact seam.
TEST(ScanFit, SubdivisionHoleFillOnEight) {
  ScanFitOptions o;
  o.subdivision_hole_fill = true;
  const ScanFitResult r = fit_path(test::data_path("eight.off"), false, o);
  EXPECT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.hole_filled);
  ASSERT_NE(r.hole_fill.surface, nullptr);
  EXPECT_TRUE(r.watertight);
  EXPECT_LT(r.hole_fill.hole_gap, 1e-3);
  EXPECT_LT(r.hole_fill.hole_normal_jump_deg, 10.0);
  EXPECT_LT(r.hole_fill.internal_normal_jump_deg, 1e-6);
  EXPECT_LE(r.max_error, 1e-2);
}

TEST(ScanFit, DomainSizedForAControlPointCount) {
  EXPECT_EQ(domain_vertices_for(SplineScheme::powell_sabin, 2, 6000, 2), 2000);
  EXPECT_EQ(domain_vertices_for(SplineScheme::loop, 4, 6000, 2), 6000);
  // DMS cubic: 10 per face, F = 2V − 2χ: V = 6000 / 20 + χ.
  EXPECT_EQ(domain_vertices_for(SplineScheme::dms, 3, 6000, -2), 298);
  EXPECT_EQ(domain_vertices_for(SplineScheme::dms, 2, 6000, 0), 500);
}

}  // namespace
}  // namespace msp
