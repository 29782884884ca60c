#include "apps/repair_options.h"

#include <cstdio>

namespace msp::cli {

void add_repair_options(CLI::App* sub, RepairChoice& choice, const std::string& components_default) {
  choice.components = components_default;
  auto* repair = sub->add_flag("--repair", choice.repair,
                               "Repair first: weld duplicates, remove duplicate faces, split non-manifold vertices and "
                               "edges, orient, flip/collapse degenerate faces, choose components (docs/method/input.md)");
  sub->add_option("--weld-tolerance", choice.weld_tolerance,
                  "With --repair: weld vertices closer than this distance (model units; default 0 = exact duplicates)")
      ->needs(repair)
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--components", choice.components,
                  "With --repair: keep the largest component by area, or all (default " + components_default + ")")
      ->needs(repair)
      ->check(CLI::IsMember({"largest", "all"}));
  sub->add_option("--fill-holes", choice.fill_holes,
                  "With --repair: close boundary loops with at most N edges by a fair patch (Liepa 2003; default 0 = none)")
      ->needs(repair)
      ->check(CLI::Range(0, HoleFillingOptions::max_hole_edges));
}

RepairOptions to_repair_options(const RepairChoice& choice) {
  RepairOptions o;
  o.weld_tolerance = choice.weld_tolerance;
  o.components = choice.components == "all" ? ComponentChoice::all : ComponentChoice::largest;
  o.fill_holes = choice.fill_holes;
  return o;
}

nlohmann::json repair_report_json(const RepairResult& r) {
  nlohmann::json j = {{"welded_vertices", r.welded_vertices},
                      {"collapsed_faces_removed", r.collapsed_faces_removed},
                      {"removed_isolated_vertices", r.removed_isolated_vertices},
                      {"flipped_faces", r.flipped_faces},
                      {"duplicate_faces_removed", r.duplicate_faces_removed},
                      {"non_manifold_vertices_split", r.non_manifold_vertices_split},
                      {"non_manifold_edges_resolved", r.non_manifold_edges_resolved},
                      {"faces_detached", r.faces_detached},
                      {"degenerate_flips", r.degenerate_flips},
                      {"degenerate_collapses", r.degenerate_collapses},
                      {"degenerate_faces_remaining", r.degenerate_faces_remaining},
                      {"components_removed", r.components_removed},
                      {"holes_filled", r.holes_filled},
                      {"input_area", r.input_area},
                      {"removed_area_fraction", r.removed_area_fraction},
                      {"added_area_fraction", r.added_area_fraction},
                      {"max_displacement", r.max_displacement},
                      {"output_vertices", r.mesh.n_vertices()},
                      {"output_faces", r.mesh.n_faces()}};
  j["steps"] = nlohmann::json::array();
  for (const RepairStep& s : r.steps)
    j["steps"].push_back({{"name", s.name},
                          {"count", s.count},
                          {"faces_removed", s.faces_removed},
                          {"faces_added", s.faces_added},
                          {"vertices_added", s.vertices_added},
                          {"vertices_removed", s.vertices_removed},
                          {"unresolved", s.unresolved},
                          {"removed_area_fraction", s.removed_area_fraction},
                          {"added_area_fraction", s.added_area_fraction},
                          {"max_displacement", s.max_displacement}});
  return j;
}

nlohmann::json with_repairs(nlohmann::json report, const std::optional<RepairResult>& repair) {
  report["repairs"] = repair ? repair_report_json(*repair) : nlohmann::json(nullptr);
  return report;
}

void accept_repair_copies(ValidationReport& validation) { validation.duplicate_vertices = DefectSample{}; }

std::string repair_summary_text(const RepairResult& r) {
  std::string out;
  char line[400];
  for (const RepairStep& s : r.steps) {
    if (s.count + s.faces_removed + s.faces_added + s.vertices_added + s.vertices_removed + s.unresolved == 0) continue;
    std::snprintf(line, sizeof line,
                  "  repair %s: %zu (faces -%zu +%zu, vertices +%zu -%zu, %zu unresolved; area -%.3g%% +%.3g%%, moved <= %.3g)\n",
                  s.name.c_str(), s.count, s.faces_removed, s.faces_added, s.vertices_added, s.vertices_removed,
                  s.unresolved, 100 * s.removed_area_fraction, 100 * s.added_area_fraction, s.max_displacement);
    out += line;
  }
  if (out.empty()) out = "  repair: nothing to change\n";
  return out;
}

}  // namespace msp::cli
