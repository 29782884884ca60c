// msp inspect MESH [--json FILE] [--repair [--weld-tolerance T] [--components all|largest] [--fill-holes N] [-o OUT]] [--quiet]
#include "apps/cli_common.h"
#include "apps/repair_options.h"
#include "apps/commands.h"
#include "apps/load_mesh.h"
#include "apps/exit_codes.h"
#include "msp/io/atomic_file.h"
#include "apps/inspect_report.h"
#include "msp/core/progress.h"
#include "msp/io/read_mesh.h"
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "msp/io/write_mesh.h"

#include <cstdio>
#include <iostream>
#include <memory>

namespace msp::cli {

namespace {

struct InspectOptions {
  std::string mesh;
  std::string format;
  std::string json;
  std::string output;
  RepairChoice repair;
  CommonOptions common;
};

void print_summary(const InspectInput& in, const Topology& t) {
  std::printf("%s (%s%s): %zu vertices, %zu edges, %zu faces\n", in.path.c_str(), in.format.c_str(),
              in.binary ? ", binary" : "", t.stored_vertices, t.edges, t.faces);
  std::printf("  %zu component%s, %zu boundary loop%s, Euler characteristic %ld, genus %s, %s, %s\n",
              t.components.size(), t.components.size() == 1 ? "" : "s", t.boundary_loops.size(),
              t.boundary_loops.size() == 1 ? "" : "s", t.euler_characteristic,
              t.genus ? std::to_string(*t.genus).c_str() : "n/a", t.orientable ? "orientable" : "NOT orientable",
              t.manifold ? "manifold" : "NOT manifold");
  const std::size_t shown = 10;
  for (std::size_t c = 0; c < t.components.size() && c < shown; ++c) {
    const ComponentTopology& k = t.components[c];
    std::printf("  component %zu: %zu vertices, %zu faces, %zu boundary loops, chi %ld, genus %s\n", c, k.vertices,
                k.faces, k.boundary_loops, k.euler_characteristic, k.genus ? std::to_string(*k.genus).c_str() : "n/a");
  }
  for (std::size_t b = 0; b < t.boundary_loops.size() && b < shown; ++b)
    std::printf("  boundary loop %zu: %zu vertices, length %.6g\n", b, t.boundary_loops[b].vertices.size(),
                t.boundary_loops[b].length);
  if (t.boundary_loops.size() > shown) std::printf("  ... (%zu boundary loops in all)\n", t.boundary_loops.size());
}

int run_inspect(const InspectOptions& o) {
  RunContext ctx("inspect", o.common, o.json);
  Progress& progress = ctx.progress();
  MeshFile file = read_input_mesh(o.mesh, o.format, &progress, &ctx);
  InspectInput input{o.mesh, to_string(file.format), file.binary, file.file_faces, file.polygons_triangulated, nullptr};

  std::unique_ptr<RepairResult> repaired;
  const TriangleMesh* mesh = &file.mesh;
  if (o.repair.repair) {
    progress.start("repair");
    repaired = std::make_unique<RepairResult>(repair_mesh(file.mesh, to_repair_options(o.repair)));
    progress.finish();
    mesh = &repaired->mesh;
    input.repair = repaired.get();
  }
  progress.start("topology and validation");
  const Topology topology = compute_topology(*mesh);
  ValidationReport validation = validate_mesh(*mesh, topology);
  if (repaired) accept_repair_copies(validation);
  progress.finish();

  print_summary(input, topology);
  if (repaired) std::printf("%s", repair_summary_text(*repaired).c_str());
  const auto messages = validation.messages(o.mesh, repaired ? std::vector<int>{} : file.source_face);
  if (messages.empty()) std::printf("  defects: none\n");
  for (const std::string& m : messages) std::cerr << m << "\n";
  if (!validation.has_errors() && validation.has_repairable() && !o.repair.repair)
    std::cerr << o.mesh << ": run with --repair to fix the repairable defects\n";

  ctx.write_report(inspect_report_json(input, topology, validation));
  if (!o.output.empty()) {
    if (validation.has_errors()) {
      std::cerr << "msp inspect: error: " << o.output << " not written: the mesh still has defects no repair can fix\n";
      return exit_code::invalid_mesh;
    }
    write_mesh(*mesh, o.output);
  }
  return validation.clean() ? exit_code::success : exit_code::invalid_mesh;
}

}  // namespace

Command add_inspect_command(CLI::App& app) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* sub = app.add_subcommand("inspect", "Read a mesh, validate it and report its topology");
  sub->add_option("mesh", o->mesh, "Input mesh (.obj, .off, .ply, .stl; - reads standard input, with --format)")->required();
  add_stdin_format(sub, o->format);
  sub->add_option("--json", o->json, "Write the report as JSON to this file (- for standard output)")
      ->check(output_file({".json"}, true));
  add_repair_options(sub, o->repair, "all");
  sub->add_option("-o,--output", o->output, "With --repair: write the repaired mesh (.obj, .off, .ply, .stl)")
      ->needs(sub->get_option("--repair"))
      ->check(output_file({".obj", ".off", ".ply", ".stl"}));
  add_common_options(sub, o->common);
  sub->footer(
      "Exit status: 0 clean mesh; 3 file unreadable (missing, empty, truncated, garbage, bad indices); 4 the mesh has\n"
      "defects (the report is still written: it is what inspect is for); 2 bad command line.");
  return {sub, [o] { return run_inspect(*o); }};
}

}  // namespace msp::cli
