// Sweep files and their expansion: a TOML file names a base scenario and axes of scenario keys
// (values, seeded random ranges, or cases setting several keys); the runs are the Cartesian
// product of the axes, each a complete scenario with an id and validated before anything runs.
// Also the --shard I/N selection of runs. File format and examples: docs/experiments.md.
#pragma once

#include "experiments/batch/sweep_common.hpp"
#include "experiments/engine/scenario.hpp"
#include "experiments/engine/session.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace biped {

// One run of the expansion: its scenario settings (applied to the base scenario in order) and the
// resolved scenario, ready to run.
struct SweepRun {
  std::size_t index = 0;                                    // position in the expansion, 0-based
  std::string id;                                           // "<index>-<hash of the configuration>"
  nlohmann::ordered_json parameters;                        // axis values, by axis key or name
  std::vector<std::pair<std::string, nlohmann::ordered_json>> settings;  // key, typed value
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
// and gait parameters resolved through the session (its robot loaded once), so a bad value in any
// run is a SweepError (naming the file, the key and what is valid) before the first run starts.
Sweep loadSweep(const std::string& path, Session& session);

// "I/N", 1-based (I in 1..N, as Slurm array task ids); shard I holds the runs whose index
// satisfies index % N == I - 1. Throws SweepError for malformed text.
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
};
Shard parseShard(const std::string& text);
bool inShard(std::size_t run_index, const Shard& shard);

}  // namespace biped
