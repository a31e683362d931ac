#include "experiments/engine/run_outputs.hpp"

#include "biped/support/atomic_file.hpp"
#include "experiments/engine/timeseries_hdf5.hpp"

#include "biped/support/number_text.hpp"
#include "biped/support/text_file.hpp"
#include "experiments/engine/json_values.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace biped {

namespace {

using json = nlohmann::ordered_json;
using Field = TimeseriesField;
using Kind = TimeseriesField::Kind;
using Presence = TimeseriesField::Presence;
using V = TimeseriesVector;

}  // namespace

// The columns of timeseries.csv in order: four of the sample, a block of eight per joint, then
// the toe moment (when reported) and the ground's force (docs/experiments.md, "The time series").
const std::vector<TimeseriesField>& timeseriesFields() {
  static const std::vector<Field> fields = {
      {"time", false, Kind::Number, Presence::Always, "s", "time of the control sample",
       [](const TimeseriesRow& r, int) { return r.t(); }, [](SampleRecord& r, int, double v) { r.t = v; }},
      {"stance", false, Kind::Stance, Presence::Always, "", "stance leg: right or left",
       [](const TimeseriesRow& r, int) { return r.stance() == Stance::Right ? 0.0 : 1.0; },
       [](SampleRecord& r, int, double v) { r.stance = v == 0.0 ? Stance::Right : Stance::Left; }},
      {"step", false, Kind::Integer, Presence::Always, "", "step index, 0 first; a touchdown starts the next",
       [](const TimeseriesRow& r, int) { return static_cast<double>(r.step()); },
       [](SampleRecord& r, int, double v) { r.step = static_cast<int>(v); }},
      {"pivot_x", false, Kind::Number, Presence::Always, "m", "world x of the stance contact point (on the ground, y = 0)",
       [](const TimeseriesRow& r, int) { return r.pivotWorld().x(); },
       [](SampleRecord& r, int, double v) { r.pivot_world = Point2(v, 0.0); }},
      {"q", true, Kind::Number, Presence::Always, "rad",
       "joint {j} angle in the robot's coordinates (docs/model.md); q0 is the stance contact's angle",
       [](const TimeseriesRow& r, int j) { return r.at(V::Q, j); }, [](SampleRecord& r, int j, double v) { r.q[j] = v; }},
      {"q_d", true, Kind::Number, Presence::Always, "rad", "the gait's reference of joint {j}",
       [](const TimeseriesRow& r, int j) { return r.at(V::QDesired, j); }, [](SampleRecord& r, int j, double v) { r.q_d[j] = v; }},
      {"error", true, Kind::Number, Presence::Always, "rad", "q{j} - q_d{j}",
       [](const TimeseriesRow& r, int j) { return r.at(V::Q, j) - r.at(V::QDesired, j); }, nullptr},
      {"qdot", true, Kind::Number, Presence::Always, "rad/s", "joint {j} rate",
       [](const TimeseriesRow& r, int j) { return r.at(V::Qdot, j); }, nullptr},
      {"tau", true, Kind::Number, Presence::Always, "N m",
       "torque applied at joint {j}, held over the sample: the command within the joint's torque_limit "
       "(actuator_limits; tau0 = 0 with a passive toe)",
       [](const TimeseriesRow& r, int j) { return r.at(V::Tau, j); }, nullptr},
      {"tau_commanded", true, Kind::Number, Presence::Always, "N m",
       "the controller's command at joint {j} (tau{j} differs where the actuator saturated it)",
       [](const TimeseriesRow& r, int j) { return r.at(V::TauCommanded, j); }, nullptr},
      {"Gamma", true, Kind::Number, Presence::Always, "rad/s^2",
       "the true lumped uncertainty of joint {j}, eq. (1): the actual plant's acceleration minus the nominal model's for "
       "the same torque",
       [](const TimeseriesRow& r, int j) { return r.at(V::Gamma, j); }, nullptr},
      {"Gamma_hat", true, Kind::Number, Presence::UncertaintyEstimate, "rad/s^2",
       "the controller's estimate of Gamma{j} (its observer's output; 0 for backstepping, whose law uses 0); empty, not "
       "0, for a controller that reports none (ctc, ctc_matched, most plugins) and for joint 0",
       [](const TimeseriesRow& r, int j) { return r.at(V::GammaHat, j); }, nullptr},
      {"W_norm", true, Kind::Number, Presence::WeightNorms, "",
       "Euclidean norm of the SRWNN weights of joint {j}; empty without networks (every built-in law but iabc) and for "
       "joint 0",
       [](const TimeseriesRow& r, int j) { return r.at(V::WeightNorm, j); }, nullptr},
      {"toe_moment_required", false, Kind::Number, Presence::ToeMoment, "N m",
       "only when the controller reports it: the moment the stance toe would need for the commanded accelerations (0 "
       "when the toe law is met)",
       [](const TimeseriesRow& r, int) { return r.toeMomentRequired(); }, nullptr},
      {"contact_fx_N", false, Kind::Number, Presence::Always, "N", "the ground's force on the stance contact, world x (walking direction)",
       [](const TimeseriesRow& r, int) { return r.contactForce().x(); }, nullptr},
      {"contact_fy_N", false, Kind::Number, Presence::Always, "N", "the ground's force on the stance contact, world y (up)",
       [](const TimeseriesRow& r, int) { return r.contactForce().y(); }, nullptr},
  };
  return fields;
}

namespace {

// A description with "{j}" replaced by the joint: its index, or "<j>" in the docs.
std::string withJoint(const char* text, const std::string& joint) {
  std::string out = text;
  for (std::size_t at; (at = out.find("{j}")) != std::string::npos;) out.replace(at, 3, joint);
  return out;
}

bool hasValues(const Field& f, int joint, const ControlOutputs& outputs) {
  switch (f.presence) {
    case Presence::Always: return true;
    case Presence::UncertaintyEstimate: return outputs.uncertainty_estimate && joint > 0;
    case Presence::WeightNorms: return outputs.weight_norms && joint > 0;
    case Presence::ToeMoment: return outputs.toe_moment;
  }
  return false;
}

// The per-joint fields form one block per joint, between the single fields before and after them.
std::vector<TimeseriesColumn> columnsOf(int dof, const ControlOutputs* outputs) {
  const std::vector<Field>& fields = timeseriesFields();
  std::vector<TimeseriesColumn> out;
  auto add = [&](const Field& f, int j) {
    const bool values = !outputs || hasValues(f, j, *outputs);
    if (f.presence == Presence::ToeMoment && !values) return;  // the column exists only with the value
    out.push_back({f.per_joint ? f.name + std::to_string(j) : f.name, f.unit, withJoint(f.description, std::to_string(j)), &f, j, values});
  };
  const auto first_joint_field =
      std::find_if(fields.begin(), fields.end(), [](const Field& f) { return f.per_joint; });
  const auto after_joint_fields = std::find_if(first_joint_field, fields.end(), [](const Field& f) { return !f.per_joint; });
  for (auto f = fields.begin(); f != first_joint_field; ++f) add(*f, 0);
  for (int j = 0; j < dof; ++j)
    for (auto f = first_joint_field; f != after_joint_fields; ++f) add(*f, j);
  for (auto f = after_joint_fields; f != fields.end(); ++f) add(*f, 0);
  return out;
}

json timeOrNull(double t) { return t >= 0 ? json(t) : json(nullptr); }

json actuated(const VectorN& v) {
  json a = json::array();
  for (int i = 1; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// The toe moment the ground must supply for q0 to follow its plan (underactuation.hpp): with a
// passive toe what the paper's scenario lacks, with an actuated one tau_0. From the kept samples.
json toeMomentSummary(const SimulationResult& r) {
  if (!r.control_outputs.toe_moment || r.records.empty()) return nullptr;
  double sum_sq = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    const double moment = r.records.row(i).toeMomentRequired();
    sum_sq += moment * moment;
    peak = std::max(peak, std::abs(moment));
  }
  return {{"initial", r.records.row(0).toeMomentRequired()},
          {"rms", std::sqrt(sum_sq / r.records.size())},
          {"peak_abs", peak}};
}

// The floor of the run, and whether it is the one its gait was designed for.
json groundJson(const ScenarioRun& run) {
  const auto of = [](const Ground& g) {
    return json{{"friction_coefficient", g.friction_coefficient}, {"min_normal_force", g.min_normal_force_N}};
  };
  json j = of(run.ground);
  j["gait_designed_for"] = run.gait_ground ? of(*run.gait_ground) : json(nullptr);
  j["same_as_gait"] = run.gait_ground ? json(*run.gait_ground == run.ground) : json(nullptr);
  return j;
}

json touchdownsJson(const std::vector<TouchdownRecord>& touchdowns) {
  json list = json::array();
  for (const auto& td : touchdowns)
    list.push_back({{"step", td.step},
                    {"t", td.t},
                    {"planned_t", td.planned_t},
                    {"early_by", td.planned_t - td.t},
                    {"x", td.x_world},
                    {"planned_x", td.planned_x},
                    {"penetration", td.penetration_m},
                    {"impulse", toJson(td.impulse_Ns)},
                    {"old_contact_velocity_y", td.old_contact_velocity_y},
                    {"impulse_in_friction_cone", td.impulse_in_friction_cone}});
  return list;
}

// The stance contact against the ground's limits (configuration: friction_coefficient,
// min_normal_force, contact_limits), over every sample and touchdown of the run.
json contactJson(const SimulationResult& r) {
  const ContactMetrics& c = r.contact;
  return {{"min_normal_force", r.samples > 0 ? json(c.min_normal_force_N) : json(nullptr)},
          {"min_normal_force_time", timeOrNull(c.min_normal_force_time)},
          {"peak_friction_ratio", c.peak_friction_ratio >= 0 ? json(c.peak_friction_ratio) : json(nullptr)},
          {"peak_friction_ratio_time", timeOrNull(c.peak_friction_ratio_time)},
          {"violating_samples", c.violating_samples},
          {"violating_touchdowns", c.violating_touchdowns},
          {"first_violation", c.first_violation ? json(toString(*c.first_violation)) : json(nullptr)},
          {"first_violation_time", timeOrNull(c.first_violation_time)},
          {"first_violation_text", c.first_violation_text}};
}

json limitOrNull(double limit) { return std::isfinite(limit) ? json(limit) : json(nullptr); }

// Per joint (index = coordinate, names in "joints"), over the control samples.
json actuatorsJson(const ScenarioRun& run) {
  const ActuatorMetrics& a = run.result.actuators;
  json limits = json::array(), saturated = json::array(), peak = json::array();
  for (int j = 0; j < a.torque_limit_Nm.size(); ++j) {
    limits.push_back(limitOrNull(a.torque_limit_Nm[j]));
    saturated.push_back(a.saturated_samples[j]);
    peak.push_back(a.peak_abs_commanded_Nm[j]);
  }
  return {{"limits", run.configuration.value("actuator_limits", "")},
          {"torque_limit", limits},
          {"saturated_samples", saturated},
          {"peak_abs_commanded", peak}};
}

json jointLimitsJson(const ScenarioRun& run) {
  const JointLimitMetrics& m = run.result.joint_limits;
  json excursion = json::array(), excursion_time = json::array();
  for (int j = 0; j < m.max_excursion_rad.size(); ++j) {
    excursion.push_back(m.max_excursion_rad[j]);
    excursion_time.push_back(timeOrNull(m.max_excursion_time_s[j]));
  }
  json first_exit = nullptr;
  if (m.first_exit_joint >= 0)
    first_exit = {{"joint", run.result.joint_names[static_cast<std::size_t>(m.first_exit_joint)]},
                  {"t", m.first_exit_time_s},
                  {"q", m.first_exit_value_rad}};
  return {{"limits", run.configuration.value("joint_limits", "")},
          {"max_excursion", excursion},
          {"max_excursion_time", excursion_time},
          {"first_exit", first_exit}};
}

void writeTimeseriesCsv(const SimulationResult& r, const std::vector<TimeseriesColumn>& columns, std::ostream& csv) {
  for (std::size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i].name;
  csv << "\n";
  // Ten significant digits: a fixed precision for a data file (the summary's metrics, computed
  // from every sample at full precision, are the numbers to compare). A row is formatted into one
  // buffer and written to the stream in blocks.
  const std::size_t row_bytes = columns.size() * (kDataTextBytes + 1) + 1;
  std::string block;
  block.reserve(std::max<std::size_t>(1 << 16, 2 * row_bytes));
  std::vector<char> row(row_bytes);
  for (std::size_t k = 0; k < r.records.size(); ++k) {
    const TimeseriesRow s = r.records.row(k);
    char* end = row.data();
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const TimeseriesColumn& c = columns[i];
      if (i) *end++ = ',';
      if (!c.has_values) continue;
      if (c.field->kind == Kind::Stance) {
        const std::string stance = toString(s.stance());  // "right" or "left": no allocation
        end = std::copy(stance.begin(), stance.end(), end);
      } else if (c.field->kind == Kind::Integer) {
        end = std::to_chars(end, end + kDataTextBytes, static_cast<long long>(c.field->get(s, c.joint))).ptr;
      } else {
        end = writeDataText(end, c.field->get(s, c.joint));
      }
    }
    *end++ = '\n';
    block.append(row.data(), end);
    if (block.size() + row_bytes > block.capacity()) {
      csv.write(block.data(), static_cast<std::streamsize>(block.size()));
      block.clear();
    }
  }
  csv.write(block.data(), static_cast<std::streamsize>(block.size()));
}

json sidecarJson(const std::vector<TimeseriesColumn>& columns, const std::string& file) {
  json sidecar;
  sidecar["file"] = file;
  sidecar["rows"] = "one per recorded control sample (record_every: every N-th, the first of every step and the last)";
  sidecar["empty_cell"] = "the controller has no such quantity (Gamma_hat, W_norm without an SRWNN observer)";
  sidecar["positions"] = "world positions of every joint point per sample: biped animate RUN_DIR --positions FILE.csv";
  json list = json::array();
  for (const TimeseriesColumn& c : columns) list.push_back({{"name", c.name}, {"unit", c.unit}, {"description", c.description}});
  sidecar["columns"] = list;
  return sidecar;
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!out.empty() && !out.back().empty() && out.back().back() == '\r') out.back().pop_back();
  return out;
}

// The columns of a header that the schema reads back, with the joints they cover.
struct ReadColumn {
  std::size_t index;
  const Field* field;
  int joint;
};

std::vector<ReadColumn> readColumns(const std::vector<std::string>& header, const std::string& path, int& dof) {
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < header.size(); ++i) at.emplace(header[i], i);
  dof = 0;
  while (at.count("q" + std::to_string(dof))) ++dof;
  if (dof > kMaxDof)
    throw std::runtime_error(path + ": " + std::to_string(dof) + " joints, more than " + std::to_string(kMaxDof));
  std::string needed;
  for (const Field& f : timeseriesFields())
    if (f.set) needed += (needed.empty() ? "" : ", ") + std::string(f.name) + (f.per_joint ? "<j>" : "");
  std::vector<ReadColumn> out;
  for (const Field& f : timeseriesFields()) {
    if (!f.set) continue;
    for (int j = 0; j < (f.per_joint ? std::max(dof, 1) : 1); ++j) {
      const std::string name = f.per_joint ? f.name + std::to_string(j) : f.name;
      const auto it = at.find(name);
      if (it == at.end())
        throw std::runtime_error(path + ": no column '" + name +
                                 "' (a timeseries.csv of biped simulate or biped reproduce has " + needed + ")");
      out.push_back({it->second, &f, j});
    }
  }
  return out;
}

double cellValue(const Field& f, const std::string& cell, const std::string& where) {
  if (f.kind == Kind::Stance) {
    try {
      return stanceFromString(cell) == Stance::Right ? 0.0 : 1.0;
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  const char* begin = cell.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE) throw std::runtime_error(where + ": '" + cell + "' is not a number");
  // A damaged file's NaN or infinity would reach the animation's page and break its data.
  if (!std::isfinite(v)) throw std::runtime_error(where + ": '" + cell + "' is not a finite number");
  if (f.kind == Kind::Integer && (v != std::floor(v) || std::abs(v) > 1e9))
    throw std::runtime_error(where + ": '" + cell + "' is not a step number (an integer up to 1e9)");
  return v;
}

}  // namespace

std::vector<TimeseriesColumn> timeseriesColumns(int dof, const ControlOutputs& outputs) { return columnsOf(dof, &outputs); }

std::vector<TimeseriesColumn> timeseriesColumns(const SimulationResult& r) {
  return timeseriesColumns(static_cast<int>(r.metrics.rms_error.size()), r.control_outputs);
}

std::size_t maxTimeseriesColumns(int dof) { return columnsOf(dof, nullptr).size(); }

std::string timeseriesColumnsMarkdown() {
  std::string md = "| column | unit | meaning |\n|---|---|---|\n";
  for (const Field& f : timeseriesFields()) {
    md += std::string("| `") + f.name + (f.per_joint ? "<j>" : "") + "` | " + (*f.unit ? f.unit : "-") + " | " +
          withJoint(f.description, "<j>") + " |\n";
  }
  return md;
}

json summaryJson(const ScenarioRun& run) {
  const SimulationResult& r = run.result;
  json j;
  j["configuration"] = run.configuration;
  j["status"] = toString(r.status);
  j["error"] = r.error;
  j["fell"] = r.fell;
  j["fall_time"] = r.fell ? json(r.fall_time) : json(nullptr);
  j["end_time"] = r.end_time;
  j["samples"] = r.samples;
  j["steps_completed"] = r.steps_completed;
  j["rms_error"] = actuated(r.metrics.rms_error);
  j["max_abs_error"] = actuated(r.metrics.max_error);
  j["peak_abs_torque"] = toJson(r.metrics.peak_torque);
  j["positive_work"] = toJson(r.metrics.positive_work);
  j["rms_gamma"] = actuated(r.metrics.rms_gamma);
  j["rms_gamma_minus_gamma_hat"] = actuated(r.metrics.rms_gamma_error);
  // The observer study (docs/experiments.md): RMS(Gamma - Gamma_hat) / RMS(Gamma) per joint (null
  // where Gamma is 0) and the largest ||W_hat_l|| of the run (null without SRWNNs).
  j["gamma_ratio"] = json::array();
  for (int i = 1; i < r.metrics.rms_gamma.size(); ++i)
    j["gamma_ratio"].push_back(r.metrics.rms_gamma[i] > 0.0 ? json(r.metrics.rms_gamma_error[i] / r.metrics.rms_gamma[i])
                                                            : json(nullptr));
  j["max_weight_norm"] = r.control_outputs.weight_norms && r.metrics.max_weight_norm.size() > 0
                             ? actuated(r.metrics.max_weight_norm)
                             : json(nullptr);
  j["stance_toe_angle"] = {{"rms_actual_minus_planned", r.metrics.rms_error[0]},
                           {"max_abs_actual_minus_planned", r.metrics.max_error[0]}};
  j["toe_moment_required"] = toeMomentSummary(r);
  j["touchdowns"] = touchdownsJson(r.touchdowns);
  // m: the deepest the swing contact was below the ground at an impact (null: no touchdown).
  json deepest = nullptr;
  for (const TouchdownRecord& td : r.touchdowns)
    if (deepest.is_null() || td.penetration_m > deepest.get<double>()) deepest = td.penetration_m;
  j["max_touchdown_penetration"] = deepest;
  j["contact"] = contactJson(r);
  j["actuators"] = actuatorsJson(run);
  j["joint_limits"] = jointLimitsJson(run);
  j["ground"] = groundJson(run);
  j["clamped_links"] = json::array();
  for (std::size_t i = 0; i < r.link_names.size(); ++i)
    if (r.clamped_links_mask & (1u << i)) j["clamped_links"].push_back(r.link_names[i]);
  j["wall_time"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0 ? r.end_time / r.wall_time_s : 0.0;
  return j;
}

void writeRunOutputs(const ScenarioRun& run, const std::string& directory) {
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  const std::vector<TimeseriesColumn> columns = timeseriesColumns(run.result);
  const bool hdf5 = run.record_format == SimulationSettings::RecordFormat::Hdf5;
  const std::string file = hdf5 ? "timeseries.h5" : "timeseries.csv";
  const fs::path dir(directory);
  // The three files appear together or not at all: each completed (written, checked, on disk)
  // under a temporary name before any replaces its predecessor, so a failure keeps the previous
  // run's files whole and never mixes them with this one's. summary.json is the mark of a
  // complete run directory: the previous one is removed before the first rename and the new one
  // renamed last, so a kill between the renames (SIGKILL, a power cut) leaves a time series
  // without a summary, never a summary beside another run's time series.
  AtomicFile series((dir / file).string(), hdf5 ? std::ios::out | std::ios::binary : std::ios::out);
  if (hdf5)
    writeTimeseriesHdf5(run.result, columns, series.stream(), (dir / file).string());
  else
    writeTimeseriesCsv(run.result, columns, series.stream());
  AtomicFile sidecar((dir / "timeseries.columns.json").string());
  sidecar.stream() << sidecarJson(columns, file).dump(1) << "\n";
  AtomicFile summary((dir / "summary.json").string());
  summary.stream() << summaryJson(run).dump(1) << "\n";
  series.complete();
  sidecar.complete();
  summary.complete();
  std::error_code ignored;
  fs::remove(dir / "summary.json", ignored);
  series.publish();
  sidecar.publish();
  summary.publish();
  // A run written over another in the other format leaves one time series, not two.
  fs::remove(dir / (hdf5 ? "timeseries.csv" : "timeseries.h5"), ignored);
}

std::string timeseriesFile(const std::string& run_directory) {
  namespace fs = std::filesystem;
  for (const char* name : {"timeseries.h5", "timeseries.csv"})
    if (fs::exists(fs::path(run_directory) / name)) return (fs::path(run_directory) / name).string();
  return {};
}

Timeseries readTimeseries(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".h5" ? readTimeseriesHdf5(path) : readTimeseriesCsv(path);
}

Timeseries readTimeseriesCsv(const std::string& path) {
  const std::optional<std::string> text = readTextFile(path);
  if (!text) throw std::runtime_error(path + ": cannot read");
  std::istringstream in(*text);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty (no header line)");
  const std::vector<std::string> header = splitCsvLine(line);
  int dof = 0;
  const std::vector<ReadColumn> columns = readColumns(header, path, dof);
  Timeseries records;
  for (long line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = splitCsvLine(line);
    const std::string where = path + ":" + std::to_string(line_number);
    if (cells.size() < header.size())
      throw std::runtime_error(where + ": " + std::to_string(cells.size()) + " values, the header has " +
                               std::to_string(header.size()));
    SampleRecord s;
    s.q.resize(dof);
    s.q_d.resize(dof);
    for (const ReadColumn& c : columns)
      c.field->set(s, c.joint, cellValue(*c.field, cells[c.index], where + ": column " + header[c.index]));
    records.push_back(s);
  }
  if (records.empty()) throw std::runtime_error(path + ": no samples (only the header)");
  return records;
}

}  // namespace biped
