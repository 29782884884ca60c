// Tests of atlas/metric/unified_metric: the unified discrete conformal metric (Zhang et al. 2014) for
// Thurston, inversive-distance and vertex-scaling schemes — curvature Jacobian against central
// differences, symmetry, definiteness, the cotan Laplacian for vertex scaling, and how well each
// scheme's initial metric reproduces the input lengths.
#include "msp/atlas/metric/unified_metric.h"
#include "msp/atlas/metric/vertex_scaling_energy.h"
#include "atlas_test_meshes.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

std::vector<double> plus(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> c(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) c[i] = a[i] + b[i];
  return c;
}

struct JacobianCheck {
  double fd_error = 0;        // ‖J − J_fd‖_F / ‖J‖_F
  double asymmetry = 0;       // ‖J − Jᵀ‖_F / ‖J‖_F
  double row_sum = 0;         // ‖J 1‖ / ‖J‖_F
  Eigen::VectorXd eigenvalues;
};

JacobianCheck check_jacobian(const IntrinsicTriangulation& T, const UnifiedMetric& m, const std::vector<double>& u) {
  const int n = T.n_vertices();
  JacobianCheck c;
  const UnifiedEvaluation ev = evaluate_unified(T, m, u, true);
  EXPECT_EQ(ev.n_degenerate_faces, 0);
  const Eigen::MatrixXd J = Eigen::MatrixXd(assemble_curvature_jacobian(T, ev.halfedge_weight));
  const double h = 1e-6;
  Eigen::MatrixXd J_fd(n, n);
  for (int j = 0; j < n; ++j) {
    std::vector<double> up = u, um = u;
    up[j] += h;
    um[j] -= h;
    const std::vector<double> Kp = evaluate_unified(T, m, up, false).curvature;
    const std::vector<double> Km = evaluate_unified(T, m, um, false).curvature;
    for (int i = 0; i < n; ++i) J_fd(i, j) = (Kp[i] - Km[i]) / (2 * h);
  }
  c.fd_error = (J - J_fd).norm() / J.norm();
  c.asymmetry = (J - J.transpose()).norm() / J.norm();
  c.row_sum = (J * Eigen::VectorXd::Ones(n)).norm() / J.norm();
  c.eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (J + J.transpose())).eigenvalues();
  return c;
}

// A jittered torus, so that no two triangles are alike, with a random conformal factor on top
// of the scheme's u0 (away from the symmetric start).
class UnifiedJacobian : public ::testing::Test {
 protected:
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 9, 7, 0.1, 9));
  std::vector<double> du = test::random_vector(T.n_vertices(), 0.1, 4);
};

TEST_F(UnifiedJacobian, ThurstonMatchesFiniteDifferencesAndIsPSD) {
  for (RadiusInit init : {RadiusInit::face_mean, RadiusInit::face_minimum}) {
    const UnifiedMetric m = make_unified_metric(T, ConformalScheme::thurston, init);
    for (double eta : m.eta) ASSERT_TRUE(eta >= 0.0 && eta <= 1.0);
    const JacobianCheck c = check_jacobian(T, m, plus(m.u0, du));
    EXPECT_LT(c.fd_error, 1e-6);
    EXPECT_LT(c.asymmetry, 1e-15);
    EXPECT_LT(c.row_sum, 1e-13);
    // Closed surface, Φ ∈ [0, π/2]: positive semidefinite, kernel = constants (Chow, Luo 2003).
    const double top = c.eigenvalues[c.eigenvalues.size() - 1];
    EXPECT_LT(std::abs(c.eigenvalues[0]), 1e-12 * top);
    EXPECT_GT(c.eigenvalues[1], 1e-6 * top);
  }
}

TEST_F(UnifiedJacobian, InversiveDistanceMatchesFiniteDifferences) {
  for (RadiusInit init : {RadiusInit::face_mean, RadiusInit::face_minimum}) {
    const UnifiedMetric m = make_unified_metric(T, ConformalScheme::inversive_distance, init);
    const JacobianCheck c = check_jacobian(T, m, plus(m.u0, du));
    EXPECT_LT(c.fd_error, 1e-6);
    EXPECT_LT(c.asymmetry, 1e-15);
    EXPECT_LT(c.row_sum, 1e-13);
    // Definiteness is not asserted: no theorem covers every u.
  }
}

TEST_F(UnifiedJacobian, VertexScalingIsTheCotanLaplacian) {
  const UnifiedMetric m = make_unified_metric(T, ConformalScheme::vertex_scaling);
  const JacobianCheck c = check_jacobian(T, m, du);
  EXPECT_LT(c.fd_error, 1e-6);
  EXPECT_LT(c.asymmetry, 1e-15);
  const double top = c.eigenvalues[c.eigenvalues.size() - 1];
  EXPECT_LT(std::abs(c.eigenvalues[0]), 1e-12 * top);
  EXPECT_GT(c.eigenvalues[1], 1e-6 * top);
  // The same metric in the existing vertex-scaling code: ∂K/∂u = its Hessian (SSP 2008 Eq. (10)),
  // and the same curvatures.
  IntrinsicTriangulation S = T;
  S.set_conformal_factors(du);
  const Eigen::MatrixXd L = Eigen::MatrixXd(vertex_scaling_hessian(S));
  const Eigen::MatrixXd J = Eigen::MatrixXd(unified_curvature_jacobian(T, m, du));
  const double diff = (L - J).norm() / L.norm();
  EXPECT_LT(diff, 1e-13);
  const std::vector<double> K = evaluate_unified(T, m, du, false).curvature, K_ref = S.curvatures();
  for (int v = 0; v < T.n_vertices(); ++v) EXPECT_NEAR(K[v], K_ref[v], 1e-13);
}

TEST(UnifiedMetric, JacobianOnAMeshWithBoundary) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::grid_disk(6));
  for (ConformalScheme s : {ConformalScheme::thurston, ConformalScheme::inversive_distance,
                            ConformalScheme::vertex_scaling}) {
    const UnifiedMetric m = make_unified_metric(T, s);
    const JacobianCheck c = check_jacobian(T, m, plus(m.u0, test::random_vector(T.n_vertices(), 0.05, 2)));
    EXPECT_LT(c.fd_error, 1e-6) << to_string(s);
    EXPECT_LT(c.row_sum, 1e-13) << to_string(s);
  }
}

// Max and mean of |l(u0) − l| / l over the edges.
struct LengthError {
  double max = 0, mean = 0, max_ratio = 1, min_ratio = 1;
};
LengthError length_error(const IntrinsicTriangulation& T, const UnifiedMetric& m) {
  const std::vector<double> l = unified_edge_lengths(T, m, m.u0);
  LengthError r;
  for (int e = 0; e < T.n_edges(); ++e) {
    const double rel = std::abs(l[e] - T.length(e)) / T.length(e);
    r.max = std::max(r.max, rel);
    r.mean += rel / T.n_edges();
    r.max_ratio = std::max(r.max_ratio, l[e] / T.length(e));
    r.min_ratio = std::min(r.min_ratio, l[e] / T.length(e));
  }
  return r;
}

// The start metric of every radius rule: inversive distance and vertex scaling reproduce the
// mesh's lengths (Thurston's, clamped, need not).
void expect_initial_metrics(const char* name, const IntrinsicTriangulation& T) {
  for (RadiusInit init : {RadiusInit::face_mean, RadiusInit::face_minimum, RadiusInit::least_squares}) {
    EXPECT_NO_THROW(make_unified_metric(T, ConformalScheme::thurston, init)) << name;
    const LengthError ei = length_error(T, make_unified_metric(T, ConformalScheme::inversive_distance, init));
    EXPECT_LT(ei.max, 1e-14) << name;
  }
  const LengthError ev = length_error(T, make_unified_metric(T, ConformalScheme::vertex_scaling));
  EXPECT_LT(ev.max, 1e-15) << name;
}

TEST(UnifiedMetric, InitialLengthsGeneratedTorus) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 40, 20));
  expect_initial_metrics("generated torus 40x20", T);
  // Thurston's metric is not the mesh's in general (the clamp acts), inversive distance is.
  const UnifiedMetric th = make_unified_metric(T, ConformalScheme::thurston, RadiusInit::face_mean);
  EXPECT_GT(length_error(T, th).max, 1e-3);
  const IntrinsicTriangulation J = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 20, 10, 0.1, 3));
  expect_initial_metrics("jittered torus 20x10", J);
}

TEST(UnifiedMetric, InitialLengthsOnFileMeshes) {
  const std::vector<std::filesystem::path> files = {std::filesystem::path(MSP_DATA_DIR) / "torus.obj",
                                                    std::filesystem::path(MSP_DATA_DIR) / "kitten.nf20k.off",
                                                    std::filesystem::path(MSP_DATA_DIR) / "eight.off"};
  for (const auto& f : files) {
    const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(read_mesh(f.string()).mesh);
    expect_initial_metrics(f.filename().string().c_str(), T);
  }
}

TEST(UnifiedMetric, InversiveRadiiOfTheMinimumRuleKeepCirclesApart) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 12, 6, 0.1, 5));
  const UnifiedMetric m = make_unified_metric(T, ConformalScheme::inversive_distance, RadiusInit::face_minimum);
  // γ_i + γ_j ≤ l_ij ⇔ I ≥ 1 (up to rounding).
  for (double I : m.eta) EXPECT_GE(I, 1.0 - 1e-12);
  const UnifiedMetric t = make_unified_metric(T, ConformalScheme::thurston, RadiusInit::face_minimum);
  EXPECT_EQ(t.n_clamped_low + t.n_clamped_high, static_cast<int>(std::count_if(
                                                    m.eta.begin(), m.eta.end(), [](double I) { return I > 1.0; })));
}

TEST(UnifiedMetric, RejectsAFaceViolatingTheTriangleInequality) {
  // One face with sides 1, 1, 3: the corner radius (1 + 1 − 3)/2 at one vertex is negative.
  IntrinsicTriangulation T;
  try {
    T = IntrinsicTriangulation::from_lengths(3, {{0, 1, 2}}, {1.0, 1.0, 3.0});
  } catch (const InvalidInput&) {
    GTEST_SKIP() << "from_lengths already rejects the face";
  }
  for (ConformalScheme s : {ConformalScheme::thurston, ConformalScheme::inversive_distance}) {
    EXPECT_THROW(make_unified_metric(T, s), InvalidInput) << to_string(s);
  }
}

}  // namespace
}  // namespace msp
