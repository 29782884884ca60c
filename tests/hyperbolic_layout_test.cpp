// Tests of atlas/hyperbolic/hyperbolic_layout: the Poincaré-disk development of a cut hyperbolic metric.
// Ground truth: the fan of eight equilateral triangles with angle π/4 (the vertex star of the
// {3,8} tiling, flat in H²), whose development is the regular octagon at radius tanh(ℓ/2) and
// closes exactly; and the uniformized metrics of the genus ≥ 2 meshes (hyperbolic_flow to 1e-12),
// whose development must reproduce every edge length and flip nothing.
#include "msp/atlas/hyperbolic/hyperbolic_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/hyperbolic/hyperbolic_geometry.h"
#include "msp/atlas/hyperbolic/hyperbolic_metric.h"
#include "msp/atlas/hyperbolic/hyperbolic_triangle.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

constexpr double pi = std::numbers::pi;

// The star of the {3,8} tiling: vertex 0 in the middle, 1..8 around, every side ℓ with
// cosh ℓ = cos θ/(1 − cos θ), θ = π/4 (the equilateral triangle of angle π/4).
IntrinsicTriangulation octagon_fan(double& l) {
  const double c = std::cos(pi / 4);
  l = std::acosh(c / (1 - c));
  std::vector<Triangle> tris;
  for (int i = 0; i < 8; ++i) tris.push_back({0, 1 + i, 1 + (i + 1) % 8});
  return IntrinsicTriangulation::from_lengths(9, tris, std::vector<double>(24, l));
}

TEST(HyperbolicLayout, OctagonFanClosesOnTheRegularOctagon) {
  double l = 0;
  const IntrinsicTriangulation T = octagon_fan(l);
  ASSERT_NEAR(equilateral_hyperbolic_angle(l), pi / 4, 1e-15);
  HyperbolicLayoutOptions opt;
  opt.root_face = 0;
  const HyperbolicLayout L = layout_hyperbolic_disk(T, std::vector<double>(T.n_edges(), l),
                                                    std::vector<char>(T.n_edges(), 0), opt);
  ASSERT_TRUE(L.ok) << L.message;
  EXPECT_TRUE(L.is_disk);
  EXPECT_EQ(L.flipped_triangles, 0);
  EXPECT_LT(L.max_relative_edge_error, 1e-15);
  EXPECT_LT(L.max_closure_mismatch, 1e-14);  // the eighth face closes the fan (rounding: ~ε e^ℓ)
  EXPECT_EQ(static_cast<int>(L.copy_vertex.size()), 9);  // nothing cut: one copy per vertex
  // The root face's first corner is the centre (at the origin); the others lie on the circle
  // of radius tanh(ℓ/2), a multiple of π/4 apart.
  const int h = T.face_halfedge(0);
  ASSERT_EQ(T.tail(h), 0);
  const int centre = L.corner_copy[static_cast<std::size_t>(h)];
  EXPECT_LT(L.copy_poincare[static_cast<std::size_t>(centre)].norm(), 1e-300);
  for (int c = 0; c < 9; ++c) {
    if (c == centre) continue;
    const Eigen::Vector2d z = L.copy_poincare[static_cast<std::size_t>(c)];
    EXPECT_NEAR(z.norm(), std::tanh(l / 2), 1e-15);
    const double k = std::atan2(z.y(), z.x()) / (pi / 4);
    EXPECT_NEAR(k, std::round(k), 1e-14);
    // Klein and hyperboloid coordinates are the same point.
    EXPECT_LT((hyperboloid_to_klein(L.copy_point[static_cast<std::size_t>(c)]) - L.copy_klein[static_cast<std::size_t>(c)]).norm(), 1e-15);
  }
  EXPECT_NEAR(L.max_distance_from_origin, l, 1e-14);
  EXPECT_NEAR(L.min_one_minus_radius, 1 - std::tanh(l / 2), 1e-15);
}

TEST(HyperbolicLayout, RejectsBadInput) {
  double l = 0;
  const IntrinsicTriangulation T = octagon_fan(l);
  const std::vector<double> len(T.n_edges(), l);
  const std::vector<char> cut(T.n_edges(), 0);
  EXPECT_THROW(layout_hyperbolic_disk(T, std::vector<double>(3, l), cut), InvalidInput);
  EXPECT_THROW(layout_hyperbolic_disk(T, len, std::vector<char>(2, 0)), InvalidInput);
  std::vector<double> bad = len;
  bad[3] = -1;
  EXPECT_THROW(layout_hyperbolic_disk(T, bad, cut), InvalidInput);
  bad[3] = 3 * l;  // a face with a side longer than the other two together
  EXPECT_THROW(layout_hyperbolic_disk(T, bad, cut), InvalidInput);
  HyperbolicLayoutOptions opt;
  opt.root_face = 99;
  EXPECT_THROW(layout_hyperbolic_disk(T, len, cut, opt), InvalidInput);
}

struct Uniformized {
  IntrinsicTriangulation tri;
  HyperbolicFlowResult flow;
};

Uniformized uniformize(const std::filesystem::path& file) {
  IntrinsicTriangulation T = IntrinsicTriangulation::from_mesh(read_mesh(file.string()).mesh);
  const HyperbolicMetric m = make_hyperbolic_metric(T, HyperbolicScheme::circle_packing, uniformization_length_scale(T));
  HyperbolicFlowOptions opt;
  opt.tolerance = 1e-12;
  HyperbolicFlowResult r = hyperbolic_flow(T, m, std::vector<double>(T.n_vertices(), 0.0), opt);
  return {std::move(T), std::move(r)};
}

// Every edge is the side of a face placed from two placed copies, at its exact length from
// them; only a copy that was already there can be off, by at most the closure mismatch. So the
// edge error is the closure error, seen through the shortest edge (plus rounding, ≤ 1e-13).
void expect_error_is_closure(const Uniformized& U, const HyperbolicLayout& L) {
  const double min_l = *std::min_element(U.flow.edge_lengths.begin(), U.flow.edge_lengths.end());
  EXPECT_LE(L.max_relative_edge_error, L.max_closure_mismatch / min_l + 1e-13) << "shortest edge " << min_l;
}

// eight.off (genus 2, data/) and 3holes.off (genus 3, corpus): the uniformization metric to
// 1e-12 develops with every edge to 1e-9 and no flip.
void expect_uniformized_layout(const std::filesystem::path& f) {
  const Uniformized U = uniformize(f);
  ASSERT_TRUE(U.flow.ok) << U.flow.message;
  const CutGraph cut = compute_cut_graph(U.tri);
  const HyperbolicLayout L = layout_hyperbolic_disk(U.tri, U.flow.edge_lengths, cut.is_cut_edge);
  EXPECT_TRUE(L.ok) << L.message;
  EXPECT_TRUE(L.is_disk);
  EXPECT_EQ(L.flipped_triangles, 0);
  EXPECT_LT(L.max_relative_edge_error, 1e-9);
  // A curvature error of 1e-12 per vertex rotates each closure by at most that much, times the
  // domain's extent (r ≤ 20 here): well below 1e-9.
  EXPECT_LT(L.max_closure_mismatch, 1e-9);
  EXPECT_EQ(static_cast<int>(L.face_order.size()), U.tri.n_faces());
  expect_error_is_closure(U, L);
}

TEST(HyperbolicLayout, UniformizedGenusTwo) { expect_uniformized_layout(test::data_path("eight.off")); }

TEST(HyperbolicLayoutCorpus, UniformizedGenusThree) { expect_uniformized_layout(test::corpus_mesh("3holes.off")); }

// fertility (genus 4) and botijo (genus 5): how far out the domain goes and what is left of the
// precision there. botijo's edge error is above the 1e-9 layout tolerance: the double-precision
// lengths' own curvature error (~1e-15 per vertex) rotates the development about points up to
// sinh r away, and the shortest edges see that closure error relative to their length.
// Asserted: no flip, the closure within 1e-9 and the edge error explained by it
// (expect_error_is_closure).
TEST(HyperbolicLayoutCorpus, HighGenusPrecision) {
  for (const char* name : {"fertility.off", "botijo.off"}) {
    SCOPED_TRACE(name);
    const Uniformized U = uniformize(test::corpus_mesh(name));
    ASSERT_TRUE(U.flow.ok) << U.flow.message;
    const CutGraph cut = compute_cut_graph(U.tri);
    const HyperbolicLayout L = layout_hyperbolic_disk(U.tri, U.flow.edge_lengths, cut.is_cut_edge);
    EXPECT_EQ(L.flipped_triangles, 0);
    EXPECT_LT(L.max_closure_mismatch, 1e-9);
    expect_error_is_closure(U, L);
  }
}

}  // namespace
}  // namespace msp
