// Running a sweep: the runs of a shard on a pool of worker threads, each finished run appended to
// results.jsonl as one row (one write, so a kill loses no finished run; fsync'ed in groups, so a
// power cut loses at most the short runs of one second), a restart in the same directory resuming
// where it stopped (sweep.json must match: same sweep, same shard), and SIGINT/SIGTERM letting the
// running runs finish and starting no new one. Docs: docs/experiments.md.
#pragma once

#include "experiments/batch/sweep_file.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>

namespace biped {

// The row of one finished run (results.jsonl): id, index, parameters, status, error, metrics,
// wall_time. An exception from the run is a row with status "error" and its message.
nlohmann::ordered_json runSweepRun(const SweepRun& run, Session& session);

// `biped sweep`: runs the sweep's runs of `shard` into `out_dir` with `jobs` threads, skipping the
// runs already in out_dir/results.jsonl. Returns false when stopped by SIGINT/SIGTERM.
struct SweepOptions {
  std::string out_dir;
  unsigned jobs = 1;
  std::optional<Shard> shard;
  bool progress = false;  // a progress line on stderr
};
struct SweepOutcome {
  std::size_t selected = 0, skipped = 0, finished = 0, failed = 0;
  bool interrupted = false;
  int stop_signal = 0;  // SIGINT or SIGTERM when interrupted
};
SweepOutcome runSweep(const Sweep& sweep, Session& session, const SweepOptions& options);

}  // namespace biped
