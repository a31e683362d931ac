// The Python module's simulate() and Run (python_module.hpp): a scenario run through the session,
// as `biped simulate` runs it, with its time series as arrays from the one column table.
#include "experiments/python/python_module.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/writable_path.hpp"
#include "controllers/plugin_loader.hpp"
#include "experiments/engine/run_outputs.hpp"
#include "experiments/engine/session.hpp"
#include "experiments/engine/stop_request.hpp"

#include <dlfcn.h>

#include <mutex>
#include <optional>

namespace biped::python {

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

namespace {

struct PyRun {
  ScenarioRun run;
  std::string controller, gait;
  // Built on first access (with the GIL).
  py::object summary, timeseries, arrays, columns, diagnostics;
};

}  // namespace

ScenarioRequest scenarioRequest(const py::object& scenario, const py::object& overrides, const std::string& controller,
                                const py::object& gait, const py::object& robot, const py::object& seed) {
  ScenarioRequest request;
  if (!scenario.is_none()) request.scenario_file = resolveDataFile(DataFileKind::Scenario, pathText(scenario));
  request.controller = controller;
  if (!gait.is_none()) request.gait = gait.cast<std::string>();
  if (!robot.is_none()) request.robot = robotPath(pathText(robot));
  if (!seed.is_none())
    request.seed = static_cast<unsigned long>(requireInteger(settingText(seed, "seed"), "", "seed", 0, 4294967295.0));
  request.settings = settings(overrides);
  return request;
}

py::object makeRun(ScenarioRun run, std::string controller, std::string gait) {
  auto r = std::make_shared<PyRun>();
  r->run = std::move(run);
  r->controller = std::move(controller);
  r->gait = std::move(gait);
  return py::cast(r);
}

namespace {

// The columns of timeseries.csv as arrays, from the one column table (run_outputs.hpp): an empty
// cell there is NaN here, the step an integer array, the stance a string array.
py::object timeseriesDict(const SimulationResult& r) {
  py::dict d;
  const std::size_t m = r.records.size();
  for (const TimeseriesColumn& column : timeseriesColumns(r)) {
    const TimeseriesField& f = *column.field;
    if (f.kind == TimeseriesField::Kind::Stance) {
      py::list stance;
      for (std::size_t i = 0; i < m; ++i) stance.append(toString(r.records.row(i).stance()));
      d[py::str(column.name)] = py::module_::import("numpy").attr("array")(stance, "dtype"_a = "<U5");
    } else if (f.kind == TimeseriesField::Kind::Integer) {
      py::array_t<long> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = static_cast<long>(f.get(r.records.row(i), column.joint));
      d[py::str(column.name)] = a;
    } else {
      py::array_t<double> a(static_cast<py::ssize_t>(m));
      double* w = a.mutable_data();
      for (std::size_t i = 0; i < m; ++i) w[i] = column.has_values ? f.get(r.records.row(i), column.joint) : kNaN;
      d[py::str(column.name)] = a;
    }
  }
  return std::move(d);
}

// The per-joint columns as (samples, n) matrices: column j of arrays["q"] is timeseries["q<j>"].
py::object jointArraysDict(const SimulationResult& r) {
  const auto m = static_cast<py::ssize_t>(r.records.size());
  const py::ssize_t n = static_cast<py::ssize_t>(r.joint_names.size());
  std::map<std::string, py::array_t<double>> arrays;
  std::vector<std::string> order;
  for (const TimeseriesColumn& column : timeseriesColumns(r)) {
    const TimeseriesField& f = *column.field;
    if (!f.per_joint) continue;
    auto [it, added] = arrays.try_emplace(f.name, py::array_t<double>({m, n}));
    if (added) {
      order.push_back(f.name);
      std::fill(it->second.mutable_data(), it->second.mutable_data() + m * n, kNaN);
    }
    if (!column.has_values) continue;
    auto w = it->second.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < m; ++i) w(i, column.joint) = f.get(r.records.row(static_cast<std::size_t>(i)), column.joint);
  }
  py::dict d;
  for (const std::string& name : order) d[py::str(name)] = arrays.at(name);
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
    for (std::size_t i = 0; i < r.records.size(); ++i) {
      const TimeseriesRow row = r.records.row(i);
      a.mutable_at(i) = static_cast<int>(k) < row.diagnostics() ? row.diagnostic(static_cast<int>(k)) : kNaN;
    }
    d[py::str(r.diagnostic_names[k])] = a;
  }
  return std::move(d);
}

std::shared_ptr<PyRun> simulate(const py::object& scenario, const py::object& overrides, const py::object& controller,
                                const py::object& gait, const py::object& robot, const py::object& seed,
                                const py::object& plugins, const py::object& out, bool check) {
  // Everything from Python first (with the GIL), then the run without it.
  ControllerChoice choice = controllerArgument(controller);
  const ScenarioRequest request = scenarioRequest(scenario, overrides, choice.name, gait, robot, seed);
  const std::vector<std::string> plugin_paths = stringList(plugins, "plugins");
  const bool write_out = !out.is_none();  // out="" is refused by the check below, not ignored
  const std::string out_dir = write_out ? pathText(out) : std::string();
  if (!plugin_paths.empty()) exposeSymbolsForPlugins();

  // Ctrl-C during a run of a built-in controller (the GIL released, nothing in Python runs to
  // see it): in the main thread, SIGINT ends the run at its next sample as in `biped simulate`,
  // its partial results are written, then the interrupt goes to Python's handler. A controller
  // written in Python sees it itself (the loop checks for signals every sample).
  StopRequest stop;
  std::optional<StopOnSignals> on_ctrl_c;
  const py::module_ threading = py::module_::import("threading");
  if (!choice.supplied.controller && threading.attr("current_thread")().is(threading.attr("main_thread")()))
    on_ctrl_c.emplace(stop, true);
  auto result = std::make_shared<PyRun>();
  try {
    py::gil_scoped_release release;
    // biped simulate (experiments/cli/cli_simulate.cpp), step by step.
    Session session(plugin_paths);
    const Scenario s = session.scenario(request);
    std::optional<RunDirectoryLock> lock;
    if (write_out) {
      requireWritableDirectory(out_dir, "out");
      lock.emplace(out_dir, "biped.simulate (Python)");
    }
    result->run = session.run(s, std::move(choice.supplied), &stop);
    result->controller = result->run.configuration["controller"]["name"].get<std::string>();
    result->gait = s.gait;
    if (write_out) writeRunOutputs(result->run, out_dir);
  } catch (const std::exception&) {
    raiseFromController(choice.raised);  // a Python controller's exception in its reset
    throw;
  }
  // A Python controller's exception ended the run: raised here, after the partial results are written.
  raiseFromController(choice.raised);
  on_ctrl_c.reset();
  if (stop.requested()) {  // Python's own SIGINT handler now (KeyboardInterrupt by default)
    PyErr_SetInterrupt();
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  const SimulationResult& r = result->run.result;
  if (check && stoppedShortOfResult(r))
    throw std::runtime_error("run stopped: " + r.error + (write_out ? " (partial results written)" : ""));
  return result;
}

}  // namespace

namespace {

// "ok | fell | ...": every RunStatus, for the docstring (kept alive: pybind11 keeps the pointer).
const std::string& statusChoices() {
  static const std::string text = [] {
    std::string out;
    for (const std::string& name : enumChoices(kRunStatusNames)) out += (out.empty() ? "" : " | ") + name;
    return out;
  }();
  return text;
}

}  // namespace

void defineRuns(py::module_& m) {
  py::class_<PyRun, std::shared_ptr<PyRun>>(m, "Run", "The result of simulate(): time series, summary, configuration.")
      .def_property_readonly("status", [](const PyRun& r) { return toString(r.run.result.status); },
                             statusChoices().c_str())
      .def_property_readonly("error", [](const PyRun& r) { return r.run.result.error; })
      .def_property_readonly("controller", [](const PyRun& r) { return r.controller; })
      .def_property_readonly("gait", [](const PyRun& r) { return r.gait; })
      .def_property_readonly("summary", [](PyRun& r) {
        if (!r.summary) r.summary = toPython(summaryJson(r.run));
        return r.summary;
      }, "dict: the content of summary.json")
      .def_property_readonly("configuration", [](PyRun& r) { return toPython(r.run.configuration); },
                             "dict: the scenario with every parameter resolved (summary['configuration'])")
      .def_property_readonly("timeseries", [](PyRun& r) {
        if (!r.timeseries) r.timeseries = timeseriesDict(r.run.result);
        return r.timeseries;
      }, "dict column -> numpy array, the columns of timeseries.csv (NaN where the CSV cell is empty)")
      .def_property_readonly("arrays", [](PyRun& r) {
        if (!r.arrays) r.arrays = jointArraysDict(r.run.result);
        return r.arrays;
      }, "dict per-joint field -> (samples, n) numpy array: q, q_d, error, qdot, tau, Gamma, Gamma_hat, W_norm; "
         "column j is timeseries['<field><j>'] (NaN where that column is empty)")
      .def_property_readonly("columns", [](PyRun& r) {
        if (!r.columns) r.columns = columnsList(r.run.result);
        return r.columns;
      }, "list of {name, unit, description}: timeseries.columns.json's columns")
      .def_property_readonly("diagnostics", [](PyRun& r) {
        if (!r.diagnostics) r.diagnostics = diagnosticsDict(r.run.result);
        return r.diagnostics;
      }, "dict: the controller's further diagnostics (diagnosticNames(), e.g. U0), per recorded sample; its declared outputs (Gamma_hat, W_norm, toe moment) are time-series columns")
      .def("write", [](const PyRun& r, const py::object& directory) {
        const std::string dir = pathText(directory);
        requireWritableDirectory(dir, "directory");
        const RunDirectoryLock lock(dir, "biped Run.write (Python)");
        writeRunOutputs(r.run, dir);
      }, "directory"_a, "Write timeseries.csv, timeseries.columns.json and summary.json (as biped simulate --out).")
      .def("animate", [](const PyRun& r, const py::object& path, const py::object& fps, int dpi, int width,
                         const std::string& python) {
        const SimulationResult& s = r.run.result;
        writeRunAnimation(r.run, r.controller + ": gait " + r.gait + ", status " + toString(s.status) + ", t = 0 .. " +
                                     shortestText(s.end_time) + " s",
                          path, fps, dpi, width, python);
      }, "path"_a, py::kw_only(), "fps"_a = py::none(), "dpi"_a = 80, "width"_a = 512, "python"_a = "/usr/bin/python3",
           "Write the animated walk: FILE.html (a self-contained page), FILE.gif or FILE.mp4, as simulate --animate.")
      .def("__repr__", [](const PyRun& r) {
        const auto& s = r.run.result;
        return "biped.Run(controller='" + r.controller + "', gait='" + r.gait + "', status='" + toString(s.status) +
               "', samples=" + std::to_string(s.samples) + ", end_time=" + shortestText(s.end_time) + ")";
      });

  m.def("simulate", &simulate, "scenario"_a = py::none(), "overrides"_a = py::none(), py::kw_only(),
        "controller"_a = py::none(), "gait"_a = py::none(), "robot"_a = py::none(), "seed"_a = py::none(),
        "plugins"_a = py::none(), "out"_a = py::none(), "check"_a = false,
        "Run one scenario, as biped simulate.\n\n"
        "scenario: a scenario TOML path (default experiments/scenarios/paper.toml); overrides: {key: value} or\n"
        "['key=value', ...], each exactly --set key=value (scenario keys, controller, gait, controller.<p>,\n"
        "gait.<p>; lists as comma-separated values), applied in order after robot, controller and gait and\n"
        "before seed (the command line's order). plugins: controller plugin paths (--plugin). out: also write\n"
        "the run's files there (--out). check: raise RunError for a run that stopped (status error,\n"
        "wall-time-limit, timeseries-limit or interrupted), as the command line exits 2; by default the Run reports it in status.\n"
        "The GIL is released while the run is built and simulated: threads can run several at once.");
}

}  // namespace biped::python
