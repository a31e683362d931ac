// `biped sweep` as a user runs it, as a child process: killed with SIGKILL in the middle and
// rerun (no finished run lost, no duplicate, a torn last line dropped), stopped by SIGINT (exit
// 130 with a resume hint), and a bad sweep file refused with exit 2 before any run.
#include "cli_test_support.hpp"
#include "sweep_test_support.hpp"
#include "biped/support/text_file.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

using namespace biped;
using biped::test::ScratchDir;
using biped::test::slurp;
using biped::test::spawnBiped;
using biped::test::waitStatus;

namespace {

// Long enough per run (0.1 s simulated, about 0.1 s of wall time) that a kill lands mid-sweep.
std::string sweepText() {
  return "[base]\nset = { mode = \"single-support\", duration = 0.1 }\n"
         "[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"ctc\"]\n"
         "[[axis]]\nkey = \"alpha\"\nvalues = [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75]\n";
}
constexpr std::size_t kRuns = 16;

std::size_t completeLines(const std::string& path) {
  const std::string text = readTextFile(path).value_or("");
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Waits until the results file has `rows` complete rows (or the child ended by itself).
void waitForRows(pid_t pid, const std::string& path, std::size_t rows) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (completeLines(path) < rows && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) FAIL("the sweep ended before it could be interrupted");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}


// Every line whole, parsable, each run once, the same content as a clean run.
void checkComplete(const std::string& results, const std::string& clean_results) {
  const std::string text = slurp(results);
  REQUIRE(!text.empty());
  CHECK(text.back() == '\n');
  const ResultsFile file = readResults(results);
  CHECK(file.torn_bytes == 0);
  std::set<std::string> ids;
  for (const auto& row : file.rows) CHECK(ids.insert(row["id"].get<std::string>()).second);
  CHECK(ids.size() == kRuns);
  CHECK(test::rowsById(results) == test::rowsById(clean_results));
}

}  // namespace

TEST_CASE("sweep CLI: SIGKILL in the middle loses no finished run and the rerun completes without duplicates") {
  const ScratchDir dir("sweep_kill");
  const std::string file = dir.write("sweep.toml", sweepText());
  const std::string out = dir / "out", results = dir / "out/results.jsonl";
  REQUIRE(WEXITSTATUS(waitStatus(spawnBiped({"sweep", file, "--out", dir / "clean", "--jobs", "2"}, dir / "clean.err"))) == 0);

  const pid_t pid = spawnBiped({"sweep", file, "--out", out, "--jobs", "2"}, dir / "killed.err");
  waitForRows(pid, results, 4);
  kill(pid, SIGKILL);
  const int status = waitStatus(pid);
  REQUIRE(WIFSIGNALED(status));
  const std::size_t before = readResults(results).rows.size();
  CHECK(before >= 4);
  CHECK(before < kRuns);
  CHECK(readResults(results).torn_bytes == 0);

  // What a write cut short would leave: a last line without its newline.
  std::ofstream(results, std::ios::app) << "{\"id\":\"00003-";
  REQUIRE(readResults(results).torn_bytes > 0);

  const int rerun = waitStatus(spawnBiped({"sweep", file, "--out", out, "--jobs", "2"}, dir / "rerun.err"));
  CHECK(WEXITSTATUS(rerun) == 0);
  const std::string log = slurp(dir / "rerun.err");
  CHECK_THAT(log, Catch::Contains("dropping a partial last row"));
  CHECK_THAT(log, Catch::Contains(std::to_string(before) + " already done"));
  checkComplete(results, dir / "clean/results.jsonl");
}

TEST_CASE("sweep CLI: SIGINT stops dispatching and exits 130 with a resume hint and the rerun resumes") {
  const ScratchDir dir("sweep_sigint");
  const std::string file = dir.write("sweep.toml", sweepText());
  const std::string out = dir / "out", results = dir / "out/results.jsonl";
  const pid_t pid = spawnBiped({"sweep", file, "--out", out, "--jobs", "1"}, dir / "int.err");
  waitForRows(pid, results, 2);
  kill(pid, SIGINT);
  const int status = waitStatus(pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK_THAT(slurp(dir / "int.err"), Catch::Contains("interrupted by SIGINT") && Catch::Contains("again to resume"));
  CHECK(readResults(results).rows.size() < kRuns);
  CHECK(readResults(results).torn_bytes == 0);

  REQUIRE(WEXITSTATUS(waitStatus(spawnBiped({"sweep", file, "--out", out, "--jobs", "2"}, dir / "rerun.err"))) == 0);
  REQUIRE(WEXITSTATUS(waitStatus(spawnBiped({"sweep", file, "--out", dir / "clean", "--jobs", "2"}, dir / "clean.err"))) == 0);
  checkComplete(results, dir / "clean/results.jsonl");
}

TEST_CASE("sweep CLI: a bad sweep file exits 2 with the error before any run or output") {
  const ScratchDir dir("sweep_cli_bad");
  const std::string file = dir.write("bad.toml", sweepText() + "[[axis]]\nkey = \"controller.Kq\"\nvalues = [1.0]\n");
  const int status = waitStatus(spawnBiped({"sweep", file, "--out", dir / "out"}, dir / "bad.err"));
  CHECK(WEXITSTATUS(status) == 2);
  CHECK_THAT(slurp(dir / "bad.err"), Catch::Contains("bad.toml") && Catch::Contains("controller.Kq"));
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
  const int shard = waitStatus(spawnBiped({"sweep", dir.write("ok.toml", sweepText()), "--out", dir / "o2", "--shard", "0/3"},
                                          dir / "shard.err"));
  CHECK(WEXITSTATUS(shard) == 2);
  CHECK_THAT(slurp(dir / "shard.err"), Catch::Contains("--shard '0/3'"));
}

TEST_CASE("sweep CLI: merge exits non-zero for missing runs unless --allow-missing") {
  const ScratchDir dir("sweep_cli_merge");
  const std::string file = dir.write("sweep.toml", sweepText());
  REQUIRE(WEXITSTATUS(waitStatus(spawnBiped({"sweep", file, "--out", dir / "s1", "--shard", "1/8"}, dir / "s1.err"))) == 0);
  const int incomplete = waitStatus(spawnBiped({"sweep", "merge", dir / "s1", "--out", dir / "m.jsonl"}, dir / "m.err"));
  CHECK(WEXITSTATUS(incomplete) == 1);
  CHECK_THAT(slurp(dir / "m.err"), Catch::Contains("2 of 16 runs") && Catch::Contains("14 runs missing"));
  const int allowed =
      waitStatus(spawnBiped({"sweep", "merge", dir / "s1", "--out", dir / "m.jsonl", "--allow-missing"}, dir / "m2.err"));
  CHECK(WEXITSTATUS(allowed) == 0);
  CHECK(readResults(dir / "m.jsonl").rows.size() == 2);
}

TEST_CASE("sweep CLI: a second sweep on a directory in use is refused naming the first, the first finishes without duplicates") {
  const ScratchDir dir("sweep_cli_lock");
  const std::string file = dir.write("sweep.toml", sweepText());
  const std::string out = dir / "out", results = dir / "out/results.jsonl";
  const pid_t first = spawnBiped({"sweep", file, "--out", out, "--jobs", "1"}, dir / "first.err");
  waitForRows(first, results, 1);  // it holds the lock now
  const int second = waitStatus(spawnBiped({"sweep", file, "--out", out, "--jobs", "1"}, dir / "second.err"));
  CHECK(WIFEXITED(second));
  CHECK(WEXITSTATUS(second) == 2);
  const std::string message = slurp(dir / "second.err");
  CHECK_THAT(message, Catch::Contains(out + " is in use by another writer (biped sweep, pid " + std::to_string(first)) &&
                          Catch::Contains("another --out"));
  // The lock is on the directory: removing the file that names the holder lets no one in (issue 23).
  REQUIRE(std::filesystem::remove(out + "/.biped-lock"));
  const int third = waitStatus(spawnBiped({"sweep", file, "--out", out, "--jobs", "1"}, dir / "third.err"));
  CHECK(WEXITSTATUS(third) == 2);
  CHECK_THAT(slurp(dir / "third.err"), Catch::Contains(out + " is in use by another writer (holder unknown)"));
  int status = 0;
  REQUIRE(waitpid(first, &status, WNOHANG) == 0);  // refused while the first still ran
  CHECK(WEXITSTATUS(waitStatus(first)) == 0);
  REQUIRE(WEXITSTATUS(waitStatus(spawnBiped({"sweep", file, "--out", dir / "clean", "--jobs", "2"}, dir / "clean.err"))) == 0);
  checkComplete(results, dir / "clean/results.jsonl");
  // The lock goes with its holder: the same command again resumes (nothing left to run).
  CHECK(WEXITSTATUS(waitStatus(spawnBiped({"sweep", file, "--out", out}, dir / "again.err"))) == 0);
  CHECK_THAT(slurp(dir / "again.err"), Catch::Contains(std::to_string(kRuns) + " already done"));
  CHECK(readResults(results).rows.size() == kRuns);
}

TEST_CASE("sweep CLI: shards of one sweep run at the same time, each in its own directory, and merge complete") {
  const ScratchDir dir("sweep_cli_shards");
  const std::string file = dir.write("sweep.toml", sweepText());
  std::vector<pid_t> shards;
  for (int i = 1; i <= 3; ++i)
    shards.push_back(spawnBiped({"sweep", file, "--out", dir / ("shard-" + std::to_string(i) + "-of-3"), "--shard",
                                 std::to_string(i) + "/3"},
                                dir / ("shard" + std::to_string(i) + ".err")));
  for (const pid_t pid : shards) CHECK(WEXITSTATUS(waitStatus(pid)) == 0);
  const int merged = waitStatus(spawnBiped({"sweep", "merge", dir / "shard-1-of-3", dir / "shard-2-of-3",
                                            dir / "shard-3-of-3", "--out", dir / "merged.jsonl"},
                                           dir / "merge.err"));
  CHECK(WEXITSTATUS(merged) == 0);
  CHECK(readResults(dir / "merged.jsonl").rows.size() == kRuns);
}
