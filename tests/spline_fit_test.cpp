// Fitting Powell–Sabin splines with Ceres: exact reproduction of a quadratic surface, accuracy on
// a torus of revolution with parameter correction, the fairing trade-off, and the split solver
// against Ceres.
#include "msp/spline/spline_fit.h"
#include "msp/spline/powell_sabin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "test_support.h"

namespace msp {
namespace {

Eigen::Vector3d random_barycentric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  double a = u(rng), b = u(rng);
  if (a + b > 1) a = 1 - a, b = 1 - b;
  return {1 - a - b, a, b};
}

Vec3 point_on(const IntrinsicTriangulation& tri, const std::vector<Vec3>& points, int face, const Eigen::Vector3d& b) {
  const std::array<int, 3> hs = tri.face_halfedges(face);
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < 3; ++k) p += b[k] * points[static_cast<std::size_t>(tri.tail(hs[k]))];
  return p;
}

struct FitSetup {
  FlatAtlasResult atlas;
  std::unique_ptr<PowellSabinSpace> space;
  std::vector<Vec3> start;
  std::vector<double> area;
};

FitSetup setup(const TriangleMesh& domain) {
  FitSetup s;
  s.atlas = compute_flat_atlas(domain);
  // Not required to be ok: make_torus(32, 16)'s atlas misses the 1e-9 orthogonality check at
  // 1.9e-9, which does not matter to a fit.
  EXPECT_TRUE(s.atlas.metric.ok) << s.atlas.message;
  s.space = std::make_unique<PowellSabinSpace>(s.atlas.metric.flow.triangulation, s.atlas.atlas);
  s.start = tangent_plane_controls(*s.space, s.atlas.metric.mesh.points);
  s.area = face_areas_3d(s.atlas.metric.flow.triangulation, s.atlas.metric.mesh.points);
  return s;
}

TEST(SplineFit, ReproducesAQuadraticSurfaceExactly) {
  // A Delaunay disk in z = 0: the flat metric is the plane's own (u = 0, no flip), so chart
  // coordinates are a rigid image of (x, y) and (x, y, q(x, y)) lies in the PS space.
  const FitSetup s = setup(test::make_circle_domain({}, 0.12, 5));
  ASSERT_EQ(s.atlas.metric.flow.n_flips, 0u);
  auto q = [](double x, double y) { return 0.2 - 0.5 * x + 0.3 * y + 0.8 * x * x - 0.4 * x * y + 0.6 * y * y; };
  const IntrinsicTriangulation& tri = s.space->triangulation();
  std::mt19937 rng(2);
  std::vector<SplineSample> samples;
  for (int f = 0; f < tri.n_faces(); ++f)
    for (int k = 0; k < 12; ++k) {
      SplineSample sm;
      sm.face = f;
      sm.barycentric = random_barycentric(rng);
      const Vec3 p = point_on(tri, s.atlas.metric.mesh.points, f, sm.barycentric);
      sm.target = Vec3(p.x(), p.y(), q(p.x(), p.y()));
      samples.push_back(sm);
    }
  SplineFitOptions o;
  o.fairing = 0;  // the thin-plate energy of a quadratic is not zero
  o.rounds = 2;
  const SplineFitResult r = fit_spline(*s.space, s.start, samples, s.area, 2.0, o);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.rms_error, 1e-12);
  EXPECT_LT(r.max_error, 1e-10);
  // Off the samples too.
  double worst = 0;
  for (int f = 0; f < tri.n_faces(); ++f) {
    const Eigen::Vector3d b = random_barycentric(rng);
    const Vec3 p = point_on(tri, s.atlas.metric.mesh.points, f, b);
    worst = std::max(worst, (s.space->evaluate(r.control, f, b).position - Vec3(p.x(), p.y(), q(p.x(), p.y()))).norm());
  }
  EXPECT_LT(worst, 1e-10);
}

//! Samples of the torus of revolution (R, r) at random parameters of a coarse domain mesh: the
//! domain point pushed onto the torus along the tube's normal (the exact closest point).
std::vector<SplineSample> torus_samples(const FitSetup& s, double big, double small, int per_face) {
  const IntrinsicTriangulation& tri = s.space->triangulation();
  std::mt19937 rng(4);
  std::vector<SplineSample> samples;
  for (int f = 0; f < tri.n_faces(); ++f)
    for (int k = 0; k < per_face; ++k) {
      SplineSample sm;
      sm.face = f;
      sm.barycentric = random_barycentric(rng);
      const Vec3 p = point_on(tri, s.atlas.metric.mesh.points, f, sm.barycentric);
      const Vec3 centre = big * Vec3(p.x(), p.y(), 0).normalized();
      sm.target = centre + small * (p - centre).normalized();
      sm.normal = (p - centre).normalized();
      samples.push_back(sm);
    }
  return samples;
}

TEST(SplineFit, TorusOfRevolutionWithParameterCorrection) {
  const FitSetup s = setup(test::make_torus(32, 16, 2.0, 0.7));
  const std::vector<SplineSample> samples = torus_samples(s, 2.0, 0.7, 16);
  SplineFitOptions o;
  o.rounds = 4;
  const SplineFitResult r = fit_spline(*s.space, s.start, samples, s.area, 2 * std::sqrt(2.7 * 2.7 * 2 + 0.7 * 0.7), o);
  EXPECT_TRUE(r.ok) << r.message;
  ASSERT_EQ(r.rounds.size(), 4u);
  // Parameter correction lowers the error (the samples' parameters start off their foot points).
  EXPECT_LT(r.rounds.back().rms_error, 0.2 * r.rounds.front().rms_error);
  EXPECT_LT(r.rms_error, 5e-5);
  EXPECT_LT(r.max_error, 2e-4);
}

TEST(SplineFit, FairingTradesAccuracyForSmoothness) {
  const FitSetup s = setup(test::make_torus(24, 12, 2.0, 0.7));
  const std::vector<SplineSample> samples = torus_samples(s, 2.0, 0.7, 8);
  double last_error = 0, last_fairing = std::numeric_limits<double>::infinity();
  for (double lambda : {1e-9, 1e-7, 1e-5}) {
    SplineFitOptions o;
    o.fairing = lambda;
    o.rounds = 1;
    const SplineFitResult r = fit_spline(*s.space, s.start, samples, s.area, 6.0, o);
    const double bending = r.rounds[0].fairing_energy / lambda;
    EXPECT_GT(r.rms_error, last_error) << "lambda " << lambda;
    EXPECT_LT(bending, last_fairing) << "lambda " << lambda;
    last_error = r.rms_error, last_fairing = bending;
  }
}

TEST(SplineFit, TangentDistanceFits) {
  const FitSetup s = setup(test::make_torus(24, 12, 2.0, 0.7));
  SplineFitOptions o;
  o.distance = FitDistance::tangent;
  o.rounds = 3;
  const SplineFitResult r = fit_spline(*s.space, s.start, torus_samples(s, 2.0, 0.7, 8), s.area, 6.0, o);
  EXPECT_TRUE(r.ok);
  EXPECT_LT(r.rms_error, 2e-4);
}

TEST(SplineFit, SplitSolveMatchesCeres) {
  // Two independent solvers of one round's least squares (no parameter correction in between,
  // so the same system): Ceres's sparse normal Cholesky on 3-vectors, and the split solve
  // (spline/split_least_squares.h: K ⊗ I₃ by CHOLMOD, conjugate gradients for the tangent form's
  // coupling). Both point distance and tangent form.
  const FitSetup s = setup(test::make_torus(24, 12, 2.0, 0.7));
  const std::vector<SplineSample> samples = torus_samples(s, 2.0, 0.7, 8);
  for (FitDistance distance : {FitDistance::point, FitDistance::tangent}) {
    SplineFitOptions o;
    o.distance = distance;
    o.rounds = 1;
    o.solver = FitSolver::ceres;
    const SplineFitResult ceres = fit_spline(*s.space, s.start, samples, s.area, 6.0, o);
    o.solver = FitSolver::split;
    const SplineFitResult split = fit_spline(*s.space, s.start, samples, s.area, 6.0, o);
    ASSERT_TRUE(ceres.ok && split.ok) << ceres.message << split.message;
    // The controls are determined only up to the weak fairing (λ = 1e-12) in some directions;
    // the surface at the data and the energy are what the least squares fixes.
    double sum2 = 0;
    for (const SplineSample& sm : samples)
      sum2 += (s.space->evaluate(ceres.control, sm.face, sm.barycentric).position -
               s.space->evaluate(split.control, sm.face, sm.barycentric).position).squaredNorm() / 36.0;
    const double rms = std::sqrt(sum2 / static_cast<double>(samples.size()));
    const double e_ceres = ceres.rounds[0].energy, e_split = split.rounds[0].energy;
    // The split solve stops when E − E* ≤ 1e-8 E (split_least_squares.h). The data rows weigh
    // |Δ|² by at least α/(n · diagonal²) (α = 0.1: tangential slides are cheap), so the rms
    // displacement of the surface at the samples, relative to the diagonal, is at most
    // √(1e-8 E / α) away from the optimum (Ceres's direct solve).
    EXPECT_LE(rms, std::sqrt(1e-8 * e_split / o.tangent_weight)) << "rms displacement";
    EXPECT_GE(e_split, e_ceres * (1 - 1e-12));
    EXPECT_LE(e_split, e_ceres * (1 + 1e-8));
  }
}

TEST(SplineFit, RejectsBadInput) {
  const FitSetup s = setup(test::make_torus(12, 8));
  SplineFitOptions bad;
  bad.fairing = -1;
  EXPECT_THROW(fit_spline(*s.space, s.start, torus_samples(s, 2.0, 0.7, 2), s.area, 1.0, bad), InvalidInput);
  EXPECT_THROW(fit_spline(*s.space, {}, torus_samples(s, 2.0, 0.7, 2), s.area, 1.0), InvalidInput);
  EXPECT_THROW(fit_spline(*s.space, s.start, {}, s.area, 1.0), InvalidInput);
}

}  // namespace
}  // namespace msp
