// Shared by the sweep tests: a scratch directory per test, sweep files written from text, the
// session, and rows compared by id without their wall time.
#pragma once

#include "experiments/batch/sweep.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace biped::test {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("biped_test_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

// One session for the sweep tests (the shipped robots, built-in controllers), as `biped sweep` has.
inline Session& sweepSession() {
  static Session session;
  return session;
}

// Every run of a sweep, resolved as it would run (resolveSweepRun), in index order.
inline std::vector<SweepRun> runsOf(const Sweep& sweep) {
  std::vector<SweepRun> runs;
  for (std::size_t index = 0; index < sweep.run_count; ++index)
    runs.push_back(resolveSweepRun(sweep, index, sweepSession()));
  return runs;
}

// A short, cheap sweep: single support for `duration` seconds, controllers x alpha.
inline std::string shortSweepText(const std::string& duration = "0.02") {
  return "[base]\nset = { mode = \"single-support\", duration = " + duration +
         " }\n"
         "[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"ctc\", \"backstepping\"]\n"
         "[[axis]]\nkey = \"alpha\"\nvalues = [0.0, 1.0, 2.0]\n";
}

inline std::map<std::string, nlohmann::ordered_json> rowsById(const std::string& results_path) {
  std::map<std::string, nlohmann::ordered_json> out;
  for (const auto& row : readResults(results_path).rows) out.emplace(row["id"].get<std::string>(), comparableRow(row));
  return out;
}

}  // namespace biped::test
