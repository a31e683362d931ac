// The Python module's Gait and the registries as data (python_module.hpp): what `biped gait` and
// `biped list` give, as arrays and dicts.
#include "experiments/python/python_module.hpp"

#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/parameters.hpp"
#include "experiments/engine/scenario.hpp"
#include "experiments/engine/session.hpp"
#include "gaits/builtin_gaits.hpp"
#include "gaits/gait_table.hpp"

#include <cmath>

namespace biped::python {

namespace {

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

// The times `biped gait --dt DT` writes (gaits/gait_table.hpp), under the same size guard.
py::array_t<double> gaitTimes(const PyGait& g, double dt, double max_output_bytes) {
  requireFinite(dt, "", "dt", 1e-6, 1.0);
  requireFinite(max_output_bytes, "", "max_output_bytes", 0.0, 1e15);
  gaits::checkGaitTableSize(*g.gait, dt, max_output_bytes, "dt", "max_output_bytes");
  const long rows = gaits::gaitTableRows(*g.gait, dt);
  py::array_t<double> a(rows);
  auto w = a.mutable_unchecked<1>();
  for (long i = 0; i < rows; ++i) w(i) = gaits::gaitTableTime(*g.gait, dt, i);
  return a;
}

// Samples between checks for Ctrl-C in a long sampling (PyErr_CheckSignals costs a few ns; a
// sample of a state-following gait tens of microseconds).
constexpr py::ssize_t kSamplesBetweenSignalChecks = 1024;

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
    if (i % kSamplesBetweenSignalChecks == kSamplesBetweenSignalChecks - 1 && PyErr_CheckSignals() != 0)
      throw py::error_already_set();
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

}  // namespace

void defineRegistries(py::module_& m) {
  m.def("controllers", [](const py::object& robot, const py::object& plugins) {
        const std::vector<std::string> paths = stringList(plugins, "plugins");
        if (!paths.empty()) exposeSymbolsForPlugins();
        return registryDict(makeRobotContext(robotArgument(robot), paths)->controllers);
      }, "robot"_a = py::none(), "plugins"_a = py::none(),
        "The controllers (as biped list): {name: {summary, parameters: {name: {kind, default, unit, doc, min, max, ...}}}}; "
        "defaults from the robot's gains file.");
  m.def("gaits", [](const py::object& robot) {
        gaits::GaitRegistry registry("gait");
        gaits::registerBuiltinGaits(registry, robotArgument(robot));
        return registryDict(registry);
      }, "robot"_a = py::none(), "The gaits (as biped list), same form as controllers().");
  m.def("scenario_keys", [] { return scenarioKeys(); },
        "The scenario keys simulate(overrides=...) takes, besides controller, gait, controller.<p>, gait.<p>.");
  m.def("paper_scenario", [] { return paperScenarioPath(); }, "Path of experiments/scenarios/paper.toml (the default).");
}

void defineGait(py::module_& m) {
  py::class_<PyGait>(m, "Gait",
                     "A reference trajectory from the gait registry (as biped gait).\n\n"
                     "Gait(name='steady', parameters=None, robot=None)\n"
                     "parameters: {key: value} as --set key=value of biped gait; robot: a Robot, a name or a path.")
      .def(py::init(&makeGait), "name"_a = "steady", "parameters"_a = py::none(), "robot"_a = py::none())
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
        for (int k = 0; k < g.gait->stepCount(); ++k) v.push_back(toString(g.gait->stance(k)));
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
      .def("times", &gaitTimes, "dt"_a = 0.001, py::kw_only(), "max_output_bytes"_a = gaits::kDefaultMaxGaitTableBytes,
           "The sample times of biped gait --dt DT: 0, DT, ..., duration. A table whose CSV could exceed "
           "max_output_bytes (as biped gait --max-output-bytes; 0: no limit) is refused (InputError).")
      .def("sample", &sampleGait, "t"_a,
           "The reference at time(s) t on the nominal schedule: dict t, q, qdot, qddot ((len(t), n) arrays; "
           "(n,) for a scalar t), step, stance, phase, hip and swing_toe_tip ((len(t), 2), m, world frame).")
      .def("__repr__", [](const PyGait& g) {
        return "biped.Gait('" + g.name + "', steps=" + std::to_string(g.gait->stepCount()) +
               ", duration=" + shortestText(g.gait->duration()) + ")";
      });
}

}  // namespace biped::python
