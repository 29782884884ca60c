// msp_bench_fit: times the whole scan fit (spline/scan_fit.h, what `msp fit` runs) phase by
// phase on dense scans: a generated noisy torus of revolution (200k vertices by default — the
// scan size of the fit's 60 s target) and the corpus's kitten
// (40k vertices) and skull (50k). The reference measured in the same run is the decimation
// (OpenMesh's quadric decimater, a standard library operation on the same scan): every phase is
// also given as a multiple of it. The accuracy columns are there so that a fast but wrong run
// cannot look good. Prints a markdown table. Not a test: run it by hand.
//
//   msp_bench_fit [--repeat N] [--case SUBSTRING] [--corpus DIR] [--domain-vertices N] [--scheme S] [--grid-fairing]
//                 [--solver automatic|ceres|split]
//
// Every case runs in its own child process (fork), so "peak RSS" is that case's alone.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>
#include <map>
#include <string>
#include <vector>

#include "bench_support.h"
#include "msp/io/read_mesh.h"
#include "msp/spline/scan_fit.h"

namespace {

using msp::bench::median;

struct Case {
  std::string name;
  std::function<msp::TriangleMesh()> build;  // not timed
};

//! Torus of revolution (R = 3, r = 1) sampled n × m, every point moved along the normal by
//! uniform noise of ±noise·r (a scanner's), quads split along alternating diagonals.
msp::TriangleMesh noisy_torus(int n, int m, double noise) {
  msp::TriangleMesh t;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-noise, noise);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double a = 2 * std::numbers::pi * i / n, b = 2 * std::numbers::pi * j / m;
      const double rr = 1.0 + u(rng);
      t.points.emplace_back((3 + rr * std::cos(b)) * std::cos(a), (3 + rr * std::cos(b)) * std::sin(a), rr * std::sin(b));
    }
  auto id = [&](int i, int j) { return ((i % n + n) % n) * m + (j % m + m) % m; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2) {
        t.triangles.push_back({a, b, c});
        t.triangles.push_back({a, c, d});
      } else {
        t.triangles.push_back({a, b, d});
        t.triangles.push_back({b, c, d});
      }
    }
  return t;
}

int run_case(const Case& c, int repeat, int domain_vertices, msp::SplineScheme scheme, bool grid_fairing, msp::FitSolver solver) {
  const msp::TriangleMesh scan = c.build();
  std::vector<double> domain, atlas, space, projection, fit, hole, tess, measure, total, ratio;
  msp::ScanFitResult last;
  for (int r = 0; r < repeat; ++r) {
    msp::ScanFitOptions o;
    o.domain_vertices = domain_vertices;
    o.scheme = scheme;
    o.dms.graded_fairing = !grid_fairing;
    o.fit.solver = solver;
    o.baseline = false;
    msp::ScanFitResult R = msp::fit_scan(scan, o);
    const msp::ScanFitTimings& t = R.timings;
    domain.push_back(t.domain);
    atlas.push_back(t.atlas);
    space.push_back(t.space);
    projection.push_back(t.projection);
    fit.push_back(t.fit);
    hole.push_back(t.hole);
    tess.push_back(t.tessellation);
    measure.push_back(t.measure);
    total.push_back(t.total);
    ratio.push_back(t.total / t.domain);
    last = std::move(R);
  }
  if (!last.spline) {  // the metric failed: fit_scan stopped after the atlas
    std::fprintf(stderr, "%s: %s\n", c.name.c_str(), last.message.c_str());
    return 1;
  }
  std::printf("| %s | %s | %zu | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | **%.2f** | %.1f | %.1e | %.1e | "
              "%.0e | %.0f |\n",
              c.name.c_str(), last.scheme.c_str(), scan.n_vertices(), last.spline->n_control_points(), median(domain), median(atlas),
              median(space), median(projection), median(fit), median(hole), median(tess), median(measure),
              median(total), median(ratio), last.rms_error, last.max_error, last.continuity.max_jacobian_jump,
              msp::bench::peak_rss_mib());
  std::fflush(stdout);
  return last.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3, domain_vertices = 2000;
  std::string filter, dir;
  msp::SplineScheme scheme = msp::SplineScheme::powell_sabin;
  bool grid_fairing = false;
  msp::FitSolver solver = msp::FitSolver::automatic;
  std::string solver_name = "automatic";
  const std::map<std::string, msp::SplineScheme> schemes{
      {"powell-sabin", msp::SplineScheme::powell_sabin}, {"dms", msp::SplineScheme::dms}, {"loop", msp::SplineScheme::loop}};
  const std::map<std::string, msp::FitSolver> solvers{
      {"automatic", msp::FitSolver::automatic}, {"ceres", msp::FitSolver::ceres}, {"split", msp::FitSolver::split}};
  CLI::App app{"msp_bench_fit: the whole scan fit (msp fit) per phase against the decimation of the same scan"};
  app.add_option("--repeat", repeat, "runs per case; times are medians")->check(CLI::Range(1, 1000000000))->capture_default_str();
  app.add_option("--case", filter, "only cases whose name contains this");
  msp::bench::add_corpus_option(app, dir);
  app.add_option("--domain-vertices", domain_vertices, "vertices of the spline domain")->check(CLI::Range(1, 1000000000))->capture_default_str();
  std::string scheme_name = "powell-sabin";
  app.add_option("--scheme", scheme_name, "powell-sabin, dms or loop")->check(CLI::IsMember({"powell-sabin", "dms", "loop"}))->capture_default_str();
  app.add_flag("--grid-fairing", grid_fairing, "DMS: grid fairing");
  app.add_option("--solver", solver_name, "automatic, ceres or split")->check(CLI::IsMember({"automatic", "ceres", "split"}))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  solver = solvers.at(solver_name);
  scheme = schemes.at(scheme_name);
  std::vector<Case> cases;
  cases.push_back({"noisy torus 500x400", [] { return noisy_torus(500, 400, 1e-3); }});
  for (const char* name : {"kitten.nv40k.off", "skull.obj"}) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    if (!msp::bench::mesh_present(name, filter, path)) return 2;
    cases.push_back({name, [path] { return msp::read_mesh(path).mesh; }});
  }
  std::printf("fit_scan with default options but no baseline%s, solver %s, domain %d vertices; times in s, median of %d; ×decim = "
              "total / decimation in the same run (median); rms / max relative to the bounding-box diagonal; C1 = max "
              "relative Jacobian jump across domain edges; RSS = peak of the case's process.\n\n",
              grid_fairing ? " (DMS: grid fairing)" : "", solver_name.c_str(), domain_vertices, repeat);
  std::printf("| case | scheme | scan vertices | control points | decimate | flow+atlas | space | project | fit | hole | "
              "tessellate | measure | total | ×decim | rms | max | C1 | peak RSS MiB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  return msp::bench::run_cases_in_processes(cases, filter, [&](const Case& c) { return run_case(c, repeat, domain_vertices, scheme, grid_fairing, solver); });
}
