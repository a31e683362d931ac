// The `biped` command line: one executable, one subcommand per task.
#include "experiments/cli/cli_animate.hpp"
#include "experiments/cli/cli_gait.hpp"
#include "experiments/cli/cli_model.hpp"
#include "experiments/cli/cli_reproduce.hpp"
#include "experiments/cli/cli_simulate.hpp"
#include "experiments/cli/cli_sweep.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/support/parameters.hpp"
#include "biped/model/robot_description.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"biped: simulation and control workbench for the nine-link planar biped"};
  app.require_subcommand(1);
  biped::addModelCommand(app);
  biped::addGaitCommand(app);
  biped::addSimulateCommand(app);
  biped::addListCommand(app);
  biped::addReproduceCommand(app);
  biped::addSweepCommand(app);
  biped::addAnimateCommand(app);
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
