// Tests of atlas/charts/homography_fit: exact recovery of random homographies from 4 and from many
// points (also far from the origin, where an unnormalised DLT is ill-conditioned), the
// behaviour under noise (error at the noise level, the geometric refinement no worse than the
// DLT), and degenerate input rejected with InvalidInput.
#include "msp/atlas/charts/homography_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "msp/atlas/charts/rigid_motion.h"
#include "msp/core/errors.h"

namespace msp {
namespace {

//! A random homography that keeps the square [−1, 1]² (shifted by centre, scaled by size) on
//! one side of its line at infinity: w ∈ [0.5, 1.5] there.
Eigen::Matrix3d random_homography(std::mt19937& rng, const Eigen::Vector2d& centre, double size) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix3d n = Eigen::Matrix3d::Identity();  // in normalised coordinates
  n.topLeftCorner<2, 2>() += 0.4 * Eigen::Matrix2d::NullaryExpr([&] { return u(rng); });
  n(0, 2) = u(rng);
  n(1, 2) = u(rng);
  n(2, 0) = 0.25 * u(rng);
  n(2, 1) = 0.25 * u(rng);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();  // normalised → world
  s(0, 0) = s(1, 1) = size;
  s.topRightCorner<2, 1>() = centre;
  return s * n * s.inverse();
}

std::vector<Eigen::Vector2d> random_points(std::mt19937& rng, int n, const Eigen::Vector2d& centre, double size) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) p.push_back(centre + size * Eigen::Vector2d(u(rng), u(rng)));
  return p;
}

std::vector<Eigen::Vector2d> mapped(const Eigen::Matrix3d& h, const std::vector<Eigen::Vector2d>& p) {
  std::vector<Eigen::Vector2d> q;
  for (const auto& x : p) q.push_back(apply_motion(h, x));
  return q;
}

//! Distance of two homographies as matrices of unit Frobenius norm (either sign). Not via the
//! determinant, which cancels badly for matrices whose entries span many orders of magnitude.
double relative_difference(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d na = a / a.norm(), nb = b / b.norm();
  return std::min((na - nb).norm(), (na + nb).norm());
}

TEST(HomographyFit, RecoversRandomHomographiesExactly) {
  std::mt19937 rng(11);
  double worst_matrix = 0, worst_error = 0, worst_offset_error = 0;
  for (int trial = 0; trial < 50; ++trial) {
    // Patches of size 1e-2 to 5, at the origin and off it. (A tiny patch far from the origin
    // with a perspective strong on the patch's own scale has no accurate world-space matrix:
    // its entries cancel, whatever the fit.)
    const Eigen::Vector2d centre = trial % 2 ? Eigen::Vector2d(10, -20) : Eigen::Vector2d::Zero();
    const double size = trial % 3 == 0 ? 5.0 : trial % 3 == 1 ? 1.0 : (trial % 2 ? 0.2 : 1e-2);
    const Eigen::Matrix3d h = random_homography(rng, centre, size);
    for (int n : {4, 5, 40}) {
      const std::vector<Eigen::Vector2d> p = random_points(rng, n, centre, size);
      const HomographyFit fit = fit_homography(p, mapped(h, p));
      EXPECT_TRUE(fit.ok);
      EXPECT_NEAR(fit.matrix.determinant(), 1.0, 1e-12);
      // Relative to the scale of the map: the target points span about `size`.
      worst_matrix = std::max(worst_matrix, relative_difference(fit.matrix, h));
      double& worst_here = trial % 2 ? worst_offset_error : worst_error;
      worst_here = std::max(worst_here, fit.max_error / size);
    }
  }
  EXPECT_LT(worst_error, 1e-12);
  // Off the origin (|centre| / size up to 100) the world-space matrix's own evaluation cancels
  // to about ε (|centre| / size)²: the targets, computed with the true matrix, carry as much.
  EXPECT_LT(worst_offset_error, 5e-12);
  // Entrywise, the world-space matrix off the origin mixes scales (centre · perspective row).
  EXPECT_LT(worst_matrix, 1e-10);
}

TEST(HomographyFit, MatrixRecoveredToRoundingNearTheOrigin) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d h = random_homography(rng, Eigen::Vector2d::Zero(), 1.0);
    const std::vector<Eigen::Vector2d> p = random_points(rng, 4 + trial, Eigen::Vector2d::Zero(), 1.0);
    EXPECT_LT(relative_difference(fit_homography(p, mapped(h, p)).matrix, h), 1e-12);
  }
}

TEST(HomographyFit, NoiseGivesErrorsAtTheNoiseLevel) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1);
  const double sigma = 1e-5;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d h = random_homography(rng, Eigen::Vector2d(2, 3), 1.0);
    const std::vector<Eigen::Vector2d> p = random_points(rng, 400, Eigen::Vector2d(2, 3), 1.0);
    std::vector<Eigen::Vector2d> q = mapped(h, p);
    for (auto& x : q) x += sigma * Eigen::Vector2d(noise(rng), noise(rng));
    const HomographyFit fit = fit_homography(p, q);
    // rms |H p − q| of the optimum: σ √(2 − 8/N) per point for 2N equations and 8 unknowns.
    const double expected = sigma * std::sqrt(2.0 - 8.0 / 400.0);
    EXPECT_TRUE(fit.ok);
    EXPECT_NEAR(fit.rms_error, expected, 0.1 * expected);
    EXPECT_LE(fit.rms_error, fit.dlt_rms_error * (1 + 1e-12));
    EXPECT_LT(fit.max_error, 6 * sigma);
    // The map itself: off by the noise averaged over the points (≪ σ · condition).
    EXPECT_LT(relative_difference(fit.matrix, h), 20 * sigma);
  }
}

TEST(HomographyFit, RejectsDegenerateInput) {
  std::mt19937 rng(1);
  const Eigen::Matrix3d h = random_homography(rng, Eigen::Vector2d::Zero(), 1.0);
  auto expect_invalid = [&](const std::vector<Eigen::Vector2d>& p, const char* what) {
    try {
      fit_homography(p, mapped(h, p));
      ADD_FAILURE() << what << ": no exception";
    } catch (const InvalidInput& e) {
    }
  };
  expect_invalid({{0, 0}, {1, 0}, {0, 1}}, "three points");
  expect_invalid({}, "no points");
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 10; ++i) line.push_back(Eigen::Vector2d(0.1 * i, 0.3 - 0.05 * i));
  expect_invalid(line, "ten collinear points");
  expect_invalid({{0, 0}, {1, 0}, {2, 0}, {0, 1}}, "four points, three collinear");
  expect_invalid({{0, 0}, {1, 0}, {0, 1}, {1, 0}, {0, 0}}, "five points, three distinct");
  expect_invalid({{0.5, 0.5}, {0.5, 0.5}, {0.5, 0.5}, {0.5, 0.5}}, "coincident points");
  const std::vector<Eigen::Vector2d> p{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  EXPECT_THROW(fit_homography(p, {{0, 0}, {1, 0}, {0, 1}}), InvalidInput);
  EXPECT_THROW(fit_homography({{0, 0}, {1, 0}, {0, 1}, {NAN, 1}}, p), InvalidInput);
  HomographyFitOptions bad;
  bad.degeneracy_tolerance = 0;
  EXPECT_FALSE(bad.is_valid());
  EXPECT_THROW(fit_homography(p, p, bad), InvalidInput);
  // The unit square onto itself: exactly the identity, no iterations needed.
  const HomographyFit id = fit_homography(p, p);
  EXPECT_LT((id.matrix - Eigen::Matrix3d::Identity()).norm(), 1e-14);
}

}  // namespace
}  // namespace msp
