// Sweep files and their runs: a TOML file names a base scenario and axes of scenario keys
// (values, seeded random ranges, or cases setting several keys); the runs are the Cartesian
// product of the axes, each a complete scenario with an id, made from its index when needed.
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

// One run of the sweep, made from its index: the axis values (`parameters`) and scenario settings
// in microseconds (sweepRunPlan), and the resolved scenario by resolveSweepRun.
struct SweepRun {
  std::size_t index = 0;                                    // position in the product, 0-based
  std::string id;                                           // "<index>-<hash of the sweep's base and the run's settings>"
  nlohmann::ordered_json parameters;                        // axis values, by axis key or name
  std::vector<std::pair<std::string, nlohmann::ordered_json>> settings;  // key, typed value
  Scenario scenario;                                        // resolveSweepRun only
  nlohmann::ordered_json configuration;                     // resolved, as in summary.json (resolveSweepRun)
};

// One axis: its points, each setting one or more scenario keys, and the value a run's row records
// for it. A key axis's point p sets keys[0] = labels[p]; a case axis's point p sets cases[p].
struct SweepAxis {
  std::string name;               // the key, or the name of a case axis
  std::vector<std::string> keys;  // the scenario keys it sets
  std::size_t size = 0;
  std::vector<nlohmann::ordered_json> labels;
  std::vector<std::vector<std::pair<std::string, nlohmann::ordered_json>>> cases;  // case axes only
};

// A sweep as read: the base and the axes. Its runs are never listed: run i is made from i when it
// is needed (the last axis varies fastest), so checking, sharding and resuming cost time and
// memory in the runs they touch, not in the size of the product.
struct Sweep {
  std::string path;
  std::string text;  // the file, verbatim
  Scenario base;     // base scenario with the inline overrides
  nlohmann::ordered_json base_configuration;
  std::vector<SweepAxis> axes;
  std::size_t run_count = 0;  // the product of the axes' sizes
  // Equal fingerprints, same runs: a hash of the format, the base configuration, every axis point
  // and the configurations resolved by the validation (loadSweep).
  std::string fingerprint;
  std::string id_seed;  // what every run's id hashes besides its settings (the base configuration's hash)
};

// Reads and validates a sweep file. Every axis value is checked against its key's type and range;
// then configurations are resolved through the session (its robot loaded once): every run's when
// the sweep has at most kFullyValidatedRuns runs, so that a bad value or combination in any run is
// a SweepError (naming the file, the run and what is valid) before the first run starts; for a
// larger sweep every point of every axis that names a controller or gait or sets their
// parameters, with every combination of the points of the axes that name them (a run whose other
// settings clash is then recorded with status error when it runs).
inline constexpr std::size_t kFullyValidatedRuns = 20000;
Sweep loadSweep(const std::string& path, Session& session);

// Run `index` (< sweep.run_count) without resolving it: id, parameters and settings.
SweepRun sweepRunPlan(const Sweep& sweep, std::size_t index);
// Run `index` with its scenario and resolved configuration; a SweepError naming the file, the run
// and its settings when they do not resolve.
SweepRun resolveSweepRun(const Sweep& sweep, std::size_t index, Session& session);

// "I/N", 1-based (I in 1..N, as Slurm array task ids); shard I holds the runs whose index
// satisfies index % N == I - 1. Throws SweepError for malformed text.
struct Shard {
  std::size_t index = 1;
  std::size_t count = 1;
};
Shard parseShard(const std::string& text);
bool inShard(std::size_t run_index, const Shard& shard);

}  // namespace biped
