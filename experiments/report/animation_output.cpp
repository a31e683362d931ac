#include "experiments/report/animation_output.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/text_file.hpp"
#include "experiments/engine/run_outputs.hpp"
#include "experiments/report/shell_command.hpp"
#include "experiments/report/walk_animation.hpp"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace biped {

namespace {

namespace fs = std::filesystem;

std::string extensionOf(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string scriptPath() { return dataPath("experiments/report/animate_walk.py"); }

// The robot file named by a run's configuration: as given when absolute, else relative to the
// data folder, the current directory or the run directory, the first that exists.
std::string resolveRobot(const std::string& path, const fs::path& run_dir) {
  if (fs::path(path).is_absolute()) {
    if (!fs::exists(path)) throw std::runtime_error("animate: robot file " + path + " (from the run's summary.json) not found; name one with --robot");
    return path;
  }
  const std::vector<fs::path> candidates = {dataDirectory() / path, fs::path(path), run_dir / path};
  for (const auto& c : candidates)
    if (fs::exists(c)) return c.string();
  std::string tried;
  for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
  throw std::runtime_error("animate: robot file '" + path + "' (from the run's summary.json) not found (tried " + tried +
                           "); name one with --robot");
}

// A run directory's title for the animation: controller, gait, status and times from summary.json.
std::string runTitle(const nlohmann::json& summary, const fs::path& run_dir, const Timeseries& records) {
  std::ostringstream title;
  title.precision(4);
  const nlohmann::json config = summary.value("configuration", nlohmann::json::object());
  if (config.contains("controller") && config["controller"].is_object())
    title << config["controller"].value("name", std::string("?"));
  else
    title << fs::path(run_dir).filename().string();
  if (config.contains("gait") && config["gait"].is_object()) title << ": gait " << config["gait"].value("name", std::string("?"));
  if (summary.contains("status") && summary["status"].is_string()) title << ", status " << summary["status"].get<std::string>();
  title << ", t = " << records.front().t << " .. " << records.back().t << " s";
  return title.str();
}

}  // namespace

std::string animationKind(const std::string& path) {
  const std::string ext = extensionOf(path);
  if (ext == ".html" || ext == ".htm") return "html";
  if (ext == ".gif") return "gif";
  if (ext == ".mp4") return "mp4";
  throw std::invalid_argument("animation file " + path + ": unknown extension '" + ext +
                              "'; valid: .html (self-contained page), .gif, .mp4 (matplotlib; .mp4 needs ffmpeg); the world "
                              "positions: biped animate RUN_DIR --positions FILE.csv");
}

double defaultAnimationFps(const std::string& kind) { return kind == "html" ? 60.0 : 25.0; }

void checkAnimationOutput(const std::string& path, const std::string& python) {
  const std::string kind = animationKind(path);
  if (kind == "html") return;
  if (!fs::exists(python))
    throw std::runtime_error("animation file " + path + ": python interpreter '" + python +
                             "' not found; install the Debian package python3 (scripts/install-deps.sh), name one with "
                             "--python, or write .html");
  if (kind == "mp4" && runShellCommand("command -v ffmpeg > /dev/null 2>&1") != 0)
    throw std::runtime_error("animation file " + path +
                             ": writing .mp4 needs ffmpeg, which is not on the PATH; install the Debian package ffmpeg, or "
                             "write .gif or .html");
  const std::string modules = kind == "gif" ? "matplotlib, numpy, PIL" : "matplotlib, numpy";
  if (runShellCommand(shellCommand({python, "-c", "import " + modules}) + " > /dev/null 2>&1") != 0)
    throw std::runtime_error("animation file " + path + ": '" + python + "' cannot import " + modules +
                             "; install the Debian packages python3-matplotlib, python3-numpy" +
                             (kind == "gif" ? ", python3-pil" : "") + " (scripts/install-deps.sh), or write .html");
}

void writeAnimationFile(const Timeseries& records, const RobotDescription& robot, const std::string& title,
                        const std::string& path, double max_fps, const std::string& python, int dpi, int width_px) {
  const std::string kind = animationKind(path);
  const double fps = max_fps > 0 ? max_fps : defaultAnimationFps(kind);
  const WalkAnimation animation = walkAnimation(records, robot, title, fps);
  if (!fs::path(path).parent_path().empty()) fs::create_directories(fs::path(path).parent_path());
  if (kind == "html") {
    writeWalkHtml(animation, path);
    return;
  }
  // The script reads the decimated positions from a scratch file; one frame per row, played at
  // the rate of simulated time.
  static std::atomic<int> counter{0};
  const fs::path scratch =
      fs::temp_directory_path() / ("biped_animate_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".csv");
  writeWalkPositionsCsv(animation, scratch.string());
  std::ostringstream rate;
  rate.precision(10);
  rate << fps;
  const std::string command =
      shellCommand({python, scriptPath(), "--positions", scratch.string(), "--out", path, "--parts", walkParts(animation),
                    "--hip", std::to_string(animation.hip), "--fps", rate.str(), "--dpi", std::to_string(dpi), "--width",
                    std::to_string(width_px), "--title",
                    title}) +
      " > /dev/null";
  const int status = runShellCommand(command);
  std::error_code ignored;
  fs::remove(scratch, ignored);
  if (status != 0)
    throw std::runtime_error("animation file " + path + ": the script failed (exit status " + std::to_string(status) + "): " + command);
}

void animateRunDirectory(const RunAnimationRequest& o, std::ostream& progress) {
  const fs::path dir(o.run_dir);
  if (o.out.empty() && o.positions.empty())
    throw std::invalid_argument("animate: nothing to write; give --out FILE.html|FILE.gif|FILE.mp4 and/or --positions FILE.csv");
  if (!o.out.empty()) {
    try {
      animationKind(o.out);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("animate: --out: ") + e.what());
    }
  }
  if (!o.positions.empty() && extensionOf(o.positions) != ".csv")
    throw std::invalid_argument("animate: --positions " + o.positions + ": unknown extension '" + extensionOf(o.positions) +
                                "'; valid: .csv (the animations: --out FILE.html|FILE.gif|FILE.mp4)");
  const std::string what_is_a_run =
      "give the directory of a run: biped simulate --out DIR, or DIR/<controller>/ of biped reproduce --out DIR";
  if (!fs::exists(dir)) throw std::runtime_error("animate: RUN_DIR " + o.run_dir + " does not exist; " + what_is_a_run);
  if (!fs::is_directory(dir)) throw std::runtime_error("animate: RUN_DIR " + o.run_dir + " is not a directory; " + what_is_a_run);
  const fs::path csv = timeseriesFile(dir.string());
  if (csv.empty()) {
    // A reproduce directory: name its runs.
    std::vector<std::string> runs;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_directory() && !timeseriesFile(entry.path().string()).empty()) runs.push_back(entry.path().string());
    std::sort(runs.begin(), runs.end());
    std::string hint;
    for (const auto& r : runs) hint += (hint.empty() ? "; its subdirectories with runs: " : ", ") + r;
    throw std::runtime_error("animate: " + (dir / "timeseries.csv").string() + " (or timeseries.h5) not found; " +
                             what_is_a_run + hint);
  }
  if (!o.out.empty()) checkAnimationOutput(o.out, o.python);

  nlohmann::json summary = nlohmann::json::object();
  const fs::path summary_path = dir / "summary.json";
  if (fs::exists(summary_path)) {
    const std::optional<std::string> text = readTextFile(summary_path.string());
    if (!text) throw std::runtime_error("animate: " + summary_path.string() + ": cannot read");
    try {
      summary = nlohmann::json::parse(*text);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error("animate: " + summary_path.string() + ": not JSON: " + e.what());
    }
  }
  std::string robot_path = o.robot;
  if (robot_path.empty()) {
    const auto config = summary.find("configuration");
    if (config == summary.end() || !config->is_object() || !config->contains("robot") || !(*config)["robot"].is_string())
      throw std::runtime_error("animate: " + summary_path.string() +
                               (fs::exists(summary_path) ? " names no configuration.robot" : " not found") +
                               "; name the robot file with --robot");
    robot_path = resolveRobot((*config)["robot"].get<std::string>(), dir);
  }
  const RobotDescription robot = loadRobotDescription(robot_path);
  const Timeseries records = readTimeseries(csv.string());
  if (static_cast<int>(records.front().q.size()) != robot.dof())
    throw std::runtime_error("animate: " + csv.string() + " has " + std::to_string(records.front().q.size()) +
                             " joints, robot " + robot.name + " (" + robot_path + ") has " + std::to_string(robot.dof()) +
                             "; name the run's robot with --robot");
  const std::string title = runTitle(summary, dir, records);
  if (!o.positions.empty()) {
    const WalkAnimation positions = walkAnimation(records, robot, title, o.fps);
    if (!fs::path(o.positions).parent_path().empty()) fs::create_directories(fs::path(o.positions).parent_path());
    writeWalkPositionsCsv(positions, o.positions);
    progress << "animate: wrote " << o.positions << " (" << positions.frames.size() << " samples)\n";
  }
  if (!o.out.empty()) {
    writeAnimationFile(records, robot, title, o.out, o.fps, o.python, o.dpi, o.width_px);
    progress << "animate: wrote " << o.out << " (" << fs::file_size(o.out) << " bytes)\n";
  }
}

}  // namespace biped
