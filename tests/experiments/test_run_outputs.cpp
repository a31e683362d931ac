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
