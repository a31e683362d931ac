#include "experiments/cli/cli_common.hpp"

#include "biped/support/atomic_file.hpp"
#include "biped/support/parameters.hpp"

namespace biped {

CLI::Option* addJointVectorOption(CLI::App& app, const std::string& name, std::vector<double>& target,
                                  const std::string& description, double lo, double hi) {
  return app.add_option(name, target, description + " (comma-separated, one number per joint 0..n-1)")
      ->delimiter(',')
      ->expected(1, kMaxDof)
      ->check(numberIn(lo, hi));
}

CLI::Validator numberIn(double lo, double hi, LowerBound lower) {
  return CLI::Validator(
      [lo, hi, lower](std::string& value) -> std::string {
        try {
          requireNumber(value, "", "value", lo, hi, lower);
        } catch (const NumericInputError& e) {
          return e.what();
        }
        return "";
      },
      "NUMBER in " + rangeText(lo, hi, lower));
}

CLI::Validator dataFile(DataFileKind kind) {
  return CLI::Validator(
      [kind](std::string& value) -> std::string {
        try {
          value = resolveDataFile(kind, value);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return "";
      },
      "FILE or NAME");
}

CLI::Validator integerIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& value) -> std::string {
        try {
          requireInteger(value, "", "value", lo, hi);
        } catch (const NumericInputError& e) {
          return e.what();
        }
        return "";
      },
      "INTEGER in " + rangeText(lo, hi));
}

VectorN toJointVector(const std::vector<double>& v, int dof, const std::string& option) {
  if (v.size() != static_cast<std::size_t>(dof))
    throw CLI::ValidationError(option + ": expected " + std::to_string(dof) + " values (joints 0.." +
                               std::to_string(dof - 1) + " of the robot), got " + std::to_string(v.size()));
  VectorN out(dof);
  for (int i = 0; i < dof; ++i) out[i] = v[i];
  return out;
}

}  // namespace biped

namespace biped {

void addScenarioOptions(CLI::App& cmd, ScenarioOptions& o) {
  cmd.add_option("--config", o.config, "scenario file (TOML) or shipped scenario name (rabbit_walk); default paper")
      ->transform(dataFile(DataFileKind::Scenario));
  cmd.add_option("--set", o.sets,
                 "override a scenario key (alpha=0.5, sample_period=1e-4, mode=single-support) or a parameter "
                 "(controller.K1=..., gait.steps=6); repeatable");
  cmd.add_option("--plugin", o.plugins, "load controllers from this shared library; repeatable")->check(CLI::ExistingFile);
  cmd.add_option("--robot", o.robot, "robot file (TOML) or shipped robot name (rabbit), the scenario key robot; "
                                     "default: the scenario's")
      ->transform(dataFile(DataFileKind::Robot));
  cmd.add_option("--seed", o.seed, "random seed (SRWNN initial weights); default: the scenario's")->check(integerIn(0, 4294967295.0));
}

ScenarioRequest scenarioRequest(const ScenarioOptions& o) {
  ScenarioRequest r;
  r.scenario_file = o.config;
  r.robot = o.robot;
  r.controller = o.controller;
  r.gait = o.gait;
  for (const auto& s : o.sets) r.settings.push_back(parseAssignment(s));
  if (o.seed >= 0) r.seed = static_cast<unsigned long>(o.seed);
  return r;
}

void writeOutputFile(const std::string& path, const std::string& text, const std::string& option) {
  try {
    writeFileAtomically(path, text);
  } catch (const std::runtime_error& e) {
    throw CLI::ValidationError(option, e.what());
  }
}

}  // namespace biped
