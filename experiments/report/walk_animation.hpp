// A run as an animation: per sample, the world positions of every joint point and link end of
// the actual posture (q) and the planned one (q_d), the time, the step and the stance; written as
// a CSV of positions (`biped animate RUN_DIR --positions FILE.csv`, the documented way to get the
// world positions per sample), or as one self-contained HTML page (inline SVG, JavaScript and
// JSON, no network) with play, pause, speed, a time slider and axes in metres
// (docs/experiments.md, "Watching a walk"). The kinematics are forwardKinematics of
// biped/model/chain_geometry.hpp, placed at the sample's stance pivot, as writeWalkSvg does.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"
#include "experiments/engine/run_result.hpp"

#include <string>
#include <vector>

namespace biped {

// One sample of a run: the postures in world coordinates (x forward, y up, m), the stance tree's
// points placed at the stance pivot.
struct WalkFrame {
  double t = 0.0;  // s
  int step = 0;
  Stance stance = Stance::Right;
  Point2 pivot = Point2::Zero();  // the stance contact point, world (m)
  Posture actual, planned;        // from q and from q_d
};

struct WalkAnimation {
  std::string title;
  std::string robot_name;
  int links = 0;  // n: links = joints = coordinates
  int hip = 0;    // the tree link whose proximal joint is the hip (hipLink)
  std::vector<WalkFrame> frames;
  // The smallest box holding every point of every frame, actual and planned (m).
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

// The samples kept for an animation of at most `max_fps` frames per second of simulated time:
// the first, every later one at least 1/max_fps after the last kept, the first of every step and
// the last. max_fps <= 0 keeps every sample.
std::vector<std::size_t> animationSamples(const Timeseries& records, double max_fps);

// Frames of the kept samples. Throws std::invalid_argument when there are no records or a sample
// has not one coordinate per joint of `robot`.
WalkAnimation walkAnimation(const Timeseries& records, const RobotDescription& robot, const std::string& title,
                            double max_fps);

// The world positions per frame as CSV (units in the column names): time_s, step, stance,
// pivot_x_m, pivot_y_m, then for each tree link i = 0..n-1 joint<i>_x_m, joint<i>_y_m (its
// proximal joint), end<i>_x_m, end<i>_y_m (its distal point), then swing_contact_x_m,
// swing_contact_y_m (the other leg's contact point); all of that for the actual posture, then the
// same names prefixed `planned_` for q_d. Throws std::runtime_error naming the path.
void writeWalkPositionsCsv(const WalkAnimation& animation, const std::string& path);
std::string walkPositionsCsv(const WalkAnimation& animation);

// The self-contained HTML page. Its body's data-status is "ready" once the first frame is drawn,
// "error: ..." after a script error; `#t=0.35` (or `?t=0.35`) opens it paused at that time.
std::string walkHtml(const WalkAnimation& animation);
void writeWalkHtml(const WalkAnimation& animation, const std::string& path);

// The parts of the tree links as one letter each (ChainModel::part: 's' stance leg, 'w' swing
// leg, 't' unpaired), for the drawing scripts.
std::string walkParts(const WalkAnimation& animation);

}  // namespace biped
