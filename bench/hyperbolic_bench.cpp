// msp_bench_hyperbolic: times the hyperbolic Ricci flow (atlas/hyperbolic_metric.h, the shared
// Newton driver of atlas/curvature_newton.h) phase by phase, both schemes, to max|K| < 1e-12 with
// K̄ ≡ 0, on a generated ~100k-face genus-2 plate (issue 5's benchmark size) and the shared
// skull.obj (100k faces, genus 2) and botijo.off (82k faces, genus 5) when present. The
// reference is one CHOLMOD supernodal analyse + factorize + solve of the same Hessian (∂K/∂u at
// the start, the flow's pattern), measured in the same process. The accuracy columns (iterations,
// max error, area error against −2πχ) are there so that a fast but wrong result cannot look good.
// Prints a markdown table. Not a test: run it by hand.
//
//   msp_bench_hyperbolic [--repeat N] [--case SUBSTRING] [--meshes DIR]
//
// Every case (mesh × scheme) runs in its own child process (fork), so that "peak RSS" (getrusage
// ru_maxrss of the child) is the peak of that case alone: mesh, flow and reference together.
#include "atlas/hyperbolic_metric.h"
#include "atlas/intrinsic_triangulation.h"
#include "atlas_test_meshes.h"
#include "bench_support.h"
#include "io/read_mesh.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

namespace {

using msp::bench::median;
using msp::bench::peak_rss_mib;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Case {
  std::string name;  // mesh, scheme: what --case matches
  std::string mesh;
  msp::HyperbolicScheme scheme;
  std::function<msp::IntrinsicTriangulation()> build;  // not timed
};

// The reference: CHOLMOD (supernodal LLT, the flow's solver) on ∂K/∂u at the start point, lower
// triangle: analyse + factorize + solve, seconds. Assembly is not included.
double reference_seconds(const msp::IntrinsicTriangulation& T, const msp::HyperbolicMetric& m) {
  const Eigen::SparseMatrix<double> H = msp::hyperbolic_curvature_jacobian(T, m, m.u0);
  Eigen::SparseMatrix<double> L = H.triangularView<Eigen::Lower>();
  L.makeCompressed();
  Eigen::VectorXd b(L.rows());
  for (int v = 0; v < L.rows(); ++v) b[v] = (v % 7) - 3.0;
  const auto t0 = Clock::now();
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver;
  solver.analyzePattern(L);
  solver.factorize(L);
  const Eigen::VectorXd x = solver.solve(b);
  const double s = seconds_since(t0);
  if (solver.info() != Eigen::Success || !x.allFinite()) std::fprintf(stderr, "reference: CHOLMOD failed\n");
  return s;
}

// Runs one case `repeat` times and prints its table row; called in a child process.
int run_case(const Case& c, int repeat, bool verbose) {
  msp::IntrinsicTriangulation T;
  try {
    T = c.build();
  } catch (const std::exception& e) {
    std::printf("| %s | %s | skipped: %s |\n", c.mesh.c_str(), to_string(c.scheme), e.what());
    return 0;
  }
  const std::vector<double> target(T.n_vertices(), 0.0);
  msp::HyperbolicFlowOptions opt;
  opt.tolerance = 1e-12;  // as the tests: the area then meets 1e-8 relative
  const double area = -2.0 * std::numbers::pi * T.euler_characteristic();
  std::vector<double> setup, evaluate, assemble, analyse, factorize, solve, total, reference;
  msp::HyperbolicFlowResult last;
  for (int r = 0; r < repeat; ++r) {
    const msp::HyperbolicMetric m = msp::make_hyperbolic_metric(T, c.scheme, msp::uniformization_length_scale(T));
    reference.push_back(reference_seconds(T, m));
    msp::HyperbolicFlowResult R = msp::hyperbolic_flow(T, m, target, opt);
    const msp::HyperbolicFlowTimings& t = R.timings;
    setup.push_back(t.setup);
    evaluate.push_back(t.evaluate);
    assemble.push_back(t.assemble);
    analyse.push_back(t.analyse);
    factorize.push_back(t.factorize);
    solve.push_back(t.solve);
    total.push_back(t.total);
    if (verbose) {
      std::fprintf(stderr, "%s, %s, run %d: %s\n  errors:", c.name.c_str(), to_string(c.scheme), r + 1,
                   R.brief_report().c_str());
      for (double e : R.error_history) std::fprintf(stderr, " %.2e", e);
      std::fprintf(stderr, "\n  reference %.3f s\n", reference.back());
    }
    last = std::move(R);
  }
  const double tot = median(total), ref = median(reference);
  std::printf("| %s | %s | %d | %s | %d | %.1e | %.1e | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f | %.0f |\n",
              c.mesh.c_str(), to_string(c.scheme), T.n_faces(), last.converged ? "yes" : to_string(last.stop).c_str(),
              last.iterations, last.max_curvature_error, std::abs(last.hyperbolic_area - area) / area, median(evaluate),
              median(assemble), median(analyse), median(factorize), median(solve), tot, ref, tot / ref,
              peak_rss_mib());
  std::fflush(stdout);
  return last.converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  bool verbose = false;
  std::string filter, meshes = MSP_BENCH_MESH_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--verbose") {
      verbose = true;
    } else if (a == "--case" && i + 1 < argc) {
      filter = argv[++i];
    } else if (a == "--meshes" && i + 1 < argc) {
      meshes = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: %s [--repeat N] [--case SUBSTRING] [--meshes DIR] [--verbose]\n"
                   "  --repeat N   runs per case (default 3); times are medians\n"
                   "  --case S     only cases whose name contains S (e.g. skull, or vertex scaling)\n"
                   "  --meshes D   the shared meshes (default %s)\n"
                   "  --verbose    error history per run on stderr\n",
                   argv[0], MSP_BENCH_MESH_DIR);
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  using msp::IntrinsicTriangulation;
  std::vector<Case> cases;
  std::vector<std::string> missing;
  for (msp::HyperbolicScheme s : {msp::HyperbolicScheme::circle_packing, msp::HyperbolicScheme::vertex_scaling}) {
    const std::string suffix = std::string(", ") + to_string(s);
    // Genus-2 voxel plate (5x3 voxels, two holes), unit squares split 32 x 32: 102400 faces.
    cases.push_back({"genus-2 plate" + suffix, "genus-2 plate", s, [] {
                       return IntrinsicTriangulation::from_mesh(msp::test::voxel_plate(5, 3, {{1, 1}, {3, 1}}, 32));
                     }});
    for (const char* file : {"skull.obj", "botijo.off"}) {
      const std::filesystem::path f = std::filesystem::path(meshes) / file;
      if (!std::filesystem::exists(f)) {
        if (s == msp::HyperbolicScheme::circle_packing) missing.push_back(f.string());
        continue;
      }
      cases.push_back({std::string(file) + suffix, file, s,
                       [f] { return IntrinsicTriangulation::from_mesh(msp::read_mesh(f.string()).mesh); }});
    }
  }
  std::printf("Hyperbolic Ricci flow, K-bar = 0, to max|K| < 1e-12 (Newton, CHOLMOD, the shared driver); times in s, "
              "median of %d; area error = |A - (-2 pi chi)| / (-2 pi chi) with A from the final lengths (L'Huilier); "
              "reference = one CHOLMOD analyse+factorize+solve of dK/du at the start; RSS = peak of the case's "
              "process.\n\n",
              repeat);
  for (const std::string& m : missing) std::printf("(%s not found: its rows are skipped)\n\n", m.c_str());
  std::printf("| case | scheme | faces | converged | iters | max err | area err | evaluate | assemble | analyse | "
              "factorize | solve | total | reference | total/ref | peak RSS MiB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  return msp::bench::run_cases_in_processes(cases, filter, [&](const Case& c) { return run_case(c, repeat, verbose); });
}
