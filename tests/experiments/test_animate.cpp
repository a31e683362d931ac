// The animated walk (issue 11, items 4 and 5): the frames' world positions are the kinematics'
// (the stance contact at the pivot, link lengths kept, the conventions' upright posture), the
// decimation keeps what it promises, the positions CSV and the HTML page are what the docs say,
// and `biped animate` / `biped simulate --animate` as a user runs them (a child process): pages,
// GIFs, and clear errors naming the path and the valid choices. The page in a real browser:
// tests/experiments/browser_animation_test.sh.
#include "experiments/report/animation_output.hpp"
#include "experiments/engine/run_outputs.hpp"
#include "experiments/report/walk_animation.hpp"
#include "biped/support/text_file.hpp"
#include "experiment_test_support.hpp"
#include "cli_test_support.hpp"
#include "sweep_test_support.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <sstream>
#include <vector>
#include <string>
#include <tuple>

using namespace biped;
using biped::test::ScratchDir;
using biped::test::Outcome;
using biped::test::runBiped;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// RABBIT walking two steps (a stance exchange) with CTC on the fast closed-form plant.
const ScenarioRun& rabbitWalk() {
  static const ScenarioRun run = [] {
    const RobotDescription robot = loadRobotDescription(rabbitRobotPath());
    ControllerRegistry controllers("controller");
    registerBuiltinControllers(controllers, robot);
    gaits::GaitRegistry gaits("gait");
    gaits::registerBuiltinGaits(gaits, robot);
    Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/rabbit_walk.toml");
    applyScenarioSetting(s, "controller", "ctc");
    applyScenarioSetting(s, "gait.steps", "2");
    applyScenarioSetting(s, "plant", "closed-form");
    return experiment_test::session().run(s);
  }();
  return run;
}

// A short single-support run of the paper's scenario through `biped simulate` into `dir`.
std::string simulatePaper(const ScratchDir& dir, const std::string& extra = "") {
  const std::string run = dir / "run";
  const Outcome o = runBiped("simulate --set mode=single-support --set duration=0.2 --set plant=closed-form --controller ctc --out " +
                             run + extra);
  INFO(o.output);
  REQUIRE(o.status == 0);
  return run;
}

}  // namespace

TEST_CASE("walk animation frames are the kinematics at the stance pivot, across stance exchanges") {
  const ScenarioRun& run = rabbitWalk();
  const SimulationResult& r = run.result;
  REQUIRE(r.status == RunStatus::Ok);
  REQUIRE(r.steps_completed == 2);
  const RobotDescription robot = loadRobotDescription(rabbitRobotPath());
  const ChainModel right = buildChainModel(robot, Stance::Right), left = buildChainModel(robot, Stance::Left);
  const WalkAnimation a = walkAnimation(r.records, robot, "rabbit", 0.0);  // every sample
  REQUIRE(a.frames.size() == r.records.size());
  CHECK(a.links == 5);
  CHECK(walkParts(a).size() == 5);
  bool exchanged = false;
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    const WalkFrame& f = a.frames[k];
    const SampleRecord& s = r.records[k];
    const ChainModel& chain = s.stance == Stance::Right ? right : left;
    CHECK(f.t == s.t);
    CHECK(f.step == s.step);
    CHECK(f.stance == s.stance);
    for (const auto& [p, q] : {std::pair<const Posture*, const VectorN*>{&f.actual, &s.q}, {&f.planned, &s.q_d}}) {
      // The stance contact (joint 0) is at the pivot, on the ground.
      CHECK((p->joint[0] - s.pivot_world).norm() < 1e-12);
      CHECK(std::abs(p->joint[0].y()) < 1e-12);
      for (int i = 0; i < p->n; ++i) {
        CHECK((p->end[i] - p->joint[i]).norm() == Approx(chain.length_m[i]).margin(1e-12));
        CHECK((p->joint[i] - pointPosition(chain, chain.joint(i), *q) - s.pivot_world).norm() < 1e-12);
      }
      CHECK((p->swing_contact - pointPosition(chain, chain.swing_contact, *q) - s.pivot_world).norm() < 1e-12);
    }
    for (const Posture* p : {&f.actual, &f.planned})
      for (int i = 0; i < p->n; ++i) {
        CHECK(p->joint[i].x() >= a.x_min - 1e-12);
        CHECK(p->end[i].y() <= a.y_max + 1e-12);
      }
    if (k > 0 && f.stance != a.frames[k - 1].stance) {
      // At the exchange the old swing contact becomes the pivot (it landed within a sample).
      exchanged = true;
      CHECK((f.pivot - a.frames[k - 1].actual.swing_contact).norm() < 0.01);
      CHECK(f.pivot.x() > a.frames[k - 1].pivot.x() + 0.3);  // RABBIT's steps are 0.5 m
    }
  }
  CHECK(exchanged);
}

TEST_CASE("walk animation of the upright posture puts the hip where docs/model.md's conventions do") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  SampleRecord s;
  s.q.resize(9);
  s.q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  s.q_d = s.q;
  s.pivot_world = Point2(0.5, 0.0);
  Timeseries one;
  one.push_back(s);
  const WalkAnimation a = walkAnimation(one, robot, "upright", 60.0);
  REQUIRE(a.frames.size() == 1);
  const Posture& p = a.frames[0].actual;
  CHECK(a.hip == 4);
  CHECK(p.joint[4].x() == Approx(0.5 - 0.0876).margin(1e-3));
  CHECK(p.joint[4].y() == Approx(1.0342).margin(1e-3));
  CHECK(p.joint[2].x() == Approx(0.5 - 0.0868).margin(1e-3));  // stance ankle
  CHECK(p.joint[2].y() == Approx(0.1012).margin(1e-3));
  CHECK((p.swing_contact - Point2(0.5, 0.0)).norm() < 1e-3);  // both toe tips at the pivot
}

TEST_CASE("animation samples: the first, the last, every step's first, at most max_fps per second") {
  const SimulationResult& r = rabbitWalk().result;
  const std::vector<std::size_t> kept = animationSamples(r.records, 20.0);
  REQUIRE(kept.size() >= 3);
  CHECK(kept.front() == 0);
  CHECK(kept.back() == r.records.size() - 1);
  int steps_started = 0;
  for (std::size_t k = 1; k < kept.size(); ++k) {
    const SampleRecord &a = r.records[kept[k - 1]], &b = r.records[kept[k]];
    const bool new_step = b.step != r.records[kept[k] - 1].step;
    steps_started += new_step;
    if (!new_step && kept[k] + 1 != r.records.size()) CHECK(b.t - a.t >= 0.05 - 1e-9);
  }
  int step_changes = 0;
  for (std::size_t i = 1; i < r.records.size(); ++i) step_changes += r.records[i].step != r.records[i - 1].step;
  CHECK(step_changes >= 1);
  CHECK(steps_started == step_changes);
  const double span = r.records.back().t - r.records.front().t;
  CHECK(kept.size() <= static_cast<std::size_t>(span * 20.0) + 2 + 2);
  CHECK(animationSamples(r.records, 0.0).size() == r.records.size());
}

TEST_CASE("walk positions CSV and page: documented columns, a row per frame, self-contained HTML") {
  const ScenarioRun& run = rabbitWalk();
  ScratchDir dir("animate_files");
  writeRunOutputs(run, dir / "run");
  const Timeseries read = readTimeseriesCsv(dir / "run/timeseries.csv");
  REQUIRE(read.size() == run.result.records.size());
  for (std::size_t k = 0; k < read.size(); k += 97) {
    CHECK(read[k].t == Approx(run.result.records[k].t).epsilon(1e-9));
    CHECK(read[k].stance == run.result.records[k].stance);
    CHECK(read[k].step == run.result.records[k].step);
    CHECK(read[k].pivot_world.x() == Approx(run.result.records[k].pivot_world.x()).margin(1e-9));
    for (int j = 0; j < 5; ++j) CHECK(read[k].q_d[j] == Approx(run.result.records[k].q_d[j]).margin(1e-8));
  }
  const RobotDescription robot = loadRobotDescription(rabbitRobotPath());
  const WalkAnimation a = walkAnimation(read, robot, "rabbit <walk> & co", 60.0);
  const std::string csv = walkPositionsCsv(a);
  std::istringstream in(csv);
  std::string header, row;
  std::getline(in, header);
  CHECK(header.rfind("time_s,step,stance,pivot_x_m,pivot_y_m,joint0_x_m,joint0_y_m,end0_x_m,end0_y_m,", 0) == 0);
  CHECK(contains(header, ",swing_contact_x_m,swing_contact_y_m,planned_joint0_x_m,"));
  const std::string last = ",planned_swing_contact_x_m,planned_swing_contact_y_m";
  CHECK(header.substr(header.size() - last.size()) == last);
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  CHECK(columns == 5 + 2 * (4 * 5 + 2));
  std::size_t rows = 0;
  while (std::getline(in, row)) {
    ++rows;
    CHECK(std::count(row.begin(), row.end(), ',') + 1 == columns);
  }
  CHECK(rows == a.frames.size());

  const std::string page = walkHtml(a);
  CHECK(contains(page, "<title>rabbit &lt;walk&gt; &amp; co</title>"));
  CHECK(contains(page, "\\u003cwalk>"));  // no "<" inside the data
  CHECK(contains(page, "data-status=\"loading\""));
  CHECK(contains(page, "dataset.status = \"ready\""));
  CHECK(contains(page, "id=\"play\""));
  CHECK(contains(page, "id=\"speed\""));
  CHECK(contains(page, "id=\"slider\""));
  // No network: nothing loaded from elsewhere, the only URL the SVG namespace.
  CHECK_FALSE(contains(page, " src="));
  CHECK_FALSE(contains(page, "<link"));
  std::string rest = page;
  for (std::size_t at; (at = rest.find("http://www.w3.org/2000/svg")) != std::string::npos;) rest.erase(at, 26);
  CHECK_FALSE(contains(rest, "http:"));
  CHECK_FALSE(contains(rest, "https:"));
}

TEST_CASE("biped animate writes the page and the positions of a run directory, simulate --animate the same page") {
  ScratchDir dir("animate_cli");
  const std::string run = simulatePaper(dir, " --animate " + (dir / "sim.html"));
  const Outcome o = runBiped("animate " + run + " --out " + (dir / "walk.html") + " --positions " + (dir / "positions.csv"));
  INFO(o.output);
  REQUIRE(o.status == 0);
  CHECK(contains(o.output, "wrote " + (dir / "walk.html")));
  const std::string page = readTextFile(dir / "walk.html").value_or("");
  CHECK(page == readTextFile(dir / "sim.html").value_or("x"));
  CHECK(contains(page, "ctc: gait steady"));
  CHECK(page.size() < 200000);
  const std::string csv = readTextFile(dir / "positions.csv").value_or("");
  // Every sample (no --fps): 0.2 s at 0.25 ms, plus the first.
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 801);
}

TEST_CASE("biped animate writes a GIF through matplotlib, and an MP4 only with ffmpeg") {
  ScratchDir dir("animate_gif");
  const std::string run = simulatePaper(dir);
  Outcome o = runBiped("animate " + run + " --out " + (dir / "walk.gif") + " --fps 10 --dpi 40");
  INFO(o.output);
  REQUIRE(o.status == 0);
  const std::string gif = readTextFile(dir / "walk.gif").value_or("");
  CHECK(gif.rfind("GIF89a", 0) == 0);
  // The logical screen's width, bytes 6-7 little-endian: --width, 512 px by default.
  const auto gifWidth = [](const std::string& g) {
    return g.size() < 8 ? -1 : static_cast<unsigned char>(g[6]) | (static_cast<unsigned char>(g[7]) << 8);
  };
  CHECK(gifWidth(gif) == 512);
  o = runBiped("animate " + run + " --out " + (dir / "small.gif") + " --fps 10 --dpi 40 --width 200");
  REQUIRE(o.status == 0);
  CHECK(gifWidth(readTextFile(dir / "small.gif").value_or("")) == 200);
  o = runBiped("animate " + run + " --out " + (dir / "small.gif") + " --width 10");
  CHECK(o.status != 0);
  CHECK(contains(o.output, "--width"));
  o = runBiped("animate " + run + " --out " + (dir / "walk.mp4") + " --fps 10 --dpi 40");
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) {
    CHECK(o.status != 0);
    CHECK(contains(o.output, "ffmpeg"));
    CHECK(contains(o.output, ".gif"));
  } else {
    INFO(o.output);
    CHECK(o.status == 0);
    CHECK(readTextFile(dir / "walk.mp4").value_or("(missing)").substr(4, 4) == "ftyp");  // an MP4 container
  }
  o = runBiped("animate " + run + " --out " + (dir / "walk.gif") + " --python /nonexistent/python3");
  CHECK(o.status != 0);
  CHECK(contains(o.output, "/nonexistent/python3"));
}

TEST_CASE("biped animate refuses a damaged time series by row and column: non-finite values, broken step numbers") {
  ScratchDir dir("animate_damaged");
  const std::string run = simulatePaper(dir);
  const std::string csv = readTextFile(run + "/timeseries.csv").value();
  const std::string header = csv.substr(0, csv.find('\n'));
  std::vector<std::string> names;
  std::stringstream header_cells(header);
  for (std::string name; std::getline(header_cells, name, ',');) names.push_back(name);
  const auto column = [&](const std::string& name) {
    const auto at = std::find(names.begin(), names.end(), name);
    REQUIRE(at != names.end());
    return static_cast<std::size_t>(at - names.begin());
  };
  // Row 3 (file line 4) damaged in one cell at a time.
  const auto damaged = [&](const std::string& name, const std::string& value) {
    std::vector<std::string> lines;
    std::stringstream in(csv);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::vector<std::string> cells;
    std::stringstream row(lines[3]);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    cells[column(name)] = value;
    std::string joined;
    for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    lines[3] = joined;
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    std::ofstream(run + "/timeseries.csv") << text;
  };
  for (const auto& [name, value, expected] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"q2", "nan", "'nan' is not a finite number"},
           {"time", "-inf", "'-inf' is not a finite number"},
           {"step", "1e300", "'1e300' is not a step number"},
           {"step", "0.5", "'0.5' is not a step number"}}) {
    INFO(name << " = " << value);
    damaged(name, value);
    const Outcome o = runBiped("animate " + run + " --out " + (dir / "walk.html"));
    CHECK(o.status != 0);
    CHECK(contains(o.output, run + "/timeseries.csv:4: column " + name + ": " + expected));
  }
}

TEST_CASE("biped animate refuses a bad RUN_DIR, a missing timeseries and an unknown extension, naming them") {
  ScratchDir dir("animate_errors");
  const std::string out = " --out " + (dir / "walk.html");
  Outcome o = runBiped("animate " + (dir / "missing") + out);
  CHECK(o.status != 0);
  CHECK(contains(o.output, dir / "missing"));
  CHECK(contains(o.output, "does not exist"));
  CHECK(contains(o.output, "biped simulate --out DIR"));
  o = runBiped("animate " + dir.write("file.txt", "x") + out);
  CHECK(o.status != 0);
  CHECK(contains(o.output, "is not a directory"));
  // A reproduce directory: no timeseries.csv of its own, its runs named.
  std::filesystem::create_directories(dir / "reproduce/iabc");
  dir.write("reproduce/iabc/timeseries.csv", "time\n");
  o = runBiped("animate " + (dir / "reproduce") + out);
  CHECK(o.status != 0);
  CHECK(contains(o.output, dir / "reproduce/timeseries.csv"));
  CHECK(contains(o.output, dir / "reproduce/iabc"));
  o = runBiped("animate " + (dir / "reproduce/iabc") + out);  // no summary.json: no robot
  CHECK(o.status != 0);
  CHECK(contains(o.output, "--robot"));
  o = runBiped("animate " + (dir / "reproduce/iabc") + out + " --robot " + defaultRobotPath());
  CHECK(o.status != 0);
  CHECK(contains(o.output, dir / "reproduce/iabc/timeseries.csv"));
  CHECK(contains(o.output, "'stance'"));

  const std::string run = simulatePaper(dir);
  o = runBiped("animate " + run + " --out " + (dir / "walk.xyz"));
  CHECK(o.status != 0);
  CHECK(contains(o.output, dir / "walk.xyz"));
  for (const char* valid : {".html", ".gif", ".mp4", "--positions FILE.csv"}) CHECK(contains(o.output, valid));
  o = runBiped("animate " + run + " --positions " + (dir / "p.txt"));
  CHECK(o.status != 0);
  CHECK(contains(o.output, dir / "p.txt"));
  CHECK(contains(o.output, ".csv"));
  o = runBiped("animate " + run);
  CHECK(o.status != 0);
  CHECK(contains(o.output, "--out FILE.html"));
  CHECK(contains(o.output, "--positions FILE.csv"));
  // simulate --animate checks the extension before the run.
  o = runBiped("simulate --set mode=single-support --set duration=0.01 --out " + (dir / "r2") + " --animate " + (dir / "w.svg"));
  CHECK(o.status != 0);
  CHECK(contains(o.output, dir / "w.svg"));
  CHECK(contains(o.output, ".html"));
  CHECK_FALSE(std::filesystem::exists(dir / "r2/timeseries.csv"));
  CHECK_THROWS_WITH(animationKind("a/b.png"), Catch::Contains("a/b.png") && Catch::Contains(".gif"));
}
