// msp_bench_flow: times the vertex-scaling Ricci flow (atlas/metric/vertex_scaling_flow.h) phase by phase on
// generated meshes and the corpus's skull.obj (not with --quick) and compares the total with one
// CHOLMOD analyse + factorise + solve of the same mesh's cotan Laplacian, measured in the same
// process. Prints a markdown table. Not a test: run it by hand.
//
//   msp_bench_flow [--repeat N] [--quick] [--case SUBSTRING] [--verbose] [--corpus DIR] [--skull PATH] [--orderings]
//
// Every case runs in its own child process (fork), so that "peak RSS" (getrusage ru_maxrss of
// the child) is the peak of that case alone: mesh generation, flow and reference together.
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/atlas/metric/vertex_scaling_flow.h"
#include "msp/atlas/metric/vertex_scaling_energy.h"
#include "atlas_test_meshes.h"
#include "bench_support.h"
#include "cholmod_reference.h"
#include "msp/io/read_mesh.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>


#include <algorithm>
#include <chrono>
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
  std::string name;
  // Builds the triangulation and the target curvatures (not timed).
  std::function<void(msp::IntrinsicTriangulation&, std::vector<double>&)> build;
};

// The vertex of highest valence (ties: the lowest index), O(n_halfedges).
int highest_valence_vertex(const msp::IntrinsicTriangulation& T) {
  std::vector<int> valence(T.n_vertices(), 0);
  for (int h = 0; h < T.n_halfedges(); ++h) ++valence[T.tail(h)];
  for (int h = 0; h < T.n_halfedges(); ++h) {
    if (T.twin(h) < 0) ++valence[T.head(h)];  // boundary: the incoming side counts too
  }
  return static_cast<int>(std::max_element(valence.begin(), valence.end()) - valence.begin());
}

// Closed surface with all of 2πχ at the highest-valence vertex, 0 elsewhere.
void one_cone(const msp::IntrinsicTriangulation& T, std::vector<double>& target) {
  target.assign(T.n_vertices(), 0.0);
  target[highest_valence_vertex(T)] = 2.0 * std::numbers::pi * T.euler_characteristic();
}

// The reference: CHOLMOD (supernodal LLT, the flow's solver) on the cotan Laplacian of the
// intrinsic Delaunay triangulation of the input (cotan weights ≥ 0 there) plus 1e-8·I:
// analyse + factorise + solve, seconds. Assembly is not included.
double reference_seconds(const msp::IntrinsicTriangulation& input) {
  msp::IntrinsicTriangulation T = input;
  T.flip_to_delaunay(msp::FlipKind::ptolemy);
  Eigen::SparseMatrix<double> H = msp::vertex_scaling_hessian(T);
  Eigen::SparseMatrix<double> L = H.triangularView<Eigen::Lower>();
  for (int v = 0; v < L.rows(); ++v) L.coeffRef(v, v) += 1e-8;
  L.makeCompressed();
  return msp::bench::cholmod_reference_seconds(L, true);
}

// --orderings: analyse / factorise times and fill of the reference matrix per CHOLMOD ordering.
void compare_orderings(const std::string& name, const msp::IntrinsicTriangulation& input) {
  msp::IntrinsicTriangulation T = input;
  T.flip_to_delaunay(msp::FlipKind::ptolemy);
  Eigen::SparseMatrix<double> H = msp::vertex_scaling_hessian(T);
  Eigen::SparseMatrix<double> L = H.triangularView<Eigen::Lower>();
  for (int v = 0; v < L.rows(); ++v) L.coeffRef(v, v) += 1e-8;
  L.makeCompressed();
  const struct {
    const char* label;
    int ordering;  // -1: CHOLMOD's default strategy (nmethods = 0)
  } orderings[] = {{"default", -1}, {"AMD", CHOLMOD_AMD}, {"METIS", CHOLMOD_METIS}, {"NESDIS", CHOLMOD_NESDIS}};
  for (const auto& o : orderings) {
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver;
    if (o.ordering >= 0) {
      solver.cholmod().nmethods = 1;
      solver.cholmod().method[0].ordering = o.ordering;
    }
    auto t0 = Clock::now();
    solver.analyzePattern(L);
    const double ta = seconds_since(t0);
    t0 = Clock::now();
    solver.factorize(L);
    const double tf = seconds_since(t0);
    std::printf("| %s | %s | %.3f | %.3f | %.2e | %.2e |\n", name.c_str(), o.label, ta, tf,
                solver.cholmod().lnz, solver.cholmod().fl);
  }
  std::fflush(stdout);
}

// Runs one case `repeat` times and prints its table row; called in a child process.
int run_case(const Case& c, int repeat, bool verbose) {
  msp::IntrinsicTriangulation T;
  std::vector<double> target;
  try {
    c.build(T, target);
  } catch (const std::exception& e) {
    std::printf("| %s | skipped: %s |\n", c.name.c_str(), e.what());
    return 0;
  }
  std::vector<double> setup, delaunay, evaluate, assemble, analyse, factorize, solve, total, reference;
  msp::RicciFlowResult last;
  for (int r = 0; r < repeat; ++r) {
    reference.push_back(reference_seconds(T));
    msp::RicciFlowResult R = msp::vertex_scaling_flow(T, target);
    const msp::RicciFlowTimings& t = R.timings;
    setup.push_back(t.setup);
    delaunay.push_back(t.delaunay);
    evaluate.push_back(t.evaluate);
    assemble.push_back(t.assemble);
    analyse.push_back(t.analyse);
    factorize.push_back(t.factorize);
    solve.push_back(t.solve);
    total.push_back(t.total);
    if (verbose) {
      std::fprintf(stderr, "%s run %d: %s\n  errors:", c.name.c_str(), r + 1, R.brief_report().c_str());
      for (double e : R.error_history) std::fprintf(stderr, " %.2e", e);
      std::fprintf(stderr, "\n  step halvings %d, orderings %d, reference %.3f s\n", R.n_step_halvings, R.n_orderings,
                   reference.back());
    }
    last = std::move(R);
  }
  const double tot = median(total), ref = median(reference);
  std::printf("| %s | %d | %s | %d | %d/%d | %zu | %.1e | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f "
              "| %.2f | %.0f |\n",
              c.name.c_str(), T.n_faces(), last.ok ? "yes" : to_string(last.stop).c_str(), last.iterations,
              last.n_analyses, last.n_factorizations, last.n_flips, last.max_curvature_error, median(setup),
              median(delaunay), median(evaluate), median(assemble), median(analyse), median(factorize), median(solve),
              tot, ref, tot / ref, peak_rss_mib());
  std::fflush(stdout);
  return last.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  bool quick = false, verbose = false, orderings = false;
  std::string filter, corpus, skull;
  CLI::App app{"msp_bench_flow: the vertex-scaling Ricci flow per phase against one CHOLMOD factorisation"};
  app.add_option("--repeat", repeat, "runs per case; times are medians")->check(CLI::Range(1, 1000000000))->capture_default_str();
  app.add_flag("--quick", quick, "small meshes only (~10k faces)");
  app.add_option("--case", filter, "only cases whose name contains this");
  app.add_flag("--verbose", verbose, "error history per run on stderr");
  app.add_flag("--orderings", orderings, "instead of the flow: CHOLMOD orderings on each case's cotan Laplacian");
  msp::bench::add_corpus_option(app, corpus);
  app.add_option("--skull", skull, "the skull mesh (default: skull.obj in the corpus)");
  CLI11_PARSE(app, argc, argv);
  if (skull.empty()) skull = (std::filesystem::path(corpus) / "skull.obj").string();
  if (!quick && !msp::bench::mesh_present("skull.obj, one cone", filter, skull)) return 2;
  using msp::IntrinsicTriangulation;
  std::vector<Case> cases;
  // Genus-2 voxel plate (5x3 voxels, two holes), unit squares split s x s: 100 s² faces.
  const int s = quick ? 10 : 32;
  cases.push_back({"genus-2 plate, one cone", [s](IntrinsicTriangulation& T, std::vector<double>& k) {
                     T = IntrinsicTriangulation::from_mesh(msp::test::voxel_plate(5, 3, {{1, 1}, {3, 1}}, s));
                     one_cone(T, k);
                   }});
  if (!quick) {
    cases.push_back({"skull.obj, one cone", [skull](IntrinsicTriangulation& T, std::vector<double>& k) {
                       T = IntrinsicTriangulation::from_mesh(msp::read_mesh(skull).mesh);
                       one_cone(T, k);
                     }});
  }
  const std::vector<std::array<int, 2>> tori =
      quick ? std::vector<std::array<int, 2>>{{100, 50}} : std::vector<std::array<int, 2>>{{316, 158}, {1000, 500}};
  for (const auto& nm : tori) {
    const int n = nm[0], m = nm[1];
    cases.push_back({"torus " + std::to_string(n) + "x" + std::to_string(m) + ", flat",
                     [n, m](IntrinsicTriangulation& T, std::vector<double>& k) {
                       T = IntrinsicTriangulation::from_mesh(msp::test::torus_mesh(3.0, 1.0, n, m));
                       k.assign(T.n_vertices(), 0.0);
                     }});
  }

  if (orderings) {
    std::printf("| case | ordering | analyse s | factorize s | nnz(L) | flops |\n|---|---|---|---|---|---|\n");
    for (const Case& c : cases) {
      if (!filter.empty() && c.name.find(filter) == std::string::npos) continue;
      msp::IntrinsicTriangulation T;
      std::vector<double> target;
      c.build(T, target);
      compare_orderings(c.name, T);
    }
    return 0;
  }
  std::printf("Vertex-scaling flow to max|K-Kbar| < 1e-10 (Newton, CHOLMOD, Ptolemy flips); times in s, median of "
              "%d; reference = CHOLMOD analyse+factorize+solve of the cotan Laplacian + 1e-8 I; RSS = peak of the "
              "case's process.\n\n",
              repeat);
  std::printf("| case | faces | converged | iters | analyses/factorizations | flips | max err | setup | delaunay | "
              "evaluate | assemble | analyse | factorize | solve | total | reference | total/ref | peak RSS MiB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  return msp::bench::run_cases_in_processes(cases, filter, [&](const Case& c) { return run_case(c, repeat, verbose); });
}
