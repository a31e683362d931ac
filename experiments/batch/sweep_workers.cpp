// The worker pool of `biped sweep` and the row of one run (sweep_workers.hpp).
//
// Workers are threads sharing one session: each run builds its own controller and plant (and
// Simbody system) over the session's constant robot model and shared, immutable gaits; the rest
// they touch is read-only (the registries, muParser's locale); the determinism test checks 1 and 2
// workers give bit-identical metrics.
#include "experiments/batch/sweep_workers.hpp"
#include "biped/support/atomic_file.hpp"
#include "biped/support/directory_lock.hpp"
#include "experiments/batch/sweep_results.hpp"

#include "experiments/engine/run_outputs.hpp"
#include "experiments/engine/stop_request.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace biped {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using sweep_detail::readJsonFile;

namespace {

// The row of a run that could not run: status error, its message, no metrics.
json errorRow(json row, const std::string& message) {
  row["status"] = "error";
  row["error"] = message;
  row["metrics"] = nullptr;
  return row;
}

json rowStart(const SweepRun& run) { return {{"id", run.id}, {"index", run.index}, {"parameters", run.parameters}}; }

}  // namespace

nlohmann::ordered_json runSweepRun(const SweepRun& run, Session& session) {
  const auto start = std::chrono::steady_clock::now();
  json row = rowStart(run);
  try {
    const ScenarioRun result = session.run(run.scenario);
    json summary = summaryJson(result);
    row["status"] = summary["status"];
    row["error"] = summary["error"];
    json metrics;
    double worst = 0.0;
    for (const auto& v : summary["rms_error"]) worst = std::max(worst, v.get<double>());
    metrics["worst_rms_error"] = worst;
    for (const char* key : {"rms_error", "max_abs_error", "peak_abs_torque", "rms_gamma", "rms_gamma_minus_gamma_hat",
                            "stance_toe_angle", "steps_completed", "fell", "fall_time", "end_time", "samples",
                            "clamped_links", "contact", "gamma_ratio", "max_weight_norm"})
      metrics[key] = summary[key];
    // The observer study's scalars: the gamma-ratio range over the joints and the largest weight norm.
    double ratio_min = 0.0, ratio_max = 0.0, weights = 0.0;
    bool any_ratio = false;
    for (const auto& v : summary["gamma_ratio"])
      if (v.is_number() && std::isfinite(v.get<double>())) {
        const double x = v.get<double>();
        ratio_min = any_ratio ? std::min(ratio_min, x) : x;
        ratio_max = any_ratio ? std::max(ratio_max, x) : x;
        any_ratio = true;
      }
    metrics["min_gamma_ratio"] = any_ratio ? json(ratio_min) : json(nullptr);
    metrics["max_gamma_ratio"] = any_ratio ? json(ratio_max) : json(nullptr);
    bool weights_finite = summary["max_weight_norm"].is_array();
    for (const auto& v : summary["max_weight_norm"]) {
      if (v.is_number() && std::isfinite(v.get<double>())) weights = std::max(weights, v.get<double>());
      else weights_finite = false;  // a diverged network: NaN or infinite
    }
    metrics["peak_weight_norm"] = weights_finite ? json(weights) : json(nullptr);
    metrics["touchdowns"] = summary["touchdowns"].size();
    row["metrics"] = metrics;
  } catch (const std::exception& e) {
    row = errorRow(std::move(row), e.what());
  } catch (...) {
    row = errorRow(std::move(row), "unknown exception (not a std::exception)");
  }
  row["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

namespace {

// 2: runs are not listed (made from their index), ids hash the base and the run's settings.
constexpr int kFormatVersion = 2;

json shardJson(const std::optional<Shard>& shard) {
  if (!shard) return nullptr;
  return {{"index", shard->index}, {"count", shard->count}, {"rule", "run index % count == index - 1"}};
}

json sweepJson(const Sweep& sweep, const std::optional<Shard>& shard) {
  json j;
  j["format"] = kFormatVersion;
  j["biped_version"] = BIPED_VERSION;
  j["sweep_file"] = fs::absolute(sweep.path).string();
  j["fingerprint"] = sweep.fingerprint;
  j["runs_total"] = sweep.run_count;
  j["shard"] = shardJson(shard);
  j["axes"] = json::array();
  for (const auto& a : sweep.axes) j["axes"].push_back({{"name", a.name}, {"keys", a.keys}, {"size", a.size}});
  j["sweep_file_content"] = sweep.text;
  return j;
}

// Run `index`, resolved as it starts: one whose settings do not resolve (a combination the
// validation of a large sweep did not try) is a row with status error and the reason.
json runSweepIndex(const Sweep& sweep, std::size_t index, Session& session) {
  SweepRun run;
  try {
    run = resolveSweepRun(sweep, index, session);
  } catch (const std::exception& e) {
    json row = errorRow(rowStart(sweepRunPlan(sweep, index)), e.what());
    row["wall_time"] = 0.0;
    return row;
  }
  return runSweepRun(run, session);
}

std::string clock(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  return buffer;
}

// One row, one write() to an O_APPEND descriptor: a kill of the process leaves whole rows (they are
// in the kernel's cache), and at worst a partial last line, which the next start drops.
void appendRow(int fd, const std::string& line, const std::string& path) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

void syncRows(int fd, const std::string& path) {
  if (::fsync(fd) != 0) throw std::runtime_error(path + ": fsync failed: " + std::strerror(errno));
}

// When rows reach the disk (fsync): the row of a run that took at least this long at once, other
// rows at once unless the last fsync was less than this long ago, and all when the sweep returns. So
// a power cut loses only rows written within this interval after an fsync, each of a run shorter
// than it (the next start runs them again), and short runs do not each pay an fsync: one was a
// tenth of a 0.2 s run's cost.
constexpr std::chrono::milliseconds kRowSyncInterval{1000};

}  // namespace

SweepOutcome runSweep(const Sweep& sweep, Session& session, const SweepOptions& options) {
  const fs::path dir(options.out_dir);
  fs::create_directories(dir);
  // Held until the sweep returns: two processes on one --out would both run every pending run
  // and append duplicate rows. Shards of one sweep write separate directories and do not contend.
  const DirectoryLock lock(options.out_dir, "biped sweep",
                           "two processes on one --out would run the same runs twice. Wait for it to finish (then "
                           "rerun this command to resume), or use another --out directory");
  const fs::path sweep_json = dir / "sweep.json", results_path = dir / "results.jsonl";
  const json shard = shardJson(options.shard);
  if (fs::exists(sweep_json)) {
    const json old = readJsonFile(sweep_json);
    if (old.value("fingerprint", "") != sweep.fingerprint || old["shard"] != shard)
      throw SweepError(sweep_json.string() + ": " + options.out_dir + " holds results of another sweep or shard (file " +
                       old.value("sweep_file", "?") + ", " + std::to_string(old.value("runs_total", 0)) +
                       " runs, fingerprint " + old.value("fingerprint", "?") + ", shard " + old["shard"].dump() +
                       "); this one is " + sweep.path + " with " + std::to_string(sweep.run_count) +
                       " runs, fingerprint " + sweep.fingerprint + ", shard " + shard.dump() +
                       ". Resuming would mix them: use another --out directory, or remove this one");
  } else if (fs::exists(results_path)) {
    throw SweepError(results_path.string() + " exists without sweep.json beside it: not a sweep directory of this tool; "
                     "use another --out directory");
  }
  writeFileAtomically(sweep_json, sweepJson(sweep, options.shard).dump(1) + "\n");
  writeFileAtomically(dir / "base_configuration.json", sweep.base_configuration.dump(1) + "\n");

  // One streaming pass over the rows: each must be a run of this sweep (its id the one its index
  // makes), at most once.
  std::vector<bool> done(sweep.run_count, false);
  const ResultsScan existing = scanResults(results_path.string(), [&](json& row, const ResultsLine& where) {
    const std::string id = row["id"];
    const std::size_t index = row["index"].get<std::size_t>();
    if (index >= sweep.run_count || sweepRunPlan(sweep, index).id != id)
      throw SweepError(results_path.string() + ":" + std::to_string(where.line) + ": row id '" + id +
                       "' is not a run of " + sweep.path + "; use another --out directory");
    // A sweep appends each run once: a second row of one run is damage (two sweeps in one folder
    // without its lock, a hand edit), refused rather than carried on.
    if (done[index])
      throw SweepError(results_path.string() + ": run '" + id + "' has two rows; the file was written twice for it "
                       "(biped sweep merge " + options.out_dir + " --out FILE keeps one of identical rows and names "
                       "conflicting ones); resume from a file with one row per run, or use another --out directory");
    done[index] = true;
  });
  if (existing.torn_bytes > 0) {
    std::cerr << "sweep: dropping a partial last row of " << results_path.string() << " (" << existing.torn_bytes
              << " bytes, left by an interrupted write)\n";
    fs::resize_file(results_path, existing.valid_bytes);
  }

  SweepOutcome outcome;
  std::vector<std::size_t> pending;
  // The runs inShard() selects, stepped through rather than tested one by one.
  const std::size_t first = options.shard ? options.shard->index - 1 : 0, stride = options.shard ? options.shard->count : 1;
  for (std::size_t index = first; index < sweep.run_count; index += stride) {
    ++outcome.selected;
    if (done[index])
      ++outcome.skipped;
    else
      pending.push_back(index);
  }

  const int fd = ::open(results_path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(results_path.string() + ": cannot open: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};

  // SIGINT/SIGTERM: workers take no new run; the running ones finish (a second signal is fatal,
  // which loses nothing either: every finished row is already written).
  StopRequest stop;
  const StopOnSignals signals(stop);
  std::atomic<bool> write_failed{false};
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::string first_error;
  const auto start = std::chrono::steady_clock::now();
  auto synced = start;
  auto progress = [&] {
    if (!options.progress) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t now = outcome.finished, left = pending.size() - now;
    std::ostringstream line;
    line << "\rsweep: " << outcome.skipped + now << "/" << outcome.selected << " done, " << outcome.failed << " failed, "
         << clock(elapsed) << " elapsed, ETA " << (now ? clock(elapsed / now * left) : std::string("?")) << "   ";
    std::cerr << line.str() << std::flush;
  };
  progress();
  auto worker = [&] {
    while (!stop.requested() && !write_failed) {
      const std::size_t i = next++;
      if (i >= pending.size()) return;
      const json row = runSweepIndex(sweep, pending[i], session);
      const std::lock_guard<std::mutex> lock(mutex);
      try {
        // An error message with invalid UTF-8 must not cost the row.
        appendRow(fd, row.dump(-1, ' ', false, json::error_handler_t::replace) + "\n", results_path.string());
        const auto now = std::chrono::steady_clock::now();
        const double run_s = row["wall_time"].get<double>();
        if (run_s >= std::chrono::duration<double>(kRowSyncInterval).count() || now - synced >= kRowSyncInterval) {
          syncRows(fd, results_path.string());
          synced = now;
        }
      } catch (const std::exception& e) {
        if (first_error.empty()) first_error = e.what();
        write_failed = true;
        return;
      }
      ++outcome.finished;
      if (row["status"] == "error") ++outcome.failed;
      progress();
    }
  };
  const unsigned jobs = std::max(1u, std::min<unsigned>(options.jobs, static_cast<unsigned>(std::max<std::size_t>(1, pending.size()))));
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (options.progress) std::cerr << "\n";
  if (!first_error.empty()) throw std::runtime_error(first_error);
  syncRows(fd, results_path.string());
  outcome.interrupted = stop.requested();
  outcome.stop_signal = stop.signal();
  return outcome;
}

}  // namespace biped
