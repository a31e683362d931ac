// The results of a sweep: results.jsonl, JSON Lines with one row per finished run in completion
// order (a partial last line, left by a killed write, is not a row), and `biped sweep merge`,
// which joins the rows of shard directories into one file in run order, refusing shards of
// different sweeps and reporting duplicated and missing runs. Format: docs/experiments.md.
#pragma once

#include "experiments/batch/sweep_common.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace biped {

// A results file read in one streaming pass, a row at a time (memory: one row). A last line
// without its newline (a write cut short by a kill) is not a row: it is reported through
// `torn_bytes` and left to the caller to drop. A line that is not a JSON object with a string id
// and an integer index is a SweepError naming file and line. A missing file has no rows.
struct ResultsScan {
  std::uintmax_t valid_bytes = 0;  // length of the complete lines
  std::uintmax_t torn_bytes = 0;
};
struct ResultsLine {
  std::uintmax_t offset = 0, length = 0;  // the row's bytes in the file, without its newline
  std::size_t line = 0;                   // 1-based
};
ResultsScan scanResults(const std::string& path,
                        const std::function<void(nlohmann::ordered_json& row, const ResultsLine& where)>& each);

// Every row of a results file, in file order (scanResults).
struct ResultsFile {
  std::vector<nlohmann::ordered_json> rows;
  std::uintmax_t valid_bytes = 0;
  std::uintmax_t torn_bytes = 0;
};
ResultsFile readResults(const std::string& path);

// A row's content without what legitimately differs between two executions (wall time), for
// checking that duplicates agree and that runs are deterministic.
nlohmann::ordered_json comparableRow(const nlohmann::ordered_json& row);

// `biped sweep merge`: joins results of shard directories (each with its sweep.json) into one
// file in run order, streaming: it keeps where each run's row is (a few bytes per run), not the
// rows. Duplicates are named by run id, missing runs by index (the id's first part).
struct MergeReport {
  std::size_t expected = 0, merged = 0;
  std::vector<std::string> identical_duplicates, conflicting_duplicates, missing;
};
MergeReport mergeSweepResults(const std::vector<std::string>& dirs, const std::string& out_file);

}  // namespace biped
