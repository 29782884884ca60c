// msp flow as users script it: the JSON report's keys, the metric file, exit codes.
#include "tests/test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

namespace msp {
namespace {

using test::run_msp;

TEST(FlowCommand, GenusTwoReportAndMetricFile) {
  test::ScratchDir dir;
  const auto r = run_msp("flow '" + test::data_path("eight.off") + "' --json '" + (dir / "r.json").string() + "' -o '" +
                         (dir / "m.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = test::load_json(dir / "r.json");
  for (const char* k : {"scheme", "converged", "iterations", "max_curvature_error", "gauss_bonnet_residual",
                        "singular_vertices", "area_distortion", "timings_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["scheme"], "vertex-scaling");
  EXPECT_EQ(j["converged"], true);
  EXPECT_LT(j["max_curvature_error"].get<double>(), 1e-10);
  EXPECT_LT(std::abs(j["gauss_bonnet_residual"].get<double>()), 1e-9);
  ASSERT_EQ(j["singular_vertices"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["singular_vertices"][0]["target_curvature"].get<double>(), -4 * std::numbers::pi);
  EXPECT_LT(j["area_distortion"]["log_scale_min"].get<double>(), j["area_distortion"]["log_scale_max"].get<double>());
  EXPECT_GT(j["timings_s"]["flow"].get<double>(), 0.0);

  const auto m = test::load_json(dir / "m.json");
  EXPECT_EQ(m["format"], "msp-metric");
  const std::size_t nv = m["vertices"];
  EXPECT_EQ(m["u"].size(), nv);
  EXPECT_EQ(m["faces"].size(), m["face_edges"].size());
  const long chi = static_cast<long>(nv) - static_cast<long>(m["edge_lengths"].size()) + static_cast<long>(m["faces"].size());
  EXPECT_EQ(chi, -2) << "chi of genus 2";
  EXPECT_TRUE(m.contains("mesh")) << "the star was refined: the modified mesh is written";
}

TEST(FlowCommand, BadConeFileAndBadMeshAreClearErrors) {
  test::ScratchDir dir;
  test::write_text(dir / "cones.txt", "0 -2pi\n");  // Gauss-Bonnet needs -4pi on genus 2
  auto r = run_msp("flow '" + test::data_path("eight.off") + "' --cones '" + (dir / "cones.txt").string() + "' --json '" +
                   (dir / "r.json").string() + "'");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.output.find("Gauss-Bonnet"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "r.json"));
  test::write_text(dir / "garbled.txt", "0 minus-four-pi\n");
  r = run_msp("flow '" + test::data_path("eight.off") + "' --cones '" + (dir / "garbled.txt").string() + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("garbled.txt: line 1"), std::string::npos) << r.output;
  test::write_text(dir / "book.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  r = run_msp("flow '" + (dir / "book.obj").string() + "'");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.output.find("non-manifold edges"), std::string::npos) << r.output;
  EXPECT_EQ(run_msp("flow '" + test::data_path("eight.off") + "' --boundary round").exit_code, 2);
}

TEST(FlowCommand, NotConvergedExitsFiveAndWritesNoMetric) {
  test::ScratchDir dir;
  const auto r = run_msp("flow '" + test::data_path("eight.off") + "' --method gradient --max-iterations 3 --json '" +
                         (dir / "r.json").string() + "' -o '" + (dir / "m.json").string() + "'");
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_EQ(test::load_json(dir / "r.json")["converged"], false);
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
}

}  // namespace
}  // namespace msp
