// msp_bench_cad_export: STEP and IGES export (io/step_writer.h) of closed B-spline shells of
// growing size: the time to build the shell from the patches' topology (vertices by a spatial
// hash, shared edges made once, no sewing), to write the file, and (up to --read-max faces) to
// read it back with OpenCASCADE and check it (BRepCheck_Analyzer, free edges). The patches tile
// a torus (radii 3 and 1): an n × 2n grid of biquadratic Bézier patches whose control points are
// the torus's points on a (2n) × (4n) periodic grid, shared by neighbouring patches exactly, as
// msp's spline patches share their edges; the spline export differs only in its patch shapes
// (collapsed rows, inner knots). Seconds per 10k faces constant down the table = linear.
//
//   msp_bench_cad_export [--sizes 8,16,32,64] [--repeat 3] [--read-max 2048]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_support.h"
#include "msp/io/step_writer.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

//! n × 2n biquadratic patches on a torus; patch (i, j) uses grid points 2i..2i+2, 2j..2j+2.
std::vector<msp::StepPatch> torus_patches(int n) {
  const int nu = 2 * n, nv = 4 * n;
  auto point = [&](int a, int b) {
    const double u = 2 * M_PI * (a % nu) / nu, v = 2 * M_PI * (b % nv) / nv;
    return msp::Vec3((3 + std::cos(u)) * std::cos(v), (3 + std::cos(u)) * std::sin(v), std::sin(u));
  };
  std::vector<msp::StepPatch> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      msp::StepPatch p{2, 2, {}};
      for (int a = 0; a <= 2; ++a)
        for (int b = 0; b <= 2; ++b) p.points.push_back(point(2 * i + a, 2 * j + b));
      out.push_back(p);
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"STEP/IGES export time against the number of faces"};
  std::vector<int> sizes = {8, 16, 32, 64};
  int repeat = 3, read_max = 2048;
  std::string dir = (std::filesystem::temp_directory_path() / "msp_bench_cad_export").string();
  app.add_option("--sizes", sizes, "n: n × 2n faces per model")->delimiter(',')->capture_default_str();
  app.add_option("--repeat", repeat, "repetitions (medians)")->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--read-max", read_max, "read back and check models up to this many faces")->capture_default_str();
  app.add_option("--dir", dir, "scratch folder for the files")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (!msp::step_support_available()) {
    std::fprintf(stderr, "msp was built without OpenCASCADE\n");
    return 2;
  }
  std::filesystem::create_directories(dir);
  std::printf("| faces | edges | vertices | solid | shell s | STEP transfer s | STEP total s | STEP s / 10k faces | STEP MB | "
              "IGES total s | IGES s / 10k faces | STEP read s | read s / 10k faces | valid | free edges |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : sizes) {
    const std::vector<msp::StepPatch> patches = torus_patches(n);
    const std::filesystem::path step = std::filesystem::path(dir) / "torus.step", iges = std::filesystem::path(dir) / "torus.igs";
    std::vector<double> shell, write, transfer, iges_write, read;
    msp::StepWriteReport w;
    msp::CadShapeAnalysis a;
    for (int r = 0; r < repeat; ++r) {
      w = msp::write_step(step, patches);
      shell.push_back(w.build_seconds);
      write.push_back(w.build_seconds + w.write_seconds);
      transfer.push_back(w.transfer_seconds);
      const auto t = Clock::now();
      msp::write_iges(iges, patches);
      iges_write.push_back(since(t));
      if (static_cast<int>(patches.size()) <= read_max) {
        const msp::StepModel m = msp::read_step_surfaces(step);
        read.push_back(m.read_seconds);
        if (r == 0) a = m.analyse();
      }
    }
    const double per = 1e4 / static_cast<double>(w.faces);
    const bool was_read = !read.empty();
    char read_cells[128] = "— | — | — | —";
    if (was_read)
      std::snprintf(read_cells, sizeof read_cells, "%.2f | %.2f | %s | %d", msp::bench::median(read),
                    msp::bench::median(read) * per, a.valid ? "yes" : "no", a.free_edges);
    std::printf("| %d | %d | %d | %s | %.3f | %.2f | %.2f | %.2f | %.1f | %.2f | %.2f | %s |\n", w.faces, w.edges, w.vertices,
                w.solid ? "yes" : "no", msp::bench::median(shell), msp::bench::median(transfer), msp::bench::median(write),
                msp::bench::median(write) * per, static_cast<double>(w.bytes) / 1e6, msp::bench::median(iges_write),
                msp::bench::median(iges_write) * per, read_cells);
    std::fflush(stdout);
  }
  return 0;
}
