// The Python module `biped` (docs/python.md; its parts: python_module.hpp): the module, and its
// errors, biped.Error and subclasses carrying the command line's messages.
#include "experiments/python/python_module.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/import/foreign_readers.hpp"
#include "biped/model/robot_description.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/directory_lock.hpp"
#include "biped/support/text_file.hpp"
#include "controllers/controller_gains.hpp"
#include "controllers/plugin_loader.hpp"
#include "gaits/periodic_gait_file.hpp"

namespace biped::python {

namespace {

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

// The translation of the project's exceptions: a bad input is an InputError (a ValueError), a
// failure while running a RunError, the actual model's and a plugin's their own.
void defineErrors(py::module_& m) {
  g_error = newException(m, "Error", py::make_tuple(py::handle(PyExc_Exception)),
                               "Every error of the biped module; the message is the biped command line's.");
  g_input_error = newException(
      m, "InputError", py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)),
      "A bad input: an unknown or malformed scenario key, parameter, name or value, a defective robot, gains, "
      "gait, scenario or sweep file (the command line exits 2 for these).");
  g_run_error = newException(m, "RunError", py::make_tuple(py::handle(g_error), py::handle(PyExc_RuntimeError)),
                                   "A failure while running or writing: an output that cannot be written, a run "
                                   "stopped (simulate(check=True)), a gait design that failed.");
  g_unphysical_error = newException(
      m, "UnphysicalModelError", py::make_tuple(py::handle(g_error), py::handle(PyExc_RuntimeError)),
      "The actual model cannot be evaluated at that time: a negative actual mass under mass_policy 'error', or an "
      "actual inertia matrix that is not positive definite.");
  g_plugin_error = newException(m, "PluginError", py::make_tuple(py::handle(g_error), py::handle(PyExc_RuntimeError)),
                                      "A controller plugin that cannot be loaded.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const UnphysicalModelError& e) {
      PyErr_SetString(g_unphysical_error, e.what());
    } catch (const PluginError& e) {
      PyErr_SetString(g_plugin_error, e.what());
    } catch (const RobotFileError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const GainsFileError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const gaits::GaitFileError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const TextFileError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const DirectoryInUseError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const std::invalid_argument& e) {  // ParameterError, ScenarioError, SweepError, NumericInputError
      PyErr_SetString(g_input_error, e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(g_run_error, e.what());
    }
  });
}

}  // namespace biped::python

PYBIND11_MODULE(biped, m) {
  namespace python = biped::python;
  m.doc() =
      "biped: simulation and control workbench for planar biped robots (docs/python.md).\n\n"
      "Robot (dynamics at a state), Gait (reference trajectories), simulate (a scenario run: time\n"
      "series and summary as in timeseries.csv and summary.json; controller= may be a Python object\n"
      "with compute(t, q, qdot, reference)), Simulation (the closed loop stepped sample by sample),\n"
      "run_sweep / reproduce / animate (the command line's batch work), read_sweep / sweep_table\n"
      "(sweep results). Errors are biped.Error (InputError: a ValueError; RunError, UnphysicalModelError,\n"
      "PluginError: RuntimeErrors) with the messages of the biped command line.";
  m.attr("__version__") = BIPED_VERSION;
  m.attr("__license__") = BIPED_LICENSE;  // SPDX; the text: LICENSE in the doc folder
  m.def("data_directory", [] { return biped::dataDirectory().string(); },
        "The data folder in use (robots, gains, scenarios; docs/installing.md): $BIPED_DATA_DIR, else\n"
        "share/biped beside the installed module or the build tree. Raises RunError when none is found.");
  biped::registerForeignModelReaders();  // Robot('model.urdf'), import_robot
  python::defineErrors(m);
  python::defineRobot(m);
  python::defineRegistries(m);
  python::defineGait(m);
  python::defineRuns(m);
  python::defineSweeps(m);
  python::defineControllersInPython(m);
  python::defineBatch(m);
}
