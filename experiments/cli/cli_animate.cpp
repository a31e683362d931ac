// `biped animate RUN_DIR`: the command-line face of experiments/report/animation_output.hpp.
#include "experiments/cli/cli_animate.hpp"
#include "experiments/cli/cli_common.hpp"

#include "experiments/report/animation_output.hpp"

#include <iostream>
#include <memory>

namespace biped {

void addAnimateCommand(CLI::App& app) {
  auto o = std::make_shared<RunAnimationRequest>();
  CLI::App* cmd = app.add_subcommand(
      "animate",
      "Animate a run directory: a self-contained HTML page (play, pause, speed, time slider), a GIF or MP4, or the world "
      "positions of the joint points per sample as CSV");
  cmd->add_option("RUN_DIR", o->run_dir, "a run directory (biped simulate --out DIR, or DIR/<controller>/ of biped reproduce)")
      ->required();
  cmd->add_option("--out", o->out, "FILE.html (self-contained page), FILE.gif or FILE.mp4 (matplotlib; mp4 needs ffmpeg)");
  cmd->add_option("--positions", o->positions,
                  "FILE.csv: world positions (m) of every joint point and link end per sample, actual and planned");
  cmd->add_option("--fps", o->fps,
                  "frames kept per second of simulated time; default 60 for .html, 25 for .gif/.mp4, every sample for "
                  "--positions")
      ->check(numberIn(0.0, 1e6));
  cmd->add_option("--robot", o->robot, "the run's robot file; default: the robot of RUN_DIR/summary.json")->transform(dataFile(DataFileKind::Robot));
  cmd->add_option("--python", o->python, "Python 3 interpreter with matplotlib, numpy and Pillow (.gif, .mp4)")
      ->capture_default_str();
  cmd->add_option("--dpi", o->dpi, "resolution of .gif and .mp4 frames")->capture_default_str()->check(integerIn(20, 600));
  cmd->add_option("--width", o->width_px, "width of .gif and .mp4 frames in pixels (the height follows the view)")
      ->capture_default_str()->check(integerIn(64, 4096));
  cmd->callback([o] { animateRunDirectory(*o, std::cerr); });
}

}  // namespace biped
