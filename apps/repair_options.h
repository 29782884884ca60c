#pragma once
//! The repair options every command that reads a surface shares (--repair, --weld-tolerance,
//! --components, --fill-holes), and the repair summary of the JSON reports (docs/cli.md,
//! "Repair summary").
#include "msp/core/hole_filling.h"
#include "msp/core/repair.h"
#include "msp/core/validate.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace msp::cli {

struct RepairChoice {
  bool repair = false;
  double weld_tolerance = 0.0;
  std::string components;  //!< "largest" or "all"; the command's default when empty
  int fill_holes = 0;
};

//! Adds the options to `sub`; `components_default` is "largest" for commands that need one
//! surface, "all" for inspect.
void add_repair_options(CLI::App* sub, RepairChoice& choice, const std::string& components_default);

RepairOptions to_repair_options(const RepairChoice& choice);

//! Keys: the totals (welded_vertices, ..., removed_area_fraction, added_area_fraction,
//! max_displacement) and steps[{name, count, faces_removed, faces_added, vertices_added,
//! vertices_removed, unresolved, removed_area_fraction, added_area_fraction, max_displacement}].
nlohmann::json repair_report_json(const RepairResult& r);

//! `report` with "repairs": the summary with --repair, null without.
nlohmann::json with_repairs(nlohmann::json report, const std::optional<RepairResult>& repair);

//! After --repair, vertices with equal coordinates are the repair's own copies (welding ran
//! first; the fan split makes copies on purpose, and welding them would undo it): they are no
//! defect of the repaired mesh, so the validation of a repaired mesh does not count them.
void accept_repair_copies(ValidationReport& validation);

//! One line per step that changed something, for stdout.
std::string repair_summary_text(const RepairResult& r);

}  // namespace msp::cli
