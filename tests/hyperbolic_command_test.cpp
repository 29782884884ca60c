// Tests of `msp hyperbolic` and `msp teichmuller`: the report keys (docs/cli.md) with values that
// check themselves (SL(2,R) generators with det 1 and |tr| > 2 whose traces give the reported
// lengths, projective transitions to 1e-9, a large affine misfit), the glTF with two UV sets
// through the Khronos glTF-Validator, the Poincaré-disk picture, the distance matrix of
// `msp teichmuller`, and bad input: a clear error, a non-zero exit code, no output written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "tests/test_support.h"

namespace msp {
namespace {

namespace fs = std::filesystem;

TEST(HyperbolicCommand, GenusTwoReportGltfAndPicture) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "eight.json", glb = dir.path() / "klein.glb", svg = dir.path() / "tiling.svg";
  const test::CommandResult r = test::run_msp("hyperbolic '" + test::data_path("eight.off") + "' -q --scheme circle-packing --json '" +
                                              json.string() + "' -o '" + glb.string() + "' --picture '" +
                                              svg.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = test::load_json(json);
  for (const char* key : {"converged", "max_curvature_error", "hyperbolic_area", "layout_max_edge_error",
                          "flipped_triangles", "generators", "relation_residual", "charts", "transition_group",
                          "max_transition_residual", "max_affine_fit_residual", "teichmuller",
                          "start_triangulation", "delaunay_flips", "ear_flips", "mesh_attempt"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["start_triangulation"], "mesh");  // automatic: it converges on its own triangles
  EXPECT_NEAR(j["hyperbolic_area"].get<double>(), 4 * std::numbers::pi, 1e-8 * 4 * std::numbers::pi);  // −2πχ, χ = −2
  EXPECT_EQ(j["flipped_triangles"].get<int>(), 0);
  EXPECT_EQ(j["transition_group"], "projective");
  EXPECT_LT(j["max_transition_residual"].get<double>(), 1e-9);
  EXPECT_GT(j["max_affine_fit_residual"].get<double>(), 1e-3);
  EXPECT_LT(j["relation_residual"].get<double>(), 1e-8);
  ASSERT_EQ(j["generators"].size(), 4u);
  for (const auto& g : j["generators"]) {
    const auto& m = g["sl2r"];
    const double a = m[0][0], b = m[0][1], c = m[1][0], d = m[1][1];
    EXPECT_NEAR(a * d - b * c, 1, 1e-9);
    EXPECT_NEAR(std::abs(a + d), g["trace"].get<double>(), 1e-9 * std::abs(a + d));
    EXPECT_GT(std::abs(a + d), 2);
    EXPECT_NEAR(g["translation_length"].get<double>(), 2 * std::acosh(std::abs(a + d) / 2), 1e-9);
  }
  const auto& t = j["teichmuller"];
  ASSERT_TRUE(t["spectrum_computed"].get<bool>()) << t["message"];
  EXPECT_EQ(t["length_spectrum"].size(), 20u);
  EXPECT_TRUE(t["spectrum_complete"].get<bool>());
  EXPECT_NEAR(t["systole"].get<double>(), t["length_spectrum"][0].get<double>(), 1e-12);
  test::expect_valid_gltf({glb});
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_GT(text.size(), 10000u);
}

TEST(HyperbolicCommand, OpenSurfaceReportsItsFreeGroup) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "hole.json";
  const test::CommandResult r =
      test::run_msp("hyperbolic '" + test::data_path("eight.hole.off") + "' -q --json '" + json.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = test::load_json(json);
  EXPECT_TRUE(j["ok"].get<bool>()) << j["message"];
  const auto& g = j["open_group"];
  ASSERT_TRUE(g["computed"].get<bool>()) << g["message"];
  EXPECT_LT(g["relation_residual"].get<double>(), 1e-8);
  EXPECT_EQ(g["loops"].size(), 5u);  // 2g + r cut loops
  ASSERT_EQ(g["boundaries"].size(), 1u);
  const double length = g["boundaries"][0]["length"];
  EXPECT_NEAR(g["boundaries"][0]["translation_length"].get<double>(), length, 1e-12 * length);
}

TEST(HyperbolicCommand, EulerCharacteristicZeroIsAClearErrorAndWritesNothing) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "t.json", glb = dir.path() / "t.glb";
  const test::CommandResult r = test::run_msp("hyperbolic '" + test::data_path("torus.obj") + "' -q --json '" +
                                              json.string() + "' -o '" + glb.string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("Euler characteristic 0"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(json));
  EXPECT_FALSE(fs::exists(glb));
  const test::CommandResult bad = test::run_msp("hyperbolic '" + test::data_path("eight.off") + "' -q -o '" +
                                                (dir.path() / "x.step").string() + "'");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

// Three meshes: the descriptor of each and the distance matrices. The eight twice must be at
// distance 0, the eight and the skull not; every mesh has its 7 length coordinates.
TEST(TeichmullerCommand, ThreeMeshesGiveDescriptorsAndADistanceMatrix) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "t.json";
  const std::string eight = test::data_path("eight.off"), skull = test::data_path("skull_low_resolution.obj");
  const test::CommandResult r =
      test::run_msp("teichmuller '" + eight + "' '" + skull + "' '" + eight + "' -q --json '" + json.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = test::load_json(json);
  ASSERT_EQ(j["meshes"].size(), 3u);
  for (const auto& m : j["meshes"]) {
    EXPECT_EQ(m["genus"], 2);
    EXPECT_TRUE(m["spectrum_computed"].get<bool>()) << m["message"];
    EXPECT_EQ(m["length_spectrum"].size(), 20u);
    EXPECT_GT(m["systole"].get<double>(), 0);
    ASSERT_TRUE(m["coordinates_computed"].get<bool>()) << m["message"];
    ASSERT_EQ(m["length_coordinates"].size(), 7u);
    for (const auto& c : m["length_coordinates"]) {
      EXPECT_GE(c["length"].get<double>(), m["systole"].get<double>() * (1 - 1e-7)) << c["name"];
      EXPECT_LT(c["error_estimate"].get<double>(), 1e-10) << c["name"];
      EXPECT_FALSE(c["loop_word"].empty());
    }
  }
  const auto& d = j["spectrum_distances"];
  ASSERT_EQ(d.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(d[i][i].get<double>(), 0.0);
  EXPECT_EQ(d[0][2].get<double>(), 0.0);   // the same mesh twice
  EXPECT_GT(d[0][1].get<double>(), 0.01);  // the eight is not the skull
  EXPECT_EQ(d[0][1].get<double>(), d[1][0].get<double>());
  const auto& c = j["coordinate_distances"];  // marking dependent, but the same mesh gives the same marking
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0][2].get<double>(), 0.0);
  EXPECT_GT(c[0][1].get<double>(), 0.01);
}

// A surface with boundary is described by its double (genus 2g + r − 1 = 4 for eight.hole): its
// one boundary curve is a closed geodesic of the double, fixed by the mirror symmetry, so its
// length — taken from the double's metric — is a length of the double's spectrum.
TEST(TeichmullerCommand, OpenSurfaceIsDescribedByItsDouble) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "t.json";
  const test::CommandResult r =
      test::run_msp("teichmuller '" + test::data_path("eight.hole.off") + "' -q --json '" + json.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = test::load_json(json)["meshes"][0];
  EXPECT_EQ(m["genus"], 2);
  EXPECT_EQ(m["boundary_loops"], 1);
  EXPECT_EQ(m["descriptor_of"], "double");
  EXPECT_EQ(m["double"]["double_genus"], 4);
  ASSERT_TRUE(m["spectrum_computed"].get<bool>()) << m["message"];
  ASSERT_EQ(m["double"]["boundary_lengths"].size(), 1u);
  const double boundary = m["double"]["boundary_lengths"][0];
  double nearest = 1e300;
  for (const auto& g : m["geodesics"]) nearest = std::min(nearest, std::abs(g["length"].get<double>() - boundary));
  EXPECT_LT(nearest, 1e-8 * boundary);
  EXPECT_EQ(m["double"]["length_coordinates"].size(), 19u);  // 6·4 − 5, of the double
  ASSERT_TRUE(m["coordinates_computed"].get<bool>()) << m["message"];
  ASSERT_EQ(m["length_coordinates"].size(), 9u);  // 6g − 6 + 3r of the surface itself
  for (const auto& c : m["length_coordinates"]) {
    EXPECT_TRUE(c["error_estimate"].is_null());  // one development only (no right side of a boundary loop)
    if (c["role"] == "boundary") {
      EXPECT_NEAR(c["length"].get<double>(), boundary, 1e-10 * boundary);
    }
  }
}

TEST(TeichmullerCommand, TorusIsAClearError) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "t.json";
  const test::CommandResult r =
      test::run_msp("teichmuller '" + test::data_path("torus.obj") + "' -q --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("torus.obj"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(json));
}

}  // namespace
}  // namespace msp
