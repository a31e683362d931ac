#include "experiments/engine/scenario_runner.hpp"

#include "biped/support/number_text.hpp"
#include "experiments/engine/json_values.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace biped {

namespace {

struct ResolvedParameters {
  ParameterSet controller, gait;
};

ResolvedParameters resolveRunParameters(const Scenario& scenario, const ControllerRegistry& controllers,
                                        const gaits::GaitRegistry& gaits) {
  // The scenario's seed feeds a controller's own `seed` unless that is set explicitly.
  std::map<std::string, std::string> controller_overrides = scenario.controller_parameters;
  for (const auto& spec : controllers.find(scenario.controller).parameters)
    if (spec.name == "seed" && !controller_overrides.count("seed")) controller_overrides["seed"] = std::to_string(scenario.seed);
  return {controllers.resolve(scenario.controller, controller_overrides), gaits.resolve(scenario.gait, scenario.gait_parameters)};
}

std::vector<TimeseriesColumn> timeseriesColumns(int n, bool toe_moment);

// The settings of the run, with max_records from max_timeseries_bytes: rows of the widest kind
// (every column kMaxCsvNumberBytes). A run whose rows by its
// planned end (every record_every-th sample, the first of every step and the last) would exceed
// them is refused before it starts.
SimulationSettings limitTimeseries(const PreparedScenario& p, SimulationSettings sim) {
  if (!sim.keep_samples || sim.max_timeseries_bytes <= 0) return sim;
  const double columns = static_cast<double>(timeseriesColumns(p.robot.dof(), true).size());
  const double max_rows = std::floor(sim.max_timeseries_bytes / (kMaxCsvNumberBytes * columns));
  const double end_time = runEnd(*p.gait, sim).planned_s;
  const double samples = std::floor(end_time / sim.sample_period_s) + 1.0;
  const double rows = std::ceil(samples / sim.record_every) + p.gait->stepCount() + 1.0;
  if (rows > max_rows)
    throw ScenarioError("the time series could have " + shortestText(rows) + " rows of " + shortestText(columns) +
                        " columns (the run's end " + shortestText(end_time) + " s / sample_period " +
                        shortestText(sim.sample_period_s) + " s / record_every " + std::to_string(sim.record_every) +
                        "), up to " + shortestText(std::ceil(rows * columns * kMaxCsvNumberBytes / 1e6)) +
                        " MB, above scenario key 'max_timeseries_bytes' = " + shortestText(sim.max_timeseries_bytes) +
                        "; raise record_every, shorten duration or the gait, or raise max_timeseries_bytes (0: no limit)");
  sim.max_records = static_cast<long>(std::max(1.0, max_rows));
  return sim;
}

}  // namespace

nlohmann::ordered_json resolveScenario(const Scenario& scenario, const ControllerRegistry& controllers,
                                       const gaits::GaitRegistry& gaits) {
  const ResolvedParameters p = resolveRunParameters(scenario, controllers, gaits);
  return scenarioToJson(scenario, p.controller.asText(), p.gait.asText());
}

PreparedScenario prepareScenario(const Scenario& scenario, const ControllerRegistry& controllers,
                                 const gaits::GaitRegistry& gaits) {
  const ResolvedParameters resolved = resolveRunParameters(scenario, controllers, gaits);
  PreparedScenario p;
  p.robot = loadScenarioRobot(scenario);
  p.gait = gaits.find(scenario.gait).make(resolved.gait);
  p.controller = controllers.find(scenario.controller).make(resolved.controller);
  p.configuration = scenarioToJson(scenario, resolved.controller.asText(), resolved.gait.asText());
  return p;
}

ScenarioRun runScenario(const Scenario& scenario, const ControllerRegistry& controllers,
                        const gaits::GaitRegistry& gaits) {
  const PreparedScenario p = prepareScenario(scenario, controllers, gaits);
  const SimulationSettings simulation = limitTimeseries(p, scenario.simulation);
  ScenarioRun run;
  run.configuration = p.configuration;
  run.result = simulateClosedLoop(p.robot, scenario.levels, *p.gait, *p.controller, simulation);
  return run;
}

nlohmann::ordered_json summaryJson(const ScenarioRun& run) {
  const SimulationResult& r = run.result;
  nlohmann::ordered_json j;
  j["configuration"] = run.configuration;
  j["status"] = r.status;
  j["error"] = r.error;
  j["fell"] = r.fell;
  j["fall_time"] = r.fell ? nlohmann::ordered_json(r.fall_time) : nlohmann::ordered_json(nullptr);
  j["end_time"] = r.end_time;
  j["samples"] = r.samples;
  j["steps_completed"] = r.steps_completed;
  auto actuated = [](const VectorN& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (int i = 1; i < v.size(); ++i) a.push_back(v[i]);
    return a;
  };
  j["rms_error"] = actuated(r.metrics.rms_error);
  j["max_abs_error"] = actuated(r.metrics.max_error);
  j["peak_abs_torque"] = toJson(r.metrics.peak_torque);
  j["rms_gamma"] = actuated(r.metrics.rms_gamma);
  j["rms_gamma_minus_gamma_hat"] = actuated(r.metrics.rms_gamma_error);
  // The observer study (docs/experiments.md): RMS(Gamma - Gamma_hat) / RMS(Gamma) per joint (null
  // where Gamma is 0) and the largest ||W_hat_l|| of the run (null without SRWNNs).
  j["gamma_ratio"] = nlohmann::ordered_json::array();
  for (int i = 1; i < r.metrics.rms_gamma.size(); ++i)
    j["gamma_ratio"].push_back(r.metrics.rms_gamma[i] > 0.0
                                   ? nlohmann::ordered_json(r.metrics.rms_gamma_error[i] / r.metrics.rms_gamma[i])
                                   : nlohmann::ordered_json(nullptr));
  const bool has_weights =
      std::find(r.diagnostic_names.begin(), r.diagnostic_names.end(), "W_norm1") != r.diagnostic_names.end();
  j["max_weight_norm"] = has_weights && r.metrics.max_weight_norm.size() > 0 ? actuated(r.metrics.max_weight_norm)
                                                                              : nlohmann::ordered_json(nullptr);
  j["stance_toe_angle"] = {{"rms_actual_minus_planned", r.metrics.rms_error[0]},
                           {"max_abs_actual_minus_planned", r.metrics.max_error[0]}};
  // The toe moment the ground must supply for q0 to follow its plan (underactuation.hpp): with a
  // passive toe what the paper's scenario lacks, with an actuated one tau_0. From the kept samples.
  j["toe_moment_required"] = nullptr;
  const auto moment = std::find(r.diagnostic_names.begin(), r.diagnostic_names.end(), "toe_moment_required");
  if (moment != r.diagnostic_names.end() && !r.records.empty()) {
    const std::size_t m = static_cast<std::size_t>(moment - r.diagnostic_names.begin());
    double sum_sq = 0.0, peak = 0.0;
    for (const SampleRecord& s : r.records) {
      sum_sq += s.diagnostics[m] * s.diagnostics[m];
      peak = std::max(peak, std::abs(s.diagnostics[m]));
    }
    j["toe_moment_required"] = {{"initial", r.records.front().diagnostics[m]},
                                {"rms", std::sqrt(sum_sq / r.records.size())},
                                {"peak_abs", peak}};
  }
  j["touchdowns"] = nlohmann::ordered_json::array();
  for (const auto& td : r.touchdowns)
    j["touchdowns"].push_back({{"step", td.step},
                               {"t", td.t},
                               {"planned_t", td.planned_t},
                               {"early_by", td.planned_t - td.t},
                               {"x", td.x_world},
                               {"planned_x", td.planned_x},
                               {"impulse", toJson(td.impulse_Ns)},
                               {"old_contact_velocity_y", td.old_contact_velocity_y},
                               {"impulse_in_friction_cone", td.impulse_in_friction_cone}});
  // The stance contact against the ground's limits (configuration: friction_coefficient,
  // min_normal_force, contact_limits), over every sample and touchdown of the run.
  const ContactMetrics& c = r.contact;
  auto time_or_null = [](double t) { return t >= 0 ? nlohmann::ordered_json(t) : nlohmann::ordered_json(nullptr); };
  j["contact"] = {{"min_normal_force", r.samples > 0 ? nlohmann::ordered_json(c.min_normal_force_N) : nlohmann::ordered_json(nullptr)},
                  {"min_normal_force_time", time_or_null(c.min_normal_force_time)},
                  {"peak_friction_ratio", c.peak_friction_ratio >= 0 ? nlohmann::ordered_json(c.peak_friction_ratio)
                                                                     : nlohmann::ordered_json(nullptr)},
                  {"peak_friction_ratio_time", time_or_null(c.peak_friction_ratio_time)},
                  {"violating_samples", c.violating_samples},
                  {"violating_touchdowns", c.violating_touchdowns},
                  {"first_violation", c.first_violation.empty() ? nlohmann::ordered_json(nullptr)
                                                                : nlohmann::ordered_json(c.first_violation)},
                  {"first_violation_time", time_or_null(c.first_violation_time)},
                  {"first_violation_text", c.first_violation_text}};
  j["clamped_links"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.link_names.size(); ++i)
    if (r.clamped_links_mask & (1u << i)) j["clamped_links"].push_back(r.link_names[i]);
  j["wall_time"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0 ? r.end_time / r.wall_time_s : 0.0;
  return j;
}

namespace {

// The columns of timeseries.csv in order, for the header and the sidecar that documents them
// (docs/experiments.md, "The time series"). An observer column is empty in every row when the
// controller has no such diagnostic (not 0, which would read as a perfect estimate).
std::vector<TimeseriesColumn> timeseriesColumns(int n, bool toe_moment) {
  std::vector<TimeseriesColumn> c = {
      {"time", "s", "time of the control sample"},
      {"stance", "", "stance leg: right or left"},
      {"step", "", "step index, 0 first (a touchdown starts the next)"},
      {"pivot_x", "m", "world x of the stance contact point (y = 0, the ground)"}};
  for (int j = 0; j < n; ++j) {
    const std::string J = std::to_string(j);
    c.push_back({"q" + J, "rad", "joint " + J + " angle, the robot's coordinates (docs/model.md); joint 0 the stance contact"});
    c.push_back({"q_d" + J, "rad", "joint " + J + " reference of the gait"});
    c.push_back({"error" + J, "rad", "q" + J + " - q_d" + J});
    c.push_back({"qdot" + J, "rad/s", "joint " + J + " rate"});
    c.push_back({"tau" + J, "N m", "joint " + J + " torque commanded (held over the sample); tau0 = 0 with a passive toe"});
    c.push_back({"Gamma" + J, "rad/s^2",
                 "true lumped uncertainty of joint " + J + ", eq. (1): the actual plant's acceleration minus the nominal "
                 "model's for the same torque"});
    c.push_back({"Gamma_hat" + J, "rad/s^2", "the controller's estimate of Gamma" + J + " (SRWNN output); empty without an observer"});
    c.push_back({"W_norm" + J, "", "Euclidean norm of the SRWNN weights of joint " + J + "; empty without an observer"});
  }
  if (toe_moment)
    c.push_back({"toe_moment_required", "N m",
                 "moment the stance toe would need for the commanded accelerations (0 when the toe law is met)"});
  c.push_back({"contact_fx_N", "N", "ground force on the stance contact, x (walking direction)"});
  c.push_back({"contact_fy_N", "N", "ground force on the stance contact, y (up)"});
  return c;
}

}  // namespace

std::vector<TimeseriesColumn> timeseriesColumns(const SimulationResult& r) {
  const bool toe_moment =
      std::find(r.diagnostic_names.begin(), r.diagnostic_names.end(), "toe_moment_required") != r.diagnostic_names.end();
  return timeseriesColumns(static_cast<int>(r.metrics.rms_error.size()), toe_moment);
}

void writeRunOutputs(const ScenarioRun& run, const std::string& directory) {
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  const std::string csv_path = (fs::path(directory) / "timeseries.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw std::runtime_error(csv_path + ": cannot write");
  const SimulationResult& r = run.result;
  // Column index of each joint's observer diagnostics, if the controller has them.
  auto find = [&](const std::string& name) {
    for (std::size_t i = 0; i < r.diagnostic_names.size(); ++i)
      if (r.diagnostic_names[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int n = static_cast<int>(r.metrics.rms_error.size());
  std::array<int, kMaxDof> gamma_hat{}, w_norm{};
  const int toe_moment = find("toe_moment_required");
  for (int j = 0; j < n; ++j) {
    gamma_hat[j] = find("Gamma_hat" + std::to_string(j));
    w_norm[j] = find("W_norm" + std::to_string(j));
  }
  const std::vector<TimeseriesColumn> columns = timeseriesColumns(n, toe_moment >= 0);
  for (std::size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i].name;
  csv << "\n";
  // Ten significant digits: a fixed precision for a data file (the summary's metrics, computed
  // from every sample at full precision, are the numbers to compare).
  csv.precision(10);
  for (const SampleRecord& s : r.records) {
    csv << s.t << "," << toString(s.stance) << "," << s.step << "," << s.pivot_world.x();
    for (int j = 0; j < n; ++j) {
      csv << "," << s.q[j] << "," << s.q_d[j] << "," << s.q[j] - s.q_d[j] << "," << s.qdot[j] << "," << s.tau[j] << ","
          << s.gamma[j] << ",";
      if (gamma_hat[j] >= 0) csv << s.diagnostics[gamma_hat[j]];
      csv << ",";
      if (w_norm[j] >= 0) csv << s.diagnostics[w_norm[j]];
    }
    if (toe_moment >= 0) csv << "," << s.diagnostics[toe_moment];
    csv << "," << s.contact_force_N.x() << "," << s.contact_force_N.y() << "\n";
  }
  if (!csv) throw std::runtime_error(csv_path + ": write failed");
  // The sidecar: every column's name, unit and meaning, in order (machine-readable docs).
  nlohmann::ordered_json sidecar;
  sidecar["file"] = "timeseries.csv";
  sidecar["rows"] = "one per recorded control sample (record_every: every N-th, the first of every step and the last)";
  sidecar["empty_cell"] = "the controller has no such quantity (Gamma_hat, W_norm without an SRWNN observer)";
  sidecar["positions"] = "world positions of every joint point per sample: biped animate RUN_DIR --positions FILE.csv";
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const TimeseriesColumn& c : columns) list.push_back({{"name", c.name}, {"unit", c.unit}, {"description", c.description}});
  sidecar["columns"] = list;
  const std::string sidecar_path = (fs::path(directory) / "timeseries.columns.json").string();
  std::ofstream side(sidecar_path);
  side << sidecar.dump(1) << "\n";
  if (!side) throw std::runtime_error(sidecar_path + ": cannot write");
  const std::string json_path = (fs::path(directory) / "summary.json").string();
  std::ofstream js(json_path);
  if (!js) throw std::runtime_error(json_path + ": cannot write");
  js << summaryJson(run).dump(1) << "\n";
}

}  // namespace biped
