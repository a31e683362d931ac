// The results of a sweep: results.jsonl, JSON Lines with one row per finished run in completion
// order (a partial last line, left by a killed write, is not a row), and `biped sweep merge`,
// which joins the rows of shard directories into one file in run order, refusing shards of
// different sweeps and reporting duplicated and missing runs. Format: docs/experiments.md.
#pragma once

#include "experiments/batch/sweep_common.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace biped {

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

// `biped sweep merge`: joins results of shard directories (each with its sweep.json).
struct MergeReport {
  std::size_t expected = 0, merged = 0;
  std::vector<std::string> identical_duplicates, conflicting_duplicates, missing;
};
MergeReport mergeSweepResults(const std::vector<std::string>& dirs, const std::string& out_file);

}  // namespace biped
