// The two schemas of a run are one table each in the code, and the docs show those tables as
// generated: the scenario keys (experiments/engine/scenario.cpp: type, unit, default, range,
// meaning) and the time-series columns (experiments/engine/run_outputs.cpp). A key or a column
// added to the code without the docs fails here; the message names a file with the table to paste.
// The tables also drive what the code reads and writes, checked against each other here.
#include "biped/support/text_file.hpp"
#include "experiment_test_support.hpp"
#include "experiments/engine/run_outputs.hpp"
#include "experiments/engine/scenario.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace biped;

namespace {

std::string docs() { return readTextFile(std::string(BIPED_SOURCE_DIR) + "/docs/experiments.md").value(); }

// Whether the docs hold `table` verbatim; if not, the table is written beside the test for pasting.
bool docsHold(const std::string& table, const std::string& name) {
  if (docs().find(table) != std::string::npos) return true;
  const std::filesystem::path out = std::filesystem::temp_directory_path() / ("biped_" + name + ".md");
  std::ofstream(out) << table;
  WARN("docs/experiments.md does not hold the generated " << name << " table; the table is in " << out.string());
  return false;
}

}  // namespace

TEST_CASE("docs/experiments.md shows the scenario key table and the time-series column table as generated") {
  CHECK(docsHold(scenarioKeysMarkdown(), "scenario_keys"));
  CHECK(docsHold(timeseriesColumnsMarkdown(), "timeseries_columns"));
}

TEST_CASE("the scenario key table drives the echo, the text and the typed settings alike") {
  const Scenario defaults;
  const nlohmann::ordered_json echo = experiment_test::session().configuration(defaults);
  std::set<std::string> echoed;
  for (const auto& [key, value] : echo.items()) echoed.insert(key);
  for (const ScenarioKey& k : scenarioKeyTable()) {
    INFO(k.name);
    CHECK(!k.description.empty());
    if (k.type == ScenarioKey::Type::Name || k.type == ScenarioKey::Type::Parameter) continue;
    // Every plain key is echoed, and its echo, given back as a typed value, is the same setting.
    REQUIRE(echoed.count(k.name) == 1);
    Scenario again;
    applyScenarioValue(again, k.name, echo.at(k.name));
    CHECK(experiment_test::session().configuration(again).at(k.name) == echo.at(k.name));
    // A value of another type is refused by name, not read as text.
    if (k.type == ScenarioKey::Type::Real || k.type == ScenarioKey::Type::Integer) {
      Scenario s;
      CHECK_THROWS_WITH(applyScenarioValue(s, k.name, nlohmann::ordered_json::array({1})),
                        Catch::Contains("'" + k.name + "'") && Catch::Contains("must be"));
      CHECK_THROWS_WITH(applyScenarioValue(s, k.name, "1"), Catch::Contains("must be"));
    }
  }
  CHECK(scenarioKeys().size() + 4 == scenarioKeyTable().size());  // + controller, gait and their parameters
}

TEST_CASE("the time-series column table drives the header, the sidecar and the reader alike") {
  const ScenarioRun run = [] {
    Scenario s = loadScenario(paperScenarioPath());
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"mode", "single-support"}, {"plant", "closed-form"}, {"duration", "0.002"}})
      applyScenarioSetting(s, k, v);
    return experiment_test::session().run(s);
  }();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("biped_schema_" + std::to_string(::getpid()));
  writeRunOutputs(run, dir.string());
  const std::vector<TimeseriesColumn> columns = timeseriesColumns(run.result);
  std::string header;
  for (const TimeseriesColumn& c : columns) header += (header.empty() ? "" : ",") + c.name;
  const std::string csv = readTextFile((dir / "timeseries.csv").string()).value();
  CHECK(csv.substr(0, csv.find('\n')) == header);
  // Read back: every column the table reads, equal to what was recorded to the CSV's 10 digits.
  const Timeseries read = readTimeseriesCsv((dir / "timeseries.csv").string());
  REQUIRE(read.size() == run.result.records.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    const SampleRecord &a = run.result.records[i], &b = read[i];
    CHECK(b.t == Approx(a.t).epsilon(1e-9));
    CHECK(b.stance == a.stance);
    CHECK(b.step == a.step);
    CHECK((b.q - a.q).cwiseAbs().maxCoeff() <= 1e-9 * (1 + a.q.cwiseAbs().maxCoeff()));
    CHECK((b.q_d - a.q_d).cwiseAbs().maxCoeff() <= 1e-9 * (1 + a.q_d.cwiseAbs().maxCoeff()));
  }
  std::filesystem::remove_all(dir);
}
