#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "msp/core/errors.h"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"msp: manifold splines on computed atlases (discrete Ricci flow, affine and projective atlases, "
               "spline fitting)"};
  app.set_version_flag("--version", std::string("msp ") + MSP_VERSION);
  app.require_subcommand(1);
  const std::vector<msp::cli::Command> commands{msp::cli::add_inspect_command(app), msp::cli::add_flow_command(app),
                                              msp::cli::add_atlas_command(app), msp::cli::add_signature_command(app),
                                              msp::cli::add_hyperbolic_command(app), msp::cli::add_teichmuller_command(app),
                                              msp::cli::add_fit_command(app), msp::cli::add_check_atlas_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? msp::exit_code::success : msp::exit_code::usage;
  }
  const std::string name = app.get_subcommands().front()->get_name();
  try {
    for (const auto& command : commands)
      if (command.app->parsed()) return command.run();
  } catch (const msp::IOError& e) {
    std::cerr << "msp " << name << ": error: " << e.what() << "\n";
    return msp::exit_code::file_error;
  } catch (const msp::InvalidInput& e) {
    std::cerr << "msp " << name << ": error: " << e.what() << "\n";
    return msp::exit_code::invalid_mesh;
  } catch (const msp::SolverError& e) {
    std::cerr << "msp " << name << ": error: " << e.what() << "\n";
    return msp::exit_code::solver_failed;
  } catch (const std::bad_alloc&) {
    std::cerr << "msp " << name << ": error: out of memory\n";
    return msp::exit_code::internal_error;
  } catch (const std::exception& e) {
    std::cerr << "msp " << name << ": internal error: " << e.what() << "\n";
    return msp::exit_code::internal_error;
  }
  return msp::exit_code::internal_error;
}
