// The Python module's controllers written in Python and its stepped closed loop
// (python_module.hpp): a Python object with compute(t, q, qdot, reference) runs as a Controller in
// the same loop as the C++ laws, and Simulation steps that loop one control sample at a time.
#include "experiments/python/python_module.hpp"

#include "biped/support/number_text.hpp"
#include "experiments/engine/monitor.hpp"
#include "experiments/engine/run_outputs.hpp"

#include <cmath>
#include <optional>

namespace biped::python {

// A Python exception raised inside the loop: the loop ends the run (status error) and the caller,
// back in Python, raises the original (with its traceback).
struct PythonRaised {
  std::optional<py::error_already_set> error;
};

namespace {

// What a controller written in Python sees of the robot: the nominal model of the current stance
// (Assumption 1), as a C++ law sees it through NominalModel.
struct PyNominalModel {
  NominalModel model;
};

// The reference at one sample (JointReference), as arrays.
struct PyReference {
  py::array_t<double> q, qdot, qddot;
};

// A joint torque vector a Python controller returned: real numbers, one per joint, finite.
void torquesFromPython(const py::handle& value, const NominalModel& model, double t, VectorN& tau) {
  const int n = model.dof();
  const py::array raw = py::array::ensure(value);
  const auto fail = [&](const std::string& what) {
    throw py::type_error("the Python controller's compute() returned " + what + " at t = " + shortestText(t) +
                         " s; it must return " + std::to_string(n) + " joint torques (N m, joints 0.." +
                         std::to_string(n - 1) + ") as a sequence or numpy array of real numbers");
  };
  const std::string type_name = py::str(py::type::handle_of(value).attr("__name__"));
  if (!raw) fail("a " + type_name);
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    fail(py::isinstance<py::array>(value) ? "an array of dtype " + std::string(py::str(raw.dtype()))
                                          : "a " + type_name + " (as an array: dtype " + std::string(py::str(raw.dtype())) + ")");
  if (raw.ndim() != 1 || raw.shape(0) != n)
    fail(raw.ndim() == 1 ? std::to_string(raw.shape(0)) + " values" : "an array of " + std::to_string(raw.ndim()) + " dimensions");
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  for (int j = 0; j < n; ++j) {
    tau[j] = a.at(j);
    if (!std::isfinite(tau[j]))
      throw std::invalid_argument("the Python controller's compute() returned tau[" + std::to_string(j) + "] = " +
                                  shortestText(tau[j]) + " (joint '" + model.robot().joints[j].name + "') at t = " +
                                  shortestText(t) + " s: every torque must be finite");
  }
  if (model.stanceToe() == StanceToe::Passive && tau[0] != 0.0)
    throw std::invalid_argument("the Python controller's compute() returned tau[0] = " + shortestText(tau[0]) +
                                " at t = " + shortestText(t) +
                                " s, but the stance toe (joint 0) is passive (stance_toe = \"passive\"): the ground "
                                "cannot take a moment there; return 0 for joint 0");
}

// A controller written in Python, run by the loop like any Controller. Every call into Python
// takes the GIL (the loop runs without it) and checks for signals, so Ctrl-C stops a long run.
class PythonController final : public Controller {
 public:
  PythonController(py::object law, std::shared_ptr<PythonRaised> raised)
      : law_(std::move(law)), raised_(std::move(raised)) {}
  ~PythonController() override {
    py::gil_scoped_acquire gil;
    law_ = py::object();
    reset_ = py::object();
    compute_ = py::object();
  }

  void reset(const NominalModel& model, bool first_run) override {
    model_ = model;
    py::gil_scoped_acquire gil;
    callPython([&] {
      if (!compute_) compute_ = law_.attr("compute");
      if (!reset_ && py::hasattr(law_, "reset")) reset_ = law_.attr("reset");
      if (reset_) reset_(PyNominalModel{model}, first_run);
    });
  }

  void computeControl(const ControlInput& in, ControlOutput& out) override {
    py::gil_scoped_acquire gil;
    callPython([&] {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      PyReference reference{vectorArray(in.reference.q), vectorArray(in.reference.qdot), vectorArray(in.reference.qddot)};
      const py::object tau = compute_(in.t, vectorArray(in.q), vectorArray(in.qdot), std::move(reference));
      out.tau.resize(model_->dof());
      torquesFromPython(tau, *model_, in.t, out.tau);
    });
  }

 private:
  // Runs Python code; a Python exception, or what it returned being no torques (TypeError,
  // ValueError), is kept for the caller and ends the run here.
  template <class F>
  void callPython(F&& f) {
    try {
      try {
        f();
      } catch (const py::builtin_exception& e) {
        e.set_error();
        throw py::error_already_set();
      } catch (const std::invalid_argument& e) {
        py::value_error(e.what()).set_error();
        throw py::error_already_set();
      }
    } catch (py::error_already_set& e) {
      const std::string message = e.what();
      raised_->error = std::move(e);
      throw std::runtime_error("the Python controller raised " + message);
    }
  }

  py::object law_, reset_, compute_;
  std::shared_ptr<PythonRaised> raised_;
  std::optional<NominalModel> model_;
};

}  // namespace

ControllerChoice controllerArgument(const py::object& controller) {
  ControllerChoice choice;
  if (controller.is_none()) return choice;
  if (py::isinstance<py::str>(controller)) {
    choice.name = controller.cast<std::string>();
    return choice;
  }
  if (!py::hasattr(controller, "compute") || !PyCallable_Check(controller.attr("compute").ptr()))
    throw py::type_error("controller: expected a registered controller's name (str) or an object with a method "
                         "compute(t, q, qdot, reference) -> tau (and optionally reset(model, first_run)), got " +
                         std::string(py::str(py::type::handle_of(controller).attr("__name__"))));
  choice.raised = std::make_shared<PythonRaised>();
  choice.supplied.name = "python:" + std::string(py::str(py::type::handle_of(controller).attr("__qualname__")));
  choice.name = choice.supplied.name;  // the scenario's controller: its file's parameters are not this one's
  choice.supplied.controller = std::make_unique<PythonController>(controller, choice.raised);
  return choice;
}

void raiseFromController(const std::shared_ptr<PythonRaised>& raised) {
  if (raised && raised->error) {
    py::error_already_set e = std::move(*raised->error);
    raised->error.reset();
    throw e;
  }
}

namespace {

// A controller whose output a Simulation step may give instead of asking it (the plant under
// given torques); otherwise the scenario's law.
class SteppedController final : public Controller {
 public:
  explicit SteppedController(Controller& law) : law_(law) {}
  void reset(const NominalModel& model, bool first_run) override { law_.reset(model, first_run); }
  void computeControl(const ControlInput& in, ControlOutput& out) override {
    if (given_)
      out.tau = *given_;
    else
      law_.computeControl(in, out);
  }
  ControlOutputs outputs() const override { return law_.outputs(); }
  const std::vector<std::string>& diagnosticNames() const override { return law_.diagnosticNames(); }
  void diagnostics(std::vector<double>& values) const override { law_.diagnostics(values); }

  std::optional<VectorN> given_;  // N m

 private:
  Controller& law_;
};

// biped.Simulation: a scenario prepared as simulate() prepares it, stepped from Python.
class PySimulation {
 public:
  PySimulation(py::object scenario, py::object overrides, py::object controller, py::object gait, py::object robot,
               py::object seed, py::object plugins)
      : scenario_(std::move(scenario)),
        overrides_(std::move(overrides)),
        controller_(std::move(controller)),
        gait_(std::move(gait)),
        robot_(std::move(robot)),
        seed_(std::move(seed)),
        plugins_(std::move(plugins)) {
    reset();
  }

  // Builds the run again from its arguments (a Python controller object is reset, not rebuilt).
  void reset() {
    ControllerChoice choice = controllerArgument(controller_);
    const ScenarioRequest request = scenarioRequest(scenario_, overrides_, choice.name, gait_, robot_, seed_);
    const std::vector<std::string> plugin_paths = stringList(plugins_, "plugins");
    if (!plugin_paths.empty()) exposeSymbolsForPlugins();
    loop_.reset();
    stepped_.reset();
    prepared_.reset();
    raised_ = choice.raised;
    finished_ = false;
    try {
      py::gil_scoped_release release;
      if (!session_ || session_->plugins() != plugin_paths) session_ = std::make_unique<Session>(plugin_paths);
      const Scenario s = session_->scenario(request);
      prepared_ = std::make_unique<PreparedRun>(session_->prepare(s, std::move(choice.supplied)));
      controller_name_ = prepared_->configuration["controller"]["name"].get<std::string>();
      gait_name_ = s.gait;
      stepped_ = std::make_unique<SteppedController>(*prepared_->controller);
      loop_ = std::make_unique<ClosedLoopSimulation>(prepared_->robot, prepared_->levels, *prepared_->gait, *stepped_,
                                                     prepared_->simulation);
    } catch (const std::exception&) {
      raiseFromController(raised_);  // the Python controller's own exception (in its reset), else this one
      throw;
    }
  }

  bool step(long samples, const py::object& tau) {
    if (samples < 0) throw std::invalid_argument("step: samples = " + std::to_string(samples) + "; it must be >= 0");
    requireRunning("step");
    if (tau.is_none()) {
      stepped_->given_.reset();
    } else {
      VectorN given = jointVector(tau, prepared_->robot->dof(), "tau", -1e9, 1e9);
      if (prepared_->simulation.stance_toe == StanceToe::Passive && given[0] != 0.0)
        throw std::invalid_argument("step: tau[0] = " + shortestText(given[0]) +
                                    ", but the stance toe (joint 0) is passive: the ground cannot take a moment there; "
                                    "give 0 for joint 0 (or stance_toe = \"actuated\")");
      stepped_->given_ = std::move(given);
    }
    return advance([&](long k) { return k < samples; });
  }

  bool runUntil(const py::object& t) {
    requireRunning("run");
    stepped_->given_.reset();
    if (t.is_none()) return advance([](long) { return true; });
    const double until = t.cast<double>();
    if (!std::isfinite(until)) throw std::invalid_argument("run: until = " + shortestText(until) + " s; it must be finite");
    return advance([&](long) { return loop_->time() < until - 1e-12; });
  }

  const ClosedLoopSimulation& loop() const {
    if (!loop_) throw std::logic_error("the Simulation has no run (reset() failed)");
    return *loop_;
  }
  const PreparedRun& prepared() const { return *prepared_; }
  bool finished() const { return finished_; }
  const std::string& controllerName() const { return controller_name_; }
  const std::string& gaitName() const { return gait_name_; }

  // The run as simulate() returns it; ends the Simulation (reset() starts again).
  ScenarioRun result() {
    if (finished_) throw std::logic_error("result() was already taken; reset() starts the run again");
    finished_ = true;
    return scenarioRun(*prepared_, loop_->finish());
  }

 private:
  void requireRunning(const char* what) const {
    if (finished_) throw std::logic_error(std::string(what) + ": result() has ended this run; reset() starts it again");
  }

  // Steps while `more(k)` for the k-th sample of this call and the run goes on; signals are
  // checked between samples so Ctrl-C stops a long call.
  template <class More>
  bool advance(More more) {
    bool running = !loop_->ended();
    for (long k = 0; running && more(k);) {
      {
        py::gil_scoped_release release;
        for (long chunk = 0; chunk < kSamplesPerSignalCheck && running && more(k); ++chunk, ++k)
          running = loop_->step();
      }
      raiseFromController(raised_);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return running;
  }

  static constexpr long kSamplesPerSignalCheck = 1000;

  py::object scenario_, overrides_, controller_, gait_, robot_, seed_, plugins_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<PreparedRun> prepared_;
  std::unique_ptr<SteppedController> stepped_;
  std::unique_ptr<ClosedLoopSimulation> loop_;
  std::shared_ptr<PythonRaised> raised_;
  std::string controller_name_, gait_name_;
  bool finished_ = false;
};

py::dict touchdownDict(const TouchdownRecord& td) {
  py::dict d;
  d["step"] = td.step;
  d["t"] = td.t;
  d["planned_t"] = td.planned_t;
  d["x"] = td.x_world;
  d["planned_x"] = td.planned_x;
  d["impulse"] = pointArray(td.impulse_Ns);
  return d;
}

}  // namespace

void defineControllersInPython(py::module_& m) {
  py::class_<PyNominalModel>(m, "NominalModel",
                             "What a controller written in Python knows of the robot: the nominal model of the "
                             "current stance's tree (given to its reset(model, first_run)).")
      .def_property_readonly("dof", [](const PyNominalModel& m) { return m.model.dof(); }, "n: joints 0..n-1")
      .def_property_readonly("stance", [](const PyNominalModel& m) { return toString(m.model.stance()); },
                             "'right' | 'left': the leg on the ground")
      .def_property_readonly("stance_toe", [](const PyNominalModel& m) { return toString(m.model.stanceToe()); },
                             "'passive' (tau[0] must be 0) | 'actuated'")
      .def_property_readonly("robot_name", [](const PyNominalModel& m) { return m.model.robot().name; })
      .def_property_readonly("joint_names", [](const PyNominalModel& m) {
        std::vector<std::string> names;
        for (const auto& j : m.model.robot().joints) names.push_back(j.name);
        return names;
      })
      .def_property_readonly("torque_limits", [](const PyNominalModel& m) {
        VectorN limits(m.model.dof());
        for (int j = 0; j < m.model.dof(); ++j) limits[j] = m.model.torqueLimit(j);
        return vectorArray(limits);
      }, "N m per joint (inf: none); the loop clamps the torques to them (actuator_limits = 'saturate')")
      .def("terms", [](const PyNominalModel& m, const py::object& q, const py::object& qdot) {
        const VectorN qv = jointVector(q, m.model.dof(), "q", -100, 100);
        const VectorN qd = jointVector(qdot, m.model.dof(), "qdot", -1e4, 1e4);
        DynamicsTerms t(m.model.dof());
        m.model.terms(qv, qd, t);
        return termsDict(t);
      }, "q"_a, "qdot"_a,
           "The nominal M (n x n), C (the vector C(q, qdot) qdot), G, F at (q, qdot): M qdd + C + G + F = tau.")
      .def("__repr__", [](const PyNominalModel& m) {
        return "biped.NominalModel('" + m.model.robot().name + "', stance='" + toString(m.model.stance()) + "')";
      });

  py::class_<PyReference>(m, "Reference", "The gait's reference at one sample: q, qdot, qddot (joints 0..n-1).")
      .def_readonly("q", &PyReference::q, "rad")
      .def_readonly("qdot", &PyReference::qdot, "rad/s")
      .def_readonly("qddot", &PyReference::qddot, "rad/s^2");

  py::class_<PySimulation>(
      m, "Simulation",
      "A scenario's closed loop, stepped from Python one control sample at a time.\n\n"
      "Simulation(scenario=None, overrides=None, *, controller=None, gait=None, robot=None, seed=None, plugins=None)\n"
      "takes simulate()'s arguments; controller may be an object written in Python. step(n) runs n control\n"
      "samples, step(n, tau=...) applies the given torques instead of asking the controller; run() goes to the\n"
      "end (run(until=t) to time t). t, q, qdot: the plant's state, at the next sample. result(): the Run.")
      .def(py::init<py::object, py::object, py::object, py::object, py::object, py::object, py::object>(),
           "scenario"_a = py::none(), "overrides"_a = py::none(), py::kw_only(), "controller"_a = py::none(),
           "gait"_a = py::none(), "robot"_a = py::none(), "seed"_a = py::none(), "plugins"_a = py::none())
      .def("step", &PySimulation::step, "samples"_a = 1, py::kw_only(), "tau"_a = py::none(),
           "Runs `samples` control samples (a touchdown before one included); with tau (N m, one per joint) the\n"
           "plant gets tau over them and the controller is not asked. False once the run has ended.")
      .def("run", &PySimulation::runUntil, "until"_a = py::none(),
           "Runs to the end (or to time `until`, s). False once the run has ended.")
      .def("reset", &PySimulation::reset, "Starts the run again from the scenario (a Python controller is reset).")
      .def("result", [](PySimulation& s) { return makeRun(s.result(), s.controllerName(), s.gaitName()); },
           "The Run (as simulate() returns it) of what has been simulated; ends this run (reset() starts again).")
      .def_property_readonly("t", [](const PySimulation& s) { return s.loop().time(); }, "s, the plant's time")
      .def_property_readonly("q", [](const PySimulation& s) { return vectorArray(s.loop().q()); },
                             "rad, the plant's coordinates (stance tree); at the next sample, before a touchdown "
                             "located in the last interval (the next step applies it)")
      .def_property_readonly("qdot", [](const PySimulation& s) { return vectorArray(s.loop().qdot()); }, "rad/s")
      .def_property_readonly("stance", [](const PySimulation& s) { return toString(s.loop().lastSample().stance); })
      .def_property_readonly("step_index", [](const PySimulation& s) { return s.loop().lastSample().step; },
                             "the step under way, 0 first (one more per touchdown)")
      .def_property_readonly("phase", [](const PySimulation& s) { return s.loop().lastSample().phase; },
                             "how far the step had come at the last sample (0..1)")
      .def_property_readonly("tau", [](const PySimulation& s) { return vectorArray(s.loop().lastSample().output.tau); },
                             "N m, the torque applied since the last sample (within the actuator limits)")
      .def_property_readonly("reference", [](const PySimulation& s) {
        const JointReference& r = s.loop().lastSample().input.reference;
        return PyReference{vectorArray(r.q), vectorArray(r.qdot), vectorArray(r.qddot)};
      }, "the gait's reference at the last sample")
      .def_property_readonly("touchdowns", [](const PySimulation& s) {
        py::list l;
        for (const TouchdownRecord& td : s.loop().touchdowns()) l.append(touchdownDict(td));
        return l;
      }, "list of {step, t, planned_t, x, planned_x, impulse}: the touchdowns so far")
      .def_property_readonly("done", [](const PySimulation& s) { return s.finished() || s.loop().ended(); })
      .def_property_readonly("controller", &PySimulation::controllerName)
      .def_property_readonly("gait", &PySimulation::gaitName)
      .def_property_readonly("configuration", [](const PySimulation& s) { return toPython(s.prepared().configuration); })
      .def("__repr__", [](const PySimulation& s) {
        return "biped.Simulation(controller='" + s.controllerName() + "', gait='" + s.gaitName() +
               "', t=" + shortestText(s.loop().time()) + ", step_index=" + std::to_string(s.loop().lastSample().step) +
               (s.loop().ended() ? ", done" : "") + ")";
      });
}

}  // namespace biped::python
