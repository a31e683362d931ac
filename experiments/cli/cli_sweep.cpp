// `biped sweep FILE --out DIR`, `biped sweep merge DIR... --out FILE` and `biped sweep plot`:
// the command-line face of experiments/batch/sweep.hpp (docs/experiments.md).
#include "experiments/cli/cli_sweep.hpp"
#include "experiments/cli/cli_common.hpp"

#include "experiments/batch/sweep.hpp"
#include "experiments/engine/stop_request.hpp"
#include "biped/support/data_directory.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <iostream>
#include <memory>

extern char** environ;

namespace biped {

namespace {

struct SweepCommandOptions {
  std::string file, out, shard;
  unsigned jobs = 1;
  bool quiet = false, check = false, list = false;
};

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
  bool allow_missing = false;
};

struct PlotOptions {
  std::string input, x, series, metric = "worst_rms_error", out;
  int dpi = 300;
  bool linear_y = false, log_x = false;
};

void runSweepCommand(const SweepCommandOptions& o) {
  if (o.file.empty()) throw SweepError("sweep: give a sweep file (biped sweep FILE --out DIR), or a subcommand: merge, plot");
  if (o.out.empty() && !o.check && !o.list) throw SweepError("sweep: --out DIR is required");
  SweepOptions options;
  options.out_dir = o.out;
  options.jobs = o.jobs;
  if (!o.shard.empty()) options.shard = parseShard(o.shard);
  options.progress = !o.quiet && ::isatty(STDERR_FILENO);
  Session session;
  const Sweep sweep = loadSweep(o.file, session);
  if (!o.check && !o.list) requireWritableDirectory(o.out, "--out");  // before the first run
  if (o.check || o.list) {
    std::cout << o.file << ": valid, " << sweep.run_count << " runs, fingerprint " << sweep.fingerprint << "\n";
    if (o.list)
      for (std::size_t index = 0; index < sweep.run_count; ++index) {
        const SweepRun run = sweepRunPlan(sweep, index);
        std::cout << run.id << ' ' << run.parameters.dump() << '\n';
      }
    std::cout << std::flush;
    return;
  }
  const SweepOutcome r = runSweep(sweep, session, options);
  std::cerr << "sweep: " << r.selected << " runs" << (options.shard ? " in shard " + o.shard : std::string())
            << " of " << sweep.run_count << ": " << r.finished << " finished now, " << r.skipped << " already done, "
            << r.failed << " failed (status error); rows in " << o.out << "/results.jsonl\n";
  if (r.interrupted) {
    std::cerr << "sweep: interrupted by " << stopSignalName(r.stop_signal) << ": "
              << r.selected - r.skipped - r.finished
              << " runs not done; every finished run is saved. Run the same command again to resume.\n";
    throw CLI::RuntimeError(128 + r.stop_signal);
  }
}

void runMergeCommand(const MergeOptions& o) {
  const MergeReport r = mergeSweepResults(o.dirs, o.out);
  auto list = [](const std::vector<std::string>& ids) {
    std::string out;
    for (std::size_t i = 0; i < ids.size() && i < 10; ++i) out += " " + ids[i];
    return out + (ids.size() > 10 ? " ..." : "");
  };
  std::cerr << "sweep merge: " << r.merged << " of " << r.expected << " runs into " << o.out << "\n";
  if (!r.identical_duplicates.empty())
    std::cerr << "sweep merge: " << r.identical_duplicates.size() << " duplicate run ids with identical results (kept once):"
              << list(r.identical_duplicates) << "\n";
  if (!r.conflicting_duplicates.empty())
    std::cerr << "sweep merge: " << r.conflicting_duplicates.size()
              << " duplicate run ids with DIFFERENT results (the first directory's kept):" << list(r.conflicting_duplicates)
              << "\n";
  if (!r.missing.empty())
    std::cerr << "sweep merge: " << r.missing.size() << " runs missing:" << list(r.missing)
              << (o.allow_missing ? " (allowed by --allow-missing)" : " (rerun their shards, or pass --allow-missing)")
              << "\n";
  if (!r.conflicting_duplicates.empty() || (!r.missing.empty() && !o.allow_missing)) throw CLI::RuntimeError(1);
}

void runPlotCommand(const PlotOptions& o) {
  const std::string script = dataPath("experiments/report/sweep_plot.py");
  std::vector<std::string> args = {"/usr/bin/python3", script, o.input, "--metric", o.metric};
  if (!o.x.empty()) args.insert(args.end(), {"--x", o.x});
  if (!o.series.empty()) args.insert(args.end(), {"--series", o.series});
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  args.insert(args.end(), {"--dpi", std::to_string(o.dpi)});
  if (o.linear_y) args.push_back("--linear-y");
  if (o.log_x) args.push_back("--log-x");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("sweep plot: cannot start /usr/bin/python3 (install python3-matplotlib)");
  // The script reports every problem itself, as one line naming the option, file or line.
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw CLI::RuntimeError(WIFEXITED(status) ? WEXITSTATUS(status) : 1);
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a parameter sweep (a TOML sweep file) with N workers; merge and plot results");
  cmd->add_option("file", o->file, "sweep file (TOML; docs/experiments.md) or shipped sweep name (uncertainty)")
      ->transform(dataFile(DataFileKind::Sweep));
  cmd->add_option("--out", o->out, "output directory: results.jsonl, sweep.json, base_configuration.json");
  cmd->add_option("--jobs,-j", o->jobs, "worker threads (default 1)")->check(integerIn(1, 1024));
  cmd->add_option("--shard", o->shard,
                  "run only shard I of N (1-based, 1 <= I <= N): the runs whose index % N == I - 1");
  cmd->add_flag("--check", o->check, "validate the file and print its run count and fingerprint; run nothing");
  cmd->add_flag("--list", o->list, "--check, then every run's id and parameters, one per line");
  cmd->add_flag("--quiet", o->quiet, "no progress line (it is shown only when stderr is a terminal anyway)");
  cmd->callback([o, cmd] {
    if (cmd->get_subcommands().empty()) runSweepCommand(*o);
  });

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = cmd->add_subcommand("merge", "Join the results.jsonl of shard directories; report duplicates and missing runs");
  merge->add_option("dirs", m->dirs, "output directories of `biped sweep` (one per shard)")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", m->out, "merged JSON Lines file, rows in run order")->required();
  merge->add_flag("--allow-missing", m->allow_missing, "exit 0 even when runs of the expansion are missing");
  merge->callback([m] { runMergeCommand(*m); });

  auto p = std::make_shared<PlotOptions>();
  CLI::App* plot = cmd->add_subcommand(
      "plot", "Draw a metric against one axis, one line per controller and per value of the other axes (PNG, PDF, SVG)");
  plot->add_option("input", p->input, "a sweep output directory, or a results file (.jsonl, e.g. from merge)")
      ->required()
      ->check(CLI::ExistingPath);
  plot->add_option("--x", p->x, "parameter on the x axis (default: the first numeric axis)");
  plot->add_option("--series", p->series,
                   "parameter giving one line per value (default: the controller when several, and the other axes)");
  plot->add_option("--metric", p->metric,
                   "metric of the rows: worst_rms_error (default), steps_completed, end_time, or rms_error[J] etc.");
  plot->add_option("--out", p->out, "PNG file; the PDF and SVG are written beside it (default: DIR/<metric>_vs_<x>.png)");
  plot->add_option("--dpi", p->dpi, "resolution of the PNG")->capture_default_str()->check(integerIn(30, 1200));
  plot->add_flag("--linear-y", p->linear_y, "linear y axis (default log)");
  plot->add_flag("--log-x", p->log_x, "logarithmic x axis (e.g. for gain scales)");
  plot->callback([p] { runPlotCommand(*p); });
}

}  // namespace biped
