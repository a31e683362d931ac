// A run's files and their one schema: DIR/summary.json (the configuration, metrics, touchdowns
// and status), DIR/timeseries.csv (one row per recorded sample) and its sidecar
// DIR/timeseries.columns.json (every column's name, unit and meaning). The time series' columns
// are one table (timeseriesFields) that the CSV writer, the reader behind `biped animate`, the
// sidecar, the Python module's arrays and the docs' column table all follow.
#pragma once

#include "biped/support/directory_lock.hpp"

#include "experiments/engine/run_result.hpp"
#include "experiments/engine/session.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace biped {

// One kind of time-series column: a single column, or one per joint (name + joint index).
struct TimeseriesField {
  enum class Kind { Number, Integer, Stance };  // Stance: the text "right" or "left"
  // Which runs have a value in the column (an empty cell otherwise, never 0, which would read as
  // a value): every run; a controller that reports an uncertainty estimate or weight norms
  // (joints 1..n-1 only: joint 0 has no observer); and a column that exists only when the
  // controller reports a toe moment.
  enum class Presence { Always, UncertaintyEstimate, WeightNorms, ToeMoment };
  const char* name;  // the column's name, or its prefix when per_joint ("q" -> q0, q1, ...)
  bool per_joint;
  Kind kind;
  Presence presence;
  const char* unit;
  const char* description;  // "{j}": the joint index
  double (*get)(const TimeseriesRow& row, int joint);
  // What reading a time series back fills (readTimeseriesCsv); null: the column is not read.
  void (*set)(SampleRecord& record, int joint, double value);
};
const std::vector<TimeseriesField>& timeseriesFields();

// One column of a run's timeseries.csv, in file order.
struct TimeseriesColumn {
  std::string name, unit, description;
  const TimeseriesField* field = nullptr;
  int joint = 0;
  bool has_values = true;  // false: every cell of the column is empty for this run
};
std::vector<TimeseriesColumn> timeseriesColumns(int dof, const ControlOutputs& outputs);
std::vector<TimeseriesColumn> timeseriesColumns(const SimulationResult& result);
// The widest a run's time series can be (every optional column present): for the size guard.
std::size_t maxTimeseriesColumns(int dof);
// The column table of docs/experiments.md ("The time series"): | column | unit | meaning |, a
// per-joint column as name<j>.
std::string timeseriesColumnsMarkdown();

// summary.json content: configuration, metrics, touchdowns, status.
nlohmann::ordered_json summaryJson(const ScenarioRun& run);

// The lock of a run directory while a run is made and written into it (biped/support/directory_lock.hpp):
// a second writer is refused naming this one (`holder`, "biped simulate").
class RunDirectoryLock : public DirectoryLock {
 public:
  RunDirectoryLock(const std::string& directory, const std::string& holder)
      : DirectoryLock(directory, holder,
                      "two runs writing one directory would mix their files. Wait for it to finish, or write to "
                      "another directory") {}
};

// DIR/timeseries.csv (or DIR/timeseries.h5 with record_format = "hdf5"), its sidecar and
// DIR/summary.json (DIR is created). Throws naming the file that cannot be written.
void writeRunOutputs(const ScenarioRun& run, const std::string& directory);

// The samples of a run directory's timeseries.csv as writeRunOutputs writes it: every column the
// schema reads back (time, stance, step, pivot x, q, q_d; the other fields stay empty). Throws
// std::runtime_error naming the path and line when the file cannot be read, a column needed is
// missing or a value is not a number.
Timeseries readTimeseriesCsv(const std::string& path);
// The same from a timeseries.csv or timeseries.h5 (by the extension; timeseries_hdf5.hpp).
Timeseries readTimeseries(const std::string& path);
// A run directory's time series: DIR/timeseries.h5 or DIR/timeseries.csv; empty when neither exists.
std::string timeseriesFile(const std::string& run_directory);

}  // namespace biped
