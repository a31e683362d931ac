// The Python module `biped` (docs/python.md), one file per part, all over the same session and
// run outputs as the command line, so a result from Python is the command line's result and an
// error carries its message:
//   biped_module.cpp        the module, its errors (biped.Error and subclasses)
//   python_conversions.cpp  numpy arrays and Python values to and from the project's types
//   python_robot.cpp        Robot: a robot file's structure, nominal and actual dynamics at a state
//   python_gaits.cpp        Gait, and the registries as data (controllers(), gaits(), scenario_keys())
//   python_runs.cpp         simulate() and Run: a scenario run's time series, summary, files
//   python_sweeps.cpp       read_sweep(), sweep_table(), read_sweep_info()
//   python_batch.cpp        run_sweep(), reproduce(), animate(): the command line's batch work
//   python_simulation.cpp   controllers written in Python, Simulation: the closed loop stepped from Python
// This header is internal to the module.
#pragma once

#include "biped/dynamics/robot_model.hpp"
#include "biped/model/types.hpp"
#include "experiments/engine/session.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace biped::python {

namespace py = pybind11;
using namespace pybind11::literals;
using json = nlohmann::ordered_json;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// --- conversions (python_conversions.cpp)
py::array_t<double> vectorArray(const VectorN& v);
py::array_t<double> matrixArray(const MatrixN& m);
py::array_t<double> pointArray(const Point2& p);
py::dict termsDict(const DynamicsTerms& t);  // {M, C, G, F} as arrays
// A joint vector from Python (list, tuple, numpy array): one finite value per joint, in the same
// range as the command line's option (`biped model --q`: [-100, 100], --qdot: [-1e4, 1e4]).
VectorN jointVector(const py::handle& obj, int dof, const std::string& name, double lo, double hi);
VectorN jointVectorOrZero(const py::object& obj, int dof, const std::string& name, double lo, double hi);
py::object toPython(const json& j);
// A value from Python as the text the command line would take after `key=` (--set key=value).
std::string settingText(const py::handle& v, const std::string& key);
// Overrides as ordered (key, value) text pairs: a dict {key: value} (in its order), or a list of
// "key=value" strings exactly as given to --set.
std::vector<std::pair<std::string, std::string>> settings(const py::object& overrides);
std::map<std::string, std::string> parameterMap(const py::object& parameters);
std::vector<std::string> stringList(const py::object& obj, const std::string& name);
std::string pathText(const py::object& obj);

// --- robots (python_robot.cpp)
// "nine_link" and "rabbit" name the shipped robots; anything else is a robot file.
std::string robotPath(const std::string& robot);
// A robot argument: a Robot, a name or path, or None (the nine-link robot).
std::shared_ptr<const RobotModel> robotArgument(const py::object& robot);

// --- plugins (python_runs.cpp)
// The first call with plugins makes this module's symbols global (a plugin resolves the project's
// functions against the process).
void exposeSymbolsForPlugins();

// --- runs (python_runs.cpp)
// simulate()'s arguments as a request (controller: a registered name or empty).
ScenarioRequest scenarioRequest(const py::object& scenario, const py::object& overrides, const std::string& controller,
                                const py::object& gait, const py::object& robot, const py::object& seed);
// A biped.Run of a finished run.
py::object makeRun(ScenarioRun run, std::string controller, std::string gait);

// --- batch work (python_batch.cpp)
// A run's animation (html, gif or mp4 by the extension), as biped simulate --animate writes it.
void writeRunAnimation(const ScenarioRun& run, const std::string& title, const py::object& path, const py::object& fps,
                       int dpi, int width, const std::string& python);

// --- controllers written in Python (python_simulation.cpp)
struct PythonRaised;
// A controller argument: None or a registered name (text, in `name`), or an object with
// compute(t, q, qdot, reference) -> tau and optionally reset(model, first_run), wrapped as a
// Controller in `supplied` and named "python:<its class>". Anything else is a TypeError.
struct ControllerChoice {
  std::string name;  // the scenario's controller; empty: the scenario file's
  std::shared_ptr<PythonRaised> raised;  // where the wrapped object's exception is kept
  SuppliedController supplied;
};
ControllerChoice controllerArgument(const py::object& controller);
// Raises the Python exception a controller written in Python raised inside the loop, if any.
void raiseFromController(const std::shared_ptr<PythonRaised>& raised);

// The parts of the module.
void defineRobot(py::module_& m);
void defineRegistries(py::module_& m);
void defineGait(py::module_& m);
void defineRuns(py::module_& m);
void defineSweeps(py::module_& m);
void defineControllersInPython(py::module_& m);
void defineBatch(py::module_& m);

}  // namespace biped::python
