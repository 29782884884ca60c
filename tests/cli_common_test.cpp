// The conventions every msp subcommand shares (apps/cli_common.h, docs/cli.md "Conventions"):
// "-" as standard input and (for --json) standard output, output paths checked before any work,
// usage errors exiting 2 with one prefix, "did you mean", short number errors, defaults in
// --help, warnings for ignored options and triangulated polygons, one scheme vocabulary with the
// old names as aliases, --threads, --verbose and the reports' schema_version.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include "tests/test_support.h"

namespace msp {
namespace {

namespace fs = std::filesystem;
using test::run_msp;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }
const std::string torus = "'" + test::data_path("torus.obj") + "'";

bool has(const test::CommandResult& r, const std::string& needle) { return r.output.find(needle) != std::string::npos; }

//! Runs msp with stdout and stderr apart (run_msp joins them): what a pipe reading stdout gets.
struct Split {
  int exit_code = -1;
  std::string out, err;
};
Split run_split(const std::string& args) {
  test::ScratchDir dir;
  const test::CommandResult r =
      run_msp(args + " >'" + (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'; (exit $?)");
  auto read = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  return {r.exit_code, read(dir / "out"), read(dir / "err")};
}

TEST(CliCommon, StdinMeshNeedsAFormatAndReadsLikeTheFile) {
  test::ScratchDir dir;
  const std::string off = test::data_path("eight.hole.off");
  auto r = run_msp("inspect - --format off --json " + quoted(dir / "stdin.json") + " < '" + off + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_msp("inspect '" + off + "' --json " + quoted(dir / "file.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json a = test::load_json(dir / "stdin.json"), b = test::load_json(dir / "file.json");
  EXPECT_EQ(a["file"]["path"], "-");
  for (const char* key : {"vertices", "faces", "edges", "genus", "euler_characteristic", "boundary_loops", "defects"})
    EXPECT_EQ(a[key], b[key]) << key;
  // No format: a usage error naming --format, before anything is read.
  r = run_msp("inspect - < '" + off + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r, "msp inspect: error: -: reading a mesh from standard input needs --format")) << r.output;
  // Garbage on stdin: the file error names "-", never the temporary copy.
  test::write_text(dir / "junk.off", "OFF\n100 50 0\n0 0 0\n");
  r = run_msp("flow - --format off -q < " + quoted(dir / "junk.off"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "msp flow: error: -:")) << r.output;
  EXPECT_FALSE(has(r, "msp-stdin-")) << r.output;
  // The algorithm subcommands read stdin too (the flow on the torus through a pipe).
  r = run_msp("flow - --format OBJ -q --json " + quoted(dir / "flow.json") + " < " + torus);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::load_json(dir / "flow.json")["mesh"], "-");
}

TEST(CliCommon, JsonDashIsTheOnlyThingOnStdout) {
  Split r = run_split("flow " + torus + " --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws if anything else is on stdout
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["schema_version"], 1);
  EXPECT_NE(r.err.find("Newton iterations"), std::string::npos) << "the summary goes to stderr: " << r.err;
  // Without --json -, the summary is on stdout as usual.
  r = run_split("flow " + torus);
  EXPECT_NE(r.out.find("Newton iterations"), std::string::npos) << r.out;
  r = run_split("inspect " + torus + " --json -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["genus"], 1);
  EXPECT_FALSE(fs::exists("-")) << "a file named '-' was created";
}

TEST(CliCommon, OutputPathsAreCheckedBeforeAnyWork) {
  test::ScratchDir dir;
  const fs::path json = dir / "r.json";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases{
      {"fit " + torus + " -o /missing/x.step --json " + quoted(json), "/missing/x.step: the folder /missing does not exist"},
      {"fit " + torus + " -o " + quoted(dir / "out.png") + " --json " + quoted(json), "unknown output format '.png'"},
      {"flow " + torus + " -o " + quoted(dir / "m.glb") + " --json " + quoted(json), "unknown output format '.glb' (expected .json)"},
      {"atlas " + torus + " -o " + quoted(dir / "a.png") + " --json " + quoted(json), "(expected .glb, .gltf, .obj)"},
      {"atlas " + torus + " --picture " + quoted(dir / "a.png") + " --json " + quoted(json), "(expected .svg)"},
      {"hyperbolic " + torus + " -o " + quoted(dir / "x.step") + " --json " + quoted(json), "(expected .glb, .gltf)"},
      {"inspect " + torus + " --repair -o " + quoted(dir / "x.xyz") + " --json " + quoted(json), "(expected .obj, .off, .ply, .stl)"},
      {"signature " + torus + " --json " + quoted(dir / "r.txt"), "(expected .json)"},
      {"teichmuller " + torus + " --json " + quoted(dir / "nowhere" / "r.json"), "does not exist"},
      {"flow " + torus + " --json " + quoted(dir.path()), "is a directory"},
      {"flow " + torus + " -o -", "'-' (standard output) is accepted by --json only"},
  };
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_msp(c.args);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(has(r, c.needle)) << c.args << "\n" << r.output;
    EXPECT_LT(seconds, 2.0) << c.args << ": refused only after working";
    EXPECT_FALSE(fs::exists(json)) << c.args;
  }
  if (::geteuid() != 0) {  // root writes anywhere: the unwritable-folder case needs a user
    fs::create_directory(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const auto r = run_msp("flow " + torus + " --json " + quoted(dir / "ro" / "r.json"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(has(r, "is not writable")) << r.output;
    fs::permissions(dir / "ro", fs::perms::owner_all);
  }
}

TEST(CliCommon, UsageErrorsExitTwoWithOnePrefix) {
  test::ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> cases{
      {"fit " + torus + " --scheme loop -o " + quoted(dir / "x.step"), "msp fit: error: "},
      {"fit " + torus + " --grid-fairing", "msp fit: error: --grid-fairing applies to --scheme dms only"},
      {"fit " + torus + " --degree 9", "msp fit: error: --degree: '9' is outside 2..5"},
      {"flow " + torus + " --scheme bogus", "msp flow: error: --scheme: 'bogus' is not a scheme"},
      {"atlas", "msp atlas: error: mesh is required"},
      {"teichmuller - - --format off", "msp teichmuller: error: standard input ('-') can be read once only"},
  };
  for (const auto& [args, prefix] : cases) {
    const auto r = run_msp(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_EQ(r.output.rfind(prefix, 0), 0u) << args << ": the message starts with the prefix\n" << r.output;
    EXPECT_FALSE(has(r, "error: msp ")) << "doubled prefix: " << r.output;
  }
}

TEST(CliCommon, DirectoryAsInputSaysSo) {
  test::ScratchDir dir;
  fs::create_directory(dir / "meshes.obj");
  for (const std::string cmd : {"inspect", "flow", "fit"}) {
    const auto r = run_msp(cmd + " " + quoted(dir / "meshes.obj") + " -q");
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_TRUE(has(r, "meshes.obj: is a directory, not a mesh file")) << r.output;
  }
}

TEST(CliCommon, TyposGetDidYouMean) {
  auto r = run_msp("fti " + torus);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r, "msp: error: unknown command 'fti'; did you mean 'fit'?")) << r.output;
  r = run_msp("inpsect " + torus);
  EXPECT_TRUE(has(r, "did you mean 'inspect'?")) << r.output;
  r = run_msp("frobnicate x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r, "unknown command 'frobnicate'")) << r.output;
  EXPECT_FALSE(has(r, "did you mean")) << "nothing is near: " << r.output;
  r = run_msp("flow " + torus + " --tool 1e-9");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r, "msp flow: error: unknown option --tool; did you mean --tol?")) << r.output;
  r = run_msp("--verison");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r, "msp: error: unknown option --verison; did you mean --version?")) << r.output;
  EXPECT_EQ(run_msp("--version").exit_code, 0);
  r = run_msp("fit " + torus + " --domain-vertice=300");
  EXPECT_TRUE(has(r, "did you mean --domain-vertices?")) << r.output;
}

TEST(CliCommon, BadNumbersGetShortMessages) {
  for (const std::string& args : {"flow " + torus + " --tol abc", "hyperbolic " + torus + " --tol abc",
                                  "signature " + torus + " --tol abc"}) {
    const auto r = run_msp(args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(has(r, "--tol: 'abc' is not a number")) << r.output;
    EXPECT_LT(r.output.size(), 200u) << r.output;
  }
  auto r = run_msp("flow " + torus + " --tol -1");
  EXPECT_TRUE(has(r, "'-1' must be positive")) << r.output;
  r = run_msp("fit " + torus + " --domain-vertices abc");
  EXPECT_TRUE(has(r, "--domain-vertices: 'abc' is not an integer")) << r.output;
  r = run_msp("flow " + torus + " --threads two");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(CliCommon, HelpShowsDefaults) {
  auto r = run_msp("flow --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* d : {"1e-10", "vertex-scaling", "newton", "200", "free"}) EXPECT_TRUE(has(r, d)) << d << "\n" << r.output;
  r = run_msp("fit --help");
  for (const char* d : {"2000", "powell-sabin", "tangent", "0.005", "hermite"}) EXPECT_TRUE(has(r, d)) << d;
  r = run_msp("hyperbolic --help");
  EXPECT_TRUE(has(r, "1e-12")) << r.output;
}

TEST(CliCommon, IgnoredOptionsWarn) {
  test::ScratchDir dir;
  // Checked before the scan is read: a missing scan still shows the warning, and exits 3.
  auto r = run_msp("fit " + quoted(dir / "missing.obj") + " --degree 3");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "msp fit: warning: --degree is ignored: it applies to --scheme dms only")) << r.output;
  r = run_msp("fit " + quoted(dir / "missing.obj") + " --degree 3 --scheme dms");
  EXPECT_FALSE(has(r, "warning")) << r.output;
  r = run_msp("fit " + quoted(dir / "missing.obj") + " --colour-max 0.01");
  EXPECT_TRUE(has(r, "--colour-max is ignored: it applies to a glTF output")) << r.output;
  r = run_msp("fit " + quoted(dir / "missing.obj") + " --degree 3 -q");
  EXPECT_FALSE(has(r, "warning")) << "--quiet silences warnings: " << r.output;
  r = run_msp("flow " + torus + " --boundary fixed");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "msp flow: warning: --boundary is ignored: the surface is closed")) << r.output;
  r = run_msp("flow " + torus + " --boundary free");  // given, but the default: still ignored on a closed surface
  EXPECT_TRUE(has(r, "--boundary is ignored")) << r.output;
  r = run_msp("flow '" + test::data_path("eight.hole.off") + "' --boundary fixed");
  EXPECT_FALSE(has(r, "warning")) << "an open surface uses it: " << r.output;
  r = run_msp("inspect " + torus + " --format off");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "--format is ignored")) << r.output;
  r = run_msp("atlas " + quoted(dir / "missing.obj") + " --tiles 2");
  EXPECT_TRUE(has(r, "--tiles is ignored: there is no --picture")) << r.output;
}

TEST(CliCommon, PolygonsTriangulatedWarn) {
  test::ScratchDir dir;
  // A cube of six quads.
  test::write_text(dir / "cube.obj",
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                   "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  auto r = run_msp("inspect " + quoted(dir / "cube.obj"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "msp inspect: warning: " + (dir / "cube.obj").string() +
                         ": 6 of 6 faces had more than 3 vertices and were fan-triangulated"))
      << r.output;
  r = run_msp("flow " + quoted(dir / "cube.obj"));
  EXPECT_TRUE(has(r, "msp flow: warning:")) << r.output;
  r = run_msp("inspect " + torus);
  EXPECT_FALSE(has(r, "warning")) << r.output;
}

TEST(CliCommon, OneSchemeVocabularyWithAliases) {
  test::ScratchDir dir;
  for (const auto& [given, canonical] : std::vector<std::pair<std::string, std::string>>{
           {"yamabe", "vertex-scaling"}, {"vertex-scaling", "vertex-scaling"}, {"thurston", "circle-packing"},
           {"circle-packing", "circle-packing"}}) {
    const auto r = run_msp("flow " + torus + " -q --scheme " + given + " --json " + quoted(dir / "r.json"));
    ASSERT_EQ(r.exit_code, 0) << given << "\n" << r.output;
    EXPECT_EQ(test::load_json(dir / "r.json")["scheme"], canonical) << given;
  }
  // The hyperbolic subcommands take the same names (a missing mesh: the names parse, exit 3).
  for (const std::string cmd : {"hyperbolic", "teichmuller"})
    for (const std::string name : {"yamabe", "thurston", "vertex-scaling", "circle-packing"}) {
      const auto r = run_msp(cmd + " /nonexistent.off -q --scheme " + name);
      EXPECT_EQ(r.exit_code, 3) << cmd << " " << name << "\n" << r.output;
    }
  EXPECT_EQ(run_msp("hyperbolic /nonexistent.off --scheme inversive").exit_code, 2);
}

TEST(CliCommon, ThreadsAndVerbose) {
  auto r = run_msp("flow " + torus + " --threads 1 -v");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "msp flow: threads: 1 (TBB limit 1)")) << r.output;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  r = run_msp("flow " + torus + " -v");
  EXPECT_TRUE(has(r, "msp flow: threads: " + std::to_string(cores) + " ")) << "default: every core\n" << r.output;
  // --verbose logs the phases with durations and the Newton lines, though stderr is a pipe here.
  EXPECT_TRUE(has(r, "flow iteration   1:")) << r.output;
  EXPECT_TRUE(has(r, "reading ")) << r.output;
  const auto plain = run_msp("flow " + torus);
  EXPECT_LT(plain.output.size(), r.output.size());
  EXPECT_FALSE(has(plain, "threads:")) << plain.output;
  const Split quiet = run_split("flow " + torus + " -v -q --boundary fixed");
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_TRUE(quiet.err.empty()) << "-q wins over -v and silences the warning: " << quiet.err;
  EXPECT_NE(quiet.out.find("Newton iterations"), std::string::npos) << "the summary stays: " << quiet.out;
  EXPECT_EQ(run_msp("flow " + torus + " --threads -2").exit_code, 2);
  // fit hands the setting to its own loops (spline/spline_fit.h threads, formerly fixed at 2).
  test::ScratchDir dir;
  r = run_msp("fit " + torus + " -q --domain-vertices 100 --no-baseline --rounds 1 --threads 3 --json " +
              quoted(dir / "fit.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::load_json(dir / "fit.json")["threads"], 3);
}

TEST(CliCommon, EveryReportHasASchemaVersion) {
  test::ScratchDir dir;
  const std::string eight = "'" + test::data_path("eight.off") + "'";
  for (const std::string& args :
       {"inspect " + torus, "flow " + torus, "atlas " + torus, "signature " + torus, "hyperbolic " + eight,
        "teichmuller " + eight, "fit " + torus + " --domain-vertices 100 --no-baseline --rounds 1"}) {
    const auto r = run_msp(args + " -q --json " + quoted(dir / "r.json"));
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.output;
    const nlohmann::json j = test::load_json(dir / "r.json");
    EXPECT_EQ(j["schema_version"], 1) << args;
    EXPECT_EQ(j["threads"], std::max(1u, std::thread::hardware_concurrency())) << args;
    fs::remove(dir / "r.json");
  }
}

}  // namespace
}  // namespace msp
