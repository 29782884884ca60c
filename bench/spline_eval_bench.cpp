// msp_bench_spline_eval: the cost of one basis row (SplineSpace::basis: values and first
// derivatives of every basis function not vanishing at a point) and of one surface point
// (SplineSpace::evaluate) for every scheme behind spline/spline_space.h, on the repository's
// test meshes (data/eight.off, genus 2; data/torus.obj, genus 1): Powell–Sabin (the
// reference), DMS triangular B-splines of degree 2..5, and the Loop limit surface. The DMS and
// Powell–Sabin spaces share the flat atlas's triangulation, so they are evaluated at the same
// random (face, barycentric) points of the domain; Loop lives on the mesh's own faces and gets
// its own points. The DMS cost per point is required to be within 10× Powell–Sabin's: the
// ×PS column (median over the repetitions of the ratio measured in the same repetition, the
// schemes interleaved) is the machine-independent number. Not a test: run it by hand.
//
//   msp_bench_spline_eval [--points N] [--repeat N] [--mesh SUBSTRING] [--data-dir DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "msp/atlas/flat/flat_atlas.h"
#include "bench_support.h"
#include "msp/io/read_mesh.h"
#include "msp/spline/dms_space.h"
#include "msp/spline/loop_space.h"
#include "msp/spline/powell_sabin.h"

namespace {

using msp::bench::median;
using Clock = std::chrono::steady_clock;
using Point = std::pair<int, Eigen::Vector3d>;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<Point> random_points(const msp::SplineSpace& s, int count, unsigned seed) {
  std::vector<int> faces;
  for (int f = 0; f < s.n_faces(); ++f)
    if (s.in_domain(f)) faces.push_back(f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point> p;
  p.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    p.emplace_back(faces[rng() % faces.size()], Eigen::Vector3d(1 - a - b, a, b));
  }
  return p;
}

struct Scheme {
  std::string name;
  int degree = 0;
  std::unique_ptr<msp::SplineSpace> space;
  double construction = 0;
  const std::vector<Point>* points = nullptr;
  std::vector<msp::Vec3> control;
  std::vector<double> basis_ns, evaluate_ns, ratio, evaluate_ratio;
  double row_size = 0, sink = 0;
};

//! basis() over points [begin, end) of the scheme: seconds; counts the row entries.
double time_basis(Scheme& s, std::size_t begin, std::size_t end, std::size_t& entries) {
  msp::BasisRow row;
  double sink = 0;
  const auto t = Clock::now();
  for (std::size_t i = begin; i < end; ++i) {
    const auto& [f, b] = (*s.points)[i];
    s.space->basis(f, b, row);
    entries += row.size();
    sink += row.value.empty() ? 0.0 : row.value[0];
  }
  const double seconds = seconds_since(t);
  s.sink += sink;
  return seconds;
}

//! evaluate() (position, derivatives, normal) over points [begin, end): seconds.
double time_evaluate(Scheme& s, std::size_t begin, std::size_t end) {
  double sink = 0;
  const auto t = Clock::now();
  for (std::size_t i = begin; i < end; ++i) {
    const auto& [f, b] = (*s.points)[i];
    sink += s.space->evaluate(s.control, f, b).position.x();
  }
  const double seconds = seconds_since(t);
  s.sink += sink;
  return seconds;
}

int run_mesh(const std::string& path, int n_points, int repeat) {
  const msp::TriangleMesh mesh = msp::read_mesh(path).mesh;
  auto t = Clock::now();
  const msp::FlatAtlasResult atlas = msp::compute_flat_atlas(mesh);
  const double atlas_seconds = seconds_since(t);
  if (!atlas.ok) {
    std::printf("| %s | flat atlas failed: %s |\n", path.c_str(), atlas.message.c_str());
    return 1;
  }
  const msp::IntrinsicTriangulation& tri = atlas.metric.flow.triangulation;
  std::vector<Scheme> schemes;
  {
    Scheme s;
    s.name = "powell-sabin";
    s.degree = 2;
    t = Clock::now();
    s.space = std::make_unique<msp::PowellSabinSpace>(tri, atlas.atlas);
    s.construction = seconds_since(t);
    schemes.push_back(std::move(s));
  }
  for (int n = 2; n <= 5; ++n) {
    Scheme s;
    s.name = "dms";
    s.degree = n;
    msp::DmsOptions o;
    o.degree = n;
    t = Clock::now();
    s.space = std::make_unique<msp::DmsSpace>(tri, atlas.atlas, o);
    s.construction = seconds_since(t);
    schemes.push_back(std::move(s));
  }
  {
    Scheme s;
    s.name = "loop";
    s.degree = 4;
    t = Clock::now();
    s.space = std::make_unique<msp::LoopSpace>(mesh);
    s.construction = seconds_since(t);
    schemes.push_back(std::move(s));
  }
  const std::vector<Point> atlas_points = random_points(*schemes[0].space, n_points, 1);
  const std::vector<Point> loop_points = random_points(*schemes.back().space, n_points, 2);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (Scheme& s : schemes) {
    s.points = s.name == "loop" ? &loop_points : &atlas_points;
    s.control.resize(static_cast<std::size_t>(s.space->n_control_points()));
    for (msp::Vec3& c : s.control) c = msp::Vec3(g(rng), g(rng), g(rng));
  }
  // Interleaved in blocks of kBlock points (every scheme on a block, then the next block), so
  // that a ratio compares the same stretches of machine time even on a loaded machine.
  constexpr std::size_t kBlock = 25000;
  const std::size_t total = static_cast<std::size_t>(n_points);
  for (int r = 0; r < repeat; ++r) {
    std::vector<double> basis_s(schemes.size(), 0.0), evaluate_s(schemes.size(), 0.0);
    std::vector<std::size_t> entries(schemes.size(), 0);
    for (std::size_t begin = 0; begin < total; begin += kBlock) {
      const std::size_t end = std::min(total, begin + kBlock);
      for (std::size_t i = 0; i < schemes.size(); ++i) {
        basis_s[i] += time_basis(schemes[i], begin, end, entries[i]);
        evaluate_s[i] += time_evaluate(schemes[i], begin, end);
      }
    }
    for (std::size_t i = 0; i < schemes.size(); ++i) {
      Scheme& s = schemes[i];
      s.row_size = static_cast<double>(entries[i]) / static_cast<double>(total);
      s.basis_ns.push_back(1e9 * basis_s[i] / static_cast<double>(total));
      s.evaluate_ns.push_back(1e9 * evaluate_s[i] / static_cast<double>(total));
      s.ratio.push_back(basis_s[i] / basis_s[0]);
      s.evaluate_ratio.push_back(evaluate_s[i] / evaluate_s[0]);
    }
  }
  const std::string name = std::filesystem::path(path).filename().string();
  for (const Scheme& s : schemes)
    std::printf("| %s (%d faces) | %s | %d | %.1f | %.0f | **%.2f** | %.0f | %.2f | %.3f | %g |\n", name.c_str(),
                s.space->n_faces(), s.name.c_str(), s.degree, s.row_size, median(s.basis_ns), median(s.ratio),
                median(s.evaluate_ns), median(s.evaluate_ratio), s.construction, s.sink == 0 ? 0.0 : 1.0);
  std::printf("| %s | (flat atlas %.3f s) |\n", name.c_str(), atlas_seconds);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int n_points = 200000, repeat = 5;
  std::string filter, dir = MSP_BENCH_DATA_DIR;
  CLI::App app{"msp_bench_spline_eval: the cost of a basis row and of a surface point per spline scheme"};
  app.add_option("--points", n_points, "random domain points per repetition")->check(CLI::Range(1, 1000000000))->capture_default_str();
  app.add_option("--repeat", repeat, "repetitions; times are medians")->check(CLI::Range(1, 1000000000))->capture_default_str();
  app.add_option("--mesh", filter, "only meshes whose path contains this");
  app.add_option("--data-dir", dir, "the folder of eight.off and torus.obj")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  struct Case {
    std::string name;
  };
  std::vector<Case> cases;
  for (const char* name : {"eight.off", "torus.obj"}) {
    const std::filesystem::path path = std::filesystem::path(dir) / name;
    if (!msp::bench::mesh_present(path.string(), filter, path)) return 2;
    cases.push_back({path.string()});
  }
  std::printf("SplineSpace::basis (values + first derivatives of the non-vanishing basis functions) and ::evaluate "
              "(position, derivatives, normal) at %d random points of the domain faces, ns per point, median of %d "
              "repetitions (the schemes interleaved in blocks of 25000 points); ×PS = the ratio to Powell–Sabin measured in the same repetition (median): "
              "the machine-independent number (required: DMS within 10×). Loop on the mesh's own faces (its own "
              "points). Construction in s. Every mesh runs in its own child process.\n\n",
              n_points, repeat);
  std::printf("| mesh | scheme | degree | functions per point | basis ns/point | basis ×PS | evaluate ns/point | "
              "evaluate ×PS | construction s | checksum≠0 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  return msp::bench::run_cases_in_processes(cases, filter, [&](const Case& c) { return run_mesh(c.name, n_points, repeat); });
}
