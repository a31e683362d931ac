// `biped reproduce` on a short run: the report's tables equal the runs' summary.json, every
// figure it references exists as a non-empty PNG (or SVG), the resolved configuration is echoed,
// and bad options fail with clear errors before anything runs.
#include "experiments/cli/cli_reproduce.hpp"
#include "biped/support/text_file.hpp"
#include "experiments/report/reproduction_report.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

using namespace biped;
namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& p) { return readTextFile(p.string()).value_or(""); }

// Runs `biped reproduce ARGS` in process; returns the error message, empty on success.
std::string reproduce(std::vector<std::string> args) {
  CLI::App app;
  addReproduceCommand(app);
  args.insert(args.begin(), {"biped", "reproduce"});
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("biped_test_reproduce_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row);
  std::string cell;
  std::getline(in, cell, '|');  // before the first bar
  while (std::getline(in, cell, '|')) {
    const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

// The table rows that start with `controller | first`.
std::vector<std::vector<std::string>> rows(const std::string& report, const std::string& controller, const std::string& first) {
  std::vector<std::vector<std::string>> out;
  std::stringstream in(report);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| ", 0) != 0) continue;
    const auto c = cells(line);
    if (c.size() >= 2 && c[0] == controller && c[1] == first) out.push_back(c);
  }
  return out;
}

double number(const std::string& cell) { return std::stod(cell); }

}  // namespace

TEST_CASE("reproduce: a short run gives a report whose tables are the runs' summaries") {
  const fs::path out = scratch("short");
  REQUIRE(reproduce({"--out", out.string(), "--set", "duration=0.05", "--dpi", "40"}) == "");
  const std::string report = readFile(out / "report.md");
  REQUIRE_FALSE(report.empty());

  for (const std::string controller : {"iabc", "ctc", "backstepping", "ctc_matched"}) {
    INFO(controller);
    REQUIRE(fs::file_size(out / controller / "timeseries.csv") > 0);
    const nlohmann::json summary = nlohmann::json::parse(readFile(out / controller / "summary.json"));
    CHECK(summary["end_time"].get<double>() == Approx(0.05).margin(3e-4));
    for (int j = 1; j <= 8; ++j) {
      INFO("q" << j);
      const auto r = rows(report, controller, "q" + std::to_string(j));
      REQUIRE(r.size() == 1);
      REQUIRE(r[0].size() == 7);
      // Four significant digits in the table.
      auto same = [](const std::string& cell, double expected) { CHECK(number(cell) == Approx(expected).epsilon(6e-4)); };
      same(r[0][2], summary["rms_error"][j - 1].get<double>());
      same(r[0][3], summary["max_abs_error"][j - 1].get<double>());
      same(r[0][4], summary["peak_abs_torque"][j].get<double>());
      same(r[0][5], summary["rms_gamma"][j - 1].get<double>());
      if (controller == "iabc")
        same(r[0][6], summary["rms_gamma_minus_gamma_hat"][j - 1].get<double>() / summary["rms_gamma"][j - 1].get<double>());
      else
        CHECK(r[0][6] == "-");
    }
    const auto run = rows(report, controller, summary["status"].get<std::string>());
    REQUIRE(run.size() == 1);
    CHECK(number(run[0][2]) == summary["steps_completed"].get<int>());
    CHECK(number(run[0][3]) == summary["touchdowns"].size());
    CHECK(number(run[0][8]) == Approx(summary["stance_toe_angle"]["rms_actual_minus_planned"].get<double>()).epsilon(6e-4));

    // The configuration echo is the resolved configuration of summary.json.
    const std::string marker = "`" + controller + "`:\n\n```json\n";
    const auto at = report.find(marker);
    REQUIRE(at != std::string::npos);
    const auto begin = at + marker.size();
    const auto end = report.find("\n```", begin);
    CHECK(nlohmann::json::parse(report.substr(begin, end - begin)) == summary["configuration"]);
  }
  CHECK(report.find("duration `0.05` s") != std::string::npos);
  // The matched-gains comparison: the K1, K2 it was built from and each run's error relative to it.
  CHECK(report.find("- Gains against method: `ctc_matched` is CTC with Kp = K1 K2 + 1, Kd = K1 + K2 from K1 = "
                    "`700,300,300,500,900,900,900,900`, K2 = `200,100,100,100,100,100,200,200`") != std::string::npos);
  CHECK(report.find("Worst-joint RMS error relative to `ctc_matched`") != std::string::npos);
  CHECK(report.find("mass policy `clamp`, floor `0.01` kg") != std::string::npos);
  CHECK(report.find("build/bin/biped reproduce --out " + out.string() + " --set duration=0.05 --controllers iabc,ctc,backstepping,ctc_matched\n") !=
        std::string::npos);

  // Every referenced figure exists and is a non-empty PNG or SVG; the paper's five are there.
  const std::regex image(R"(\]\((?:\./)?(figures/[^)]+)\))");
  std::map<std::string, int> linked;  // by extension
  for (auto it = std::sregex_iterator(report.begin(), report.end(), image); it != std::sregex_iterator(); ++it) {
    const fs::path file = out / (*it)[1].str();
    INFO(file);
    REQUIRE(fs::exists(file));
    const std::string bytes = readFile(file);
    REQUIRE(bytes.size() > 1000);
    const std::string extension = file.extension().string();
    ++linked[extension];
    if (extension == ".png") CHECK(bytes.substr(0, 8) == "\x89PNG\r\n\x1a\n");
    if (extension == ".pdf") CHECK(bytes.substr(0, 5) == "%PDF-");
    if (extension == ".svg" || extension == ".html") CHECK(bytes.find("<svg") != std::string::npos);
  }
  const int pngs = linked[".png"];
  for (const char* f : {"fig5_joints_q1-q4.png", "fig6_joints_q5-q8.png", "fig7_srwnn_q1-q4_iabc.png",
                        "fig8_srwnn_q5-q8_iabc.png", "fig9_torques.png", "stance_toe.png", "contact_force.png"})
    CHECK(report.find(std::string("](figures/") + f + ")") != std::string::npos);
  CHECK(pngs == 7);  // Figs. 7-8 only for the controller with SRWNNs
  CHECK(linked[".html"] == 4);  // one animated walk per controller
  for (const char* f : {"walk_iabc.svg", "walk_ctc.svg", "walk_backstepping.svg", "walk_ctc_matched.svg"})  // its stick figures
    CHECK(report.find(std::string("](figures/") + f + ")") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("reproduce: a walk with touchdowns lists each in the touchdown table, the toe moment and tau0's figure") {
  // walking.toml (actuated stance toe) on the closed-form plant, two steps: two touchdowns, one exchange.
  const fs::path out = scratch("walk");
  REQUIRE(reproduce({"--out", out.string(), "--config", std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/walking.toml",
                     "--controllers", "ctc", "--set", "plant=closed-form", "--set", "gait.steps=2", "--dpi", "40"}) == "");
  const std::string report = readFile(out / "report.md");
  const nlohmann::json summary = nlohmann::json::parse(readFile(out / "ctc" / "summary.json"));
  const auto& touchdowns = summary["touchdowns"];
  REQUIRE(touchdowns.size() == 2);
  for (const auto& td : touchdowns) {
    const auto r = rows(report, "ctc", std::to_string(td["step"].get<int>()));
    REQUIRE(r.size() == 1);
    REQUIRE(r[0].size() == 10);
    auto same = [](const std::string& cell, double expected) { CHECK(number(cell) == Approx(expected).epsilon(6e-4)); };
    same(r[0][2], td["t"].get<double>());
    same(r[0][3], td["planned_t"].get<double>());
    same(r[0][4], td["t"].get<double>() - td["planned_t"].get<double>());
    same(r[0][5], td["x"].get<double>());
    same(r[0][6], td["planned_x"].get<double>());
    same(r[0][7], td["x"].get<double>() - td["planned_x"].get<double>());
    same(r[0][8], td["old_contact_velocity_y"].get<double>());
    CHECK(r[0][9] == (td["impulse_in_friction_cone"].get<bool>() ? "yes" : "no"));
  }
  // The stance contact's row: walking.toml records its violations (contact_limits = "record").
  const auto& contact = summary["contact"];
  char min_force[32];
  std::snprintf(min_force, sizeof min_force, "%.3e", contact["min_normal_force"].get<double>());
  const auto contact_row = rows(report, "ctc", min_force);
  REQUIRE(contact_row.size() == 1);
  REQUIRE(contact_row[0].size() == 8);
  CHECK(number(contact_row[0][3]) == Approx(contact["peak_friction_ratio"].get<double>()).epsilon(6e-4));
  CHECK(number(contact_row[0][5]) == contact["violating_samples"].get<long>());
  CHECK(number(contact_row[0][6]) == contact["violating_touchdowns"].get<int>());
  CHECK(summary["configuration"]["contact_limits"] == "record");
  CHECK(report.find("contact limits `record`") != std::string::npos);
  const auto run = rows(report, "ctc", summary["status"].get<std::string>());
  REQUIRE(run.size() == 1);
  CHECK(summary["peak_abs_torque"][0].get<double>() > 0);  // the toe is actuated
  CHECK(number(run[0][12]) == Approx(summary["peak_abs_torque"][0].get<double>()).epsilon(6e-4));
  CHECK(report.find("stance toe `actuated`") != std::string::npos);
  const nlohmann::json figures = nlohmann::json::parse(readFile(out / "figures" / "figures.json"));
  bool toe_caption = false;
  for (const auto& f : figures)
    if (f["file"] == "fig9_torques.png") toe_caption = f["caption"].get<std::string>().find("tau0") != std::string::npos;
  CHECK(toe_caption);
  const std::string svg = readFile(out / "figures" / "walk_ctc.svg");
  CHECK(svg.find("a figure every " + std::to_string(std::lround(1e3 * walkFigureInterval(summary["end_time"].get<double>(), 10))) +
                 " ms") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("reproduce: the walk picture's interval is the smallest round one with at most the figures asked for") {
  CHECK(walkFigureInterval(0.9, 10) == Approx(0.1));  // 9 intervals: 10 figures
  CHECK(walkFigureInterval(1.0, 10) == Approx(0.2));  // 0.1 would give 11
  CHECK(walkFigureInterval(4.72, 10) == Approx(0.5));
  CHECK(walkFigureInterval(0.05, 10) == Approx(0.01));
  CHECK_THROWS_AS(walkFigureInterval(1.0, 1), std::invalid_argument);
}

TEST_CASE("reproduce: --controllers and --set controller.K select runs and parameters") {
  const fs::path out = scratch("subset");
  REQUIRE(reproduce({"--out", out.string(), "--controllers", "ctc,iabc", "--set", "duration=0.02", "--set",
                     "controller.lambda=0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5", "--dpi", "40"}) == "");
  const nlohmann::json iabc = nlohmann::json::parse(readFile(out / "iabc" / "summary.json"));
  const nlohmann::json ctc = nlohmann::json::parse(readFile(out / "ctc" / "summary.json"));
  CHECK(iabc["configuration"]["controller"]["parameters"]["lambda"] == "0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5");
  CHECK_FALSE(ctc["configuration"]["controller"]["parameters"].contains("lambda"));
  CHECK_FALSE(fs::exists(out / "backstepping"));
  const std::string report = readFile(out / "report.md");
  CHECK(rows(report, "ctc", "q1").size() == 1);
  CHECK(rows(report, "backstepping", "q1").empty());
  fs::remove_all(out);
}

TEST_CASE("reproduce: bad options fail clearly before any run") {
  const fs::path out = scratch("bad");
  auto fails = [&](std::vector<std::string> args, const std::string& expected) {
    args.insert(args.begin(), {"--out", out.string()});
    const std::string error = reproduce(args);
    INFO(error);
    CHECK(error.find(expected) != std::string::npos);
    CHECK_FALSE(fs::exists(out / "report.md"));
  };
  fails({"--controllers", "iabc,nope"}, "unknown controller 'nope'; valid: ctc, iabc, backstepping, ctc_matched");
  fails({"--controllers", "iabc,iabc"}, "names 'iabc' twice");
  fails({"--set", "controller.nope=1"}, "no selected controller has parameter 'nope'");
  fails({"--set", "controller=ctc"}, "choose the controllers with --controllers");
  fails({"--set", "alpah=1"}, "unknown scenario key 'alpah'");
  fails({"--python", "/nonexistent/python3"}, "install the Debian package python3");
  fails({"--python", "/bin/false"}, "install the Debian packages python3-matplotlib and python3-numpy");
  fails({"--frobnicate"}, "frobnicate");
  CHECK(reproduce({}).find("--out is required") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "iabc"));
  fs::remove_all(out);
}

TEST_CASE("reproduce: RABBIT's hold gives a table row per actuated joint and figures of its four joints") {
  // Robots as data: the same command for a five-link robot (experiments/scenarios/rabbit_hold.toml).
  const fs::path out = scratch("rabbit");
  REQUIRE(reproduce({"--config", std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/rabbit_hold.toml", "--out",
                     out.string(), "--set", "gait.duration=0.05", "--set", "plant=closed-form", "--dpi", "40"}) == "");
  const std::string report = readFile(out / "report.md");
  CHECK(report.find("robot `rabbit`") != std::string::npos);
  CHECK(report.find("Table 1") == std::string::npos);
  for (const std::string controller : {"iabc", "ctc", "backstepping"}) {
    INFO(controller);
    const nlohmann::json summary = nlohmann::json::parse(readFile(out / controller / "summary.json"));
    REQUIRE(summary["rms_error"].size() == 4);
    CHECK(summary["status"] == "ok");
    for (int j = 1; j <= 4; ++j) CHECK(rows(report, controller, "q" + std::to_string(j)).size() == 1);
    CHECK(rows(report, controller, "q5").empty());
  }
  // The paper's two joint figures split the actuated joints in halves: q1..q2 and q3..q4.
  for (const char* figure : {"fig5_joints_q1-q2.png", "fig6_joints_q3-q4.png", "fig7_srwnn_q1-q2_iabc.png",
                             "fig8_srwnn_q3-q4_iabc.png", "fig9_torques.png"}) {
    INFO(figure);
    CHECK(fs::file_size(out / "figures" / figure) > 0);
  }
  fs::remove_all(out);
}

TEST_CASE("reproduce: a walk within torque limits reports each joint's peak against its limit and the cost of transport") {
  // The nine-link passive-toe walk, two steps, CTC: the robot file's torque limits, the runs'
  // peaks and shares of them, and the cost of transport from summary.json's positive work.
  const fs::path out = scratch("limits");
  REQUIRE(reproduce({"--out", out.string(), "--config",
                     std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/nine_link_walk.toml", "--controllers", "ctc",
                     "--set", "gait.steps=2", "--set", "actuator_limits=stop", "--dpi", "40"}) == "");
  const std::string report = readFile(out / "report.md");
  const nlohmann::json summary = nlohmann::json::parse(readFile(out / "ctc" / "summary.json"));
  REQUIRE(summary["status"] == "ok");
  CHECK(report.find("## Limits and cost") != std::string::npos);
  const std::vector<std::string> names = {"stance_ball", "stance_ankle", "stance_knee", "stance_hip",
                                          "swing_hip",   "swing_knee",   "swing_ankle", "swing_ball"};
  for (int j = 1; j <= 8; ++j) {
    std::stringstream in(report);
    std::vector<std::string> row;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("| " + names[j - 1] + " (q" + std::to_string(j) + ") |", 0) == 0) row = cells(line);
    INFO(names[j - 1]);
    REQUIRE(row.size() == 3);
    const double limit = summary["actuators"]["torque_limit"][j].get<double>();
    const double peak = summary["peak_abs_torque"][j].get<double>();
    CHECK(number(row[1]) == limit);
    CHECK(number(row[2]) == Approx(peak).epsilon(6e-4));
    const std::string share = row[2].substr(row[2].find('(') + 1);
    CHECK(number(share) == Approx(100 * peak / limit).epsilon(6e-4));
    CHECK(peak <= limit);
  }
  double work = 0.0;
  for (const auto& w : summary["positive_work"]) work += w.get<double>();
  CHECK(work > 0);
  const double distance = summary["touchdowns"].back()["x"].get<double>();
  const double weight = (2 * (0.6 + 0.6 + 4.55 + 7.63) + 49) * 9.81;  // Table 1's nominal masses
  const auto cost = rows(report, "ctc", "2");
  REQUIRE(cost.size() == 1);
  REQUIRE(cost[0].size() == 8);
  CHECK(number(cost[0][2]) == Approx(distance).epsilon(6e-4));
  CHECK(number(cost[0][3]) == Approx(work).epsilon(6e-4));
  CHECK(number(cost[0][4]) == Approx(work / (weight * distance)).epsilon(6e-4));
  CHECK(number(cost[0][4]) < 0.5);
  const double ratio = summary["contact"]["peak_friction_ratio"].get<double>();
  CHECK(number(cost[0][6]) == Approx(0.6 - ratio).epsilon(6e-4));
  CHECK(number(cost[0][7]) == 0);
  fs::remove_all(out);
}
