// What the three parts of a sweep share: SweepError, the one error type of every sweep failure
// (a bad sweep file, a results file that is not ours, a merge of unrelated shards), and the few
// helpers that more than one part needs. The helpers (namespace sweep_detail) are internal to
// experiments/batch/; callers include sweep.hpp.
#pragma once

#include "experiments/engine/scenario.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace biped {

class SweepError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The most runs a sweep file may have (the product of its axes), which a range axis's count is
// bounded by too.
inline constexpr std::size_t kMaxSweepRuns = 1000000;

namespace sweep_detail {


// The first part of run `index`'s id in a sweep of `run_count` runs: the index zero-padded to the
// largest index's width, at least 5 digits ("00042"; the id is "00042-<hash>").
std::string runIndexText(std::size_t run_count, std::size_t index);

// A JSON file (sweep.json); a missing or malformed one is a SweepError naming it.
nlohmann::ordered_json readJsonFile(const std::filesystem::path& path);

}  // namespace sweep_detail

}  // namespace biped
