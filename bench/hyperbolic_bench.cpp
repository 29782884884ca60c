// msp_bench_hyperbolic: times the hyperbolic pipeline (atlas/hyperbolic/hyperbolic_atlas.h: the Ricci flow
// of atlas/hyperbolic/hyperbolic_metric.h with the shared Newton driver, cut, layout, Fuchsian group, Klein
// charts) phase by phase, both schemes, to max|K| < 1e-12 with K̄ ≡ 0, on a generated ~100k-face genus-2 plate (the hyperbolic atlas's benchmark size) and the shared
// skull.obj (100k faces, genus 2) and botijo.off (82k faces, genus 5) of the corpus. The
// reference is one CHOLMOD supernodal analyse + factorize + solve of the same Hessian (∂K/∂u at
// the start, the flow's pattern), measured in the same process. The accuracy columns (iterations,
// max error, area error against −2πχ) are there so that a fast but wrong result cannot look good.
// Prints a markdown table. Not a test: run it by hand.
//
//   msp_bench_hyperbolic [--repeat N] [--case SUBSTRING] [--corpus DIR] [--verbose] [--spectrum]
//
// Every case (mesh × scheme) runs in its own child process (fork), so that "peak RSS" (getrusage
// ru_maxrss of the child) is the peak of that case alone: mesh, flow and reference together.
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/atlas/hyperbolic/hyperbolic_metric.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "atlas_test_meshes.h"
#include "bench_support.h"
#include "cholmod_reference.h"
#include "msp/io/read_mesh.h"
#include "msp/core/stopwatch.h"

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

using msp::Clock;
using msp::seconds_since;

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
  return msp::bench::cholmod_reference_seconds(L, false);
}

// Runs one case `repeat` times and prints its table row; called in a child process. The whole
// pipeline of compute_hyperbolic_atlas (without the length spectrum): flow, cut graph, layout,
// Fuchsian group (side pairings, developed loop holonomies, canonical generators), Klein charts
// and their verification.
int run_case(const Case& c, int repeat, bool verbose) {
  msp::IntrinsicTriangulation T;
  try {
    T = c.build();
  } catch (const std::exception& e) {
    std::printf("| %s | %s | skipped: %s |\n", c.mesh.c_str(), to_string(c.scheme), e.what());
    return 0;
  }
  msp::HyperbolicAtlasOptions opt;
  opt.scheme = c.scheme;
  opt.compute_spectrum = false;
  const double area = -2.0 * std::numbers::pi * T.euler_characteristic();
  std::vector<double> evaluate, factorize, metric, cut, layout, group, required, atlas, total, reference;
  msp::HyperbolicAtlasResult last;
  for (int r = 0; r < repeat; ++r) {
    reference.push_back(
        reference_seconds(T, msp::make_hyperbolic_metric(T, c.scheme, msp::uniformization_length_scale(T))));
    msp::HyperbolicAtlasResult R = msp::compute_hyperbolic_atlas(T, opt);
    const msp::HyperbolicFlowTimings& f = R.flow.timings;
    const msp::HyperbolicAtlasTimings& t = R.timings;
    evaluate.push_back(f.evaluate);
    factorize.push_back(f.analyse + f.factorize + f.solve);
    metric.push_back(t.metric);
    cut.push_back(t.cut);
    layout.push_back(t.layout);
    group.push_back(t.group);
    required.push_back(t.metric + t.cut + t.layout + t.group);
    atlas.push_back(t.charts + t.verify);
    total.push_back(t.total);
    if (verbose) {
      std::fprintf(stderr, "%s, %s, run %d: %s; %s\n  errors:", c.name.c_str(), to_string(c.scheme), r + 1,
                   R.flow.brief_report().c_str(), R.ok ? "ok" : R.message.c_str());
      for (double e : R.flow.error_history) std::fprintf(stderr, " %.2e", e);
      std::fprintf(stderr, "\n  reference %.3f s\n", reference.back());
    }
    last = std::move(R);
  }
  const double req = median(required), ref = median(reference);
  std::printf("| %s | %s | %d | %s | %d | %.1e | %.1e | %.2e | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | **%.3f** | %.3f "
              "| %.3f | %.3f | %.1f | %.0f |\n",
              c.mesh.c_str(), to_string(c.scheme), T.n_faces(), last.ok ? "yes" : "no", last.flow.iterations,
              last.flow.max_curvature_error, std::abs(last.flow.hyperbolic_area - area) / area,
              last.group.relation_residual, median(evaluate), median(factorize), median(metric), median(cut),
              median(layout), median(group), req, median(atlas), median(total), ref, req / ref, peak_rss_mib());
  if (!last.ok) std::fprintf(stderr, "%s: %s\n", c.name.c_str(), last.message.c_str());
  std::fflush(stdout);
  return last.flow.ok ? 0 : 1;
}

// --spectrum: the length spectrum of the case's side pairings (compute_hyperbolic_atlas with
// compute_spectrum), once per repetition; the Dirichlet domain and the enumeration timed apart.
int run_spectrum_case(const Case& c, int repeat) {
  const msp::IntrinsicTriangulation T = c.build();
  msp::HyperbolicAtlasOptions opt;
  opt.scheme = c.scheme;
  std::vector<double> domain, enumeration;
  msp::HyperbolicAtlasResult last;
  for (int r = 0; r < repeat; ++r) {
    msp::HyperbolicAtlasResult R = msp::compute_hyperbolic_atlas(T, opt);
    domain.push_back(R.spectrum.seconds_domain);
    enumeration.push_back(R.spectrum.seconds_enumeration);
    last = std::move(R);
  }
  const msp::LengthSpectrum& s = last.spectrum;
  std::printf("| %s | %s | %d | %d | %s | %.3f | %.3f | %zu | %d | %.2f | %.3f | %.6f x%d | %.6f |\n", c.mesh.c_str(),
              to_string(c.scheme), T.n_faces(), s.genus, s.ok ? "yes" : "no", median(domain),
              median(enumeration), s.tiles, s.domain_sides, s.domain_radius, s.certified_bound, s.systole,
              s.systole_multiplicity, s.lengths.empty() ? 0.0 : s.lengths.back());
  if (!last.spectrum_ok) {
    std::fprintf(stderr, "%s: no spectrum: %s\n", c.name.c_str(),
                 last.teichmuller_message.empty() ? last.message.c_str() : last.teichmuller_message.c_str());
  } else if (!s.ok) {
    std::fprintf(stderr, "%s: %s\n", c.name.c_str(), s.message.c_str());
  }
  std::fflush(stdout);
  return last.spectrum_ok && s.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  bool verbose = false, spectrum = false;
  std::string filter, meshes;
  CLI::App app{"msp_bench_hyperbolic: the hyperbolic atlas (both schemes) per phase against one CHOLMOD solve"};
  app.add_option("--repeat", repeat, "runs per case; times are medians")->check(CLI::Range(1, 1000000000))->capture_default_str();
  app.add_option("--case", filter, "only cases whose name contains this (e.g. skull, or vertex scaling)");
  msp::bench::add_corpus_option(app, meshes);
  app.add_flag("--verbose", verbose, "error history per run on stderr");
  app.add_flag("--spectrum", spectrum, "instead: the length spectrum of each case's side pairings");
  CLI11_PARSE(app, argc, argv);
  using msp::IntrinsicTriangulation;
  std::vector<Case> cases;
  for (msp::HyperbolicScheme s : {msp::HyperbolicScheme::circle_packing, msp::HyperbolicScheme::vertex_scaling}) {
    const std::string suffix = std::string(", ") + to_string(s);
    // Genus-2 voxel plate (5x3 voxels, two holes), unit squares split 32 x 32: 102400 faces.
    cases.push_back({"genus-2 plate" + suffix, "genus-2 plate", s, [] {
                       return IntrinsicTriangulation::from_mesh(msp::test::voxel_plate(5, 3, {{1, 1}, {3, 1}}, 32));
                     }});
    for (const char* file : {"skull.obj", "botijo.off"}) {
      const std::filesystem::path f = std::filesystem::path(meshes) / file;
      if (!msp::bench::mesh_present(std::string(file) + suffix, filter, f)) return 2;
      cases.push_back({std::string(file) + suffix, file, s,
                       [f] { return IntrinsicTriangulation::from_mesh(msp::read_mesh(f.string()).mesh); }});
    }
  }
  if (spectrum) {
    std::printf("length_spectrum of the side pairings of compute_hyperbolic_atlas; times in s, median of %d; domain "
                "= the Dirichlet domain, enumeration = the closed geodesics up to the certified bound; tiles, "
                "sides and radius of the last round's domain; last = the longest of the descriptor's lengths.\n\n",
                repeat);
    std::printf("| case | scheme | faces | genus | complete | domain | enumeration | tiles | sides | radius | certified "
                "bound | systole | last |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::fflush(stdout);
    return msp::bench::run_cases_in_processes(cases, filter, [&](const Case& c) { return run_spectrum_case(c, repeat); });
  }
  std::printf("compute_hyperbolic_atlas without the length spectrum: hyperbolic Ricci flow, K-bar = 0, to max|K| < "
              "1e-12 (Newton, CHOLMOD, the shared driver), cut graph, Poincare-disk layout, Fuchsian group, Klein "
              "charts + verification; times in s, median of %d; ok = the whole result verified; area error = |A - "
              "(-2 pi chi)| / (-2 pi chi); relation = the group's vertex-cycle residual in SL(2,R); evaluate / "
              "linear = the flow's curvature evaluations and CHOLMOD analyse+factorize+solve; metric+layout+group "
              "= the hyperbolic atlas's benchmark (metric, cut, layout, group); reference = one CHOLMOD analyse+factorize+solve "
              "of dK/du at the start; RSS = peak of the case's process.\n\n",
              repeat);
  std::printf("| case | scheme | faces | ok | iters | max err | area err | relation | evaluate | linear | metric | cut | "
              "layout | group | metric+layout+group | charts+verify | total | reference | (m+l+g)/ref | peak RSS MiB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  return msp::bench::run_cases_in_processes(cases, filter, [&](const Case& c) { return run_case(c, repeat, verbose); });
}
