// The `biped` command line: one executable, one subcommand per task.
#include "experiments/cli/cli_animate.hpp"
#include "experiments/cli/cli_export.hpp"
#include "experiments/cli/cli_gait.hpp"
#include "experiments/cli/cli_model.hpp"
#include "experiments/cli/cli_reproduce.hpp"
#include "experiments/cli/cli_simulate.hpp"
#include "experiments/cli/cli_sweep.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/parameters.hpp"
#include "biped/model/robot_description.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

int main(int argc, char** argv) {
  CLI::App app{"biped: simulation and control workbench for planar biped robots"};
  app.require_subcommand(1);
  // The data folder too (which installation or build tree this program reads its robots from), and
  // the licence.
  app.set_version_flag("--version", [] {
    try {
      return std::string("biped " BIPED_VERSION "\ndata: ") + biped::dataDirectory().string() + "\nlicence: " BIPED_LICENSE;
    } catch (const std::exception& e) {
      return std::string("biped " BIPED_VERSION "\ndata: not found (") + e.what() + ")\nlicence: " BIPED_LICENSE;
    }
  });
  biped::addModelCommand(app);
  biped::addGaitCommand(app);
  biped::addSimulateCommand(app);
  biped::addListCommand(app);
  biped::addReproduceCommand(app);
  biped::addSweepCommand(app);
  biped::addAnimateCommand(app);
  biped::addExportCommand(app);
  // CLI11 reads an unknown first word as a stray argument ("A subcommand is required"): name it.
  const auto known = [&app](const std::string& word) {
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->check_name(word)) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::string valid;
    for (const CLI::App* sub : app.get_subcommands({})) valid += (valid.empty() ? "" : ", ") + sub->get_name();
    std::cerr << "biped: unknown subcommand '" << argv[1] << "'; valid: " << valid << " (biped --help)\n";
    return static_cast<int>(CLI::ExitCodes::ExtrasError);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const biped::UnphysicalModelError& e) {
    std::cerr << "biped: unphysical actual model: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "biped: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
