#pragma once
//! Subcommand registration: each subcommand file adds itself to the CLI11 app and returns a
//! runner that produces the process exit code.
#include <CLI/CLI.hpp>

#include <functional>

namespace msp::cli {

//! A registered subcommand: its CLI11 node and the function that runs it once parsed.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command add_inspect_command(CLI::App& app);
Command add_flow_command(CLI::App& app);
Command add_signature_command(CLI::App& app);
Command add_atlas_command(CLI::App& app);
Command add_hyperbolic_command(CLI::App& app);
Command add_teichmuller_command(CLI::App& app);
Command add_fit_command(CLI::App& app);
Command add_check_atlas_command(CLI::App& app);

}  // namespace msp::cli
