// The Python module `biped` (docs/python.md): the robot and its nominal and actual dynamics, the
// gaits, scenario runs and sweep results of the `biped` command line, with numpy arrays in and
// out. A front end like experiments/cli/, over the same session (experiments/engine/session.hpp)
// and run outputs, so a result from Python is the result of the command line, and errors carry the
// command line's messages (translated to biped.Error subclasses at the bottom of this file).
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"
#include "biped/model/robot_export.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/parameters.hpp"
#include "biped/support/text_file.hpp"
#include "controllers/controller_gains.hpp"
#include "controllers/controller_registry.hpp"
#include "controllers/plugin_loader.hpp"
#include "experiments/batch/sweep_common.hpp"
#include "experiments/batch/sweep_results.hpp"
#include "biped/support/writable_path.hpp"
#include "experiments/engine/run_outputs.hpp"
#include "experiments/engine/scenario.hpp"
#include "experiments/engine/session.hpp"
#include "gaits/builtin_gaits.hpp"
#include "gaits/periodic_gait_file.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;
using json = nlohmann::ordered_json;

namespace biped {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Conversions

py::array_t<double> vectorArray(const VectorN& v) {
  py::array_t<double> a(v.size());
  auto w = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
  return a;
}

py::array_t<double> matrixArray(const MatrixN& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  return a;
}

py::array_t<double> pointArray(const Point2& p) {
  py::array_t<double> a(2);
  a.mutable_at(0) = p.x();
  a.mutable_at(1) = p.y();
  return a;
}

// A joint vector from Python (list, tuple, numpy array): one finite value per joint, in the same
// range as the command line's option (`biped model --q`: [-100, 100], --qdot: [-1e4, 1e4]).
VectorN jointVector(const py::handle& obj, int dof, const std::string& name, double lo, double hi) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw std::invalid_argument(name + ": expected an array of " + std::to_string(dof) + " numbers");
  if (a.ndim() != 1 || a.shape(0) != dof)
    throw std::invalid_argument(name + ": expected " + std::to_string(dof) + " values (joints 0.." + std::to_string(dof - 1) +
                                " of the robot), got shape (" +
                                [&] {
                                  std::string s;
                                  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
                                  return s + (a.ndim() == 1 ? "," : "");
                                }() + ")");
  VectorN v(dof);
  for (int i = 0; i < dof; ++i) v[i] = requireFinite(a.at(i), "", name + "[" + std::to_string(i) + "]", lo, hi);
  return v;
}

VectorN jointVectorOrZero(const py::object& obj, int dof, const std::string& name, double lo, double hi) {
  return obj.is_none() ? VectorN(VectorN::Zero(dof)) : jointVector(obj, dof, name, lo, hi);
}

py::object toPython(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(toPython(e));
      return std::move(l);
    }
    case json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = toPython(v);
      return std::move(d);
    }
    default: return py::none();
  }
}

// A value from Python as the text the command line would take after `key=` (--set key=value):
// text as given, true/false, integers in decimal, floats in the shortest text that reads back as
// the same double, lists and arrays comma-separated ("700,300,...", like --set controller.K1=...).
std::string settingText(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::array>(v) && py::cast<py::array>(v).ndim() == 0) return settingText(v.attr("item")(), key);
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::array>(v)) {
    std::string out;
    for (const py::handle e : py::iter(v)) out += (out.empty() ? "" : ",") + settingText(e, key);
    return out;
  }
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, py::module_::import("numpy").attr("bool_")))
    return py::cast<bool>(v) ? "true" : "false";
  if (!py::isinstance<py::float_>(v) && PyIndex_Check(v.ptr())) {
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
    if (!index) throw py::error_already_set();
    return py::str(index).cast<std::string>();
  }
  if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) return shortestText(py::cast<double>(v));
  throw std::invalid_argument(key + ": a " + py::str(py::type::of(v).attr("__name__")).cast<std::string>() +
                              " is not a valid value; give a string, number, boolean or list of numbers");
}

// Overrides as ordered (key, value) text pairs: a dict {key: value} (in its order), or a list of
// "key=value" strings exactly as given to --set.
std::vector<std::pair<std::string, std::string>> settings(const py::object& overrides) {
  std::vector<std::pair<std::string, std::string>> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [k, v] : overrides.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw std::invalid_argument("overrides: keys must be strings, got " + std::string(py::repr(k)));
      const std::string key = k.cast<std::string>();
      out.emplace_back(key, settingText(v, key));
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides))
    throw std::invalid_argument("overrides: give a dict {key: value} or a list of 'key=value' strings, not one string");
  for (const py::handle e : py::iter(overrides)) {
    if (!py::isinstance<py::str>(e)) throw std::invalid_argument("overrides: a list must hold 'key=value' strings, got " + std::string(py::repr(e)));
    out.push_back(parseAssignment(e.cast<std::string>()));
  }
  return out;
}

std::map<std::string, std::string> parameterMap(const py::object& parameters) {
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : settings(parameters))
    if (!out.emplace(k, v).second) throw ParameterError("--set " + k + " is given twice");
  return out;
}

std::vector<std::string> stringList(const py::object& obj, const std::string& name) {
  std::vector<std::string> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) return {py::str(obj).cast<std::string>()};
  for (const py::handle e : py::iter(obj)) {
    if (!py::isinstance<py::str>(e) && !py::hasattr(e, "__fspath__"))
      throw std::invalid_argument(name + ": expected paths, got " + std::string(py::repr(e)));
    out.push_back(py::str(e).cast<std::string>());
  }
  return out;
}

std::string pathText(const py::object& obj) {
  return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
}

// ---------------------------------------------------------------------------------------------
// Robots

// "nine_link" and "rabbit" name the shipped robots; anything else is a robot file.
std::string robotPath(const std::string& robot) {
  if (robot.empty() || robot == "nine_link") return defaultRobotPath();
  if (robot == "rabbit") return rabbitRobotPath();
  return robot;
}

// A robot: its constant model, built once; each evaluation is a cheap view of a stance and level.
struct PyRobot {
  std::shared_ptr<const RobotModel> model;
  const RobotDescription& robot() const { return model->description(); }

  BipedDynamics dynamics(const std::string& stance, double alpha, double beta) const {
    return BipedDynamics(model, stanceFromString(stance),
                         {requireFinite(alpha, "", "alpha", 0.0, 1e3), requireFinite(beta, "", "beta", 0.0, 1e3)});
  }
  int dof() const { return model->dof(); }
};

PyRobot makeRobot(const py::object& robot, const std::optional<std::string>& mass_policy, const std::optional<double>& mass_floor,
                  const std::optional<bool>& mass_rate_term) {
  RobotDescription description = loadRobotDescription(robotPath(robot.is_none() ? std::string() : pathText(robot)));
  if (mass_policy) description.mass_policy = massPolicyFromString(*mass_policy);
  if (mass_floor) description.mass_floor_kg = requireFinite(*mass_floor, "", "mass_floor", 0.0, 1e5, LowerBound::Exclusive);
  if (mass_rate_term) description.mass_rate_term = *mass_rate_term;
  return {RobotModel::make(std::move(description))};
}

// A robot argument: a Robot, a name or path, or None (the nine-link robot).
std::shared_ptr<const RobotModel> robotArgument(const py::object& robot) {
  if (robot.is_none()) return RobotModel::make(loadRobotDescription(defaultRobotPath()));
  if (py::isinstance<PyRobot>(robot)) return robot.cast<const PyRobot&>().model;
  return RobotModel::make(loadRobotDescription(robotPath(pathText(robot))));
}

py::dict termsDict(const DynamicsTerms& t) {
  py::dict d;
  d["M"] = matrixArray(t.M);
  d["C"] = vectorArray(t.C);
  d["G"] = vectorArray(t.G);
  d["F"] = vectorArray(t.F);
  return d;
}

std::vector<std::string> treeLinkNames(const PyRobot& r, const BipedDynamics& dyn) {
  std::vector<std::string> names;
  for (int p = 0; p < r.dof(); ++p) names.push_back(r.robot().links[dyn.chain().physical_link[p]].name);
  return names;
}

py::array_t<double> pointsArray(const std::array<Point2, kMaxDof>& points, int n) {
  py::array_t<double> a({n, 2});
  auto w = a.mutable_unchecked<2>();
  for (int i = 0; i < n; ++i) {
    w(i, 0) = points[i].x();
    w(i, 1) = points[i].y();
  }
  return a;
}

// ---------------------------------------------------------------------------------------------
// Registries: what `biped list` prints, as data

const char* kindName(ParameterSpec::Kind k) {
  switch (k) {
    case ParameterSpec::Kind::Real: return "real";
    case ParameterSpec::Kind::Integer: return "integer";
    case ParameterSpec::Kind::Boolean: return "boolean";
    case ParameterSpec::Kind::Text: return "text";
    case ParameterSpec::Kind::RealList: return "real list";
  }
  return "?";
}

template <class Registry>
py::dict registryDict(const Registry& registry) {
  py::dict out;
  for (const auto& e : registry.entries()) {
    py::dict parameters;
    for (const ParameterSpec& p : e.parameters) {
      py::dict spec;
      spec["kind"] = kindName(p.kind);
      spec["default"] = p.default_value;
      spec["unit"] = p.unit;
      spec["doc"] = p.doc;
      spec["min"] = p.min > -1e299 ? py::object(py::float_(p.min)) : py::object(py::none());
      spec["max"] = p.max < 1e299 ? py::object(py::float_(p.max)) : py::object(py::none());
      if (!p.choices.empty()) spec["choices"] = p.choices;
      if (p.kind == ParameterSpec::Kind::RealList && p.list_size > 0) spec["size"] = p.list_size;
      parameters[py::str(p.name)] = spec;
    }
    py::dict entry;
    entry["summary"] = e.summary;
    entry["parameters"] = parameters;
    out[py::str(e.name)] = entry;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Gaits

struct PyGait {
  std::string name;
  std::map<std::string, std::string> resolved;
  std::shared_ptr<const gaits::Gait> gait;
};

PyGait makeGait(const std::string& name, const py::object& parameters, const py::object& robot) {
  PyGait g;
  g.name = name;
  gaits::GaitRegistry registry("gait");
  gaits::registerBuiltinGaits(registry, robotArgument(robot));
  const std::map<std::string, std::string> overrides = parameterMap(parameters);
  g.resolved = registry.resolve(name, overrides).asText();
  g.gait = registry.create(name, overrides);
  return g;
}

// The times `biped gait --dt DT` writes: min(i DT, duration) for i = 0 .. round(duration / DT).
py::array_t<double> gaitTimes(const PyGait& g, double dt) {
  requireFinite(dt, "", "dt", 1e-6, 1.0);
  const long samples = std::lround(g.gait->duration() / dt);
  py::array_t<double> a(samples + 1);
  auto w = a.mutable_unchecked<1>();
  for (long i = 0; i <= samples; ++i) w(i) = std::min(i * dt, g.gait->duration());
  return a;
}

// The reference at each time (the nominal schedule, as the CSV of `biped gait`): q, qdot, qddot
// (samples x n), step, stance, phase, and the planned hip and swing toe-tip positions (samples x 2).
py::dict sampleGait(const PyGait& g, const py::object& times) {
  const auto t = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(times);
  if (!t || t.ndim() > 1) throw std::invalid_argument("times: expected a number or a one-dimensional array of times in s");
  const bool scalar = t.ndim() == 0;
  const py::ssize_t m = scalar ? 1 : t.shape(0);
  const double* tp = t.data();
  const int n = static_cast<int>(g.gait->sample(0, 0.0).q_d.size());
  py::array_t<double> q({m, static_cast<py::ssize_t>(n)}), qd({m, static_cast<py::ssize_t>(n)}),
      qdd({m, static_cast<py::ssize_t>(n)}), hip({m, py::ssize_t(2)}), tip({m, py::ssize_t(2)}), phase(m), tt(m);
  py::array_t<long> step(m);
  py::list stance;
  auto wq = q.mutable_unchecked<2>();
  auto wqd = qd.mutable_unchecked<2>();
  auto wqdd = qdd.mutable_unchecked<2>();
  auto wh = hip.mutable_unchecked<2>();
  auto wt = tip.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < m; ++i) {
    const double ti = requireFinite(tp[i], "", "times[" + std::to_string(i) + "]", -1e300, 1e300);
    const int k = g.gait->stepAt(ti);
    const double s = ti - g.gait->stepStartTime(k);
    const gaits::GaitSample gs = g.gait->sample(k, s);
    const gaits::CartesianSample c = g.gait->cartesian(k, s);
    for (int j = 0; j < n; ++j) {
      wq(i, j) = gs.q_d[j];
      wqd(i, j) = gs.qdot_d[j];
      wqdd(i, j) = gs.qddot_d[j];
    }
    wh(i, 0) = c.hip.x();
    wh(i, 1) = c.hip.y();
    wt(i, 0) = c.swing_toe_tip.x();
    wt(i, 1) = c.swing_toe_tip.y();
    phase.mutable_at(i) = gs.phase;
    step.mutable_at(i) = gs.step;
    tt.mutable_at(i) = ti;
    stance.append(toString(gs.stance));
  }
  py::module_ np = py::module_::import("numpy");
  py::dict d;
  d["t"] = tt;
  if (scalar) {
    d["t"] = tt[py::int_(0)];
    d["q"] = q[py::int_(0)];
    d["qdot"] = qd[py::int_(0)];
    d["qddot"] = qdd[py::int_(0)];
    d["step"] = step[py::int_(0)];
    d["stance"] = stance[0];
    d["phase"] = phase[py::int_(0)];
    d["hip"] = hip[py::int_(0)];
    d["swing_toe_tip"] = tip[py::int_(0)];
  } else {
    d["q"] = q;
    d["qdot"] = qd;
    d["qddot"] = qdd;
    d["step"] = step;
    d["stance"] = np.attr("array")(stance, "dtype"_a = "<U5");
    d["phase"] = phase;
    d["hip"] = hip;
    d["swing_toe_tip"] = tip;
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// Scenario runs

// The first call with plugins makes this module's symbols global: a plugin resolves the
// project's functions against the process (plugin_api.hpp), and Python loads extension modules
// with RTLD_LOCAL, which hides them. dlopen(RTLD_NOLOAD | RTLD_GLOBAL) of the loaded module
// promotes it without loading anything.
void exposeSymbolsForPlugins() {
  static std::once_flag once;
  std::call_once(once, [] {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void*>(&exposeSymbolsForPlugins), &info) || !info.dli_fname)
      throw PluginError("cannot find the biped module's own file to make its symbols visible to plugins");
    if (!dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL))
      throw PluginError(std::string("cannot make the biped module's symbols visible to plugins: ") + dlerror());
  });
}

struct PyRun {
  ScenarioRun run;
  std::string controller, gait;
  // Built on first access (with the GIL).
  py::object summary, timeseries, columns, diagnostics;
};

// The columns of timeseries.csv as arrays, from the one column table (run_outputs.hpp): an empty
// cell there is NaN here, the step an integer array, the stance a string array.
py::object timeseriesDict(const SimulationResult& r) {
  py::dict d;
  const std::size_t m = r.records.size();
  for (const TimeseriesColumn& column : timeseriesColumns(r)) {
    const TimeseriesField& f = *column.field;
    if (f.kind == TimeseriesField::Kind::Stance) {
      py::list stance;
      for (const SampleRecord& s : r.records) stance.append(toString(s.stance));
      d[py::str(column.name)] = py::module_::import("numpy").attr("array")(stance, "dtype"_a = "<U5");
    } else if (f.kind == TimeseriesField::Kind::Integer) {
      py::array_t<long> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = static_cast<long>(f.get(r.records[i], column.joint));
      d[py::str(column.name)] = a;
    } else {
      py::array_t<double> a(static_cast<py::ssize_t>(m));
      double* w = a.mutable_data();
      for (std::size_t i = 0; i < m; ++i) w[i] = column.has_values ? f.get(r.records[i], column.joint) : kNaN;
      d[py::str(column.name)] = a;
    }
  }
  return std::move(d);
}

py::object columnsList(const SimulationResult& r) {
  py::list l;
  for (const TimeseriesColumn& c : timeseriesColumns(r)) {
    py::dict d;
    d["name"] = c.name;
    d["unit"] = c.unit;
    d["description"] = c.description;
    l.append(d);
  }
  return std::move(l);
}

py::object diagnosticsDict(const SimulationResult& r) {
  py::dict d;
  for (std::size_t k = 0; k < r.diagnostic_names.size(); ++k) {
    py::array_t<double> a(static_cast<py::ssize_t>(r.records.size()));
    for (std::size_t i = 0; i < r.records.size(); ++i) a.mutable_at(i) = r.records[i].diagnostics[k];
    d[py::str(r.diagnostic_names[k])] = a;
  }
  return std::move(d);
}

std::shared_ptr<PyRun> simulate(const py::object& scenario, const py::object& overrides, const py::object& controller,
                                const py::object& gait, const py::object& robot, const py::object& seed,
                                const py::object& plugins, const py::object& out, bool check) {
  // Everything from Python first (with the GIL), then the run without it.
  ScenarioRequest request;
  if (!scenario.is_none()) request.scenario_file = pathText(scenario);
  if (!controller.is_none()) request.controller = controller.cast<std::string>();
  if (!gait.is_none()) request.gait = gait.cast<std::string>();
  if (!robot.is_none()) request.robot = robotPath(pathText(robot));
  if (!seed.is_none())
    request.seed = static_cast<unsigned long>(requireInteger(settingText(seed, "seed"), "", "seed", 0, 4294967295.0));
  request.settings = settings(overrides);
  const std::vector<std::string> plugin_paths = stringList(plugins, "plugins");
  const std::string out_dir = out.is_none() ? std::string() : pathText(out);
  if (!plugin_paths.empty()) exposeSymbolsForPlugins();

  auto result = std::make_shared<PyRun>();
  {
    py::gil_scoped_release release;
    // biped simulate (experiments/cli/cli_simulate.cpp), step by step.
    Session session(plugin_paths);
    const Scenario s = session.scenario(request);
    if (!out_dir.empty()) requireWritableDirectory(out_dir, "out");
    result->run = session.run(s);
    result->controller = s.controller;
    result->gait = s.gait;
    if (!out_dir.empty()) writeRunOutputs(result->run, out_dir);
  }
  const SimulationResult& r = result->run.result;
  if (check && stoppedShortOfResult(r))
    throw std::runtime_error("run stopped: " + r.error + (out_dir.empty() ? "" : " (partial results written)"));
  return result;
}

// ---------------------------------------------------------------------------------------------
// Sweep results

std::filesystem::path resultsFile(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (fs::is_directory(p)) {
    if (!fs::exists(p / "results.jsonl"))
      throw SweepError(path + ": no results.jsonl; not an output directory of biped sweep (or no run has finished)");
    return p / "results.jsonl";
  }
  if (!fs::exists(p)) throw SweepError(path + ": no such sweep directory or results file");
  return p;
}

std::vector<json> sweepRows(const std::string& path) {
  const std::filesystem::path file = resultsFile(path);
  ResultsFile results = readResults(file.string());
  if (results.torn_bytes) {
    const std::string message = file.string() + " ends with a partial row (" + std::to_string(results.torn_bytes) +
                                " bytes, a write cut short), ignored";
    PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1);
  }
  // Run order: rows are appended in completion order (--jobs N, resumed sweeps).
  std::stable_sort(results.rows.begin(), results.rows.end(), [](const json& a, const json& b) {
    const bool ha = a.contains("index") && a["index"].is_number(), hb = b.contains("index") && b["index"].is_number();
    if (ha != hb) return ha;
    return ha && a["index"].get<double>() < b["index"].get<double>();
  });
  return std::move(results.rows);
}

py::list rowsList(const std::vector<json>& rows) {
  py::list l;
  for (const json& row : rows) l.append(toPython(row));
  return l;
}

// Rows flattened with dotted keys ("metrics.rms_error"); a null where other rows have an object
// (metrics of an errored run) is a missing value of each of that object's keys.
void flatten(const json& j, const std::string& prefix, std::vector<std::string>& order, std::map<std::string, const json*>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) {
      flatten(v, key, order, out);
      continue;
    }
    if (!out.count(key) && std::find(order.begin(), order.end(), key) == order.end()) order.push_back(key);
    out[key] = &v;
  }
}

py::dict sweepTable(const std::vector<json>& rows) {
  std::vector<std::string> order;
  std::vector<std::map<std::string, const json*>> flat(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) flatten(rows[i], "", order, flat[i]);
  // Drop a key that is an object's name in other rows (its null stands for the missing object).
  std::vector<std::string> keys;
  for (const std::string& k : order) {
    const bool parent = std::any_of(order.begin(), order.end(), [&](const std::string& o) { return o.rfind(k + ".", 0) == 0; });
    if (!parent) keys.push_back(k);
  }
  py::module_ np = py::module_::import("numpy");
  py::dict table;
  const std::size_t m = rows.size();
  for (const std::string& key : keys) {
    std::vector<const json*> v(m, nullptr);
    for (std::size_t i = 0; i < m; ++i)
      if (auto it = flat[i].find(key); it != flat[i].end() && !it->second->is_null()) v[i] = it->second;
    const bool any = std::any_of(v.begin(), v.end(), [](const json* e) { return e != nullptr; });
    const bool all = std::all_of(v.begin(), v.end(), [](const json* e) { return e != nullptr; });
    auto every = [&](auto pred) { return any && std::all_of(v.begin(), v.end(), [&](const json* e) { return !e || pred(*e); }); };
    py::object column;
    if (all && every([](const json& e) { return e.is_number_integer(); })) {
      py::array_t<long long> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = v[i]->get<long long>();
      column = a;
    } else if (every([](const json& e) { return e.is_number(); })) {
      py::array_t<double> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = v[i] ? v[i]->get<double>() : kNaN;
      column = a;
    } else if (all && every([](const json& e) { return e.is_boolean(); })) {
      py::array_t<bool> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = v[i]->get<bool>();
      column = a;
    } else if (all && every([](const json& e) { return e.is_string(); })) {
      py::list l;
      for (const json* e : v) l.append(e->get<std::string>());
      column = np.attr("array")(l, "dtype"_a = "str");
    } else {
      // Lists of numbers of one length: a (rows x length) array, NaN for a missing row or null.
      std::size_t length = 0;
      const bool numeric_lists = every([&](const json& e) {
        if (!e.is_array() || e.empty()) return false;
        if (length == 0) length = e.size();
        return e.size() == length && std::all_of(e.begin(), e.end(), [](const json& x) { return x.is_number() || x.is_null(); });
      });
      if (numeric_lists) {
        py::array_t<double> a({static_cast<py::ssize_t>(m), static_cast<py::ssize_t>(length)});
        auto w = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < m; ++i)
          for (std::size_t j = 0; j < length; ++j)
            w(i, j) = v[i] && !(*v[i])[j].is_null() ? (*v[i])[j].get<double>() : kNaN;
        column = a;
      } else {
        py::array a = np.attr("empty")(m, "dtype"_a = "object");
        for (std::size_t i = 0; i < m; ++i) a[py::int_(i)] = v[i] ? toPython(*v[i]) : py::object(py::none());
        column = a;
      }
    }
    table[py::str(key)] = column;
  }
  return table;
}

json readJsonFile(const std::filesystem::path& path) {
  const std::optional<std::string> text = readTextFile(path.string());
  if (!text) throw SweepError(path.string() + ": cannot read");
  try {
    return json::parse(*text);
  } catch (const json::exception& e) {
    throw SweepError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

// ---------------------------------------------------------------------------------------------
// Errors

PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_run_error = nullptr;
PyObject* g_unphysical_error = nullptr;
PyObject* g_plugin_error = nullptr;

PyObject* newException(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string qualified = std::string("biped.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

}  // namespace
}  // namespace biped

using biped::PyGait;
using biped::PyRobot;
using biped::PyRun;

PYBIND11_MODULE(biped, m) {
  namespace b = biped;
  m.doc() =
      "biped: simulation and control workbench for planar biped robots (docs/python.md).\n\n"
      "Robot (dynamics at a state), Gait (reference trajectories), simulate (a scenario run: time\n"
      "series and summary as in timeseries.csv and summary.json), read_sweep / sweep_table (sweep\n"
      "results). Errors are biped.Error (InputError: a ValueError; RunError, UnphysicalModelError,\n"
      "PluginError: RuntimeErrors) with the messages of the biped command line.";
  m.attr("__version__") = BIPED_VERSION;
  m.def("data_directory", [] { return biped::dataDirectory().string(); },
        "The data folder in use (robots, gains, scenarios; docs/installing.md): $BIPED_DATA_DIR, else\n"
        "share/biped beside the installed module or the build tree. Raises RunError when none is found.");

  // --- errors ------------------------------------------------------------------------------
  b::g_error = b::newException(m, "Error", py::make_tuple(py::handle(PyExc_Exception)),
                               "Every error of the biped module; the message is the biped command line's.");
  b::g_input_error = b::newException(
      m, "InputError", py::make_tuple(py::handle(b::g_error), py::handle(PyExc_ValueError)),
      "A bad input: an unknown or malformed scenario key, parameter, name or value, a defective robot, gains, "
      "gait, scenario or sweep file (the command line exits 2 for these).");
  b::g_run_error = b::newException(m, "RunError", py::make_tuple(py::handle(b::g_error), py::handle(PyExc_RuntimeError)),
                                   "A failure while running or writing: an output that cannot be written, a run "
                                   "stopped (simulate(check=True)), a gait design that failed.");
  b::g_unphysical_error = b::newException(
      m, "UnphysicalModelError", py::make_tuple(py::handle(b::g_error), py::handle(PyExc_RuntimeError)),
      "The actual model cannot be evaluated at that time: a negative actual mass under mass_policy 'error', or an "
      "actual inertia matrix that is not positive definite.");
  b::g_plugin_error = b::newException(m, "PluginError", py::make_tuple(py::handle(b::g_error), py::handle(PyExc_RuntimeError)),
                                      "A controller plugin that cannot be loaded.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const b::UnphysicalModelError& e) {
      PyErr_SetString(b::g_unphysical_error, e.what());
    } catch (const b::PluginError& e) {
      PyErr_SetString(b::g_plugin_error, e.what());
    } catch (const b::RobotFileError& e) {
      PyErr_SetString(b::g_input_error, e.what());
    } catch (const b::GainsFileError& e) {
      PyErr_SetString(b::g_input_error, e.what());
    } catch (const b::gaits::GaitFileError& e) {
      PyErr_SetString(b::g_input_error, e.what());
    } catch (const b::TextFileError& e) {
      PyErr_SetString(b::g_input_error, e.what());
    } catch (const std::invalid_argument& e) {  // ParameterError, ScenarioError, SweepError, NumericInputError
      PyErr_SetString(b::g_input_error, e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(b::g_run_error, e.what());
    }
  });

  // --- robots ------------------------------------------------------------------------------
  py::class_<PyRobot>(m, "Robot",
                      "A robot file: its structure and numbers, and its nominal and actual dynamics at a state.\n\n"
                      "Robot(robot='nine_link', *, mass_policy=None, mass_floor=None, mass_rate_term=None)\n"
                      "robot: 'nine_link' (Table 1 of the paper), 'rabbit', or the path of a robot TOML file.\n"
                      "mass_policy ('error' | 'clamp' | 'allow'), mass_floor (kg), mass_rate_term (bool): override\n"
                      "the file's actual_model settings (as biped model --mass-policy/--mass-floor).")
      .def(py::init(&b::makeRobot), "robot"_a = "nine_link", py::kw_only(), "mass_policy"_a = py::none(),
           "mass_floor"_a = py::none(), "mass_rate_term"_a = py::none())
      .def_property_readonly("name", [](const PyRobot& r) { return r.robot().name; })
      .def_property_readonly("source", [](const PyRobot& r) { return r.robot().source; }, "the robot file")
      .def_property_readonly("dof", &PyRobot::dof, "number of joints = coordinates n")
      .def_property_readonly("joint_names", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& j : r.robot().joints) v.push_back(j.name);
        return v;
      }, "coordinate names q0..q(n-1), in the robot file's reference stance")
      .def_property_readonly("actuated", [](const PyRobot& r) {
        py::array_t<bool> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().joints[i].actuated;
        return a;
      }, "bool per joint")
      .def_property_readonly("actuated_joints", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& j : r.robot().joints)
          if (j.actuated) v.push_back(j.name);
        return v;
      })
      .def_property_readonly("link_names", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& l : r.robot().links) v.push_back(l.name);
        return v;
      }, "link i is the child of joint i (reference stance)")
      .def_property_readonly("gravity", [](const PyRobot& r) { return r.robot().gravity_mps2; }, "m/s^2")
      .def_property_readonly("nominal_masses", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().links[i].mass_nominal_kg;
        return a;
      }, "kg, per link (link order)")
      .def_property_readonly("actual_mass_expressions", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& l : r.robot().links) v.push_back(l.mass_actual_kg.text());
        return v;
      }, "the actual masses as written in the file (functions of t), per link")
      .def_property_readonly("link_lengths", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().links[i].length_m;
        return a;
      }, "m, per link")
      .def_property_readonly("inertias", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().links[i].inertia_kgm2;
        return a;
      }, "kg m^2 about the centre of mass, per link")
      .def_property_readonly("torque_limits", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().joints[i].torque_limit_Nm;
        return a;
      }, "N m per joint (inf: none)")
      .def_property_readonly("joint_limits", [](const PyRobot& r) {
        py::array_t<double> a({r.dof(), 2});
        for (int i = 0; i < r.dof(); ++i) {
          a.mutable_at(i, 0) = r.robot().joints[i].lower_rad;
          a.mutable_at(i, 1) = r.robot().joints[i].upper_rad;
        }
        return a;
      }, "rad, (n, 2): lower, upper per joint (+-inf: none)")
      .def_property_readonly("standing_posture", [](const PyRobot& r) -> py::object {
        if (r.robot().standing_posture_rad.empty()) return py::none();
        return py::array_t<double>(static_cast<py::ssize_t>(r.robot().standing_posture_rad.size()), r.robot().standing_posture_rad.data());
      }, "q at rest standing (the hold gait's default), or None")
      .def_property_readonly("reference_stance", [](const PyRobot& r) { return b::toString(r.robot().reference_stance); })
      .def_property_readonly("mass_policy", [](const PyRobot& r) { return b::toString(r.robot().mass_policy); })
      .def_property_readonly("mass_floor", [](const PyRobot& r) { return r.robot().mass_floor_kg; }, "kg")
      .def_property_readonly("mass_rate_term", [](const PyRobot& r) { return r.robot().mass_rate_term; })
      .def("tree_link_names", [](const PyRobot& r, const std::string& stance) {
        const b::BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        return b::treeLinkNames(r, dyn);
      }, "stance"_a = "right", "the links in tree order from the stance contact (the order of masses and points)")
      .def("nominal", [](const PyRobot& r, const py::object& q, const py::object& qdot, const std::string& stance) {
        const b::BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        const b::VectorN qv = b::jointVector(q, r.dof(), "q", -100, 100);
        const b::VectorN qd = b::jointVectorOrZero(qdot, r.dof(), "qdot", -1e4, 1e4);
        b::DynamicsTerms t(r.dof());
        dyn.nominal(qv, qd, t);
        return b::termsDict(t);
      }, "q"_a, "qdot"_a = py::none(), "stance"_a = "right",
           "The nominal model at (q, qdot): dict M (n x n), C (the vector C(q, qdot) = Coriolis and centrifugal "
           "terms, i.e. 'C qdot'), G, F (friction), all numpy arrays, M qdd + C + G + F = tau.")
      .def("actual", [](const PyRobot& r, const py::object& q, const py::object& qdot, double t, double alpha, double beta,
                        const std::string& stance) {
        const b::BipedDynamics dyn = r.dynamics(stance, alpha, beta);
        const b::VectorN qv = b::jointVector(q, r.dof(), "q", -100, 100);
        const b::VectorN qd = b::jointVectorOrZero(qdot, r.dof(), "qdot", -1e4, 1e4);
        b::requireFinite(t, "", "t", 0.0, 1e6);
        const b::ActualMasses masses = dyn.actualMasses(t);  // throws per the mass policy
        b::DynamicsTerms terms(r.dof());
        dyn.actual(t, qv, qd, terms);
        py::dict d = b::termsDict(terms);
        d["masses"] = b::vectorArray(masses.kg);
        d["disturbance"] = b::vectorArray(dyn.disturbance(t));
        std::vector<std::string> clamped;
        for (int p = 0; p < r.dof(); ++p)
          if (masses.clamped_mask & (1u << p)) clamped.push_back(r.robot().links[dyn.chain().physical_link[p]].name);
        d["clamped_links"] = clamped;
        return d;
      }, "q"_a, "qdot"_a = py::none(), "t"_a = 0.0, "alpha"_a = 1.0, "beta"_a = 1.0, "stance"_a = "right",
           "The actual plant at time t and uncertainty level alpha (model deviation) and beta (disturbance): "
           "dict M, C, G, F (the barred terms; C includes the mass-rate term when mass_rate_term), masses "
           "(kg, tree order), disturbance (tau_d, N m), clamped_links. Raises UnphysicalModelError per the "
           "mass policy.")
      .def("uncertainty", [](const PyRobot& r, const py::object& q, const py::object& qdot, const py::object& tau, double t,
                             double alpha, double beta, const std::string& stance) {
        const b::BipedDynamics dyn = r.dynamics(stance, alpha, beta);
        const b::VectorN qv = b::jointVector(q, r.dof(), "q", -100, 100);
        const b::VectorN qd = b::jointVectorOrZero(qdot, r.dof(), "qdot", -1e4, 1e4);
        const b::VectorN tv = b::jointVectorOrZero(tau, r.dof(), "tau", -1e9, 1e9);
        b::requireFinite(t, "", "t", 0.0, 1e6);
        b::UncertaintyTerms u;
        dyn.uncertainty(t, qv, qd, tv, u);
        py::dict d;
        d["Pi"] = b::vectorArray(u.Pi);
        d["Gamma"] = b::vectorArray(u.Gamma);
        d["qdd_actual"] = b::vectorArray(u.qdd_actual);
        return d;
      }, "q"_a, "qdot"_a = py::none(), "tau"_a = py::none(), "t"_a = 0.0, "alpha"_a = 1.0, "beta"_a = 1.0,
           "stance"_a = "right",
           "The lumped uncertainty of eq. (1) for torque tau at time t: Pi, Gamma = -M^-1 Pi and the actual "
           "acceleration qdd_actual.")
      .def("posture", [](const PyRobot& r, const py::object& q, const std::string& stance) {
        const b::BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        const b::Posture p = dyn.posture(b::jointVector(q, r.dof(), "q", -100, 100));
        py::dict d;
        d["joints"] = b::pointsArray(p.joint, p.n);
        d["ends"] = b::pointsArray(p.end, p.n);
        d["com"] = b::pointsArray(p.com, p.n);
        d["swing_contact"] = b::pointArray(p.swing_contact);
        d["links"] = b::treeLinkNames(r, dyn);
        return d;
      }, "q"_a, "stance"_a = "right",
           "Forward kinematics, pivot at the origin: joints (proximal points), ends (distal points), com "
           "(centres of mass), each (n, 2) in tree order (links), and the swing contact point.")
      .def("kinetic_energy", [](const PyRobot& r, const py::object& q, const py::object& qdot, const std::string& stance) {
        const b::BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        return dyn.kineticEnergy(b::jointVector(q, r.dof(), "q", -100, 100), b::jointVector(qdot, r.dof(), "qdot", -1e4, 1e4));
      }, "q"_a, "qdot"_a, "stance"_a = "right", "J, nominal masses")
      .def("potential_energy", [](const PyRobot& r, const py::object& q, const std::string& stance) {
        const b::BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        return dyn.potentialEnergy(b::jointVector(q, r.dof(), "q", -100, 100));
      }, "q"_a, "stance"_a = "right", "J, nominal masses, zero at y = 0")
      .def("export", [](const PyRobot& r, const std::string& format, const std::string& stance) {
        return b::exportRobot(r.robot(), b::stanceFromString(stance), b::exportFormatFromString(format));
      }, "format"_a, "stance"_a = "right",
           "The nominal single-support tree as the text of a URDF ('urdf') or MJCF ('mjcf', MuJoCo) model, as "
           "biped export writes it: its joint angles are the robot's coordinates q, so the same q gives the same "
           "inertia matrix (docs/robot-file.md, \"Exporting a robot\").")
      .def("__repr__", [](const PyRobot& r) {
        return "biped.Robot('" + r.robot().name + "', dof=" + std::to_string(r.dof()) + ", source='" + r.robot().source + "')";
      });

  // --- registries --------------------------------------------------------------------------
  m.def("controllers", [](const py::object& robot, const py::object& plugins) {
        const std::vector<std::string> paths = b::stringList(plugins, "plugins");
        if (!paths.empty()) b::exposeSymbolsForPlugins();
        return b::registryDict(b::makeRobotContext(b::robotArgument(robot), paths)->controllers);
      }, "robot"_a = py::none(), "plugins"_a = py::none(),
        "The controllers (as biped list): {name: {summary, parameters: {name: {kind, default, unit, doc, min, max, ...}}}}; "
        "defaults from the robot's gains file.");
  m.def("gaits", [](const py::object& robot) {
        b::gaits::GaitRegistry registry("gait");
        b::gaits::registerBuiltinGaits(registry, b::robotArgument(robot));
        return b::registryDict(registry);
      }, "robot"_a = py::none(), "The gaits (as biped list), same form as controllers().");
  m.def("scenario_keys", [] { return b::scenarioKeys(); },
        "The scenario keys simulate(overrides=...) takes, besides controller, gait, controller.<p>, gait.<p>.");
  m.def("paper_scenario", [] { return b::paperScenarioPath(); }, "Path of experiments/scenarios/paper.toml (the default).");

  // --- gaits -------------------------------------------------------------------------------
  py::class_<PyGait>(m, "Gait",
                     "A reference trajectory from the gait registry (as biped gait).\n\n"
                     "Gait(name='steady', parameters=None, robot=None)\n"
                     "parameters: {key: value} as --set key=value of biped gait; robot: a Robot, a name or a path.")
      .def(py::init(&b::makeGait), "name"_a = "steady", "parameters"_a = py::none(), "robot"_a = py::none())
      .def_property_readonly("name", [](const PyGait& g) { return g.name; })
      .def_property_readonly("parameters", [](const PyGait& g) { return g.resolved; }, "every parameter, resolved, as text")
      .def_property_readonly("duration", [](const PyGait& g) { return g.gait->duration(); }, "s")
      .def_property_readonly("step_count", [](const PyGait& g) { return g.gait->stepCount(); })
      .def_property_readonly("step_durations", [](const PyGait& g) {
        py::array_t<double> a(g.gait->stepCount());
        for (int k = 0; k < g.gait->stepCount(); ++k) a.mutable_at(k) = g.gait->stepDuration(k);
        return a;
      }, "s per step")
      .def_property_readonly("step_start_times", [](const PyGait& g) {
        py::array_t<double> a(g.gait->stepCount());
        for (int k = 0; k < g.gait->stepCount(); ++k) a.mutable_at(k) = g.gait->stepStartTime(k);
        return a;
      }, "s, nominal")
      .def_property_readonly("stances", [](const PyGait& g) {
        std::vector<std::string> v;
        for (int k = 0; k < g.gait->stepCount(); ++k) v.push_back(b::toString(g.gait->stance(k)));
        return v;
      }, "stance leg per step")
      .def_property_readonly("pivots", [](const PyGait& g) {
        py::array_t<double> a({g.gait->stepCount() + 1, 2});
        for (int k = 0; k <= g.gait->stepCount(); ++k) {
          a.mutable_at(k, 0) = g.gait->pivot(k).x();
          a.mutable_at(k, 1) = g.gait->pivot(k).y();
        }
        return a;
      }, "m, world position of each step's pivot; the last: where the last swing toe lands")
      .def_property_readonly("state_dependent", [](const PyGait& g) { return g.gait->stateDependent(); },
                             "True for virtual constraints (hzd): sample() gives the reference on the nominal schedule")
      .def("times", &b::gaitTimes, "dt"_a = 0.001, "The sample times of biped gait --dt DT: 0, DT, ..., duration.")
      .def("sample", &b::sampleGait, "t"_a,
           "The reference at time(s) t on the nominal schedule: dict t, q, qdot, qddot ((len(t), n) arrays; "
           "(n,) for a scalar t), step, stance, phase, hip and swing_toe_tip ((len(t), 2), m, world frame).")
      .def("__repr__", [](const PyGait& g) {
        return "biped.Gait('" + g.name + "', steps=" + std::to_string(g.gait->stepCount()) +
               ", duration=" + b::shortestText(g.gait->duration()) + ")";
      });

  // --- runs --------------------------------------------------------------------------------
  py::class_<PyRun, std::shared_ptr<PyRun>>(m, "Run", "The result of simulate(): time series, summary, configuration.")
      .def_property_readonly("status", [](const PyRun& r) { return b::toString(r.run.result.status); },
                             "ok | fell | no-touchdown | lift-off | slip | impact-slip | no-lift-off | wall-time-limit | "
                             "timeseries-limit | error")
      .def_property_readonly("error", [](const PyRun& r) { return r.run.result.error; })
      .def_property_readonly("controller", [](const PyRun& r) { return r.controller; })
      .def_property_readonly("gait", [](const PyRun& r) { return r.gait; })
      .def_property_readonly("summary", [](PyRun& r) {
        if (!r.summary) r.summary = b::toPython(b::summaryJson(r.run));
        return r.summary;
      }, "dict: the content of summary.json")
      .def_property_readonly("configuration", [](PyRun& r) { return b::toPython(r.run.configuration); },
                             "dict: the scenario with every parameter resolved (summary['configuration'])")
      .def_property_readonly("timeseries", [](PyRun& r) {
        if (!r.timeseries) r.timeseries = b::timeseriesDict(r.run.result);
        return r.timeseries;
      }, "dict column -> numpy array, the columns of timeseries.csv (NaN where the CSV cell is empty)")
      .def_property_readonly("columns", [](PyRun& r) {
        if (!r.columns) r.columns = b::columnsList(r.run.result);
        return r.columns;
      }, "list of {name, unit, description}: timeseries.columns.json's columns")
      .def_property_readonly("diagnostics", [](PyRun& r) {
        if (!r.diagnostics) r.diagnostics = b::diagnosticsDict(r.run.result);
        return r.diagnostics;
      }, "dict: every diagnostic the controller reports, per recorded sample")
      .def("write", [](const PyRun& r, const py::object& directory) {
        const std::string dir = b::pathText(directory);
        b::requireWritableDirectory(dir, "directory");
        b::writeRunOutputs(r.run, dir);
      }, "directory"_a, "Write timeseries.csv, timeseries.columns.json and summary.json (as biped simulate --out).")
      .def("__repr__", [](const PyRun& r) {
        const auto& s = r.run.result;
        return "biped.Run(controller='" + r.controller + "', gait='" + r.gait + "', status='" + b::toString(s.status) +
               "', samples=" + std::to_string(s.samples) + ", end_time=" + b::shortestText(s.end_time) + ")";
      });

  m.def("simulate", &b::simulate, "scenario"_a = py::none(), "overrides"_a = py::none(), py::kw_only(),
        "controller"_a = py::none(), "gait"_a = py::none(), "robot"_a = py::none(), "seed"_a = py::none(),
        "plugins"_a = py::none(), "out"_a = py::none(), "check"_a = false,
        "Run one scenario, as biped simulate.\n\n"
        "scenario: a scenario TOML path (default experiments/scenarios/paper.toml); overrides: {key: value} or\n"
        "['key=value', ...], each exactly --set key=value (scenario keys, controller, gait, controller.<p>,\n"
        "gait.<p>; lists as comma-separated values), applied in order after robot, controller and gait and\n"
        "before seed (the command line's order). plugins: controller plugin paths (--plugin). out: also write\n"
        "the run's files there (--out). check: raise RunError for a run that stopped (status error,\n"
        "wall-time-limit or timeseries-limit), as the command line exits 2; by default the Run reports it in status.\n"
        "The GIL is released while the run is built and simulated: threads can run several at once.");

  // --- sweeps ------------------------------------------------------------------------------
  m.def("read_sweep", [](const py::object& path) { return b::rowsList(b::sweepRows(b::pathText(path))); }, "path"_a,
        "The rows of a sweep (DIR or DIR/results.jsonl, as biped sweep writes them) as a list of dicts, in run order "
        "(index). A partial last line (a write cut short) is dropped with a RuntimeWarning.");
  m.def("sweep_table", [](const py::object& rows_or_path) {
        if (py::isinstance<py::list>(rows_or_path) || py::isinstance<py::tuple>(rows_or_path)) {
          std::vector<json> rows;
          py::module_ js = py::module_::import("json");
          for (const py::handle row : rows_or_path) rows.push_back(json::parse(js.attr("dumps")(row).cast<std::string>()));
          return b::sweepTable(rows);
        }
        return b::sweepTable(b::sweepRows(b::pathText(rows_or_path)));
      }, "rows_or_path"_a,
        "A sweep's rows as columns: {dotted key: numpy array}, one entry per row ('parameters.alpha', 'status', "
        "'metrics.worst_rms_error', 'metrics.rms_error' as (rows, joints), ...); NaN where a row has no number.");
  m.def("read_sweep_info", [](const py::object& directory) {
        namespace fs = std::filesystem;
        const fs::path dir(b::pathText(directory));
        if (!fs::is_directory(dir)) throw b::SweepError(dir.string() + ": not a directory");
        py::dict d;
        d["sweep"] = fs::exists(dir / "sweep.json") ? b::toPython(b::readJsonFile(dir / "sweep.json")) : py::object(py::none());
        d["base_configuration"] = fs::exists(dir / "base_configuration.json")
                                      ? b::toPython(b::readJsonFile(dir / "base_configuration.json"))
                                      : py::object(py::none());
        return d;
      }, "directory"_a, "sweep.json (the expansion, fingerprint, sweep file) and base_configuration.json of a sweep directory.");
}
