// `biped simulate` as a user runs it, as a child process, against the two ways a run directory was
// damaged (issue 23): a second run into the same --out (interleaved rows, one run's summary beside
// the other's time series) and SIGTERM or SIGINT in the middle of a run (a 0-byte time series
// beside an old summary). Now the second run is refused naming the first, and a signal ends the
// run like max_wall_time: partial results written, consistent, status interrupted, exit 128 + N.
#include "cli_test_support.hpp"
#include "sweep_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <sstream>
#include <thread>

using namespace biped;
using namespace biped::test;

namespace {

// Long enough that it is still running when the test acts (seconds of wall time).
const std::vector<std::string> kLongRun = {"--set", "mode=single-support", "--set", "duration=200", "--set",
                                           "record_every=100"};

std::vector<std::string> simulateInto(const std::string& out, const std::vector<std::string>& settings) {
  std::vector<std::string> args = {"simulate", "--out", out};
  args.insert(args.end(), settings.begin(), settings.end());
  return args;
}

// Waits until the run holds its directory (the holder's file appears after the lock is taken).
void waitForLock(pid_t pid, const std::string& out) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!std::filesystem::exists(out + "/.biped-lock") && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) FAIL("the run ended before the test could act");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  REQUIRE(std::filesystem::exists(out + "/.biped-lock"));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // into its samples
}

nlohmann::json summaryOf(const std::string& out) { return nlohmann::json::parse(slurp(out + "/summary.json")); }

// The time column of a timeseries.csv (after its header).
std::vector<double> timesOf(const std::string& csv) {
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  std::vector<double> times;
  while (std::getline(in, line)) times.push_back(std::stod(line.substr(0, line.find(','))));
  return times;
}

// The summary and the time series are one run's: its status, its end time as the last row's.
void checkInterruptedRun(const std::string& out, const std::string& signal_name, double duration) {
  const nlohmann::json summary = summaryOf(out);
  CHECK(summary["status"] == "interrupted");
  CHECK_THAT(summary["error"].get<std::string>(), Catch::StartsWith("interrupted by " + signal_name + " at t = "));
  CHECK(summary["configuration"]["duration"].get<double>() == duration);
  const std::vector<double> times = timesOf(out + "/timeseries.csv");
  REQUIRE(times.size() >= 2);
  CHECK(times.back() == Approx(summary["end_time"].get<double>()).margin(1e-9));
  CHECK(summary["end_time"].get<double>() < duration);
  CHECK(!std::filesystem::exists(out + "/.biped-lock"));  // released with the run
}

}  // namespace

TEST_CASE("simulate CLI: a second run into a directory in use is refused naming the first, which SIGTERM ends "
          "consistently with exit 143") {
  const ScratchDir dir("simulate_cli_lock");
  const std::string out = dir / "out";
  const pid_t first = spawnBiped(simulateInto(out, kLongRun), dir / "first.err");
  waitForLock(first, out);
  const int second =
      waitStatus(spawnBiped(simulateInto(out, {"--set", "mode=single-support", "--set", "duration=0.01"}), dir / "second.err"));
  CHECK(WEXITSTATUS(second) == 2);
  CHECK_THAT(slurp(dir / "second.err"),
             Catch::Contains(out + " is in use by another writer (biped simulate, pid " + std::to_string(first)) &&
                 Catch::Contains("two runs writing one directory would mix their files"));
  // Removing the file that names the holder lets no second writer in: the lock is the directory's.
  REQUIRE(std::filesystem::remove(out + "/.biped-lock"));
  const int third =
      waitStatus(spawnBiped(simulateInto(out, {"--set", "mode=single-support", "--set", "duration=0.01"}), dir / "third.err"));
  CHECK(WEXITSTATUS(third) == 2);
  CHECK_THAT(slurp(dir / "third.err"), Catch::Contains("in use by another writer (holder unknown)"));
  CHECK(!std::filesystem::exists(out + "/summary.json"));  // neither refused run wrote anything

  REQUIRE(::kill(first, SIGTERM) == 0);
  const int status = waitStatus(first);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 143);
  CHECK_THAT(slurp(dir / "first.err"), Catch::Contains("interrupted by SIGTERM at t = ") &&
                                           Catch::Contains("partial results written to " + out));
  checkInterruptedRun(out, "SIGTERM", 200);
}

TEST_CASE("simulate CLI: SIGINT during a run over an old one leaves the new run's partial results, never a mix") {
  const ScratchDir dir("simulate_cli_interrupt");
  const std::string out = dir / "out";
  const int old_run = waitStatus(
      spawnBiped(simulateInto(out, {"--set", "mode=single-support", "--set", "duration=0.05"}), dir / "old.err"));
  REQUIRE(WEXITSTATUS(old_run) == 0);
  REQUIRE(summaryOf(out)["status"] == "ok");
  const pid_t run = spawnBiped(simulateInto(out, kLongRun), dir / "new.err");
  waitForLock(run, out);
  REQUIRE(::kill(run, SIGINT) == 0);
  const int status = waitStatus(run);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  checkInterruptedRun(out, "SIGINT", 200);
}
