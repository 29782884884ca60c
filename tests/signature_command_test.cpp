// msp signature as users script it: the JSON report's keys and values (the torus modulus agrees
// with the library, a generated annulus gives its radius ratio), exit codes for bad input and for
// a metric that does not converge.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "msp/atlas/flat/conformal_signature.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

using test::run_msp;

std::string shell_quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

TEST(SignatureCommand, TorusReportsItsReducedModulus) {
  test::ScratchDir dir;
  const auto r =
      run_msp("signature " + shell_quoted(test::data_path("torus.obj")) + " -q --json " + shell_quoted(dir / "s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("torus, modulus tau"), std::string::npos) << r.output;
  const auto j = test::load_json(dir / "s.json");
  for (const char* k : {"type", "modulus_re", "modulus_im", "converged", "max_curvature_error", "genus",
                        "boundary_loops", "deck_residual", "generators", "timings_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["type"], "torus");
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_LT(j["max_curvature_error"].get<double>(), 1e-10);
  EXPECT_LT(j["deck_residual"].get<double>(), 1e-9);
  const double re = j["modulus_re"], im = j["modulus_im"];
  EXPECT_GT(im, 0);
  EXPECT_LE(std::abs(re), 0.5);
  EXPECT_GE(std::hypot(re, im), 1.0);
  // The same numbers as the library's.
  const ConformalSignature s = compute_conformal_signature(read_mesh(test::data_path("torus.obj")).mesh);
  EXPECT_NEAR(re, s.lattice.tau.real(), 1e-9);
  EXPECT_NEAR(im, s.lattice.tau.imag(), 1e-9);
  EXPECT_GT(j["timings_s"]["metric"].get<double>(), 0.0);
}

TEST(SignatureCommand, AnnulusReportsItsCirclesAndRadiusRatio) {
  test::ScratchDir dir;
  const double inner = 0.5, outer = 1.0;
  test::write_obj(test::make_planar_annulus(inner, outer, 120, 13, 0.25, 4), dir / "annulus.obj");
  const auto r =
      run_msp("signature " + shell_quoted(dir / "annulus.obj") + " -q --json " + shell_quoted(dir / "s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("radius ratio"), std::string::npos) << r.output;
  const auto j = test::load_json(dir / "s.json");
  EXPECT_EQ(j["type"], "circle_domain");
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["boundary_loops"], 2);
  ASSERT_EQ(j["circles"].size(), 2u);
  const auto& unit = j["circles"][0];
  EXPECT_NEAR(unit["center"][0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(unit["center"][1].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(unit["radius"].get<double>(), 1.0, 1e-12);
  const auto& hole = j["circles"][1];
  EXPECT_LT(std::hypot(hole["center"][0].get<double>(), hole["center"][1].get<double>()), 1e-9) << "concentric";
  EXPECT_NEAR(j["annulus_radius_ratio"].get<double>() / (inner / outer), 1.0, 0.005);
  EXPECT_NEAR(hole["radius"].get<double>(), j["annulus_radius_ratio"].get<double>(), 1e-15);
  for (const char* k : {"max_copy_mismatch", "max_circle_fit_residual"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_LT(j[k].get<double>(), 1e-3) << k;
  }
}

TEST(SignatureCommand, BadInputIsAClearErrorAndWritesNoReport) {
  test::ScratchDir dir;
  auto r = run_msp("signature " + shell_quoted(dir / "missing.obj") + " --json " + shell_quoted(dir / "s.json"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "s.json"));
  test::write_text(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n");
  r = run_msp("signature " + shell_quoted(dir / "nan.obj") + " --json " + shell_quoted(dir / "s.json"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.exit_code, 5) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "s.json"));
  EXPECT_EQ(run_msp("signature " + shell_quoted(test::data_path("torus.obj")) + " --tol -1").exit_code, 2);
}

TEST(SignatureCommand, NotConvergedExitsFiveWithTheReportWritten) {
  test::ScratchDir dir;
  const auto r = run_msp("signature " + shell_quoted(test::data_path("eight.off")) + " -q --max-iterations 1 --json " +
                         shell_quoted(dir / "s.json"));
  EXPECT_EQ(r.exit_code, 5) << r.output;
  const auto j = test::load_json(dir / "s.json");
  EXPECT_EQ(j["converged"], false);
  EXPECT_EQ(j["type"], "polygon");
  EXPECT_FALSE(j.contains("sides"));
}

}  // namespace
}  // namespace msp
