// Parameter sweeps: a TOML file names a base scenario and axes of scenario keys (alpha, beta,
// controller, controller.K1, gait.steps, seed, ...); the runs are the Cartesian product of the
// axes, each a complete scenario, validated before anything runs. The results of a sweep are JSON
// Lines rows (one per finished run, appended crash-safely) that `biped sweep` resumes and
// `biped sweep merge` joins across shards. File format and examples: docs/experiments.md.
#pragma once

#include "controllers/controller_registry.hpp"
#include "experiments/engine/scenario.hpp"
#include "experiments/engine/scenario_runner.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace biped {

class SweepError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// One run of the expansion: its scenario settings (applied to the base scenario in order) and the
// resolved scenario, ready to run.
struct SweepRun {
  std::size_t index = 0;                                    // position in the expansion, 0-based
  std::string id;                                           // "<index>-<hash of the configuration>"
  nlohmann::ordered_json parameters;                        // axis values, by axis key or name
  std::vector<std::pair<std::string, std::string>> settings;  // key, value as --set text
  Scenario scenario;
  nlohmann::ordered_json configuration;                     // resolved, as in summary.json
};

struct SweepAxis {
  std::string name;               // the key, or the name of a case axis
  std::vector<std::string> keys;  // the scenario keys it sets
  std::size_t size = 0;
};

struct Sweep {
  std::string path;
  std::string text;  // the file, verbatim
  Scenario base;     // base scenario with the inline overrides
  nlohmann::ordered_json base_configuration;
  std::vector<SweepAxis> axes;
  std::vector<SweepRun> runs;
  std::string fingerprint;  // hash of every run id: equal fingerprints, same expansion
};

// Reads, expands and validates a sweep file: every run's scenario is built and its controller
// and gait parameters resolved, so a bad value in any run is a SweepError (naming the file, the
// key and what is valid) before the first run starts.
Sweep loadSweep(const std::string& path, const ControllerRegistry& controllers);

// "I/N", 1-based (I in 1..N, as Slurm array task ids); shard I holds the runs whose index
// satisfies index % N == I - 1. Throws SweepError for malformed text.
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
};
Shard parseShard(const std::string& text);
bool inShard(std::size_t run_index, const Shard& shard);

// The row of one finished run (results.jsonl): id, index, parameters, status, error, metrics,
// wall_time. An exception from the run is a row with status "error" and its message.
nlohmann::ordered_json runSweepRun(const SweepRun& run, const ControllerRegistry& controllers);

// Rows of a results file. A last line without its newline (a write cut short by a kill) is not
// a row: it is reported through `torn_bytes` and left to the caller to drop. A malformed line
// elsewhere is a SweepError naming file and line.
struct ResultsFile {
  std::vector<nlohmann::ordered_json> rows;
  std::uintmax_t valid_bytes = 0;  // length of the complete lines
  std::uintmax_t torn_bytes = 0;
};
ResultsFile readResults(const std::string& path);

// A row's content without what legitimately differs between two executions (wall time), for
// checking that duplicates agree and that runs are deterministic.
nlohmann::ordered_json comparableRow(const nlohmann::ordered_json& row);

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
SweepOutcome runSweep(const Sweep& sweep, const ControllerRegistry& controllers, const SweepOptions& options);

// `biped sweep merge`: joins results of shard directories (each with its sweep.json).
struct MergeReport {
  std::size_t expected = 0, merged = 0;
  std::vector<std::string> identical_duplicates, conflicting_duplicates, missing;
};
MergeReport mergeSweepResults(const std::vector<std::string>& dirs, const std::string& out_file);

}  // namespace biped
