// Tests of atlas/mesh/intrinsic_triangulation: construction, navigation, angles, flips, Delaunay.
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/metric/lobachevsky.h"
#include "msp/atlas/mesh/triangle_geometry.h"
#include "atlas_test_meshes.h"
#include "msp/core/errors.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

TEST(TriangleAngles, EquilateralRightAndNeedle) {
  const TriangleAngles eq = triangle_angles(0.0, 0.0, 0.0);
  ASSERT_TRUE(eq.valid);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(eq.angle[k], pi / 3, 1e-15);
    EXPECT_NEAR(eq.cot[k], 1.0 / std::sqrt(3.0), 1e-15);
  }
  const TriangleAngles r = triangle_angles(2 * std::log(3.0), 2 * std::log(4.0), 2 * std::log(5.0));
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.angle[2], pi / 2, 1e-15);
  EXPECT_NEAR(r.angle[0], std::atan2(3.0, 4.0), 1e-15);
  EXPECT_NEAR(r.cot[2], 0.0, 1e-15);
  EXPECT_NEAR(r.cot[0], 4.0 / 3.0, 1e-14);
  // Needle: sides 1, 1, 1e-9; the small angle is 2 asin(0.5e-9) to full relative precision.
  const double eps = 1e-9;
  const TriangleAngles n = triangle_angles(0.0, 0.0, 2 * std::log(eps));
  ASSERT_TRUE(n.valid);
  EXPECT_NEAR(n.angle[2] / (2 * std::asin(0.5 * eps)), 1.0, 1e-14);
  EXPECT_NEAR(n.angle[0] + n.angle[1] + n.angle[2], pi, 1e-15);
  // Triangle inequality violated: angles (π, 0, 0), π opposite the longest side.
  const TriangleAngles d = triangle_angles(2 * std::log(2.5), 0.0, 0.0);
  EXPECT_FALSE(d.valid);
  EXPECT_EQ(d.angle[0], pi);
  EXPECT_EQ(d.angle[1], 0.0);
}

TEST(Lobachevsky, KnownValuesSymmetryAndDerivative) {
  // Л(π/6) = ½ Cl₂(π/3) (Cl₂(π/3) = 1.01494160640965362502), Л(π/4) = G/2 (Catalan's constant).
  EXPECT_NEAR(lobachevsky(pi / 6), 0.5 * 1.01494160640965362502, 2e-16);
  EXPECT_NEAR(lobachevsky(pi / 4), 0.5 * 0.91596559417721901505, 2e-16);
  EXPECT_NEAR(lobachevsky(pi / 2), 0.0, 1e-16);
  EXPECT_EQ(lobachevsky(0.0), 0.0);
  for (double x : {0.1, 0.7, 1.3, 2.9}) {
    EXPECT_NEAR(lobachevsky(-x), -lobachevsky(x), 4e-16);
    EXPECT_NEAR(lobachevsky(x + pi), lobachevsky(x), 1e-15);
    const double h = 1e-6;  // truncation ~h² csc²(x)/6, rounding ~1e-16/h
    const double fd = (lobachevsky(x + h) - lobachevsky(x - h)) / (2 * h);
    EXPECT_NEAR(fd, -std::log(2 * std::abs(std::sin(x))), 1e-9) << "x = " << x;
  }
}

TEST(IntrinsicTriangulation, TorusFromMeshTopologyAndLengths) {
  const TriangleMesh mesh = test::torus_mesh(3.0, 1.0, 12, 8);
  const IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(mesh);
  EXPECT_EQ(T.n_vertices(), 96);
  EXPECT_EQ(T.n_faces(), 192);
  EXPECT_EQ(T.n_edges(), 288);
  EXPECT_EQ(T.euler_characteristic(), 0);
  EXPECT_FALSE(T.has_boundary());
  EXPECT_EQ(T.check_invariants(), "");
  // u = 0: the input lengths exactly.
  for (int h = 0; h < T.n_halfedges(); ++h) {
    EXPECT_EQ(T.length(T.edge(h)), (mesh.points[T.tail(h)] - mesh.points[T.head(h)]).norm());
  }
  double total = 0;
  for (double k : T.curvatures()) total += k;
  EXPECT_NEAR(total, 0.0, 1e-11);
  for (int v = 0; v < T.n_vertices(); ++v) EXPECT_EQ(T.degree(v), 6);
}

TEST(IntrinsicTriangulation, FaceSlotIsTheIndexInFaceHalfedges) {
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 8, 6, 0.1, 5));
  T.flip_to_delaunay(FlipKind::euclidean);  // face_halfedge(f) need not stay the first-built one
  for (int f = 0; f < T.n_faces(); ++f) {
    const std::array<int, 3> hs = T.face_halfedges(f);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(T.face_slot(hs[static_cast<std::size_t>(k)]), k);
  }
}

TEST(IntrinsicTriangulation, VertexScalingOfLengths) {
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 6, 5));
  const std::vector<double> l0 = T.edge_lengths();
  const std::vector<double> u = test::random_vector(T.n_vertices(), 0.5, 7);
  T.set_conformal_factors(u);
  for (int e = 0; e < T.n_edges(); ++e) {
    const int h = T.edge_halfedge(e);
    EXPECT_NEAR(T.length(e) / (l0[e] * std::exp(0.5 * (u[T.tail(h)] + u[T.head(h)]))), 1.0, 1e-15);
    EXPECT_NEAR(T.log_length(e), 2 * std::log(l0[e]) + u[T.tail(h)] + u[T.head(h)], 1e-14);
  }
}

TEST(IntrinsicTriangulation, RejectsNonManifoldInput) {
  TriangleMesh fin;  // three triangles on edge (0, 1)
  fin.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  try {
    IntrinsicTriangulation::from_mesh(fin);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("non-manifold"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 1)"), std::string::npos) << e.what();
  }
  TriangleMesh bowtie;  // two triangles sharing only vertex 0
  bowtie.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  bowtie.triangles = {{0, 1, 2}, {0, 3, 4}};
  try {
    IntrinsicTriangulation::from_mesh(bowtie);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 0"), std::string::npos) << e.what();
  }
  TriangleMesh flipped;  // inconsistent orientation
  flipped.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  flipped.triangles = {{0, 1, 2}, {1, 2, 3}};
  EXPECT_THROW(IntrinsicTriangulation::from_mesh(flipped), InvalidInput);
  TriangleMesh unused = flipped;
  unused.triangles = {{0, 1, 2}};
  EXPECT_THROW(IntrinsicTriangulation::from_mesh(unused), InvalidInput);  // vertex 3 unused
}

TEST(IntrinsicTriangulation, FromLengthsChecksConsistency) {
  const std::vector<Triangle> tris = {{0, 1, 2}, {0, 2, 3}};
  const IntrinsicTriangulation T =
      IntrinsicTriangulation::from_lengths(4, tris, {1.0, 1.0, std::sqrt(2.0), std::sqrt(2.0), 1.0, 1.0});
  EXPECT_TRUE(T.has_boundary());
  EXPECT_EQ(T.euler_characteristic(), 1);
  const std::vector<double> k = T.curvatures();  // unit square: every corner π/2 of curvature
  for (int v = 0; v < 4; ++v) EXPECT_NEAR(k[v], pi / 2, 1e-15);
  EXPECT_THROW(IntrinsicTriangulation::from_lengths(4, tris, {1.0, 1.0, 1.5, 1.4, 1.0, 1.0}), InvalidInput);
  EXPECT_THROW(IntrinsicTriangulation::from_lengths(4, tris, {1.0, 1.0, -1.0, -1.0, 1.0, 1.0}), InvalidInput);
}

TEST(IntrinsicTriangulation, GluedOctagonIsGenusTwoWithOneCone) {
  const IntrinsicTriangulation T = test::glued_octagon();
  EXPECT_EQ(T.check_invariants(), "");
  EXPECT_EQ(T.euler_characteristic(), -2);
  EXPECT_FALSE(T.has_boundary());
  const std::vector<double> s = T.angle_sums();
  EXPECT_NEAR(s[0], 2 * pi, 1e-13);
  EXPECT_NEAR(s[1], 6 * pi, 1e-13);
  EXPECT_EQ(T.degree(1), 16);
  EXPECT_TRUE(T.is_delaunay_triangulation());
  // Subdivided, the flat metric stays flat (angle sums 2π except the cone).
  const IntrinsicTriangulation S = test::midpoint_subdivision(test::midpoint_subdivision(T));
  EXPECT_EQ(S.check_invariants(), "");
  EXPECT_EQ(S.euler_characteristic(), -2);
  const std::vector<double> k = S.curvatures();
  for (int v = 0; v < S.n_vertices(); ++v) EXPECT_NEAR(k[v], v == 1 ? -4 * pi : 0.0, 1e-12) << v;
}

TEST(IntrinsicTriangulation, EuclideanFlipsKeepTheMetric) {
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 14, 9, 0.12, 3));
  const std::vector<double> before = T.angle_sums();
  ASSERT_FALSE(T.is_delaunay_triangulation());
  const FlipToDelaunayStats st = T.flip_to_delaunay(FlipKind::euclidean);
  EXPECT_GT(st.flips, 0u);
  EXPECT_EQ(T.check_invariants(), "");
  EXPECT_TRUE(T.is_delaunay_triangulation());
  EXPECT_EQ(T.n_degenerate_faces(), 0);
  const std::vector<double> after = T.angle_sums();
  for (int v = 0; v < T.n_vertices(); ++v) EXPECT_NEAR(after[v], before[v], 1e-12) << "vertex " << v;
}

TEST(IntrinsicTriangulation, PtolemyFlipIsAnInvolutionAndMatchesEuclideanOnCyclicQuads) {
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(test::torus_mesh(3.0, 1.0, 8, 6, 0.1, 5));
  T.set_conformal_factors(test::random_vector(T.n_vertices(), 0.3, 11));
  for (int e = 0; e < T.n_edges(); ++e) {
    const int h = T.edge_halfedge(e), t = T.twin(h);
    const double lik = T.log_length(T.edge(T.prev(h))), ljk = T.log_length(T.edge(T.next(h)));
    const double lil = T.log_length(T.edge(T.next(t))), ljl = T.log_length(T.edge(T.prev(t)));
    const double lij = T.log_length(e);
    ASSERT_TRUE(T.flip(e, FlipKind::ptolemy));
    // ℓ_kl = (ℓ_ik ℓ_jl + ℓ_il ℓ_jk)/ℓ_ij with the *scaled* lengths: λ⁰ update is u-consistent.
    const double expect = 2 * std::log(std::exp(0.5 * (lik + ljl)) + std::exp(0.5 * (lil + ljk))) - lij;
    EXPECT_NEAR(T.log_length(e), expect, 1e-13);
    ASSERT_TRUE(T.flip(e, FlipKind::ptolemy));
    EXPECT_NEAR(T.log_length(e), lij, 1e-13);
  }
  EXPECT_EQ(T.check_invariants(), "");
  // Unit square split by a diagonal: cyclic, both flips give √2.
  const std::vector<Triangle> tris = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<double> sides = {1.0, 1.0, std::sqrt(2.0), std::sqrt(2.0), 1.0, 1.0};
  for (FlipKind kind : {FlipKind::ptolemy, FlipKind::euclidean}) {
    IntrinsicTriangulation Q = IntrinsicTriangulation::from_lengths(4, tris, sides);
    int diag = -1;
    for (int e = 0; e < Q.n_edges(); ++e) {
      if (!Q.is_boundary_edge(e)) diag = e;
    }
    EXPECT_NEAR(Q.delaunay_margin(diag), 0.0, 1e-15);
    ASSERT_TRUE(Q.flip(diag, kind));
    EXPECT_NEAR(Q.length(diag), std::sqrt(2.0), 1e-15);
    const int h = Q.edge_halfedge(diag);
    EXPECT_TRUE((Q.tail(h) == 1 && Q.head(h) == 3) || (Q.tail(h) == 3 && Q.head(h) == 1));
    EXPECT_FALSE(Q.flip(0, kind) && Q.is_boundary_edge(0));  // boundary edges never flip
    EXPECT_EQ(Q.check_invariants(), "");
  }
}

TEST(IntrinsicTriangulation, PtolemyFlipToDelaunayOnADeltaComplex) {
  // Random conformal factors on the subdivided glued octagon force flips that create loops
  // and multi-edges; the result must be Delaunay with valid triangles (GSC 2021, §2.5).
  IntrinsicTriangulation T = test::midpoint_subdivision(test::glued_octagon());
  T.set_conformal_factors(test::random_vector(T.n_vertices(), 1.5, 2));
  const FlipToDelaunayStats st = T.flip_to_delaunay(FlipKind::ptolemy);
  EXPECT_GT(st.flips, 0u);
  EXPECT_EQ(T.check_invariants(), "");
  EXPECT_TRUE(T.is_delaunay_triangulation());
  EXPECT_EQ(T.n_degenerate_faces(), 0);
  EXPECT_EQ(T.euler_characteristic(), -2);
  double total = 0;
  for (double k : T.curvatures()) total += k;
  EXPECT_NEAR(total, -4 * pi, 1e-11);
  int loops = 0;
  for (int e = 0; e < T.n_edges(); ++e) loops += T.tail(T.edge_halfedge(e)) == T.head(T.edge_halfedge(e));
}

}  // namespace
}  // namespace msp
