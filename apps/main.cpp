#include "apps/cli_common.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "msp/core/errors.h"

#include <algorithm>
#include <cstring>
#include <iostream>

namespace {

//! "msp <command>: " for the subcommand on the command line, "msp: " before one is known.
std::string prefix_of(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  return subs.empty() ? "msp: " : "msp " + subs.front()->get_name() + ": ";
}

//! The first unknown argument that looks like an option, with the nearest option of `sub`.
std::string option_hint(const CLI::App& sub, const std::vector<std::string>& extras) {
  for (std::string word : extras) {
    if (word.size() < 2 || word[0] != '-') continue;
    word = word.substr(0, word.find('='));
    const std::string near = msp::cli::nearest_name(word, msp::cli::option_names(sub));
    return "unknown option " + word + (near.empty() ? "" : "; did you mean " + near + "?");
  }
  return "";
}

//! A parse error as "msp <command>: error: <message>" and exit 2 (help and version: exit 0).
int usage_error(CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0 || dynamic_cast<const CLI::CallForHelp*>(&e) ||
      dynamic_cast<const CLI::CallForAllHelp*>(&e) || dynamic_cast<const CLI::CallForVersion*>(&e))
    return app.exit(e) == 0 ? msp::exit_code::success : msp::exit_code::usage;
  const std::string prefix = prefix_of(app);
  std::string message = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const auto subs = app.get_subcommands();
    const CLI::App& sub = subs.empty() ? app : *subs.front();
    const std::string hint = option_hint(sub, sub.remaining());
    if (!hint.empty()) message = hint;
  }
  std::cerr << prefix << "error: " << message << "\n"
            << "Run '" << prefix.substr(0, prefix.size() - 2) << " --help' for more information.\n";
  return msp::exit_code::usage;
}

//! argv[1] when it is neither an option nor a subcommand: "unknown command", with the nearest.
int unknown_command(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* s : app.get_subcommands({})) names.push_back(s->get_name());
  const std::string near = msp::cli::nearest_name(word, names);
  std::cerr << "msp: error: unknown command '" << word << "'" << (near.empty() ? "" : "; did you mean '" + near + "'?")
            << "\nRun 'msp --help' for the commands.\n";
  return msp::exit_code::usage;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"msp: manifold splines on computed atlases (discrete Ricci flow, affine and projective atlases, "
               "spline fitting)"};
  app.set_version_flag("--version", std::string("msp ") + MSP_VERSION);
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // --help shows every default
  const std::vector<msp::cli::Command> commands{msp::cli::add_inspect_command(app), msp::cli::add_flow_command(app),
                                              msp::cli::add_atlas_command(app), msp::cli::add_signature_command(app),
                                              msp::cli::add_hyperbolic_command(app), msp::cli::add_teichmuller_command(app),
                                              msp::cli::add_fit_command(app), msp::cli::add_check_atlas_command(app)};
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* s : app.get_subcommands({})) known = known || s->check_name(argv[1]);
    if (!known) return unknown_command(app, argv[1]);
  } else if (argc > 1) {  // an option before any subcommand: --help, --version, or a typo
    const std::vector<std::string> names = msp::cli::option_names(app);
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::cerr << "msp: error: " << option_hint(app, {argv[1]}) << "\nRun 'msp --help' for more information.\n";
      return msp::exit_code::usage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e);
  }
  const std::string prefix = prefix_of(app);
  try {
    for (const auto& command : commands)
      if (command.app->parsed()) return command.run();
  } catch (const msp::cli::UsageError& e) {
    std::cerr << prefix << "error: " << e.what() << "\n";
    return msp::exit_code::usage;
  } catch (const msp::IOError& e) {
    std::cerr << prefix << "error: " << e.what() << "\n";
    return msp::exit_code::file_error;
  } catch (const msp::InvalidInput& e) {
    std::cerr << prefix << "error: " << e.what() << "\n";
    return msp::exit_code::invalid_mesh;
  } catch (const msp::SolverError& e) {
    std::cerr << prefix << "error: " << e.what() << "\n";
    return msp::exit_code::solver_failed;
  } catch (const std::bad_alloc&) {
    std::cerr << prefix << "error: out of memory\n";
    return msp::exit_code::internal_error;
  } catch (const std::exception& e) {
    std::cerr << prefix << "internal error: " << e.what() << "\n";
    return msp::exit_code::internal_error;
  }
  return msp::exit_code::internal_error;
}
