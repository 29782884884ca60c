// Tests of `msp atlas`: the report keys (docs/cli.md) with values that check themselves (rigid
// transitions to 1e-9, 3×3 deck matrices satisfying the relation), the glTF and SVG outputs (the
// glTF read back and passed through the Khronos glTF-Validator), and bad input: a clear error,
// a non-zero exit code and no output written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/test_support.h"

namespace msp {
namespace {

namespace fs = std::filesystem;

TEST(AtlasCommand, GenusTwoReportGltfAndPicture) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "eight.json", glb = dir.path() / "eight.glb", svg = dir.path() / "eight.svg";
  const test::CommandResult r = test::run_msp("atlas '" + test::data_path("eight.off") + "' -q --json '" +
                                              json.string() + "' -o '" + glb.string() + "' --picture '" +
                                              svg.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = test::load_json(json);
  for (const char* key : {"charts", "transitions", "transition_group", "max_transition_residual",
                          "max_orthogonality_residual", "max_cocycle_residual", "layout_max_edge_error",
                          "flipped_triangles", "cut_loops", "singular_vertex", "deck_transformations",
                          "relation_residual", "precision_floor"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["transition_group"], "rigid");
  EXPECT_LT(j["max_transition_residual"].get<double>(), 1e-9);
  EXPECT_LT(j["max_cocycle_residual"].get<double>(), 1e-9);
  EXPECT_EQ(j["flipped_triangles"].get<int>(), 0);
  EXPECT_EQ(j["cut_loops"].size(), 4u);
  for (const auto& loop : j["cut_loops"]) {
    EXPECT_EQ(loop["vertices"].front(), j["singular_vertex"]);
    EXPECT_EQ(loop["vertices"].back(), j["singular_vertex"]);
  }
  // The deck matrices are rigid motions: [R b; 0 0 1] with RᵀR = I, det R = 1.
  ASSERT_EQ(j["deck_transformations"].size(), 4u);
  for (const auto& d : j["deck_transformations"]) {
    const auto& m = d["matrix"];
    const double a = m[0][0], b = m[0][1], c = m[1][0], e = m[1][1];
    EXPECT_NEAR(a * a + c * c, 1, 1e-12);
    EXPECT_NEAR(a * b + c * e, 0, 1e-12);
    EXPECT_NEAR(a * e - b * c, 1, 1e-12);
    EXPECT_EQ(m[2][0].get<double>(), 0);
    EXPECT_EQ(m[2][2].get<double>(), 1);
  }
  EXPECT_LT(j["relation_residual"].get<double>(), 1e-8);
  for (const auto& t : j["transitions"]) EXPECT_NE(t["kind"], "affine");
  EXPECT_GT(fs::file_size(glb), 1000u);
  test::expect_valid_gltf({glb});
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("viewBox"), std::string::npos);
}

TEST(AtlasCommand, TorusTransitionsAreTranslations) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "torus.json", gltf = dir.path() / "torus.gltf";
  const test::CommandResult r = test::run_msp("atlas '" + test::data_path("torus.obj") + "' -q --json '" +
                                              json.string() + "' -o '" + gltf.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = test::load_json(json);
  EXPECT_EQ(j["transition_group"], "translation");
  EXPECT_TRUE(j["singular_vertex"].is_null());
  EXPECT_EQ(j["cut_loops"].size(), 2u);
  for (const auto& d : j["deck_transformations"]) EXPECT_TRUE(d["is_translation"].get<bool>());
  test::expect_valid_gltf({gltf});
}

TEST(AtlasCommand, UserCutGraphRoundTripAndBadCuts) {
  test::ScratchDir dir;
  const fs::path first = dir.path() / "first.json", second = dir.path() / "second.json";
  const std::string mesh = "'" + test::data_path("eight.off") + "'";
  ASSERT_EQ(test::run_msp("atlas " + mesh + " -q --json '" + first.string() + "'").exit_code, 0);
  // The report's own loops, fed back as a text file (one loop per line) and as the JSON itself.
  const nlohmann::json a = test::load_json(first);
  const fs::path text = dir.path() / "loops.txt";
  {
    std::ofstream out(text);
    out << "# the loops of a previous run\n";
    for (const auto& loop : a["cut_loops"]) {
      for (const auto& v : loop["vertices"]) out << v.get<int>() << " ";
      out << "\n";
    }
  }
  for (const fs::path& cut : {text, first}) {
    SCOPED_TRACE(cut.string());
    const test::CommandResult r =
        test::run_msp("atlas " + mesh + " -q --cut '" + cut.string() + "' --json '" + second.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json b = test::load_json(second);
    EXPECT_EQ(b["boundary_word"], a["boundary_word"]);
    EXPECT_EQ(b["charts"].size(), a["charts"].size());
    EXPECT_LT(b["max_transition_residual"].get<double>(), 1e-9);
    EXPECT_LT(b["relation_residual"].get<double>(), 1e-8);
  }
  // Only two of the four loops: the cut surface is not a disk.
  const fs::path half = dir.path() / "half.txt";
  {
    std::ofstream out(half);
    for (int k = 0; k < 2; ++k) {
      for (const auto& v : a["cut_loops"][static_cast<std::size_t>(k)]["vertices"]) out << v.get<int>() << " ";
      out << "\n";
    }
  }
  test::CommandResult r = test::run_msp("atlas " + mesh + " -q --cut '" + half.string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("cut graph"), std::string::npos) << r.output;
  // Vertices that are not adjacent.
  const int base = a["singular_vertex"].get<int>();
  const fs::path jump = dir.path() / "jump.txt";
  std::ofstream(jump) << base << " " << (base + 100) % 700 << " " << (base + 300) % 700 << " " << base << "\n";
  r = test::run_msp("atlas " + mesh + " -q --cut '" + jump.string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("not joined by an edge"), std::string::npos) << r.output;
  // A token that is not a vertex index: a file error naming the line.
  const fs::path junk = dir.path() / "junk.txt";
  std::ofstream(junk) << "1 2 3\n4 x 6\n";
  r = test::run_msp("atlas " + mesh + " -q --cut '" + junk.string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("junk.txt:2"), std::string::npos) << r.output;
}

TEST(AtlasCommand, BadInputIsAClearErrorAndWritesNothing) {
  test::ScratchDir dir;
  const fs::path json = dir.path() / "r.json", glb = dir.path() / "r.glb";
  test::CommandResult r = test::run_msp("atlas '" + (dir.path() / "missing.obj").string() + "' -q --json '" +
                                        json.string() + "' -o '" + glb.string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("missing.obj"), std::string::npos) << r.output;
  const fs::path nan_mesh = dir.path() / "nan.obj";
  std::ofstream(nan_mesh) << "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n";
  r = test::run_msp("atlas '" + nan_mesh.string() + "' -q --json '" + json.string() + "' -o '" + glb.string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nan.obj"), std::string::npos) << r.output;
  r = test::run_msp("atlas '" + test::data_path("eight.off") + "' -q -o '" + (dir.path() / "x.png").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // unknown glTF extension: a usage error
  EXPECT_FALSE(fs::exists(json));
  EXPECT_FALSE(fs::exists(glb));
  EXPECT_FALSE(fs::exists(dir.path() / "x.png"));
}

}  // namespace
}  // namespace msp
