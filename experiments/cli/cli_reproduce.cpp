#include "experiments/cli/cli_reproduce.hpp"
#include "experiments/cli/cli_common.hpp"

#include "experiments/report/reproduction.hpp"
#include "experiments/report/shell_command.hpp"

#include <iostream>
#include <memory>
#include <sstream>

namespace biped {

namespace {

struct ReproduceOptions {
  ScenarioOptions scenario;  // --config, --set, --plugin, --seed, as `biped simulate`
  std::string controllers = "iabc,ctc,backstepping,ctc_matched";
  std::string out;
  std::string python = "/usr/bin/python3";
  int dpi = 300;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

// The command line that reproduces the report, as the report shows it.
std::string reproduceCommand(const ReproduceOptions& o) {
  std::vector<std::string> words = {"build/bin/biped", "reproduce", "--out", o.out};
  if (!o.scenario.config.empty()) words.insert(words.end(), {"--config", o.scenario.config});
  for (const auto& s : o.scenario.sets) words.insert(words.end(), {"--set", s});
  if (o.scenario.seed >= 0) words.insert(words.end(), {"--seed", std::to_string(o.scenario.seed)});
  for (const auto& p : o.scenario.plugins) words.insert(words.end(), {"--plugin", p});
  words.insert(words.end(), {"--controllers", o.controllers});
  return shellCommand(words);
}

void runReproduce(const ReproduceOptions& o) {
  ReproductionRequest request;
  request.scenario = scenarioRequest(o.scenario);
  request.controllers = splitList(o.controllers);
  request.out = o.out;
  request.python = o.python;
  request.dpi = o.dpi;
  request.command = reproduceCommand(o);
  Session session(o.scenario.plugins);
  runReproduction(session, request, std::cerr);
}

}  // namespace

void addReproduceCommand(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "Reproduce Section 4: run each controller on the scenario, write DIR/report.md with figures and tables");
  cmd->add_option("--out", o->out, "output directory (report.md, figures/, <controller>/)")->required();
  cmd->add_option("--controllers", o->controllers, "comma-separated controller names (biped list)")->capture_default_str();
  addScenarioOptions(*cmd, o->scenario);
  cmd->add_option("--python", o->python, "Python 3 interpreter with matplotlib and numpy")->capture_default_str();
  cmd->add_option("--dpi", o->dpi, "resolution of the PNG figures (PDF and SVG are written beside them)")->capture_default_str()->check(integerIn(30, 600));
  cmd->callback([o] { runReproduce(*o); });
}

}  // namespace biped
