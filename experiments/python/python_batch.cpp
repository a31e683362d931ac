// The Python module's batch work (python_module.hpp): running a sweep (biped sweep), the paper's
// reproduction (biped reproduce) and animations of runs (biped animate, simulate --animate),
// through the same library functions as the command line.
#include "experiments/python/python_module.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/writable_path.hpp"
#include "experiments/batch/sweep.hpp"
#include "experiments/report/animation_output.hpp"
#include "experiments/report/reproduction.hpp"

#include <csignal>
#include <iostream>
#include <sstream>

namespace biped::python {

namespace {

// The progress lines of a long call: on stderr, or nowhere.
class ProgressStream {
 public:
  explicit ProgressStream(bool shown) : shown_(shown) {}
  std::ostream& stream() { return shown_ ? std::cerr : discarded_; }

 private:
  bool shown_;
  std::ostringstream discarded_;
};

// The command line's ranges (biped animate --fps, --dpi; biped reproduce --dpi: from 30).
double fpsArgument(const py::object& fps) {
  return fps.is_none() ? 0.0 : requireFinite(fps.cast<double>(), "", "fps", 0.0, 1e6, LowerBound::Exclusive);
}

int dpiArgument(int dpi, int lowest) { return static_cast<int>(requireFinite(dpi, "", "dpi", lowest, 600)); }

py::dict runSweep(const py::object& sweep_file, const py::object& out, unsigned jobs, const py::object& shard,
                  const py::object& plugins, bool progress) {
  const std::string path = resolveDataFile(DataFileKind::Sweep, pathText(sweep_file));
  SweepOptions options;
  options.out_dir = pathText(out);
  if (jobs < 1) throw std::invalid_argument("jobs = 0; it must be >= 1");
  options.jobs = jobs;
  if (!shard.is_none()) options.shard = parseShard(shard.cast<std::string>());
  options.progress = progress;
  const std::vector<std::string> plugin_paths = stringList(plugins, "plugins");
  if (!plugin_paths.empty()) exposeSymbolsForPlugins();
  SweepOutcome outcome;
  std::size_t runs = 0;
  {
    py::gil_scoped_release release;
    Session session(plugin_paths);
    const Sweep sweep = loadSweep(path, session);
    requireWritableDirectory(options.out_dir, "out");
    runs = sweep.run_count;
    // runSweep takes SIGINT and SIGTERM for the sweep's duration (the running runs finish, no new
    // one starts) and gives them back to Python's handlers after.
    outcome = runSweep(sweep, session, options);
  }
  if (outcome.interrupted && outcome.stop_signal == SIGINT) {
    PyErr_SetString(PyExc_KeyboardInterrupt, ("sweep interrupted: every finished run is saved in " + options.out_dir +
                                              "/results.jsonl; run_sweep again with the same arguments resumes")
                                                 .c_str());
    throw py::error_already_set();
  }
  py::dict d;
  d["runs"] = runs;
  d["selected"] = outcome.selected;
  d["skipped"] = outcome.skipped;
  d["finished"] = outcome.finished;
  d["failed"] = outcome.failed;
  d["interrupted"] = outcome.interrupted;
  return d;
}

void reproduce(const py::object& out, const py::object& scenario, const py::object& overrides, const py::object& robot,
               const py::object& seed, const py::object& controllers, const py::object& plugins, int dpi,
               const std::string& python, bool progress) {
  ReproductionRequest request;
  request.scenario = scenarioRequest(scenario, overrides, "", py::none(), robot, seed);
  if (!controllers.is_none()) request.controllers = stringList(controllers, "controllers");
  request.out = pathText(out);
  request.dpi = dpiArgument(dpi, 30);
  request.python = python;
  request.command = "biped.reproduce(" + py::repr(out).cast<std::string>() + ", ...) from Python";
  const std::vector<std::string> plugin_paths = stringList(plugins, "plugins");
  if (!plugin_paths.empty()) exposeSymbolsForPlugins();
  ProgressStream lines(progress);
  py::gil_scoped_release release;
  Session session(plugin_paths);
  runReproduction(session, request, lines.stream());
}

int widthArgument(int width) { return static_cast<int>(requireFinite(width, "", "width", 64, 4096)); }

void animate(const py::object& run_dir, const py::object& out, const py::object& positions, const py::object& robot,
             const py::object& fps, int dpi, int width, const std::string& python) {
  RunAnimationRequest request;
  request.run_dir = pathText(run_dir);
  request.out = out.is_none() ? std::string() : pathText(out);
  request.positions = positions.is_none() ? std::string() : pathText(positions);
  request.robot = robot.is_none() ? std::string() : robotPath(pathText(robot));
  request.fps = fpsArgument(fps);
  request.dpi = dpiArgument(dpi, 20);
  request.width_px = widthArgument(width);
  request.python = python;
  ProgressStream lines(false);
  py::gil_scoped_release release;
  animateRunDirectory(request, lines.stream());
}

}  // namespace

void writeRunAnimation(const ScenarioRun& run, const std::string& title, const py::object& path, const py::object& fps,
                       int dpi, int width, const std::string& python) {
  const std::string file = pathText(path);
  checkAnimationOutput(file, python);
  if (run.result.records.empty())
    throw std::invalid_argument("animate: the run kept no samples (keep_samples = false); nothing to animate");
  const double max_fps = fpsArgument(fps);
  const int dots = dpiArgument(dpi, 20);
  const int pixels = widthArgument(width);
  py::gil_scoped_release release;
  writeAnimationFile(run.result.records, run.robot->description(), title, file, max_fps, python, dots, pixels);
}

void defineBatch(py::module_& m) {
  m.def("run_sweep", &runSweep, "sweep"_a, "out"_a, py::kw_only(), "jobs"_a = 1u, "shard"_a = py::none(),
        "plugins"_a = py::none(), "progress"_a = false,
        "Run a sweep file (or a shipped sweep's name) into `out`, as biped sweep FILE --out OUT --jobs N\n"
        "[--shard K/N]: resumes what is already there, appends one row per finished run to results.jsonl\n"
        "(read_sweep reads it). Returns {runs, selected, skipped, finished, failed, interrupted}. Ctrl-C lets\n"
        "the running runs finish and then raises KeyboardInterrupt; calling it again resumes.");
  m.def("reproduce", &reproduce, "out"_a, py::kw_only(), "scenario"_a = py::none(), "overrides"_a = py::none(),
        "robot"_a = py::none(), "seed"_a = py::none(), "controllers"_a = py::none(), "plugins"_a = py::none(),
        "dpi"_a = 300, "python"_a = "/usr/bin/python3", "progress"_a = true,
        "The paper's reproduction into `out`, as biped reproduce --out OUT: one run per controller (default iabc,\n"
        "ctc, backstepping, ctc_matched), the figures, the walk's stick figures and animation, report.md.\n"
        "scenario, overrides, robot, seed as for simulate(); progress lines on stderr unless progress=False.");
  m.def("animate", &animate, "run_dir"_a, "out"_a = py::none(), py::kw_only(), "positions"_a = py::none(),
        "robot"_a = py::none(), "fps"_a = py::none(), "dpi"_a = 80, "width"_a = kDefaultAnimationWidthPx,
        "python"_a = "/usr/bin/python3",
        "Animate a run directory (simulate(out=...), biped simulate --out) as biped animate: out FILE.html, .gif\n"
        "or .mp4 and/or positions FILE.csv (every joint point's world position per frame).");
}

}  // namespace biped::python
