// Fuzz target: the command line's value parsers. Each input line goes to every parser of a value
// the CLI takes as text: numbers (parseDecimal, requireNumber, requireInteger: --alpha, --t, ...),
// --shard I/N (parseShard), --set key=value (parseAssignment, then applyScenarioSetting on the
// paper scenario, and the controller's parameters resolved by its registry, as a
// run would), the enum names (--mass-policy, --stance, mode, contact_limits) and time
// expressions (TimeExpression, evaluated with its derivative). Seeds: tests/fuzz/seeds/cli_values.
#include "fuzz_support.hpp"

#include "biped/model/robot_description.hpp"
#include "biped/model/types.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/parameters.hpp"
#include "biped/support/time_expression.hpp"
#include "controllers/controller_registry.hpp"
#include "experiments/batch/sweep_file.hpp"
#include "experiments/engine/session.hpp"

#include <sstream>

using namespace biped;

namespace {

void values(const std::string& line) {
  using fuzz::refusalOrSuccess;
  static const Scenario paper = loadScenario(paperScenarioPath());
  static Session session;
  static const ControllerRegistry& controllers = session.robot(paper).controllers;
  double number = 0;
  parseDecimal(line, number);
  refusalOrSuccess([&] { requireNumber(line, "fuzz", "--alpha", 0.0, 1e6); });
  refusalOrSuccess([&] { requireInteger(line, "fuzz", "--seed", 0.0, 1e15); });
  refusalOrSuccess([&] { parseShard(line); });
  refusalOrSuccess([&] { massPolicyFromString(line); });
  refusalOrSuccess([&] { stanceFromString(line); });
  refusalOrSuccess([&] { parseEnum(kSimulationModeNames, line, "mode"); });
  refusalOrSuccess([&] { parseEnum(kContactLimitsNames, line, "contact_limits"); });
  refusalOrSuccess([&] {
    const TimeExpression e(line);
    (void)e(0.5);
    (void)e.derivative(0.5);
  });
  refusalOrSuccess([&] {
    const auto [key, value] = parseAssignment(line);
    Scenario s = paper;
    applyScenarioSetting(s, key, value);
    controllers.resolve(s.controller, s.controller_parameters);
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input = fuzz::text(data, size);
  values(input);  // the whole input as one value, newlines and all
  std::istringstream lines(input);
  for (std::string line; std::getline(lines, line);) values(line);
  return 0;
}
