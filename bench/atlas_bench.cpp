// msp_bench_atlas: times the affine-atlas pipeline (atlas/flat/flat_atlas.h) stage by stage on
// generated meshes and the corpus's skull.obj: the flat metric, then the cut
// graph, the layout (gluing and polish separately), the deck transformations, the charts and the
// verification. The reference is the flow's own time in the same run: the flat atlas's target is
// "cut graph + layout + atlas + verification under 1 s for 100k faces, well below the flow".
// The accuracy columns (ok, layout edge error, transition residual) are there so that a fast but
// wrong result cannot look good. Prints a markdown table. Not a test: run it by hand.
//
//   msp_bench_atlas [--repeat N] [--case SUBSTRING] [--corpus DIR] [--skull PATH] [--large]  (--help)
//
// Every case runs in its own child process (fork), so that "peak RSS" (getrusage ru_maxrss of
// the child) is the peak of that case alone.

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "msp/atlas/flat/flat_atlas.h"
#include "atlas_test_meshes.h"
#include "bench_support.h"
#include "msp/io/read_mesh.h"

namespace {

using msp::bench::median;
using msp::bench::peak_rss_mib;

struct Case {
  std::string name;
  std::function<msp::TriangleMesh()> build;  // not timed
};

// Runs one case `repeat` times and prints its table row; called in a child process.
int run_case(const Case& c, int repeat) {
  msp::TriangleMesh mesh;
  try {
    mesh = c.build();
  } catch (const std::exception& e) {
    std::printf("| %s | skipped: %s |\n", c.name.c_str(), e.what());
    return 0;
  }
  std::vector<double> flow, cut, layout, glue, polish, deck, charts, verify, total, ratio;
  msp::FlatAtlasResult last;
  for (int r = 0; r < repeat; ++r) {
    msp::FlatAtlasResult R = msp::compute_flat_atlas(mesh);
    const msp::FlatAtlasTimings& t = R.timings;
    flow.push_back(t.metric);
    cut.push_back(t.cut);
    layout.push_back(t.layout);
    glue.push_back(R.layout.timings.glue);
    polish.push_back(R.layout.timings.polish);
    deck.push_back(t.deck);
    charts.push_back(t.charts);
    verify.push_back(t.verify);
    total.push_back(t.atlas_total);
    ratio.push_back(t.metric > 0 ? t.atlas_total / t.metric : 0.0);
    last = std::move(R);
    if (!last.metric.ok) break;  // nothing after the metric ran: no point in repeating
  }
  const msp::PlanarLayout& L = last.layout;
  const std::string ok = last.ok ? "yes" : "no: " + last.message;
  std::printf(
      "| %s | %d | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1e → %.1e "
      "(%s, %d) | %.1e | %.0f |\n",
      c.name.c_str(), static_cast<int>(mesh.triangles.size()), ok.c_str(), median(flow), median(cut), median(layout),
      median(glue), median(polish), median(deck), median(charts), median(verify), median(total), median(ratio),
      L.glue_max_relative_edge_error, L.max_relative_edge_error,
      L.polish_accepted ? "kept" : (L.polish_run ? "dropped" : "not run"), L.polish_iterations,
      last.verification.max_transition_residual, peak_rss_mib());
  std::fflush(stdout);
  return last.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  bool large = false;
  std::string filter, corpus, skull;
  CLI::App app{"msp_bench_atlas: the flat-atlas pipeline (cut, layout, deck, charts, verify) against the flow"};
  app.add_option("--repeat", repeat, "runs per case; times are medians")->check(CLI::Range(1, 1000000000))->capture_default_str();
  app.add_option("--case", filter, "only cases whose name contains this");
  msp::bench::add_corpus_option(app, corpus);
  app.add_option("--skull", skull, "the skull mesh (default: skull.obj in the corpus)");
  app.add_flag("--large", large, "add a 1M-face torus");
  CLI11_PARSE(app, argc, argv);
  if (skull.empty()) skull = (std::filesystem::path(corpus) / "skull.obj").string();
  if (!msp::bench::mesh_present("skull.obj, one cone", filter, skull)) return 2;
  std::vector<Case> cases;
  // Genus-2 voxel plate (5x3 voxels, two holes), unit squares split 32 x 32: 102400 faces; the
  // flat metric puts one cone of angle 6π at one vertex.
  cases.push_back({"genus-2 plate, one cone", [] { return msp::test::voxel_plate(5, 3, {{1, 1}, {3, 1}}, 32); }});
  cases.push_back({"skull.obj, one cone", [skull] { return msp::read_mesh(skull).mesh; }});
  std::vector<std::array<int, 2>> tori{{316, 158}};
  if (large) tori.push_back({1000, 500});
  for (const auto& nm : tori) {
    const int n = nm[0], m = nm[1];
    cases.push_back({"torus " + std::to_string(n) + "x" + std::to_string(m) + ", flat",
                     [n, m] { return msp::test::torus_mesh(3.0, 1.0, n, m); }});
  }

  std::printf(
      "compute_flat_atlas with default options; times in s, median of %d; atlas = cut + layout + deck + "
      "charts + verify; atlas/flow = the ratio per run (median), the flow measured in the same run; edge "
      "error = max relative edge error of the layout, glued → returned (polish kept / dropped / not run, "
      "iterations); transition = max transition residual of the verification; RSS = peak of the case's "
      "process.\n\n",
      repeat);
  std::printf(
      "| case | faces | ok | flow | cut | layout | glue | polish | deck | charts | verify | atlas | "
      "atlas/flow | edge error | transition | peak RSS MiB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  return msp::bench::run_cases_in_processes(cases, filter, [&](const Case& c) { return run_case(c, repeat); });
}
