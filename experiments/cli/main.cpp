// The `biped` command line: one executable, one subcommand per task.
#include "experiments/cli/cli_animate.hpp"
#include "experiments/cli/cli_errors.hpp"
#include "experiments/cli/cli_export.hpp"
#include "experiments/cli/cli_gait.hpp"
#include "experiments/cli/cli_import.hpp"
#include "experiments/cli/cli_model.hpp"
#include "experiments/cli/cli_reproduce.hpp"
#include "experiments/cli/cli_simulate.hpp"
#include "experiments/cli/cli_sweep.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/import/foreign_readers.hpp"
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
  biped::addImportCommand(app);
  biped::registerForeignModelReaders();  // --robot FILE.urdf|.xml everywhere, and biped import
  // CLI11 reads an unknown first word as a stray argument ("A subcommand is required"): name it.
  const auto known = [&app](const std::string& word) {
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->check_name(word)) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::cerr << "biped: error: " << biped::unknownSubcommandText(app, argv[1]) << "\n";
    return biped::kExitInputError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a subcommand's own status (a sweep's), already explained
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::cerr << "biped: error: " << biped::parseErrorText(app, e) << "\n";
    return biped::kExitInputError;
  } catch (const biped::UnphysicalModelError& e) {
    std::cerr << "biped: error: unphysical actual model: " << e.what() << "\n";
    return biped::kExitUnphysicalModel;
  } catch (const std::exception& e) {
    std::cerr << "biped: error: " << e.what() << "\n";
    return biped::kExitInputError;
  }
  return biped::kExitOk;
}
