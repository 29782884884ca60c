// Tests of `msp check-atlas` on msp's own atlases written by `msp atlas -o atlas.obj` (and .glb)
// and read back: the torus atlas's seams are translations, the genus-2 single-cone atlas's are
// rotations with the cone as its one singular vertex (angle 6π), every seam's fitted map is one
// of `msp atlas`'s deck transformations (or its inverse), the verdicts agree with `msp atlas`'s
// own verification; one layout vertex moved by 1e-4 is caught with its seam named; bad input
// gives the documented exit codes and no report.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include "tests/test_support.h"

namespace msp {
namespace {

namespace fs = std::filesystem;

Eigen::Matrix3d matrix(const nlohmann::json& m) {
  Eigen::Matrix3d a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a(i, j) = m[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].get<double>();
  return a;
}

struct Reports {
  nlohmann::json atlas, check;
  int check_exit = -1;
  std::string check_output;
};

//! msp atlas MESH -o X.obj --json, then msp check-atlas X.obj --json.
Reports atlas_then_check(const test::ScratchDir& dir, const std::string& mesh, const std::string& ext = ".obj",
                         const std::string& check_options = "") {
  const fs::path out = dir / ("atlas" + ext), a = dir / "atlas.json", c = dir / "check.json";
  const test::CommandResult r =
      test::run_msp("atlas '" + test::data_path(mesh) + "' -q -o '" + out.string() + "' --json '" + a.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  Reports x;
  x.atlas = test::load_json(a);
  const test::CommandResult k =
      test::run_msp("check-atlas '" + out.string() + "' --json '" + c.string() + "' " + check_options);
  x.check_exit = k.exit_code;
  x.check_output = k.output;
  if (fs::exists(c)) x.check = test::load_json(c);
  return x;
}

//! Every seam's map is a deck transformation of msp atlas or the inverse of one (the cut's two
//! sides differ by the deck transformation of its loop), to 1e-9 of the layout's size.
void expect_seams_are_deck_transformations(const Reports& x) {
  const double scale = x.check["layout_diagonal"].get<double>();
  for (const auto& t : x.check["transitions"]) {
    const Eigen::Matrix3d m = matrix(t["matrix"]);
    double best = 1e300;
    for (const auto& d : x.atlas["deck_transformations"]) {
      const Eigen::Matrix3d g = matrix(d["matrix"]);
      for (const Eigen::Matrix3d& h : {g, Eigen::Matrix3d(g.inverse())}) {
        const Eigen::Matrix3d diff = m - h;
        best = std::min(best, std::max(diff.topLeftCorner<2, 2>().cwiseAbs().maxCoeff(),
                                       diff.topRightCorner<2, 1>().norm() / scale));
      }
    }
    EXPECT_LT(best, 1e-9) << t["seam"];
  }
}

TEST(CheckAtlasCommand, TorusAtlasSeamsAreTranslations) {
  test::ScratchDir dir;
  const Reports x = atlas_then_check(dir, "torus.obj");
  ASSERT_EQ(x.check_exit, 0) << x.check_output;
  const nlohmann::json& c = x.check;
  EXPECT_TRUE(c["ok"].get<bool>());
  EXPECT_EQ(c["transition_group"], "translation");
  EXPECT_EQ(c["transition_group"], x.atlas["transition_group"]);
  EXPECT_EQ(c["charts"].get<int>(), 1);  // the fundamental domain
  EXPECT_EQ(c["transitions"].size(), x.atlas["cut_loops"].size());
  EXPECT_EQ(c["class_counts"]["translation"].get<std::size_t>(), c["transitions"].size());
  EXPECT_LT(c["max_transition_residual"].get<double>(), 1e-9);
  EXPECT_LT(c["max_cocycle_residual"].get<double>(), 1e-9);
  EXPECT_TRUE(c["singular_vertices"].empty());
  EXPECT_EQ(c["flipped_triangles"], x.atlas["flipped_triangles"]);
  EXPECT_EQ(c["overlapping_pairs"].get<int>(), 0);
  EXPECT_EQ(c["interior_vertices"], x.atlas["vertices"]);
  for (const char* key : {"transitions", "transition_group", "max_transition_residual", "max_orthogonality_residual",
                          "max_affine_fit_residual", "underdetermined_fits", "max_cocycle_residual",
                          "flipped_triangles", "class_counts", "distortion", "cocycle_failures", "overlapping_faces"})
    EXPECT_TRUE(c.contains(key)) << key;
  expect_seams_are_deck_transformations(x);
}

TEST(CheckAtlasCommand, GenusTwoSingleConeAtlasIsRigidWithTheConeSingular) {
  test::ScratchDir dir;
  const Reports x = atlas_then_check(dir, "eight.off");
  ASSERT_EQ(x.check_exit, 0) << x.check_output;
  const nlohmann::json& c = x.check;
  EXPECT_EQ(c["transition_group"], "rigid");
  EXPECT_EQ(c["transition_group"], x.atlas["transition_group"]);
  EXPECT_EQ(c["transitions"].size(), 4u);
  EXPECT_EQ(c["class_counts"]["rigid"].get<int>(), 4);
  for (const auto& t : c["transitions"])
    EXPECT_GT(t["residuals"]["rotation"].get<double>(), 1e-6);  // not quarter turns
  ASSERT_EQ(c["singular_vertices"].size(), 1u);
  EXPECT_EQ(c["singular_vertices"][0]["vertex"], x.atlas["singular_vertex"]);
  EXPECT_NEAR(c["singular_vertices"][0]["angle"].get<double>(), 6 * std::numbers::pi, 1e-8);
  EXPECT_LT(c["max_cocycle_residual"].get<double>(), 1e-9);
  EXPECT_LT(c["max_transition_residual"].get<double>(), 1e-9);
  EXPECT_EQ(c["flipped_triangles"], x.atlas["flipped_triangles"]);
  expect_seams_are_deck_transformations(x);
  // Rotations are not translations: --require translation fails, naming a seam.
  const test::CommandResult r =
      test::run_msp("check-atlas '" + (dir / "atlas.obj").string() + "' --require translation");
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("is rigid, not translation"), std::string::npos) << r.output;
  EXPECT_EQ(test::run_msp("check-atlas '" + (dir / "atlas.obj").string() + "' --require rigid").exit_code, 0);
}

TEST(CheckAtlasCommand, ObjSplitAtItsSeamsNeedsWeld) {
  // The eight atlas rewritten with one v per vt (as some tools write OBJ): the seams become
  // boundary edges, which the report shows; --weld restores them.
  test::ScratchDir dir;
  const Reports x = atlas_then_check(dir, "eight.off");
  ASSERT_EQ(x.check_exit, 0) << x.check_output;
  std::ifstream in(dir / "atlas.obj");
  std::vector<std::string> v, vt, f;
  for (std::string l; std::getline(in, l);) (l.rfind("v ", 0) == 0 ? v : l.rfind("vt ", 0) == 0 ? vt : f).push_back(l);
  std::vector<int> vertex_of_vt(vt.size(), -1);
  for (const std::string& l : f) {
    if (l.rfind("f ", 0) != 0) continue;
    std::istringstream s(l.substr(2));
    for (std::string c; s >> c;)
      vertex_of_vt[static_cast<std::size_t>(std::stoi(c.substr(c.find('/') + 1)) - 1)] = std::stoi(c) - 1;
  }
  std::string text;
  for (int p : vertex_of_vt) text += v[static_cast<std::size_t>(p)] + "\n";  // vertex k = copy k
  for (const std::string& l : vt) text += l + "\n";
  for (const std::string& l : f) {
    if (l.rfind("f ", 0) != 0) continue;
    std::istringstream s(l.substr(2));
    text += "f";
    for (std::string c; s >> c;) {
      const std::string t = c.substr(c.find('/') + 1);
      text += " " + t + "/" + t;
    }
    text += "\n";
  }
  const fs::path split = dir / "split.obj", a = dir / "a.json", b = dir / "b.json";
  test::write_text(split, text);
  ASSERT_EQ(test::run_msp("check-atlas '" + split.string() + "' --json '" + a.string() + "'").exit_code, 0);
  const nlohmann::json plain = test::load_json(a);
  EXPECT_TRUE(plain["transitions"].empty());
  EXPECT_EQ(plain["boundary_edges"].get<int>(), 2 * x.check["seam_edges"].get<int>());
  ASSERT_EQ(test::run_msp("check-atlas '" + split.string() + "' --weld --json '" + b.string() + "'").exit_code, 0);
  const nlohmann::json welded = test::load_json(b);
  EXPECT_EQ(welded["boundary_edges"].get<int>(), 0);
  EXPECT_EQ(welded["class_counts"], x.check["class_counts"]);
  EXPECT_EQ(welded["singular_vertices"].size(), 1u);
  EXPECT_EQ(welded["max_transition_residual"], x.check["max_transition_residual"]);
}

TEST(CheckAtlasCommand, GlbAtlasChecksAtFloatPrecision) {
  // The glTF's TEXCOORD_0 are float32 (and scaled): translations to ~1e-7, not to 1e-9.
  test::ScratchDir dir;
  const Reports x = atlas_then_check(dir, "torus.obj", ".glb", "--tolerance 1e-5");
  ASSERT_EQ(x.check_exit, 0) << x.check_output;
  EXPECT_EQ(x.check["transition_group"], "translation");
  EXPECT_EQ(x.check["transitions"].size(), 2u);
  EXPECT_EQ(x.check["vertices"], x.atlas["vertices"]);  // welded back at the seams
  EXPECT_TRUE(x.check["singular_vertices"].empty());
  EXPECT_GT(x.check["max_transition_residual"].get<double>(), 1e-9);  // float32, scaled: not exact
  // The same from a .gltf (JSON with an embedded buffer).
  const Reports y = atlas_then_check(dir, "torus.obj", ".gltf", "--tolerance 1e-5");
  ASSERT_EQ(y.check_exit, 0) << y.check_output;
  EXPECT_EQ(y.check["transition_group"], "translation");
  EXPECT_EQ(y.check["class_counts"]["translation"].get<int>(), 2);
}

TEST(CheckAtlasCommand, PerturbedLayoutVertexIsCaughtWithItsSeam) {
  test::ScratchDir dir;
  const Reports x = atlas_then_check(dir, "eight.off");
  ASSERT_EQ(x.check_exit, 0) << x.check_output;
  // A seam vertex other than the cone, and one of its texture coordinates in the OBJ.
  int vertex = -1;
  for (const auto& e : x.check["transitions"][0]["edges"])
    if (e[0] != x.atlas["singular_vertex"]) vertex = e[0].get<int>();
  ASSERT_GE(vertex, 0);
  std::ifstream in(dir / "atlas.obj");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  int vt = -1;
  for (const std::string& l : lines) {
    if (l.rfind("f ", 0) != 0) continue;
    std::istringstream s(l.substr(2));
    for (std::string corner; s >> corner;)
      if (std::stoi(corner) == vertex + 1) vt = std::stoi(corner.substr(corner.find('/') + 1));
  }
  ASSERT_GT(vt, 0);
  int seen = 0;
  for (std::string& l : lines)
    if (l.rfind("vt ", 0) == 0 && ++seen == vt) {
      std::istringstream s(l.substr(3));
      double u = 0, v = 0;
      s >> u >> v;
      std::ostringstream o;
      o.precision(17);
      o << "vt " << u + 1e-4 << " " << v - 1e-4;
      l = o.str();
    }
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  const fs::path broken = dir / "broken.obj", report = dir / "broken.json";
  test::write_text(broken, text);
  const test::CommandResult r = test::run_msp("check-atlas '" + broken.string() + "' --json '" + report.string() + "'");
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("seam "), std::string::npos) << r.output;
  const nlohmann::json j = test::load_json(report);
  EXPECT_FALSE(j["ok"].get<bool>());
  bool named = false;
  for (const auto& t : j["transitions"]) {
    if (t["kind"] == "rigid") continue;
    EXPECT_EQ(t["kind"], "none");  // 1e-4 breaks every class, affine and projective included
    EXPECT_GT(t["residuals"]["projective"].get<double>(), 1e-7);
    for (const auto& e : t["edges"]) named = named || e[0] == vertex || e[1] == vertex;
  }
  EXPECT_TRUE(named);
  EXPECT_GT(j["max_transition_residual"].get<double>(), 1e-6);
}

TEST(CheckAtlasCommand, BadInputExitCodesAndNoReport) {
  test::ScratchDir dir;
  const fs::path json = dir / "r.json", obj = dir / "no_vt.obj";
  test::CommandResult r =
      test::run_msp("check-atlas '" + (dir / "missing.obj").string() + "' --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("missing.obj"), std::string::npos) << r.output;
  test::write_text(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  r = test::run_msp("check-atlas '" + obj.string() + "' --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no_vt.obj:4:"), std::string::npos) << r.output;
  test::write_text(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nf 1/1 2/1 3/1\nf 1/1 2/1 4/1\nf 2/1 1/1 3/1\n");
  r = test::run_msp("check-atlas '" + obj.string() + "' --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.output;  // an edge in three faces
  EXPECT_NE(r.output.find("non-manifold"), std::string::npos) << r.output;
  r = test::run_msp("check-atlas '" + obj.string() + "' --require conformal");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = test::run_msp("check-atlas '" + obj.string() + "' --tolerance -1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(json));
  r = test::run_msp("atlas '" + test::data_path("torus.obj") + "' -q -o '" + (dir / "atlas.ply").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // a usage error, refused before any work
  EXPECT_NE(r.output.find("(expected .glb, .gltf, .obj)"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace msp
