// A run as an animation file (the walk of walk_animation.hpp): one self-contained HTML page, or a
// GIF or MP4 drawn by experiments/report/animate_walk.py; and a run directory (biped simulate
// --out DIR, or DIR/<controller>/ of biped reproduce --out DIR) animated, with the world positions
// of every joint point per sample. `biped animate`, `biped simulate --animate FILE` and `biped
// reproduce` (figures/walk_<controller>.html) write through here.
#pragma once

#include "biped/model/robot_description.hpp"
#include "experiments/engine/run_result.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace biped {

// The kind of an animation file by its extension: "html", "gif" or "mp4". Throws
// std::invalid_argument naming the path and the valid extensions.
std::string animationKind(const std::string& path);
// Frames per second of simulated time kept when none is given: 60 for html, 25 for gif and mp4.
double defaultAnimationFps(const std::string& kind);

// Before a run: the file's extension is known and, for gif and mp4, the interpreter can import
// matplotlib and numpy (and Pillow for gif; ffmpeg is on the PATH for mp4). Throws naming what
// to install or choose instead.
void checkAnimationOutput(const std::string& path, const std::string& python);

// The width of .gif and .mp4 frames (pixels) unless one is given; the height follows the view.
inline constexpr int kDefaultAnimationWidthPx = 512;

// Writes the animation of `records` to `path` (html, gif or mp4 by its extension), at most
// `max_fps` frames per second of simulated time (<= 0: defaultAnimationFps). For gif and mp4 call
// checkAnimationOutput first (before a run): here a missing interpreter or module is only the
// script's failure.
void writeAnimationFile(const Timeseries& records, const RobotDescription& robot, const std::string& title,
                        const std::string& path, double max_fps, const std::string& python = "/usr/bin/python3",
                        int dpi = 80, int width_px = kDefaultAnimationWidthPx);

// A run directory to animate.
struct RunAnimationRequest {
  std::string run_dir;
  std::string out;        // FILE.html, FILE.gif or FILE.mp4; may be empty when positions is given
  std::string positions;  // FILE.csv; may be empty when out is given
  std::string robot;      // empty: the robot of RUN_DIR/summary.json's configuration
  std::string python = "/usr/bin/python3";
  double fps = 0.0;  // frames per second of simulated time; <= 0: the default of the output (defaultAnimationFps)
  int dpi = 80;
  int width_px = kDefaultAnimationWidthPx;  // .gif and .mp4 frames
};

// Everything is checked (RUN_DIR, its timeseries.csv and robot, the extensions, the interpreter)
// before anything is written; one line per file written goes to `progress`.
void animateRunDirectory(const RunAnimationRequest& request, std::ostream& progress);

}  // namespace biped
