// Figures fit for a paper (issue 11): the style table of experiments/report/figure_style.py (one
// colour and line style per controller, stable fallbacks for plugins), plot_reproduction.py on a
// small synthetic run (PNG at 300 dpi by default beside PDF and SVG, all listed in figures.json;
// impact spikes clipped), `biped sweep plot` (one line per controller by default, PNG/PDF/SVG,
// one-line errors naming the option, file and line), and the walk picture's axes, scale and legend.
#include "experiments/report/reproduction_report.hpp"
#include "experiments/report/svg_canvas.hpp"
#include "biped/support/text_file.hpp"
#include "sweep_test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

using namespace biped;
using biped::test::ScratchDir;
namespace fs = std::filesystem;

namespace {

const std::string kReport = std::string(BIPED_SOURCE_DIR) + "/experiments/report";

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs a shell command with stdout and stderr into `log`; returns the exit status.
int run(const std::string& command, const std::string& log) {
  const int status = std::system((command + " > " + quoted(log) + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) { return readTextFile(path).value_or(""); }

// Pixels per metre of a PNG's pHYs chunk (x), 0 when it has none.
long pngPixelsPerMetre(const std::string& path) {
  const std::string b = slurp(path);
  REQUIRE(b.substr(0, 8) == "\x89PNG\r\n\x1a\n");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned long>(static_cast<unsigned char>(b[at])) << 24) |
           (static_cast<unsigned long>(static_cast<unsigned char>(b[at + 1])) << 16) |
           (static_cast<unsigned long>(static_cast<unsigned char>(b[at + 2])) << 8) |
           static_cast<unsigned long>(static_cast<unsigned char>(b[at + 3]));
  };
  for (std::size_t at = 8; at + 8 <= b.size();) {
    const unsigned long length = be32(at);
    const std::string type = b.substr(at + 4, 4);
    if (type == "pHYs" && b[at + 8 + 8] == 1) return static_cast<long>(be32(at + 8));
    if (type == "IDAT") break;
    at += 12 + length;
  }
  return 0;
}

int lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

// Two synthetic runs of a three-joint robot (q0 the passive toe), 400 samples over 0.4 s: smooth
// signals, a touchdown at 0.2 s and an impact spike of 4e4 N m in tau1 there.
const char* kSyntheticRuns = R"PY(
import math, sys
out = sys.argv[1]
for name, scale in (("iabc", 1.0), ("my_plugin", 1.5)):
    cols = ["time", "stance", "step", "pivot_x"]
    for j in range(3):
        cols += [f"{c}{j}" for c in ("q", "q_d", "error", "qdot", "tau", "Gamma", "Gamma_hat", "W_norm")]
    cols += ["contact_fx_N", "contact_fy_N"]
    with open(f"{out}/{name}.csv", "w") as f:
        f.write(",".join(cols) + "\n")
        for k in range(400):
            t = k * 1e-3
            step = 0 if t < 0.2 else 1
            row = [f"{t}", "right" if step == 0 else "left", f"{step}", "0"]
            for j in range(3):
                qd = 0.3 * math.sin(2 * math.pi * t + j)
                e = scale * 1e-3 * math.sin(20 * t + j)
                tau = 0.0 if j == 0 else 50 * math.cos(6 * t + j) + (4e4 if j == 1 and 200 <= k < 203 else 0)
                row += [f"{qd + e}", f"{qd}", f"{e}", "0.1", f"{tau}", f"{math.sin(5 * t)}", "0.01", "1.5"]
            row += [f"{30 * math.sin(3 * t)}", f"{300 + 20 * math.cos(4 * t)}"]
            f.write(",".join(row) + "\n")
)PY";

}  // namespace

TEST_CASE("figures: the style table gives every controller its own colour and line style, plugins stable ones") {
  const ScratchDir dir("figures_style");
  const std::string script =
      "import sys, json; sys.path.insert(0, sys.argv[1]); import figure_style as fs\n"
      "names = ['iabc', 'ctc', 'ctc_matched', 'backstepping', 'my_plugin', 'other_plugin', 'third']\n"
      "a = fs.styles_for(names); b = fs.styles_for(list(reversed(names)))\n"
      "print(json.dumps({'a': {n: [a[n]['color'], str(a[n]['linestyle'])] for n in names},\n"
      "                  'b': {n: [b[n]['color'], str(b[n]['linestyle'])] for n in names},\n"
      "                  'alone': [fs.controller_style('my_plugin')['color'], str(fs.controller_style('my_plugin')['linestyle'])]}))\n";
  const std::string py = dir.write("style.py", script);
  REQUIRE(run("/usr/bin/python3 " + quoted(py) + " " + quoted(kReport), dir / "style.out") == 0);
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / "style.out"));
  std::set<std::string> colours, dashes, pairs;
  for (const auto& [name, style] : s["a"].items()) {
    INFO(name);
    pairs.insert(style.dump());
    colours.insert(style[0].get<std::string>());
    CHECK(style == s["b"][name]);  // the order of the names does not matter
  }
  CHECK(pairs.size() == s["a"].size());  // distinct (colour, line style) per name
  // The four known controllers differ in colour and in line style, each on its own.
  for (const char* n : {"iabc", "ctc", "ctc_matched", "backstepping"}) dashes.insert(s["a"][n][1].get<std::string>());
  CHECK(dashes.size() == 4);
  CHECK(s["a"]["iabc"][1] == "-");
  CHECK(s["a"]["my_plugin"] == s["alone"]);  // a plugin's fallback is a function of its name
}

TEST_CASE("figures: plot_reproduction.py writes PNG at 300 dpi, PDF and SVG, lists them and clips impact spikes") {
  const ScratchDir dir("figures_plot");
  REQUIRE(run("/usr/bin/python3 " + quoted(dir.write("runs.py", kSyntheticRuns)) + " " + quoted(dir / ""), dir / "gen.log") ==
          0);
  const std::string out = dir / "figures";
  const int status = run("/usr/bin/python3 " + quoted(kReport + "/plot_reproduction.py") + " --out " + quoted(out) +
                             " --run iabc=" + quoted(dir / "iabc.csv") + " --run my_plugin=" + quoted(dir / "my_plugin.csv") +
                             "",
                         dir / "plot.log");
  INFO(slurp(dir / "plot.log"));
  REQUIRE(status == 0);
  const nlohmann::json figures = nlohmann::json::parse(slurp(out + "/figures.json"));
  std::set<std::string> files;
  for (const auto& f : figures) {
    const std::string png = f["file"].get<std::string>();
    INFO(png);
    files.insert(png);
    CHECK(fs::path(png).extension() == ".png");
    const std::string stem = png.substr(0, png.size() - 4);
    CHECK(f["pdf"] == stem + ".pdf");
    CHECK(f["svg"] == stem + ".svg");
    CHECK(std::labs(pngPixelsPerMetre(out + "/" + png) - 11811) <= 1);  // 300 dpi = 11811 px/m
    CHECK(slurp(out + "/" + stem + ".pdf").substr(0, 5) == "%PDF-");
    CHECK(slurp(out + "/" + stem + ".svg").find("<svg") != std::string::npos);
  }
  for (const char* f : {"fig5_joints_q1-q1.png", "fig6_joints_q2-q2.png", "fig9_torques.png", "stance_toe.png",
                        "contact_force.png"})
    CHECK(files.count(f) == 1);
  CHECK(files.size() == 5);

  // The clipping rule: a 4e4 spike over three samples of 400 is cut off, a smooth signal is not.
  const std::string check =
      "import sys, numpy as np; sys.path.insert(0, sys.argv[1]); import figure_style as fs\n"
      "import matplotlib.pyplot as plt\n"
      "t = np.linspace(0, 1, 400); v = 50 * np.cos(6 * t); s = v.copy(); s[200:203] = 4e4\n"
      "print(fs.robust_limits([v]) is None)\n"
      "lo, hi = fs.robust_limits([s]); print(hi < 200 and lo > -200)\n"
      "fig, ax = plt.subplots(); ax.plot(t, s)\n"
      "print(fs.clip_spikes(ax, [('iabc', t, s, 'k')], 'N m'), ax.get_ylim()[1] < 200)\n"
      "print([x.get_text() for x in ax.texts])\n";
  REQUIRE(run("/usr/bin/python3 " + quoted(dir.write("clip.py", check)) + " " + quoted(kReport), dir / "clip.out") == 0);
  const std::string clip = slurp(dir / "clip.out");
  CHECK_THAT(clip, Catch::StartsWith("True\nTrue\nTrue True\n"));
  CHECK_THAT(clip, Catch::Contains("4e+04 N m at $t$ = 0.501 s (iabc)"));
}

TEST_CASE("figures: biped sweep plot draws one line per controller by default and refuses problems in one line") {
  const ScratchDir dir("figures_sweep_plot");
  // A case axis that sets the controller (as experiments/sweeps/gains.toml): the axis is the gain
  // scale only, yet the rows hold three controllers.
  std::ostringstream rows;
  int index = 0;
  for (const char* c : {"iabc", "ctc", "backstepping"})
    for (double s : {0.5, 1.0, 2.0}) {
      nlohmann::json row = {{"id", "0000" + std::to_string(index)}, {"index", index},
                            {"parameters", {{"gain_scale", s}, {"controller", c}}}, {"status", "ok"}, {"error", ""},
                            {"metrics", {{"worst_rms_error", 1e-3 / s / s * (c[0] == 'c' ? 10 : 1)}}}, {"wall_time", 0.1}};
      rows << row.dump() << "\n";
      ++index;
    }
  const std::string sweep = dir / "sweep";
  fs::create_directories(sweep);
  std::ofstream(sweep + "/results.jsonl") << rows.str();
  std::ofstream(sweep + "/sweep.json") << R"({"axes": [{"name": "gain_scale", "keys": ["controller"], "size": 3}]})";
  const std::string biped = BIPED_EXECUTABLE;

  REQUIRE(run(quoted(biped) + " sweep plot " + quoted(sweep) + " --log-x", dir / "ok.log") == 0);
  const std::string ok = slurp(dir / "ok.log");
  INFO(ok);
  CHECK_THAT(ok, Catch::Contains("3 lines (iabc; ctc; backstepping) of worst_rms_error against gain_scale"));
  for (const char* ext : {".png", ".pdf", ".svg"}) CHECK(fs::file_size(sweep + "/worst_rms_error_vs_gain_scale" + ext) > 1000);
  CHECK(std::labs(pngPixelsPerMetre(sweep + "/worst_rms_error_vs_gain_scale.png") - 11811) <= 1);
  // The fixture's iabc and backstepping rows have the same values (the scale only distinguishes the CTC rows).
  CHECK_THAT(ok, Catch::Contains("(the same values at every point: iabc = backstepping)"));

  // Series with the same values at every point (steps walked: all 50) are named as such.
  std::ostringstream same_rows;
  index = 0;
  for (const char* c : {"iabc", "ctc", "backstepping"})
    for (double s : {0.5, 1.0, 2.0}) {
      nlohmann::json row = {{"id", "0000" + std::to_string(index)}, {"index", index},
                            {"parameters", {{"gain_scale", s}, {"controller", c}}}, {"status", "ok"}, {"error", ""},
                            {"metrics", {{"worst_rms_error", c[0] == 'i' ? 2e-3 : 1e-3}}}, {"wall_time", 0.1}};
      same_rows << row.dump() << "\n";
      ++index;
    }
  std::ofstream(sweep + "/results.jsonl") << same_rows.str();
  REQUIRE(run(quoted(biped) + " sweep plot " + quoted(sweep), dir / "same.log") == 0);
  CHECK_THAT(slurp(dir / "same.log"), Catch::Contains("(the same values at every point: ctc = backstepping)"));

  auto refused = [&](const std::vector<std::string>& options, const std::string& input, const std::string& expected) {
    std::string command = quoted(biped) + " sweep plot " + quoted(input);
    for (const auto& o : options) command += " " + quoted(o);
    const int status = run(command, dir / "err.log");
    const std::string log = slurp(dir / "err.log");
    INFO(command << "\n" << log);
    CHECK(status != 0);
    CHECK(lines(log) == 1);
    CHECK_THAT(log, Catch::StartsWith("sweep plot: ") && Catch::Contains(expected));
    CHECK(log.find("Traceback") == std::string::npos);
  };
  refused({"--x", "controller"}, sweep, "--x 'controller' is not numeric");
  // --series with a further axis varying would join two rows at one x into a zigzag.
  std::ostringstream filtered_rows;
  index = 0;
  for (const char* filter : {"none", "contact"})
    for (double s : {0.5, 1.0}) {
      nlohmann::json row = {{"id", "0000" + std::to_string(index)}, {"index", index},
                            {"parameters", {{"gain_scale", s}, {"controller", "iabc"}, {"torque_filter", filter}}},
                            {"status", "ok"}, {"error", ""}, {"metrics", {{"worst_rms_error", 1e-3 * s}}}, {"wall_time", 0.1}};
      filtered_rows << row.dump() << "\n";
      ++index;
    }
  const std::string filtered = dir.write("filtered.jsonl", filtered_rows.str());
  refused({"--series", "controller"}, filtered, "--series 'controller' leaves torque_filter varying too");
  // A write that fails (a file-size limit of 4 kB, as a full disk): a one-line refusal, no
  // "wrote", the previous figures whole and no temporary file left (issue 23: figures are
  // written atomically, experiments/report/atomic_output.py).
  const std::string png = sweep + "/worst_rms_error_vs_gain_scale.png";
  const std::string png_before = slurp(png);
  REQUIRE(png_before.size() > 4096);
  const int limited = run("trap '' XFSZ; ulimit -f 8; " + quoted(biped) + " sweep plot " + quoted(sweep), dir / "full.log");
  const std::string full = slurp(dir / "full.log");
  INFO(full);
  CHECK(limited != 0);
  CHECK_THAT(full, Catch::StartsWith("sweep plot: cannot write ") && !Catch::Contains("wrote"));
  CHECK(slurp(png) == png_before);
  for (const auto& entry : fs::directory_iterator(sweep))
    CHECK(entry.path().filename().string().find(".tmp") == std::string::npos);
  refused({"--out", dir / "no/such/dir/plot.png"}, sweep, "--out '" + dir / "no/such/dir/plot.png" + "'");
  refused({"--out", dir / "plot.jpg"}, sweep, "--out '" + dir / "plot.jpg" + "'");
  refused({"--metric", "rms_error"}, sweep, "rows have no metric 'rms_error'");
  std::string broken = rows.str();
  broken.insert(broken.find('\n') + 1, "{\"id\": \"00001\", \"parameters\": {\n");
  const std::string bad = dir.write("bad.jsonl", broken);
  refused({}, bad, bad + ":2: not a JSON row");
}

TEST_CASE("figures: the walk picture has axes in metres, a scale bar and a legend") {
  const RobotDescription robot = loadRobotDescription(std::string(BIPED_SOURCE_DIR) + "/biped/robots/nine_link.toml");
  SimulationResult result;
  VectorN q(9);
  q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  for (int k = 0; k <= 8; ++k) {  // 0.08 s: a figure every 10 ms
    SampleRecord s;
    s.t = 0.01 * k;
    s.q = q;
    s.q_d = q;
    s.q(3) = 0.01 * k;
    result.records.push_back(s);
  }
  const ScratchDir dir("figures_walk");
  writeWalkSvg(result, robot, "test <walk> & title", dir / "walk.svg");
  const std::string svg = slurp(dir / "walk.svg");
  CHECK(svg.find(">x (m)</text>") != std::string::npos);
  CHECK(svg.find(">y (m)</text>") != std::string::npos);
  CHECK(svg.find(">0.1 m</text>") != std::string::npos);  // the scale bar
  for (const char* label : {"right leg (thick: stance)", "left leg (thin: swing)", "planned posture at the end",
                            "hip path, actual", "swing-toe path, actual", "planned paths", "ground (y = 0)"})
    CHECK(svg.find(label) != std::string::npos);
  CHECK(svg.find("test &lt;walk&gt; &amp; title; a figure every 10 ms") != std::string::npos);
  // Tick labels along both axes: 0 and 0.5 m at least.
  const std::regex tick(R"(text-anchor='(middle|end)'>(0|0\.5|1)</text>)");
  CHECK(std::distance(std::sregex_iterator(svg.begin(), svg.end(), tick), std::sregex_iterator()) >= 4);
}

TEST_CASE("figures: gait_frontier.py designs each point, tabulates it as its gait file says, resumes, refuses bad options") {
  // RABBIT, one step length at two speeds (warm-up-free cold starts of about a second each).
  ScratchDir dir("gait_frontier");
  const std::string out = dir / "frontier";
  const std::string design = dir / "base.design.toml";
  std::ofstream(design) << "[design]\ndegree = 5\ngrid_intervals = 24\n";
  const std::string command = "/usr/bin/python3 " + quoted(kReport + "/gait_frontier.py") + " --biped " +
                              quoted(BIPED_EXECUTABLE) + " --robot rabbit --config " + quoted(design) + " --out " +
                              quoted(out) + " --step-lengths 0.5 --speeds 0.6,0.7 --jobs 2";
  const std::string log = dir / "log.txt";
  REQUIRE(run(command, log) == 0);
  INFO(slurp(log));
  CHECK(slurp(log).find("2 points, 0 done before, 2 to design") != std::string::npos);
  CHECK(fs::file_size(out + "/frontier.png") > 1000);
  const std::string csv = slurp(out + "/frontier.csv");
  REQUIRE(lines(csv) == 3);
  std::stringstream in(csv);
  std::string header, row;
  std::getline(in, header);
  CHECK(header.rfind("step_length,speed,feasible,verified,peak_torque,peak_joint,cost_of_transport", 0) == 0);
  int rows = 0;
  while (std::getline(in, row)) {
    ++rows;
    std::vector<std::string> cell;
    std::stringstream fields(row);
    for (std::string c; std::getline(fields, c, ',');) cell.push_back(c);
    REQUIRE(cell.size() >= 7);
    CHECK(cell[0] == "0.5");
    CHECK(cell[2] == "True");
    CHECK(cell[3] == "True");
    // The table's peak is the largest of the gait file's [orbit] peak_torque, and the request
    // the point's: the peak-torque objective, without the robot's torque limits.
    char name[32];
    std::snprintf(name, sizeof name, "L0.5_v%g", std::stod(cell[1]));
    const std::string gait = slurp(out + "/gaits/" + name + ".toml");
    CHECK(gait.find("objective = \"peak-torque\"") != std::string::npos);
    CHECK(gait.find("robot_torque_limits = false") != std::string::npos);
    CHECK(gait.find("speed = " + cell[1] + "\n") != std::string::npos);
    std::smatch m;
    REQUIRE(std::regex_search(gait, m, std::regex("\npeak_torque = \\[([^\\]]*)\\]")));
    double peak = 0.0;
    std::stringstream values(m[1].str());
    for (std::string v; std::getline(values, v, ',');) peak = std::max(peak, std::stod(v));
    CHECK(std::stod(cell[4]) == Approx(peak).epsilon(1e-12));
    CHECK(peak < 28.4);  // below the torque-squared gait's 28.4 N m at 0.7 m/s
  }
  CHECK(rows == 2);
  // Run again: nothing left to design, the same table.
  REQUIRE(run(command + " --no-figure", log) == 0);
  CHECK(slurp(log).find("2 points, 2 done before, 0 to design") != std::string::npos);
  CHECK(slurp(out + "/frontier.csv") == csv);
  // Bad options are refused by name before any design.
  CHECK(run(command + " --speeds 0.6,fast", log) == 2);
  CHECK(slurp(log).find("--speeds '0.6,fast' is not a comma-separated list of numbers") != std::string::npos);
  CHECK(run(command + " --max-refinements 9", log) == 2);
  CHECK(slurp(log).find("--max-refinements 9: valid 0..4") != std::string::npos);
}
