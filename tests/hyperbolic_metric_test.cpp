// Tests of atlas/hyperbolic/hyperbolic_metric: the hyperbolic Ricci flows (Thurston circle packing with
// u = ln tanh(γ/2), and hyperbolic vertex scaling). Ground truth: ∂K/∂u against finite
// differences, symmetry and definiteness of the Hessian, Gauss–Bonnet through L'Huilier's
// area (independent of the angles the flow drives), quadratic convergence, invariance under
// rotation and scaling of the input. The shared meshes with χ < 0 (closed, and open with a
// geodesic boundary) must all be uniformized: converged, quadratic, area −2πχ.
#include "msp/atlas/hyperbolic/hyperbolic_metric.h"
#include "msp/atlas/metric/curvature_newton.h"
#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"
#include "msp/atlas/metric/unified_metric.h"
#include "atlas_test_meshes.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/core/repair.h"
#include "test_support.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>
#include <string>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

IntrinsicTriangulation eight() {
  return IntrinsicTriangulation::from_mesh(read_mesh((std::filesystem::path(MSP_DATA_DIR) / "eight.off").string()).mesh);
}
// Genus 3 voxel plate, every unit square split 2 x 2.
IntrinsicTriangulation genus3() {
  return IntrinsicTriangulation::from_mesh(test::voxel_plate(7, 3, {{1, 1}, {3, 1}, {5, 1}}, 2));
}

// Whatever the outcome: finite values, converged only with a verified error.
void expect_honest(const IntrinsicTriangulation& T, const HyperbolicMetric& m, const std::vector<double>& target,
                   const HyperbolicFlowResult& r, double tol) {
  ASSERT_EQ(static_cast<int>(r.u.size()), T.n_vertices());
  for (double u : r.u) ASSERT_TRUE(std::isfinite(u));
  for (double l : r.edge_lengths) ASSERT_TRUE(std::isfinite(l) && l > 0);
  const HyperbolicEvaluation ev = evaluate_hyperbolic(T, m, r.u, false);
  EXPECT_EQ(ev.n_degenerate_faces, r.n_degenerate_faces);
  double worst = 0;
  for (int v = 0; v < T.n_vertices(); ++v) worst = std::max(worst, std::abs(ev.curvature[v] - target[v]));
  EXPECT_DOUBLE_EQ(worst, r.max_curvature_error);
  EXPECT_EQ(r.ok, worst < tol);
}

// e_{k+1} ≤ C e_k² once e_k < 0.1 (steps into round-off ignored); at least one such step.
void expect_quadratic(const HyperbolicFlowResult& r, double C) {
  const ConvergenceRate q = quadratic_convergence(r.error_history);
  EXPECT_LT(q.constant, C);
  EXPECT_GE(q.steps, 1) << "no iteration in the quadratic regime was observed";
}

// Gauss–Bonnet makes area + 2πχ = Σ K, so |K| ≤ 1e-10 per vertex only bounds it by V·1e-10;
// the tests solve to 1e-12 and then ask for the area to 1e-9.
HyperbolicFlowOptions tight() {
  HyperbolicFlowOptions opt;
  opt.tolerance = 1e-12;
  return opt;
}

// Converged K ≡ 0 metric: Gauss–Bonnet with the lengths-only area, to 1e-9.
void expect_uniformized(const IntrinsicTriangulation& T, const HyperbolicFlowResult& r) {
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.max_curvature_error, 1e-12);
  EXPECT_NEAR(r.hyperbolic_area, -2 * pi * T.euler_characteristic(), 1e-9);
  EXPECT_NEAR(r.target_area, -2 * pi * T.euler_characteristic(), 1e-12);
  EXPECT_EQ(r.n_degenerate_faces, 0);
}

// Central differences of K in u, column by column, against the assembled ∂K/∂u.
void check_jacobian(const IntrinsicTriangulation& T, const HyperbolicMetric& m, const std::vector<double>& u,
                    double tol) {
  const Eigen::MatrixXd H = Eigen::MatrixXd(hyperbolic_curvature_jacobian(T, m, u));
  const int n = T.n_vertices();
  double worst = 0;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6;
    std::vector<double> up = u, um = u;
    up[j] += h;
    um[j] -= h;
    const std::vector<double> Kp = evaluate_hyperbolic(T, m, up, false).curvature;
    const std::vector<double> Km = evaluate_hyperbolic(T, m, um, false).curvature;
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs((Kp[i] - Km[i]) / (2 * h) - H(i, j)));
  }
  EXPECT_LT(worst, tol) << to_string(m.scheme);
  // Symmetric, positive definite (no kernel in hyperbolic geometry).
  EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (H + H.transpose()));
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

TEST(HyperbolicMetric, JacobianAgainstFiniteDifferences) {
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::make_genus_surface(2));
  const double scale = uniformization_length_scale(T);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.2, 0.2);
  for (HyperbolicScheme s : {HyperbolicScheme::circle_packing, HyperbolicScheme::vertex_scaling}) {
    const HyperbolicMetric m = make_hyperbolic_metric(T, s, scale);
    std::vector<double> u = m.u0;
    for (double& x : u) x += U(rng);  // a generic point, not the start
    ASSERT_EQ(evaluate_hyperbolic(T, m, u, false).n_degenerate_faces, 0);
    check_jacobian(T, m, u, 1e-7);
  }
}

TEST(HyperbolicMetric, CirclePackingLengthsAgainstCosineLaw) {
  // The stable sinh² form against cosh l = cosh γ_i cosh γ_j + sinh γ_i sinh γ_j cos Φ, γ = 2 artanh e^u.
  const IntrinsicTriangulation T = eight();
  const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, 2.0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  std::vector<double> u = m.u0;
  for (double& x : u) x = std::min(x + U(rng), -1e-3);
  const std::vector<double> l = hyperbolic_edge_lengths(T, m, u);
  double worst = 0;
  for (int e = 0; e < T.n_edges(); ++e) {
    const int h = T.edge_halfedge(e);
    const double gi = 2 * std::atanh(std::exp(u[T.tail(h)])), gj = 2 * std::atanh(std::exp(u[T.head(h)]));
    const double c = std::cosh(gi) * std::cosh(gj) + std::sinh(gi) * std::sinh(gj) * m.eta[e];
    worst = std::max(worst, std::abs(l[e] - std::acosh(c)) / l[e]);
  }
  EXPECT_LT(worst, 1e-10);
  for (double c : m.eta) EXPECT_TRUE(c >= 0.0 && c <= 1.0);
}

TEST(HyperbolicMetric, EuclideanLimitMatchesEuclideanCirclePacking) {
  // Scaled down by s, hyperbolic geometry becomes Euclidean up to O(s²): the start curvatures of
  // hyperbolic circle packing must approach those of the Euclidean Thurston metric
  // (atlas/metric/unified_metric, same face_mean radii, Φ from the Euclidean cosine law).
  const IntrinsicTriangulation T = eight();
  const UnifiedMetric e = make_unified_metric(T, ConformalScheme::thurston, RadiusInit::face_mean);
  const std::vector<double> Ke = evaluate_unified(T, e, e.u0, false).curvature;
  double previous = 1.0;
  for (double scale : {1e-1, 1e-2, 1e-3}) {
    const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, scale);
    EXPECT_EQ(m.n_clamped_low, e.n_clamped_low);
    const std::vector<double> Kh = evaluate_hyperbolic(T, m, m.u0, false).curvature;
    double worst = 0;
    for (int v = 0; v < T.n_vertices(); ++v) worst = std::max(worst, std::abs(Kh[v] - Ke[v]));
    EXPECT_LT(worst, previous * 0.05);  // falls like scale²
    previous = worst;
  }
  EXPECT_LT(previous, 1e-5);
}

// A target no triangulation-fixed metric reaches: one cone of angle 2π + 10 on eight.off. Each
// scheme must stop unconverged for its own reason, say so, and stay within the budget: circle
// packing with solver_failed (∂K/∂u not positive definite, no LU fallback), vertex scaling by
// spending its 60 iterations.
TEST(HyperbolicMetric, ExtremeTargetIsReportedHonestly) {
  const IntrinsicTriangulation T = eight();
  std::vector<double> target(T.n_vertices(), 0.0);
  target[0] = -10.0;
  HyperbolicFlowOptions opt;
  opt.max_iterations = 60;
  for (HyperbolicScheme s : {HyperbolicScheme::circle_packing, HyperbolicScheme::vertex_scaling}) {
    const HyperbolicMetric m = make_hyperbolic_metric(T, s, uniformization_length_scale(T));
    const HyperbolicFlowResult r = hyperbolic_flow(T, m, target, opt);
    expect_honest(T, m, target, r, opt.tolerance);
    EXPECT_LE(r.iterations, opt.max_iterations);
    EXPECT_FALSE(r.ok) << to_string(s);
    const HyperbolicFlowStop expected =
        s == HyperbolicScheme::circle_packing ? HyperbolicFlowStop::solver_failed : HyperbolicFlowStop::max_iterations;
    EXPECT_EQ(r.stop, expected) << to_string(s) << ": " << r.message;
    EXPECT_FALSE(r.message.empty()) << to_string(s);
  }
}

TEST(HyperbolicMetric, StartMetricReproducesInputForVertexScaling) {
  const IntrinsicTriangulation T = eight();
  const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::vertex_scaling, 0.5);
  const std::vector<double> l = hyperbolic_edge_lengths(T, m, m.u0);
  for (int e = 0; e < T.n_edges(); ++e) EXPECT_NEAR(l[e], 0.5 * T.length(e), 1e-14);
}

TEST(HyperbolicMetric, CirclePackingEight) {
  const IntrinsicTriangulation T = eight();
  ASSERT_EQ(T.euler_characteristic(), -2);
  const std::vector<double> target(T.n_vertices(), 0.0);
  for (double scale : {uniformization_length_scale(T), 1.0}) {
    const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, scale);
    const HyperbolicFlowResult r = hyperbolic_flow(T, m, target, tight());
    expect_honest(T, m, target, r, 1e-12);
    expect_uniformized(T, r);
    expect_quadratic(r, 50.0);
    EXPECT_LE(r.iterations, 20);
  }
}

TEST(HyperbolicMetric, CirclePackingGenus3) {
  const IntrinsicTriangulation T = genus3();
  ASSERT_EQ(T.euler_characteristic(), -4);
  const std::vector<double> target(T.n_vertices(), 0.0);
  const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, uniformization_length_scale(T));
  const HyperbolicFlowResult r = hyperbolic_flow(T, m, target, tight());
  expect_honest(T, m, target, r, 1e-12);
  expect_uniformized(T, r);
  expect_quadratic(r, 50.0);
  // At the solution the Hessian is still symmetric positive definite and matches differences.
  check_jacobian(T, m, r.u, 1e-6);
}

TEST(HyperbolicMetric, VertexScaling) {
  for (const bool plate : {false, true}) {
    const IntrinsicTriangulation T = plate ? genus3() : eight();
    const std::vector<double> target(T.n_vertices(), 0.0);
    const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::vertex_scaling, uniformization_length_scale(T));
    const HyperbolicFlowResult r = hyperbolic_flow(T, m, target, tight());
    expect_honest(T, m, target, r, 1e-12);
    expect_uniformized(T, r);
    expect_quadratic(r, 50.0);
  }
}

TEST(HyperbolicMetric, GradientFlowAgrees) {
  // The papers' gradient flow reaches the same metric as Newton (the solution is unique).
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::make_genus_surface(2));
  const std::vector<double> target(T.n_vertices(), 0.0);
  const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, uniformization_length_scale(T));
  const HyperbolicFlowResult newton = hyperbolic_flow(T, m, target);
  HyperbolicFlowOptions opt;
  opt.method = FlowMethod::gradient;
  opt.gradient_step = 0.2;
  opt.tolerance = 1e-9;
  opt.max_iterations = 20000;
  const HyperbolicFlowResult grad = hyperbolic_flow(T, m, target, opt);
  ASSERT_TRUE(newton.ok);
  ASSERT_TRUE(grad.ok) << grad.message;
  for (int v = 0; v < T.n_vertices(); ++v) EXPECT_NEAR(grad.u[v], newton.u[v], 1e-7);
}

TEST(HyperbolicMetric, RejectsInvalidInput) {
  const IntrinsicTriangulation torus = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 12, 8));
  const HyperbolicMetric m = make_hyperbolic_metric(torus, HyperbolicScheme::circle_packing, 0.1);
  EXPECT_THROW(hyperbolic_flow(torus, m, std::vector<double>(torus.n_vertices(), 0.0)), InvalidInput);
  EXPECT_THROW(uniformization_length_scale(torus), InvalidInput);
  const IntrinsicTriangulation T = eight();
  const HyperbolicMetric e = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing);
  EXPECT_THROW(hyperbolic_flow(T, e, std::vector<double>(3, 0.0)), InvalidInput);
  HyperbolicFlowOptions opt;
  opt.initial_u.assign(T.n_vertices(), 0.0);  // γ = ∞
  EXPECT_THROW(hyperbolic_flow(T, e, std::vector<double>(T.n_vertices(), 0.0), opt), InvalidInput);
  EXPECT_THROW(make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, -1.0), InvalidInput);
}

// An open surface with χ < 0 and K̄ ≡ 0 at every vertex, boundary included: geodesic boundary
// (geodesic curvature π − Σθ = 0), solved directly on the mesh, no double cover.
TEST(HyperbolicMetric, GeodesicBoundary) {
  const IntrinsicTriangulation T =
      IntrinsicTriangulation::from_mesh(read_mesh((std::filesystem::path(MSP_DATA_DIR) / "eight.hole.off").string()).mesh);
  ASSERT_TRUE(T.has_boundary());
  ASSERT_LT(T.euler_characteristic(), 0);
  const std::vector<double> target(T.n_vertices(), 0.0);
  for (HyperbolicScheme s : {HyperbolicScheme::circle_packing, HyperbolicScheme::vertex_scaling}) {
    const HyperbolicMetric m = make_hyperbolic_metric(T, s, uniformization_length_scale(T));
    const HyperbolicFlowResult r = hyperbolic_flow(T, m, target, tight());
    expect_honest(T, m, target, r, 1e-12);
    expect_uniformized(T, r);
  }
}

// A mesh of the shared corpus, repaired as the other shared-mesh tests do (core/repair: re-orients
// lionstatue.obj's flipped faces, welds exact duplicates, drops unreferenced vertices; no
// geometry change).
IntrinsicTriangulation load_shared(const std::filesystem::path& f) {
  return IntrinsicTriangulation::from_mesh(repair_mesh(read_mesh(f.string()).mesh).mesh);
}

// Splits the interior edge opposite every boundary vertex that lies in one face only (an "ear":
// its geodesic curvature π − θ is > 0 for every metric, so a geodesic boundary needs a second
// face there) at its midpoint, in both faces at it. Returns how many were split.
int split_boundary_ears(TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> edge_count;  // undirected edge -> faces
  std::vector<int> corners(mesh.points.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      ++edge_count[std::minmax(t[k], t[(k + 1) % 3])];
      ++corners[t[k]];
    }
  int split = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto t = mesh.triangles[f];
      const int v = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      if (corners[v] != 1 || edge_count[std::minmax(a, b)] != 2) continue;
      const int m = static_cast<int>(mesh.points.size());
      mesh.points.push_back(0.5 * (mesh.points[a] + mesh.points[b]));
      mesh.triangles[f] = {v, a, m};
      mesh.triangles.push_back({v, m, b});
      for (std::size_t g = 0; g < mesh.triangles.size(); ++g) {  // the other face at a-b: b -> a
        const auto u = mesh.triangles[g];
        const int j = u[0] == b ? 0 : u[1] == b ? 1 : u[2] == b ? 2 : -1;
        if (j < 0 || u[(j + 1) % 3] != a) continue;
        const int w = u[(j + 2) % 3];
        mesh.triangles[g] = {b, m, w};
        mesh.triangles.push_back({m, a, w});
        break;
      }
      corners[v] = 2;
      corners.push_back(4);
      ++split;
      break;
    }
  }
  return split;
}

// K_i recomputed from the returned lengths alone (not from u): 2π − Σθ inside, π − Σθ on the
// boundary (the geodesic curvature of the boundary at i).
std::vector<double> curvature_from_lengths(const IntrinsicTriangulation& T, const std::vector<double>& l) {
  std::vector<double> K(T.n_vertices());
  for (int v = 0; v < T.n_vertices(); ++v) K[v] = (T.is_boundary_vertex(v) ? 1.0 : 2.0) * pi;
  for (int f = 0; f < T.n_faces(); ++f) {
    const auto h = T.face_halfedges(f);
    const HyperbolicTriangleAngles a = hyperbolic_triangle_angles(l[T.edge(h[0])], l[T.edge(h[1])], l[T.edge(h[2])]);
    EXPECT_TRUE(a.valid) << "face " << f;
    for (int k = 0; k < 3; ++k) K[T.tail(h[(k + 2) % 3])] -= a.angle[k];  // side h_k is opposite v_{k+2}
  }
  return K;
}

// Quadratic-convergence bounds of the real-mesh runs: C in e_{k+1} ≤ C e_k² over the steps with
// e_k < 0.1 (quadratic_convergence). lionstatue.obj's skinny triangles make ∂K/∂u ill-conditioned:
// its constant is larger, the order is not. Linear convergence e_{k+1} = ρ e_k would give ρ/e_k: ≥ 1e4 for ρ ≥ 0.01 once
// e_k < 1e-6, so both bounds still tell the two apart.
constexpr double shared_mesh_C = 50.0;
constexpr double lionstatue_C = 500.0;

// Both schemes, K̄ ≡ 0 on T (closed: the uniformization metric; open: geodesic boundary). Asserts
// converged below 1e-12, e_{k+1} ≤ C e_k², area = −2πχ to 1e-8 relative, |K| (boundary: geodesic
// curvature) < 1e-10 at every vertex when recomputed from the lengths.
void expect_uniformization(const std::string& name, const IntrinsicTriangulation& T, double C = shared_mesh_C) {
  ASSERT_LT(T.euler_characteristic(), 0) << name;
  const std::vector<double> target(T.n_vertices(), 0.0);
  const double area = -2 * pi * T.euler_characteristic();
  for (HyperbolicScheme s : {HyperbolicScheme::circle_packing, HyperbolicScheme::vertex_scaling}) {
    const HyperbolicMetric m = make_hyperbolic_metric(T, s, uniformization_length_scale(T));
    const HyperbolicFlowResult r = hyperbolic_flow(T, m, target, tight());
    const ConvergenceRate q = quadratic_convergence(r.error_history);
    expect_honest(T, m, target, r, 1e-12);
    ASSERT_TRUE(r.ok) << name << " " << to_string(s) << ": " << r.message;
    EXPECT_EQ(r.n_degenerate_faces, 0);
    EXPECT_GE(q.steps, 1) << name;
    EXPECT_LT(q.constant, C) << name << " " << to_string(s);
    EXPECT_LT(std::abs(r.hyperbolic_area - area), 1e-8 * area) << name << " " << to_string(s);
    const std::vector<double> K = curvature_from_lengths(T, r.edge_lengths);
    double worst_inside = 0, worst_boundary = 0;
    for (int v = 0; v < T.n_vertices(); ++v) {
      double& worst = T.is_boundary_vertex(v) ? worst_boundary : worst_inside;
      worst = std::max(worst, std::abs(K[v]));
    }
    EXPECT_LT(worst_inside, 1e-10) << name;
    EXPECT_LT(worst_boundary, 1e-10) << name;
  }
}

// The closed meshes with χ < 0: eight.off and skull_low_resolution.obj (data/), and the corpus's
// genus 3–5 meshes. skull.obj (100k faces) is left to msp_bench_hyperbolic.
TEST(HyperbolicMetric, CommittedClosedMeshesAreUniformized) {
  for (const char* name : {"eight.off", "skull_low_resolution.obj"}) {
    const IntrinsicTriangulation T = load_shared(test::data_path(name));
    ASSERT_FALSE(T.has_boundary()) << name;
    expect_uniformization(name, T);
  }
}

TEST(HyperbolicMetricCorpus, SharedClosedMeshesAreUniformized) {
  for (const char* name : {"3holes.off", "fertility.off", "botijo.off"}) {
    const IntrinsicTriangulation T = load_shared(test::corpus_mesh(name));
    ASSERT_FALSE(T.has_boundary()) << name;
    expect_uniformization(name, T);
  }
}

// Open meshes with χ < 0, K̄ ≡ 0 everywhere: geodesic boundary (geodesic curvature π − Σθ = 0 at
// every boundary vertex, solved directly, no double cover), and Gauss–Bonnet with a geodesic
// boundary: area = −2πχ. A boundary vertex in one face only makes K̄ = 0 unreachable: refused up
// front; the mesh with those ears split is uniformized.
void expect_geodesic_boundary(const std::filesystem::path& f, double C) {
  const std::string name = f.filename().string();
  TriangleMesh mesh = repair_mesh(read_mesh(f.string()).mesh).mesh;
  TriangleMesh refined = mesh;
  const int ears = split_boundary_ears(refined);
  if (ears > 0) {
    const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(mesh);
    const std::vector<double> target(T.n_vertices(), 0.0);
    for (HyperbolicScheme s : {HyperbolicScheme::circle_packing, HyperbolicScheme::vertex_scaling}) {
      EXPECT_THROW(hyperbolic_flow(T, make_hyperbolic_metric(T, s, uniformization_length_scale(T)), target),
                   InvalidInput);
    }
  }
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(refined);
  ASSERT_TRUE(T.has_boundary()) << name;
  expect_uniformization(name + (ears > 0 ? " (ears split)" : ""), T, C);
}

TEST(HyperbolicMetric, CommittedOpenMeshGetsGeodesicBoundary) {
  expect_geodesic_boundary(test::data_path("eight.hole.off"), shared_mesh_C);
}

TEST(HyperbolicMetricCorpus, SharedOpenMeshGetsGeodesicBoundary) {
  expect_geodesic_boundary(test::corpus_mesh("lionstatue.obj"), lionstatue_C);
}

// Rotating and uniformly scaling the input changes no final hyperbolic length (beyond 1e-9
// relative): uniformization_length_scale normalises the area, and the flow reads only lengths.
TEST(HyperbolicMetric, InvariantUnderRotationAndScaling) {
  const TriangleMesh mesh = read_mesh((std::filesystem::path(MSP_DATA_DIR) / "eight.off").string()).mesh;
  TriangleMesh moved = mesh;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 shift(0.3, -1.2, 5.0);
  for (Vec3& p : moved.points) p = 3.7 * (R * p) + shift;
  const IntrinsicTriangulation A = IntrinsicTriangulation::from_mesh(mesh), B = IntrinsicTriangulation::from_mesh(moved);
  const std::vector<double> target(A.n_vertices(), 0.0);
  for (HyperbolicScheme s : {HyperbolicScheme::circle_packing, HyperbolicScheme::vertex_scaling}) {
    const HyperbolicFlowResult a =
        hyperbolic_flow(A, make_hyperbolic_metric(A, s, uniformization_length_scale(A)), target, tight());
    const HyperbolicFlowResult b =
        hyperbolic_flow(B, make_hyperbolic_metric(B, s, uniformization_length_scale(B)), target, tight());
    ASSERT_TRUE(a.ok && b.ok) << a.message << " / " << b.message;
    double worst = 0;
    for (int e = 0; e < A.n_edges(); ++e)
      worst = std::max(worst, std::abs(a.edge_lengths[e] - b.edge_lengths[e]) / a.edge_lengths[e]);
    EXPECT_LT(worst, 1e-9) << to_string(s);
  }
}

}  // namespace
}  // namespace msp
