// The time series' rows (experiments/engine/timeseries.hpp): a record read back is the record
// appended, to the bit, field by field and through the rows' view; a record of other sizes is
// refused by name; the records iterate as SampleRecord values; and a run that keeps its samples
// allocates no more for a longer run (no allocation per record, with a controller's diagnostics).
#include "experiments/engine/timeseries.hpp"
#include "support/allocation_counter.hpp"

#include "experiment_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

using namespace biped;

namespace {

SampleRecord randomRecord(std::mt19937& rng, const std::array<int, kTimeseriesVectors>& entries, int diagnostics) {
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  SampleRecord r;
  r.t = u(rng);
  r.step = static_cast<int>(rng() % 50);
  r.stance = rng() % 2 ? Stance::Left : Stance::Right;
  r.toe_moment_required = u(rng);
  r.pivot_world = Point2(u(rng), u(rng));
  r.contact_force_N = Point2(u(rng), u(rng));
  VectorN* fields[] = {&r.q, &r.q_d, &r.qdot, &r.qdot_d, &r.tau, &r.tau_commanded, &r.gamma, &r.gamma_hat, &r.weight_norm};
  for (int v = 0; v < kTimeseriesVectors; ++v) {
    fields[v]->resize(entries[v]);
    for (int j = 0; j < entries[v]; ++j) (*fields[v])[j] = u(rng);
  }
  r.diagnostics.resize(static_cast<std::size_t>(diagnostics));
  for (double& d : r.diagnostics) d = u(rng);
  return r;
}

void checkSame(const SampleRecord& a, const SampleRecord& b) {
  CHECK(a.t == b.t);
  CHECK(a.step == b.step);
  CHECK(a.stance == b.stance);
  CHECK(a.toe_moment_required == b.toe_moment_required);
  CHECK(a.pivot_world == b.pivot_world);
  CHECK(a.contact_force_N == b.contact_force_N);
  for (const auto member : {&SampleRecord::q, &SampleRecord::q_d, &SampleRecord::qdot, &SampleRecord::qdot_d,
                            &SampleRecord::tau, &SampleRecord::tau_commanded, &SampleRecord::gamma,
                            &SampleRecord::gamma_hat, &SampleRecord::weight_norm}) {
    REQUIRE((a.*member).size() == (b.*member).size());
    CHECK(a.*member == b.*member);
  }
  CHECK(a.diagnostics == b.diagnostics);
}

}  // namespace

TEST_CASE("a time series gives back its records to the bit, as values and through its rows") {
  std::mt19937 rng(7);
  for (int round = 0; round < 20; ++round) {
    std::array<int, kTimeseriesVectors> entries{};
    const int dof = 1 + static_cast<int>(rng() % kMaxDof);
    for (int v = 0; v < kTimeseriesVectors; ++v) entries[v] = v < 7 ? dof : (rng() % 2 ? dof : 0);
    if (round % 3 == 0) entries[2] = entries[3] = 0;  // a series read back from a file: some fields empty
    const int diagnostics = static_cast<int>(rng() % 4);
    INFO("round " << round << ", dof " << dof << ", diagnostics " << diagnostics);
    std::vector<SampleRecord> records;
    Timeseries series;
    series.reserve(round % 2 ? 0 : 40);  // reserved or grown
    for (int i = 0; i < 60; ++i) {
      records.push_back(randomRecord(rng, entries, diagnostics));
      series.push_back(records.back());
    }
    REQUIRE(series.size() == records.size());
    for (std::size_t i = 0; i < records.size(); ++i) {
      checkSame(series[i], records[i]);
      const TimeseriesRow row = series.row(i);
      CHECK(row.t() == records[i].t);
      CHECK(row.step() == records[i].step);
      CHECK(row.stance() == records[i].stance);
      CHECK(row.entries(TimeseriesVector::GammaHat) == entries[7]);
      for (int j = 0; j < dof; ++j) CHECK(row.at(TimeseriesVector::TauCommanded, j) == records[i].tau_commanded[j]);
      REQUIRE(row.diagnostics() == diagnostics);
      for (int k = 0; k < diagnostics; ++k) CHECK(row.diagnostic(k) == records[i].diagnostics[static_cast<std::size_t>(k)]);
    }
    checkSame(series.front(), records.front());
    checkSame(series.back(), records.back());
    const Timeseries copy = series;
    checkSame(copy[17], records[17]);
  }
}

TEST_CASE("a time series refuses a record of other sizes than its first, naming the field") {
  std::mt19937 rng(3);
  const std::array<int, kTimeseriesVectors> entries{9, 9, 9, 9, 9, 9, 9, 0, 0};
  Timeseries series;
  series.push_back(randomRecord(rng, entries, 1));
  SampleRecord other = randomRecord(rng, entries, 1);
  other.gamma_hat = VectorN::Zero(9);
  CHECK_THROWS_WITH(series.push_back(other), Catch::Contains("9 entries of gamma_hat") && Catch::Contains("have 0"));
  other = randomRecord(rng, entries, 2);
  CHECK_THROWS_WITH(series.push_back(other), Catch::Contains("2 entries of diagnostics"));
  CHECK(series.size() == 1);  // nothing appended
}

TEST_CASE("a time series iterates its records as values") {
  std::mt19937 rng(5);
  Timeseries series;
  for (int i = 0; i < 10; ++i) {
    SampleRecord r = randomRecord(rng, {5, 5, 5, 5, 5, 5, 5, 0, 0}, 0);
    r.step = i / 3;
    series.push_back(r);
  }
  const auto first_of_step_2 = std::find_if(series.begin(), series.end(), [](const SampleRecord& s) { return s.step == 2; });
  REQUIRE(first_of_step_2 != series.end());
  CHECK(first_of_step_2 - series.begin() == 6);
  CHECK(first_of_step_2->t == series[6].t);
  CHECK(std::distance(series.begin(), series.end()) == 10);
  int count = 0;
  for (const SampleRecord& s : series) count += s.step == 1;
  CHECK(count == 3);
}

TEST_CASE("a run that keeps its time series allocates nothing per record") {
  // IABC reports a diagnostic every sample: a record once copied it into a vector of its own.
  for (const char* controller : {"ctc", "iabc"}) {
    INFO(controller);
    Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/paper.toml");
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"controller", controller}, {"mode", "single-support"}, {"plant", "closed-form"}})
      applyScenarioSetting(s, k, v);
    REQUIRE(s.simulation.keep_samples);
    const PreparedRun p = experiment_test::session().prepare(s);
    SimulationResult r;
    experiment_test::runAllocations(p, 0.05, r);  // the thread's first run parses the robot's expressions
    const long short_run = experiment_test::runAllocations(p, 0.05, r);
    REQUIRE(r.records.size() > 150);
    const long long_run = experiment_test::runAllocations(p, 0.2, r);
    REQUIRE(r.records.size() > 750);
    CHECK(long_run == short_run);
  }
}
