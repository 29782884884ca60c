// The msp binary as users and scripts see it: exit codes, messages, the JSON contract, and
// no partial output on failure.
#include "tests/graded_torus.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include <fstream>

namespace msp {
namespace {

using test::run_msp;

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(InspectCommand, HelpAndVersion) {
  EXPECT_EQ(run_msp("--help").exit_code, 0);
  EXPECT_EQ(run_msp("inspect --help").exit_code, 0);
  const auto v = run_msp("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("msp 0."), std::string::npos) << v.output;
  EXPECT_EQ(run_msp("").exit_code, 2) << "a subcommand is required";
  EXPECT_EQ(run_msp("inspect").exit_code, 2);
  EXPECT_EQ(run_msp("frobnicate x").exit_code, 2);
}

TEST(InspectCommand, JsonReportHasTheContractKeys) {
  test::ScratchDir dir;
  const auto r = run_msp("inspect '" + test::data_path("eight.hole.off") + "' --json '" + (dir / "r.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = test::load_json(dir / "r.json");
  EXPECT_EQ(j["vertices"], 765);
  EXPECT_EQ(j["faces"], 1530);
  EXPECT_EQ(j["edges"], 765 + 1530 + 3);  // chi = V - E + F = -3
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["euler_characteristic"], -3);
  EXPECT_EQ(j["genus"], 2);
  EXPECT_EQ(j["orientable"], true);
  EXPECT_EQ(j["manifold"], true);
  ASSERT_EQ(j["component_list"].size(), 1u);
  for (const char* k : {"vertices", "faces", "boundary_loops", "euler_characteristic", "genus"})
    EXPECT_TRUE(j["component_list"][0].contains(k)) << k;
  for (const char* k : {"degenerate_faces", "duplicate_vertices", "non_manifold_edges", "non_manifold_vertices",
                        "isolated_vertices"})
    EXPECT_EQ(j["defects"][k], 0) << k;
  EXPECT_EQ(j["boundary_loop_list"][0]["vertices"], 6) << "one vertex and its 6 faces were removed";
  EXPECT_NE(r.output.find("genus 2"), std::string::npos) << r.output;
}

// Tiny but well-shaped triangles (2^-18 of the torus's own, area below 1e-12 · diagonal²: what
// marching cubes makes near a grid vertex) are valid input: no defect, and the commands that
// need a clean surface run on it.
TEST(InspectCommand, TinyWellShapedTrianglesAreValidInputForEveryCommand) {
  test::ScratchDir dir;
  const TriangleMesh m = test::make_graded_torus(12, 8, 18);
  test::write_obj(m, dir / "graded.obj");
  const std::string mesh = "'" + (dir / "graded.obj").string() + "'";
  auto r = run_msp("inspect " + mesh + " --json '" + (dir / "i.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = test::load_json(dir / "i.json");
  EXPECT_EQ(j["faces"], m.n_faces());
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["manifold"], true);
  for (const auto& [k, v] : j["defects"].items()) EXPECT_EQ(v, 0) << k;
  r = run_msp("flow " + mesh + " --json '" + (dir / "f.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::load_json(dir / "f.json")["converged"], true);
  r = run_msp("atlas " + mesh + " --json '" + (dir / "a.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

TEST(InspectCommand, MissingAndBrokenFilesExitThreeWithoutOutput) {
  test::ScratchDir dir;
  auto r = run_msp("inspect '" + (dir / "none.obj").string() + "' --json '" + (dir / "r.json").string() + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("none.obj: no such file"), std::string::npos) << r.output;
  test::write_text(dir / "cut.off", "OFF\n100 50 0\n0 0 0\n");
  r = run_msp("inspect '" + (dir / "cut.off").string() + "' --json '" + (dir / "r.json").string() + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  EXPECT_EQ(files_in(dir.path()), 1u) << "no report, no temporary file";
}

TEST(InspectCommand, DefectiveMeshIsReportedAndExitsFour) {
  test::ScratchDir dir;
  // Three faces on one edge.
  test::write_text(dir / "book.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  const auto r = run_msp("inspect '" + (dir / "book.obj").string() + "' --json '" + (dir / "r.json").string() + "'");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.output.find("book.obj: error: 1 non-manifold edges"), std::string::npos) << r.output;
  const auto j = test::load_json(dir / "r.json");
  EXPECT_EQ(j["manifold"], false);
  EXPECT_EQ(j["defects"]["non_manifold_edges"], 1);
  EXPECT_TRUE(j["genus"].is_null());
}

TEST(InspectCommand, UnrepairableMeshIsNeverWritten) {
  // A Moebius strip: no repair orients it.
  test::ScratchDir dir;
  const int n = 12;
  TriangleMesh m;
  for (int i = 0; i < n; ++i)
    for (int s = -1; s <= 1; s += 2) {
      const double t = 2 * M_PI * i / n, w = 0.3 * s;
      m.points.emplace_back((1 + w * std::cos(t / 2)) * std::cos(t), (1 + w * std::cos(t / 2)) * std::sin(t), w * std::sin(t / 2));
    }
  for (int i = 0; i < n; ++i) {
    int a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);
    m.triangles.push_back({a, c, d});
    m.triangles.push_back({a, d, b});
  }
  test::write_obj(m, dir / "moebius.obj");
  const auto w = run_msp("inspect '" + (dir / "moebius.obj").string() + "' --repair -o '" + (dir / "out.obj").string() + "'");
  EXPECT_EQ(w.exit_code, 4);
  EXPECT_NE(w.output.find("non-orientable"), std::string::npos) << w.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.obj"));
}

TEST(InspectCommand, RepairResolvesTheBookAndSaysHow) {
  test::ScratchDir dir;
  test::write_text(dir / "book.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  const auto out = dir / "out.obj", json = dir / "r.json";
  auto r = run_msp("inspect '" + (dir / "book.obj").string() + "' --repair -o '" + out.string() + "' --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("repair non_manifold_edges: 1"), std::string::npos) << r.output;
  auto j = test::load_json(json);
  EXPECT_EQ(j["repairs"]["non_manifold_edges_resolved"], 1);
  EXPECT_EQ(j["repairs"]["faces_detached"], 1);
  EXPECT_EQ(j["repairs"]["removed_area_fraction"], 0.0);
  EXPECT_EQ(j["components"], 2) << "inspect keeps every component by default";
  EXPECT_TRUE(std::filesystem::exists(out));
  r = run_msp("inspect '" + (dir / "book.obj").string() + "' --repair --components largest --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  j = test::load_json(json);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["faces"], 2);
  EXPECT_EQ(j["repairs"]["components_removed"], 1);
  ASSERT_TRUE(j["repairs"]["steps"].is_array());
  for (const auto& s : j["repairs"]["steps"])
    for (const char* k : {"name", "count", "faces_removed", "faces_added", "vertices_added", "vertices_removed", "unresolved",
                          "removed_area_fraction", "added_area_fraction", "max_displacement"})
      EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(run_msp("inspect '" + (dir / "book.obj").string() + "' --components largest").exit_code, 2) << "needs --repair";
  EXPECT_EQ(run_msp("inspect '" + (dir / "book.obj").string() + "' --repair --components some").exit_code, 2);
  EXPECT_EQ(run_msp("inspect '" + (dir / "book.obj").string() + "' --repair --fill-holes -3").exit_code, 2);
}

// The corpus's non-manifold beetle through every command that takes --repair.
TEST(RepairCommandCorpus, BeetleGoesThroughInspectFlowAtlasAndFit) {
  test::ScratchDir dir;
  const std::string beetle = "'" + test::corpus_mesh("beetle.obj").string() + "'";
  const auto json = dir / "r.json";
  auto check_repairs = [&](const nlohmann::json& j) {
    ASSERT_TRUE(j["repairs"].is_object()) << j.dump();
    EXPECT_EQ(j["repairs"]["non_manifold_edges_resolved"], 47);
    EXPECT_LE(j["repairs"]["removed_area_fraction"].get<double>(), 0.01);
    EXPECT_EQ(j["repairs"]["max_displacement"], 0.0);
  };
  auto r = run_msp("inspect " + beetle + " --repair --components largest --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  check_repairs(test::load_json(json));
  EXPECT_EQ(test::load_json(json)["components"], 1);
  EXPECT_EQ(run_msp("flow " + beetle + " -q").exit_code, 4) << "refused without --repair";
  for (const std::string cmd : {"flow", "fit"}) {
    SCOPED_TRACE(cmd);
    const std::string extra = cmd == "fit" ? " --domain-vertices 300 --no-baseline" : "";
    r = run_msp(cmd + " " + beetle + " --repair -q --json '" + json.string() + "'" + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto j = test::load_json(json);
    check_repairs(j);
    if (cmd == "fit") {
      std::printf("beetle fit: rms %.3g, max %.3g of the diagonal\n", j["rms_error"].get<double>(), j["max_error"].get<double>());
      EXPECT_LT(j["rms_error"].get<double>(), 0.01);
    }
  }
  // The atlas accepts the repaired beetle and reports the repair; its planar layout of this
  // surface is a separate matter (docs/benchmarks.md, "Repair"), so only the input side is checked.
  r = run_msp("atlas " + beetle + " --repair -q --json '" + json.string() + "'");
  EXPECT_EQ(r.output.find("not a clean surface"), std::string::npos) << r.output;
  check_repairs(test::load_json(json));
  r = run_msp("flow " + beetle + " --repair --components all -q");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.output.find("needs one surface"), std::string::npos) << r.output;
}

TEST(InspectCommand, RepairFixesAndWritesTheMesh) {
  test::ScratchDir dir;
  TriangleMesh m = test::make_torus(10, 6);
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  m.points.emplace_back(5, 5, 5);
  test::write_obj(m, dir / "t.obj");
  auto r = run_msp("inspect '" + (dir / "t.obj").string() + "'");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.output.find("--repair"), std::string::npos) << r.output;
  r = run_msp("inspect '" + (dir / "t.obj").string() + "' --repair -o '" + (dir / "fixed.off").string() + "' --json '" +
              (dir / "r.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = test::load_json(dir / "r.json");
  EXPECT_EQ(j["repairs"]["flipped_faces"], 1);
  EXPECT_EQ(j["repairs"]["removed_isolated_vertices"], 1);
  EXPECT_EQ(j["vertices"], 60);
  r = run_msp("inspect '" + (dir / "fixed.off").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << "the written mesh is clean: " << r.output;
}

// A report that cannot be written is found while parsing (apps/cli_common.h output_file):
// a usage error before the mesh is read.
TEST(InspectCommand, UnwritableReportIsAUsageError) {
  const auto r = run_msp("inspect '" + test::data_path("eight.off") + "' --json /nonexistent-dir/r.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output.find("eight.off (OFF)"), std::string::npos) << "the mesh was read first: " << r.output;
  EXPECT_NE(r.output.find("/nonexistent-dir/r.json"), std::string::npos) << r.output;
}

TEST(InspectCommand, WeldToleranceNeedsRepair) {
  EXPECT_EQ(run_msp("inspect '" + test::data_path("eight.off") + "' --weld-tolerance 0.1").exit_code, 2);
  EXPECT_EQ(run_msp("inspect '" + test::data_path("eight.off") + "' --repair --weld-tolerance -1").exit_code, 2);
}

}  // namespace
}  // namespace msp
