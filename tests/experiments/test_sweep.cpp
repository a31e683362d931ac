// Sweep files: grid and seeded random expansion, cases, stable ids, shard partition, validation
// errors before any run, run errors as rows, determinism across workers and shards, merge.
#include "sweep_test_support.hpp"

#include "biped/support/text_file.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <set>

using namespace biped;
using biped::test::ScratchDir;
using biped::test::runsOf;

namespace {

Sweep load(const ScratchDir& dir, const std::string& text, const std::string& name = "sweep.toml") {
  return loadSweep(dir.write(name, text), test::sweepSession());
}

std::string errorOf(const ScratchDir& dir, const std::string& text) {
  try {
    load(dir, text, "bad.toml");
  } catch (const SweepError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<double> rangeAxis(const ScratchDir& dir, const std::string& range) {
  const Sweep s = load(dir, "[[axis]]\nkey = \"alpha\"\nrange = " + range + "\n");
  std::vector<double> out;
  for (const auto& r : runsOf(s)) out.push_back(r.parameters["alpha"].get<double>());
  return out;
}

}  // namespace

TEST_CASE("sweep: a grid expands to the Cartesian product with the last axis fastest") {
  const ScratchDir dir("sweep_grid");
  const Sweep s = load(dir,
                       "[base]\nset = { mode = \"single-support\", beta = 0.5 }\n"
                       "[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"ctc\"]\n"
                       "[[axis]]\nkey = \"alpha\"\nvalues = [0.0, 0.5, 2.0]\n"
                       "[[axis]]\nkey = \"seed\"\nvalues = [1, 2]\n");
  REQUIRE(s.run_count == 12);
  REQUIRE(s.axes.size() == 3);
  const std::vector<double> alphas = {0.0, 0.5, 2.0};
  std::set<std::string> ids;
  for (std::size_t i = 0; i < s.run_count; ++i) {
    const SweepRun r = resolveSweepRun(s, i, test::sweepSession());
    CHECK(r.index == i);
    ids.insert(r.id);
    CHECK(r.scenario.controller == (i < 6 ? "iabc" : "ctc"));
    CHECK(r.scenario.levels.alpha == alphas[(i / 2) % 3]);
    CHECK(r.scenario.seed == 1 + i % 2);
    CHECK(r.scenario.levels.beta == 0.5);  // the inline override of the base
    CHECK(r.scenario.simulation.mode == SimulationSettings::Mode::SingleSupport);
    CHECK_FALSE(r.scenario.simulation.keep_samples);
    CHECK(r.parameters["alpha"] == alphas[(i / 2) % 3]);
    CHECK(r.configuration["controller"]["name"] == r.scenario.controller);
  }
  CHECK(ids.size() == 12);
  // The ids are stable: the same file gives the same ids; a changed base changes every hash.
  const Sweep again = load(dir, std::string(s.text), "copy.toml");
  CHECK(runsOf(again)[7].id == runsOf(s)[7].id);
  CHECK(again.fingerprint == s.fingerprint);
  std::string changed = s.text;
  changed.replace(changed.find("beta = 0.5"), 10, "beta = 0.7");
  const Sweep other = load(dir, changed, "changed.toml");
  CHECK(runsOf(other)[7].id.substr(0, 6) == runsOf(s)[7].id.substr(0, 6));
  CHECK(runsOf(other)[7].id != runsOf(s)[7].id);
  CHECK(other.fingerprint != s.fingerprint);
}

TEST_CASE("sweep: list-valued parameters and cases set several keys together") {
  const ScratchDir dir("sweep_cases");
  const Sweep s = load(dir,
                       "[[axis]]\nname = \"gain_scale\"\ncases = [\n"
                       "  { value = 0.5, set = { controller = \"ctc\", \"controller.Kp\" = [1,2,3,4,5,6,7,8] } },\n"
                       "  { value = 1.0, set = { controller = \"iabc\", \"controller.K1\" = [9,9,9,9,9,9,9,9] } },\n"
                       "]\n"
                       "[[axis]]\nkey = \"beta\"\nvalues = [0.0, 1.0]\n");
  REQUIRE(s.run_count == 4);
  CHECK(runsOf(s)[0].parameters["gain_scale"] == 0.5);
  CHECK(runsOf(s)[0].parameters["controller"] == "ctc");
  CHECK(runsOf(s)[0].scenario.controller == "ctc");
  CHECK(runsOf(s)[1].scenario.levels.beta == 1.0);
  CHECK(runsOf(s)[0].configuration["controller"]["parameters"]["Kp"] == "1,2,3,4,5,6,7,8");
  CHECK(runsOf(s)[2].configuration["controller"]["parameters"]["K1"] == "9,9,9,9,9,9,9,9");
}

TEST_CASE("sweep: controller names apply before parameters in any axis order") {
  const ScratchDir dir("sweep_order");
  // Choosing another controller resets its parameters: applied in file order, K2 would be lost.
  const Sweep s = load(dir,
                       "[[axis]]\nkey = \"controller.K2\"\nvalues = [[1,2,3,4,5,6,7,8]]\n"
                       "[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"backstepping\"]\n");
  REQUIRE(s.run_count == 2);
  for (const auto& r : runsOf(s)) CHECK(r.configuration["controller"]["parameters"]["K2"] == "1,2,3,4,5,6,7,8");
  CHECK(runsOf(s)[1].scenario.controller == "backstepping");
}

TEST_CASE("sweep: random ranges are uniform and seeded and reproducible") {
  const ScratchDir dir("sweep_random");
  const std::vector<double> a = rangeAxis(dir, "{ min = 0.5, max = 2.0, count = 400, seed = 7 }");
  REQUIRE(a.size() == 400);
  CHECK(a == rangeAxis(dir, "{ min = 0.5, max = 2.0, count = 400, seed = 7 }"));
  CHECK(a != rangeAxis(dir, "{ min = 0.5, max = 2.0, count = 400, seed = 8 }"));
  double mean = 0;
  for (double v : a) {
    CHECK(v >= 0.5);
    CHECK(v <= 2.0);
    mean += v / a.size();
  }
  CHECK(mean == Approx(1.25).margin(0.06));  // 4 standard errors of a uniform mean
  CHECK(std::set<double>(a.begin(), a.end()).size() == a.size());

  const std::vector<double> l = rangeAxis(dir, "{ min = 0.01, max = 100.0, count = 400, seed = 3, scale = \"log\" }");
  double mean_log = 0;
  for (double v : l) {
    CHECK(v >= 0.01);
    CHECK(v <= 100.0);
    mean_log += std::log10(v) / l.size();
  }
  CHECK(mean_log == Approx(0.0).margin(0.25));  // uniform in log10 on [-2, 2]

  const Sweep ints = load(dir, "[[axis]]\nkey = \"seed\"\nrange = { min = 1, max = 1000, count = 20, seed = 1, integer = true }\n");
  for (const auto& r : runsOf(ints)) CHECK(r.parameters["seed"].is_number_integer());
}

TEST_CASE("sweep: shards partition the runs with each run in exactly one shard") {
  for (std::size_t runs : {1u, 7u, 12u}) {
    for (std::size_t n = 1; n <= 5; ++n) {
      std::vector<int> hits(runs, 0);
      for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t r = 0; r < runs; ++r) hits[r] += inShard(r, parseShard(std::to_string(i) + "/" + std::to_string(n)));
      for (int h : hits) CHECK(h == 1);
    }
  }
  CHECK(parseShard("3/4").index == 3);
  CHECK(parseShard("3/4").count == 4);
  for (const char* bad : {"0/4", "5/4", "1/0", "4", "a/b", "1/-2", "/3", ""}) {
    INFO(bad);
    CHECK_THROWS_WITH(parseShard(bad), Catch::Contains("1-based"));
  }
}

TEST_CASE("sweep: bad files are refused before any run naming the file and the key and what is valid") {
  const ScratchDir dir("sweep_bad");
  struct Case {
    const char* text;
    std::vector<const char*> expected;
  };
  const std::vector<Case> cases = {
      {"[bse]\n", {"bad.toml:1: bse", "valid keys here: description, base, axis", "did you mean 'base'"}},
      {"[[axis]]\nkey = \"alpah\"\nvalues = [1.0]\n", {"bad.toml", "axis[0]", "'alpah'", "valid:", "alpha"}},
      {"[[axis]]\nkey = \"alpha\"\nvalues = [\"high\"]\n", {"bad.toml:3", "axis[0].values[0]", "alpha", "must be a number"}},
      {"[[axis]]\nkey = \"alpha\"\nvalues = []\n", {"bad.toml", "axis[0]", "empty axis"}},
      {"[[axis]]\nkey = \"alpha\"\nvalues = 1.0\n", {"bad.toml:3", "axis[0].values: must be an array"}},
      {"[[axis]]\nkey = \"alpha\"\nrange = { min = 2.0, max = 1.0, count = 3, seed = 1 }\n", {"bad.toml", "min", "max"}},
      {"[[axis]]\nkey = \"alpha\"\nrange = { min = 0.0, max = 1.0, count = 0, seed = 1 }\n", {"range.count = 0", "valid: [1, 1e+06]"}},
      {"[[axis]]\nkey = \"alpha\"\nrange = { min = 0.0, max = 1.0, count = 3 }\n", {"axis[0].range.seed: missing"}},
      {"[[axis]]\nkey = \"alpha\"\nrange = { min = 0.0, max = 1.0, count = 3, seed = 1, scale = \"log\" }\n", {"min > 0"}},
      {"[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"pid\"]\n", {"bad.toml", "run 1", "unknown controller 'pid'", "valid:", "ctc"}},
      {"[[axis]]\nkey = \"controller.K9\"\nvalues = [1.0]\n", {"bad.toml", "run 0", "controller.K9", "K9", "K1"}},
      {"[[axis]]\nkey = \"controller.K1\"\nvalues = [[1, 2]]\n", {"bad.toml", "run 0", "K1"}},
      {"[[axis]]\nkey = \"gait.steps\"\nvalues = [-3]\n", {"bad.toml", "run 0", "steps"}},
      {"[[axis]]\nkey = \"alpha\"\nvalues = [1.0]\n[[axis]]\nkey = \"alpha\"\nvalues = [2.0]\n", {"axis[1]", "earlier axis"}},
      {"[[axis]]\nname = \"g\"\ncases = [ { value = 1, set = { alpha = 1.0 }, extra = 2 } ]\n", {"cases[0].extra", "unknown key"}},
      {"[base]\nscenario = \"no_such_file.toml\"\n", {"bad.toml", "base.scenario", "no_such_file"}},
      {"[base]\nset = { durashun = 1.0 }\n", {"bad.toml", "base.set", "durashun", "valid:"}},
      {"[[axis]]\nkey = \"alpha\"\nvalues = [1.0\n", {"bad.toml", "not valid TOML"}},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    const std::string message = errorOf(dir, c.text);
    for (const char* e : c.expected) CHECK_THAT(message, Catch::Contains(e));
  }
}

TEST_CASE("sweep: a run that throws is a row with status error and the message") {
  const ScratchDir dir("sweep_throw");
  Sweep s = load(dir, test::shortSweepText());
  SweepRun broken = runsOf(s).front();
  broken.scenario.robot_path = dir / "vanished_robot.toml";  // e.g. removed after validation
  const nlohmann::ordered_json row = runSweepRun(broken, test::sweepSession());
  CHECK(row["status"] == "error");
  CHECK_THAT(row["error"].get<std::string>(), Catch::Contains("vanished_robot.toml"));
  CHECK(row["metrics"].is_null());
  CHECK(row["id"] == broken.id);
}

TEST_CASE("sweep: metrics are bit-identical with 1 or 2 workers and in shards") {
  const ScratchDir dir("sweep_determinism");
  const Sweep s = load(dir, test::shortSweepText());
  Session& c = test::sweepSession();
  SweepOptions one{dir / "one", 1, std::nullopt, false};
  SweepOptions two{dir / "two", 2, std::nullopt, false};
  CHECK(runSweep(s, c, one).finished == 9);
  CHECK(runSweep(s, c, two).finished == 9);
  for (std::size_t i = 1; i <= 2; ++i)
    runSweep(s, c, SweepOptions{dir / ("shard" + std::to_string(i)), 2, Shard{i, 2}, false});
  const auto a = test::rowsById(dir / "one/results.jsonl");
  REQUIRE(a.size() == 9);
  CHECK(a == test::rowsById(dir / "two/results.jsonl"));
  const MergeReport m = mergeSweepResults({dir / "shard1", dir / "shard2"}, dir / "merged.jsonl");
  CHECK(m.missing.empty());
  CHECK(a == test::rowsById(dir / "merged.jsonl"));
  // Not vacuous: the rows carry distinct, non-zero metrics.
  std::set<double> worst;
  for (const auto& [id, row] : a) worst.insert(row["metrics"]["worst_rms_error"].get<double>());
  CHECK(worst.size() == 9);
}

TEST_CASE("sweep: rerunning skips finished runs and another sweep in the same directory is refused") {
  const ScratchDir dir("sweep_resume");
  const Sweep s = load(dir, test::shortSweepText());
  Session& c = test::sweepSession();
  const SweepOptions o{dir / "out", 2, std::nullopt, false};
  CHECK(runSweep(s, c, o).finished == 9);
  const SweepOutcome again = runSweep(s, c, o);
  CHECK(again.finished == 0);
  CHECK(again.skipped == 9);
  const Sweep other = load(dir, test::shortSweepText("0.03"), "other.toml");
  CHECK_THROWS_WITH(runSweep(other, c, o), Catch::Contains("another sweep") && Catch::Contains("another --out"));
  CHECK_THROWS_WITH(runSweep(s, c, SweepOptions{dir / "out", 1, Shard{1, 2}, false}), Catch::Contains("shard"));

  // A duplicated row (a run written twice) is refused by a resume, naming the file and the run.
  const std::string results = dir / "out/results.jsonl";
  const std::string text = readTextFile(results).value();
  const std::string first_row = text.substr(0, text.find('\n') + 1);
  std::ofstream(results, std::ios::app) << first_row;
  const std::string id = nlohmann::json::parse(first_row).at("id");
  CHECK_THROWS_WITH(runSweep(s, c, o), Catch::Contains(results) && Catch::Contains("run '" + id + "' has two rows") &&
                                           Catch::Contains("biped sweep merge"));
}

TEST_CASE("sweep merge: reports identical and conflicting duplicates and missing runs") {
  const ScratchDir dir("sweep_merge");
  const Sweep s = load(dir, test::shortSweepText());
  Session& c = test::sweepSession();
  for (std::size_t i = 1; i <= 3; ++i)
    runSweep(s, c, SweepOptions{dir / ("s" + std::to_string(i)), 1, Shard{i, 3}, false});
  MergeReport full = mergeSweepResults({dir / "s1", dir / "s2", dir / "s3"}, dir / "all.jsonl");
  CHECK(full.expected == 9);
  CHECK(full.merged == 9);
  CHECK(full.missing.empty());
  CHECK(full.identical_duplicates.empty());
  CHECK(full.conflicting_duplicates.empty());

  const MergeReport gap = mergeSweepResults({dir / "s1", dir / "s3"}, dir / "gap.jsonl");
  CHECK(gap.merged == 6);
  std::vector<std::string> shard2;
  for (const auto& r : runsOf(s))
    if (inShard(r.index, Shard{2, 3})) shard2.push_back(r.id.substr(0, r.id.find('-')));  // by index
  CHECK(gap.missing == shard2);

  // s1 again under another name: identical duplicates. A copy with one metric changed: conflicts.
  std::filesystem::copy(dir / "s1", dir / "s1copy", std::filesystem::copy_options::recursive);
  std::filesystem::copy(dir / "s1", dir / "s1edit", std::filesystem::copy_options::recursive);
  {
    ResultsFile rows = readResults(dir / "s1edit/results.jsonl");
    rows.rows[1]["metrics"]["worst_rms_error"] = 0.123;
    std::ofstream out(dir / "s1edit/results.jsonl", std::ios::trunc);
    for (const auto& r : rows.rows) out << r.dump() << "\n";
  }
  const MergeReport dup = mergeSweepResults({dir / "s1", dir / "s2", dir / "s3", dir / "s1copy"}, dir / "dup.jsonl");
  CHECK(dup.identical_duplicates.size() == 3);
  CHECK(dup.conflicting_duplicates.empty());
  const MergeReport conflict = mergeSweepResults({dir / "s1", dir / "s1edit"}, dir / "conflict.jsonl");
  CHECK(conflict.conflicting_duplicates.size() == 1);
  CHECK(conflict.identical_duplicates.size() == 2);

  // Shards of different sweeps do not merge.
  const Sweep other = load(dir, test::shortSweepText("0.03"), "other.toml");
  runSweep(other, c, SweepOptions{dir / "other", 1, Shard{1, 9}, false});
  CHECK_THROWS_WITH(mergeSweepResults({dir / "s1", dir / "other"}, dir / "x.jsonl"), Catch::Contains("another sweep"));
}

// ---------------------------------------------------------------- the observer study
// (docs/experiments.md, "Observer study"): the shipped files expand as documented, and one short
// study point shows the options reach the controller.

namespace {

std::string shippedSweep(const std::string& name) { return std::string(BIPED_SOURCE_DIR) + "/experiments/sweeps/" + name; }

std::set<std::string> valuesOf(const Sweep& s, const std::string& parameter) {
  std::set<std::string> out;
  for (const auto& r : runsOf(s)) out.insert(r.parameters[parameter].dump());
  return out;
}

}  // namespace

TEST_CASE("sweep: the observer study's files expand to the documented runs") {
  const Sweep lambda = loadSweep(shippedSweep("observer_lambda.toml"), test::sweepSession());
  CHECK(lambda.run_count == 11 * 2 * 3 * 2);
  CHECK(valuesOf(lambda, "controller.lambda").size() == 11);
  CHECK(valuesOf(lambda, "controller.derivative") == std::set<std::string>{"\"recursive\"", "\"truncated\""});
  CHECK(valuesOf(lambda, "controller.robust_modification").size() == 3);
  CHECK(valuesOf(lambda, "controller.adaptation_normalization").size() == 2);
  for (const auto& r : runsOf(lambda)) {
    REQUIRE(r.scenario.controller == "iabc");
    REQUIRE(r.scenario.simulation.mode == SimulationSettings::Mode::SingleSupport);
  }
  // The first run is the paper's IABC (lambda = 0.01, truncated, sigma, no normalization).
  const auto first = runsOf(lambda).front().configuration["controller"]["parameters"];
  CHECK(first["lambda"] == "0.01");
  CHECK(first["derivative"] == "truncated");
  CHECK(first["robust_modification"] == "sigma");
  CHECK(first["adaptation_normalization"] == "none");
  CHECK(first["input_scaling"] == "none");
  CHECK(first["output_scale"] == "1");
  CHECK(runsOf(lambda).back().configuration["controller"]["parameters"]["lambda"] == "1e+08");

  const Sweep options = loadSweep(shippedSweep("observer_options.toml"), test::sweepSession());
  CHECK(options.run_count == 5 * 2 * 3 * 2);
  CHECK(valuesOf(options, "controller.input_scaling") == std::set<std::string>{"\"joint_range\"", "\"none\""});
  CHECK(valuesOf(options, "controller.output_scale").size() == 3);
  CHECK(runsOf(options)[2].configuration["controller"]["parameters"]["output_scale"] == "10");

  const Sweep rabbit = loadSweep(shippedSweep("observer_rabbit_walk.toml"), test::sweepSession());
  CHECK(rabbit.run_count == 9 * 3 * 2);
  for (const auto& r : runsOf(rabbit)) {
    REQUIRE(r.scenario.controller == "iabc");
    REQUIRE(r.scenario.levels.alpha == 1.0);
    REQUIRE(r.scenario.levels.beta == 1.0);
    REQUIRE(r.scenario.simulation.mode == SimulationSettings::Mode::Walk);
    REQUIRE(r.configuration["gait"]["parameters"]["steps"] == "50");
  }
  const Sweep nine_link = loadSweep(shippedSweep("observer_nine_link_walk.toml"), test::sweepSession());
  CHECK(nine_link.run_count == 7 * 3 * 2);
  for (const auto& r : runsOf(nine_link)) {
    REQUIRE(r.scenario.controller == "iabc");
    REQUIRE(r.scenario.levels.alpha == 0.01);
    REQUIRE(r.scenario.levels.beta == 0.01);
    REQUIRE(r.configuration["gait"]["parameters"]["steps"] == "50");
  }
}

TEST_CASE("sweep: an observer study point: lambda = 1000 removes uncertainty that lambda = 0.01 does not") {
  const ScratchDir dir("sweep_observer");
  // A short single-support run (0.2 s, 800 samples) of the paper's scenario, as observer_lambda.toml.
  const Sweep s = load(dir,
                       "[base]\nscenario = \"" + std::string(BIPED_SOURCE_DIR) +
                           "/experiments/scenarios/paper.toml\"\n"
                           "set = { mode = \"single-support\", plant = \"closed-form\", contact_limits = \"stop\", "
                           "duration = 0.2, controller = \"iabc\" }\n"
                           "[[axis]]\nkey = \"controller.lambda\"\nvalues = [0.01, 1000.0]\n"
                           "[[axis]]\nkey = \"controller.adaptation_normalization\"\nvalues = [\"none\", \"normalized\"]\n");
  REQUIRE(s.run_count == 4);
  std::vector<nlohmann::ordered_json> m;
  for (const auto& run : runsOf(s)) {
    const nlohmann::ordered_json row = runSweepRun(run, test::sweepSession());
    INFO(row.dump());
    REQUIRE(row["status"] == "ok");
    m.push_back(row["metrics"]);
  }
  // The study's metrics are there: a gamma ratio per joint, their range, the weight norms.
  REQUIRE(m[0]["gamma_ratio"].size() == 8);
  REQUIRE(m[0]["max_weight_norm"].size() == 8);
  for (const auto& x : m) {
    CHECK(x["min_gamma_ratio"].get<double>() <= x["max_gamma_ratio"].get<double>());
    CHECK(x["peak_weight_norm"].get<double>() > 0.0);
  }
  const double paper = m[0]["max_gamma_ratio"].get<double>(), fast = m[2]["max_gamma_ratio"].get<double>();
  CHECK(paper > 0.95);        // the paper's gain removes almost nothing
  CHECK(fast < 0.9 * paper);  // lambda reaches the law
  CHECK(m[2]["peak_weight_norm"].get<double>() > m[0]["peak_weight_norm"].get<double>());
  // normalization reaches the law too: it changes the result at lambda = 1000.
  CHECK(m[3]["max_gamma_ratio"].get<double>() != fast);
}

// Million-run sweeps (issues 23 and 24): the runs are made from their index, never listed, so a
// sweep at the documented limit is read, checked and sharded without building its runs (the
// times and memory: tests/benchmarks/bench_sweep_scale.py). Before, loading this file built
// 1e6 scenarios and configurations (about 40 s and 7 GB on this machine).
TEST_CASE("sweep: a million-run sweep is read without building its runs, each made from its index") {
  const ScratchDir dir("sweep_million");
  const Sweep s = load(dir,
                       "[base]\nset = { mode = \"single-support\", duration = 0.01 }\n"
                       "[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"ctc\"]\n"
                       "[[axis]]\nkey = \"alpha\"\nrange = { min = 0.0, max = 1.0, count = 500000, seed = 3 }\n");
  REQUIRE(s.run_count == 1000000);
  // The last run: the second controller and the range's last draw, as the whole expansion had it.
  const std::vector<nlohmann::ordered_json> draws =
      load(dir, "[[axis]]\nkey = \"alpha\"\nrange = { min = 0.0, max = 1.0, count = 500000, seed = 3 }\n", "draws.toml")
          .axes.front()
          .labels;
  const SweepRun last = resolveSweepRun(s, 999999, test::sweepSession());
  CHECK(last.scenario.controller == "ctc");
  CHECK(last.parameters["alpha"] == draws.back());
  CHECK(last.id.substr(0, 7) == "999999-");
  CHECK(sweepRunPlan(s, 999999).id == last.id);  // the plan's id is the resolved run's
  CHECK(sweepRunPlan(s, 500000).parameters["alpha"] == draws.front());
  CHECK(sweepRunPlan(s, 3).parameters["controller"] == "iabc");
  // A shard of 100 runs of it runs those, and a resume finds them done.
  SweepOptions options{dir / "shard", 1, Shard{7, 10000}, false};
  const SweepOutcome first = runSweep(s, test::sweepSession(), options);
  CHECK(first.selected == 100);
  CHECK(first.finished == 100);
  const SweepOutcome again = runSweep(s, test::sweepSession(), options);
  CHECK(again.skipped == 100);
  CHECK(again.finished == 0);
  for (const auto& row : readResults(dir / "shard/results.jsonl").rows) {
    CHECK(row["index"].get<std::size_t>() % 10000 == 6);
    CHECK(row["id"] == sweepRunPlan(s, row["index"].get<std::size_t>()).id);
  }
}

TEST_CASE("sweep: a large sweep is validated on its axis points with every controller it names") {
  const ScratchDir dir("sweep_large_validation");
  const std::string axes = "[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"ctc\"]\n"
                           "[[axis]]\nkey = \"controller.lambda\"\nrange = { min = 0.1, max = 1.0, count = 15000, seed = 1 }\n";
  // 30 000 runs, above kFullyValidatedRuns: ctc has no lambda, found on the grid, named by settings.
  CHECK_THAT(errorOf(dir, axes), Catch::Contains("bad.toml: the runs with controller=\"ctc\", controller.lambda=") &&
                                     Catch::Contains("controller 'ctc': unknown parameter 'lambda'"));
  // A value outside its parameter's range, checked against the declaration alone.
  CHECK_THAT(errorOf(dir, "[[axis]]\nkey = \"controller.lambda\"\nrange = { min = -2.0, max = -1.0, count = 30000, seed = 1 }\n"),
             Catch::Contains("bad.toml: the runs with controller.lambda=-") && Catch::Contains("lambda"));
  // The same clash in a sweep of at most kFullyValidatedRuns runs is refused by run, as every run is resolved.
  CHECK_THAT(errorOf(dir, "[[axis]]\nkey = \"controller\"\nvalues = [\"iabc\", \"ctc\"]\n"
                          "[[axis]]\nkey = \"controller.lambda\"\nvalues = [0.5]\n"),
             Catch::Contains("bad.toml: run 1 (controller=\"ctc\", controller.lambda=0.5)"));
}
