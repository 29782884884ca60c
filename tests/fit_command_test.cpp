// Tests of `msp fit`: the report keys (docs/cli.md) with values that check themselves (C¹ to
// 1e-9, the hole's seam, watertightness, errors relative to the diagonal), the glTF (read back by
// the Khronos glTF-Validator), and bad input: a clear error, a non-zero exit code, no output.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/test_support.h"

namespace msp {
namespace {

namespace fs = std::filesystem;

nlohmann::json fit(const test::ScratchDir& dir, const std::string& mesh, const std::string& extra, fs::path* glb_out = nullptr) {
  const fs::path json = dir / (mesh + ".json"), glb = dir / (mesh + ".glb");
  const test::CommandResult r = test::run_msp("fit '" + test::data_path(mesh) + "' -q --json '" + json.string() +
                                              "' -o '" + glb.string() + "' " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (glb_out) *glb_out = glb;
  return test::load_json(json);
}

void expect_report_keys(const nlohmann::json& j) {
  for (const char* key : {"scheme", "domain_vertices", "control_points", "rms_error", "max_error", "points_unplaced",
                          "c1_max_jump", "hole_gap", "hole_normal_jump_deg", "watertight", "timings_s", "rounds",
                          "baseline", "degrees_of_freedom"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["scheme"], "powell-sabin");
  EXPECT_EQ(j["control_points"].get<int>(), 3 * j["domain_vertices"].get<int>());
  EXPECT_LT(j["c1_max_jump"].get<double>(), 1e-9);
  EXPECT_GT(j["c1_cut_edges_measured"].get<int>(), 0);
  EXPECT_GE(j["rounds"].size(), 1u);
}

TEST(FitCommand, TorusHasNoHoleAndIsWatertight) {
  test::ScratchDir dir;
  fs::path glb;
  const nlohmann::json j = fit(dir, "torus.obj", "--domain-vertices 300", &glb);
  expect_report_keys(j);
  EXPECT_TRUE(j["ok"].get<bool>()) << j["message"];
  EXPECT_FALSE(j["hole"].get<bool>());
  EXPECT_TRUE(j["hole_gap"].is_null());
  EXPECT_TRUE(j["watertight"].get<bool>());
  EXPECT_EQ(j["points_unplaced"].get<int>(), 0);
  EXPECT_LT(j["rms_error"].get<double>(), 1e-3);
  EXPECT_LT(j["max_error"].get<double>(), 1e-2);
  test::expect_valid_gltf({glb});
}

TEST(FitCommand, GenusTwoClosesTheSingularHole) {
  test::ScratchDir dir;
  fs::path glb;
  const nlohmann::json j = fit(dir, "eight.off", "--checker", &glb);
  expect_report_keys(j);
  EXPECT_TRUE(j["hole"].get<bool>());
  EXPECT_GE(j["hole_patches"].get<int>(), 8);  // v*'s star is refined to valence ≥ 4g
  EXPECT_LT(j["hole_gap"].get<double>(), 1e-12);
  EXPECT_LT(j["hole_normal_jump_deg"].get<double>(), 1e-6);
  EXPECT_TRUE(j["watertight"].get<bool>());
  EXPECT_FALSE(j["singular_vertex"].is_null());
  test::expect_valid_gltf({glb});
}

// The other schemes (DMS, Loop) through the same command and report.
TEST(FitCommand, DmsAndLoopSchemes) {
  test::ScratchDir dir;
  fs::path glb;
  nlohmann::json j = fit(dir, "skull_low_resolution.obj", "--scheme dms --degree 3 --domain-vertices 600 --no-baseline", &glb);
  EXPECT_TRUE(j["ok"].get<bool>()) << j["message"];
  EXPECT_EQ(j["scheme"], "dms");
  EXPECT_TRUE(j["graded_fairing"].get<bool>());  // the default
  EXPECT_EQ(j["solver"], "split");               // the default for DMS
  EXPECT_EQ(j["domain_boundary_splits"].get<int>(), 0);
  EXPECT_TRUE(j["boundary_mode"].is_null());     // closed
  EXPECT_LT(j["output_max_deviation"].get<double>(), 2e-2);
  EXPECT_EQ(j["degree"].get<int>(), 3);
  EXPECT_EQ(j["control_points"].get<int>(), 10 * j["domain_faces"].get<int>());
  EXPECT_LT(j["c1_max_jump"].get<double>(), 1e-8);
  EXPECT_TRUE(j["hole_filled"].get<bool>());
  EXPECT_LT(j["hole_normal_jump_deg"].get<double>(), 1e-6);
  EXPECT_TRUE(j["watertight"].get<bool>());
  EXPECT_LT(j["spline_max_error"].get<double>(), 2e-3);
  test::expect_valid_gltf({glb});
  j = fit(dir, "skull_low_resolution.obj", "--scheme loop --control-points 2000 --no-baseline", &glb);
  EXPECT_TRUE(j["ok"].get<bool>()) << j["message"];
  EXPECT_EQ(j["scheme"], "loop");
  EXPECT_TRUE(j["graded_fairing"].is_null());
  EXPECT_EQ(j["solver"], "ceres");
  EXPECT_EQ(j["degree"].get<int>(), 4);
  EXPECT_EQ(j["control_points"].get<int>(), j["domain_vertices"].get<int>());
  EXPECT_TRUE(j["c1_max_jump"].is_null());  // per-face parameterisation: the normal jump is the measure
  EXPECT_LT(j["c1_max_normal_jump_deg"].get<double>(), 1e-6);
  EXPECT_FALSE(j["hole_filled"].get<bool>());
  EXPECT_TRUE(j["watertight"].get<bool>());
  test::expect_valid_gltf({glb});
}

TEST(FitCommand, BadInputLeavesNoOutput) {
  test::ScratchDir dir;
  const fs::path glb = dir / "out.glb", json = dir / "out.json";
  auto run = [&](const std::string& args) {
    return test::run_msp("fit " + args + " -q -o '" + glb.string() + "' --json '" + json.string() + "'");
  };
  test::CommandResult r = run("'" + (dir / "missing.obj").string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("missing.obj"), std::string::npos) << r.output;
  // Two disjoint tetrahedra: not one connected surface.
  test::write_text(dir / "two.off", "OFF\n8 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 0 0\n6 0 0\n5 1 0\n5 0 1\n"
                                    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n");
  r = run("'" + (dir / "two.off").string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  r = test::run_msp("fit '" + test::data_path("torus.obj") + "' -q -o '" + (dir / "out.png").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // a usage error, found before any work
  EXPECT_NE(r.output.find("out.png"), std::string::npos) << r.output;
  r = run("'" + test::data_path("torus.obj") + "' --domain-vertices 2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run("'" + test::data_path("torus.obj") + "' --scheme dms --degree 6");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run("'" + test::data_path("torus.obj") + "' --scheme bezier");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = test::run_msp("fit '" + test::data_path("torus.obj") + "' -q --scheme loop -o '" + (dir / "x.step").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("loop"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.step"));
  r = run("'" + test::data_path("torus.obj") + "' --grid-fairing");  // a DMS option, the default scheme is powell-sabin
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--grid-fairing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(glb));
  EXPECT_FALSE(fs::exists(json));
}

}  // namespace
}  // namespace msp
