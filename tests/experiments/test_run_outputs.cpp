// A run's files as documented (docs/experiments.md, "The time series"): timeseries.csv's header is
// the sidecar timeseries.columns.json's column list, every column has a unit entry and a meaning,
// and a quantity the controller does not have (Gamma_hat, W_norm without an SRWNN) is an empty
// cell, not 0, while IABC fills them.
#include "experiments/engine/run_outputs.hpp"
#include "biped/support/text_file.hpp"
#include "experiment_test_support.hpp"
#include "sweep_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace biped;

namespace {

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

TEST_CASE("run outputs: the sidecar documents every column, observer columns are empty without an observer") {
  const test::ScratchDir dir("run-outputs");
  for (const std::string controller : {"ctc", "iabc"}) {
    INFO(controller);
    Scenario s = loadScenario(paperScenarioPath());
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"controller", controller}, {"mode", "single-support"}, {"plant", "closed-form"}, {"duration", "0.002"}})
      applyScenarioSetting(s, k, v);
    const ScenarioRun run = experiment_test::session().run(s);
    writeRunOutputs(run, dir / controller);
    std::stringstream csv(readTextFile(dir / (controller + "/timeseries.csv")).value());
    std::string header_line, first_row;
    std::getline(csv, header_line);
    std::getline(csv, first_row);
    const std::vector<std::string> header = cells(header_line), row = cells(first_row);
    REQUIRE(row.size() == header.size());

    const nlohmann::json sidecar = nlohmann::json::parse(readTextFile(dir / (controller + "/timeseries.columns.json")).value());
    REQUIRE(sidecar.at("columns").size() == header.size());
    for (std::size_t i = 0; i < header.size(); ++i) {
      const auto& c = sidecar.at("columns").at(i);
      CHECK(c.at("name") == header[i]);
      CHECK(c.contains("unit"));
      CHECK_FALSE(c.at("description").get<std::string>().empty());
    }
    for (std::size_t i = 0; i < header.size(); ++i) {
      INFO(header[i]);
      const bool observer_column = header[i].rfind("Gamma_hat", 0) == 0 || header[i].rfind("W_norm", 0) == 0;
      const bool joint0 = header[i] == "Gamma_hat0" || header[i] == "W_norm0";  // no network on the contact
      if (observer_column && (controller == "ctc" || joint0))
        CHECK(row[i].empty());
      else
        CHECK_FALSE(row[i].empty());
    }
  }
}

TEST_CASE("record_format hdf5: timeseries.h5 holds the CSV's columns at full precision and reads back for animate") {
  const test::ScratchDir dir("run-outputs-hdf5");
  Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/rabbit_walk.toml");
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"controller", "ctc"}, {"gait.steps", "2"}, {"record_format", "hdf5"}})
    applyScenarioSetting(s, k, v);
  const ScenarioRun run = experiment_test::session().run(s);
  REQUIRE(run.result.status == RunStatus::Ok);
  CHECK(run.configuration.at("record_format") == "hdf5");
  writeRunOutputs(run, dir / "run");
  CHECK(timeseriesFile(dir / "run") == dir / "run/timeseries.h5");
  CHECK_FALSE(std::filesystem::exists(dir / "run/timeseries.csv"));
  const nlohmann::json sidecar = nlohmann::json::parse(readTextFile(dir / "run/timeseries.columns.json").value());
  CHECK(sidecar.at("file") == "timeseries.h5");

  // Read back: the records' time, stance, step, pivot, q and q_d, bit for bit (the CSV has ten digits).
  const Timeseries back = readTimeseries(dir / "run/timeseries.h5");
  REQUIRE(back.size() == run.result.records.size());
  int left = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    const SampleRecord& a = run.result.records[i];
    CHECK(back[i].t == a.t);
    CHECK(back[i].stance == a.stance);
    CHECK(back[i].step == a.step);
    CHECK(back[i].pivot_world.x() == a.pivot_world.x());
    CHECK(back[i].q == a.q);
    CHECK(back[i].q_d == a.q_d);
    left += a.stance == Stance::Left;
  }
  CHECK(left > 0);  // both stances were written and read

  // The CSV of the same run reads back to ten digits of the same values; writing it removes the .h5.
  ScenarioRun as_csv = run;
  as_csv.record_format = SimulationSettings::RecordFormat::Csv;
  writeRunOutputs(as_csv, dir / "run");
  CHECK(timeseriesFile(dir / "run") == dir / "run/timeseries.csv");
  CHECK_FALSE(std::filesystem::exists(dir / "run/timeseries.h5"));
  const Timeseries csv = readTimeseries(dir / "run/timeseries.csv");
  REQUIRE(csv.size() == back.size());
  for (std::size_t i = 0; i < csv.size(); i += 97) CHECK((csv[i].q - back[i].q).cwiseAbs().maxCoeff() < 1e-9);

  // What is not a timeseries.h5 is refused by path and dataset.
  CHECK_THROWS_WITH(readTimeseries(dir / "run/timeseries.csv.h5"), Catch::Contains("cannot open as HDF5"));
  const std::string fake = dir.write("fake.h5", "not hdf5");
  CHECK_THROWS_WITH(readTimeseries(fake), Catch::Contains(fake) && Catch::Contains("cannot open as HDF5"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "record_format", "parquet"),
                    Catch::Contains("record_format") && Catch::Contains("csv") && Catch::Contains("hdf5"));
}
