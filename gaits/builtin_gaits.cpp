// The `steady` and `gather` patterns: their parameters, footstep layouts and registration.

#include "gaits/builtin_gaits.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/parameters.hpp"
#include "gaits/periodic_gait_file.hpp"
#include "gaits/zero_dynamics_gait.hpp"

#include <filesystem>

#include <algorithm>
#include <memory>
#include <string>

namespace biped::gaits {

namespace {

// The paper's initial vector (Section 4): the upright stance of docs/model.md, "Conventions".
constexpr const char* kPaperInitialPosture = "1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92";

// Shortest text that reads back as the same doubles, comma-separated.
std::string postureText(const std::vector<double>& posture) {
  std::string text;
  for (double v : posture) text += (text.empty() ? "" : ",") + shortestText(v);
  return text;
}

}  // namespace

std::vector<ParameterSpec> commonGaitParameters() {
  return {
      integerParameter("steps", 6, "number of single-support steps (each ends at a touchdown)", 2, 200),
      realParameter("step_length", 0.3, "m",
                    "distance between successive pivots (toe-tip footprints); a passing swing foot travels twice this",
                    0.0, 1.5),
      realParameter("step_time", 0.8, "s", "duration of every step", 0.2, 10.0),
      realParameter("hip_height", 1.0, "m",
                    "hip height above the ground at every touchdown while walking; the first step lowers the hip to it "
                    "from the initial posture, the walk ends at rest at this height",
                    0.3, 2.0),
      realParameter("hip_bob", 0.005, "m", "extra hip height at mid step (every step but the first)", 0.0, 0.1),
      realParameter("swing_clearance", 0.03, "m", "height of the swing toe tip above the ground at mid swing", 0.001, 0.3),
      realParameter("landing_speed", 0.0, "m/s",
                    "downward speed of the swing toe tip as it reaches the ground at the planned touchdown time (0: "
                    "lands at rest, the plan of the paper's figure; > 0 makes touchdown happen despite small "
                    "tracking errors)",
                    0.0, 0.5),
      realParameter("torso_pitch", 0.0, "rad",
                    "forward lean of the torso from vertical while walking (reached at the end of the first step)", -0.5, 0.5),
      realParameter("stance_toe_angle", 1.92, "rad",
                    "planned q0: direction of the stance toe link (pivot -> ball); 1.92 is the initial posture's, so "
                    "the foot stays as it stands",
                    1.0, 2.6),
      realParameter("stance_ball_angle", 1.92, "rad",
                    "interior angle at the stance ball (q1) while walking; with stance_toe_angle it fixes the stance "
                    "foot, which the swing foot mirrors and lands in (1.92: the foot bar stays horizontal)",
                    1.1, 2.7),
      realParameter("min_knee_flexion", 0.1, "rad",
                    "knees bend at least this much at every touchdown and mid stance; sets the reach limits of "
                    "hip_height and step_length (a straight knee at touchdown has no finite joint velocity)",
                    0.02, 1.0),
      realListParameter("initial_posture", kPaperInitialPosture, "rad",
                        "q0..q8 at t = 0, at rest (default: the paper's upright vector); both toe tips on the ground",
                        9, -3.15, 3.15),
      textParameter("first_stance", "right", enumChoices(kStanceNames), "leg in stance during step 0"),
  };
}

GaitSettings gaitSettingsFrom(const ParameterSet& p) {
  GaitSettings s;
  s.steps = static_cast<int>(p.integer("steps"));
  s.step_length_m = p.real("step_length");
  s.step_time_s = p.real("step_time");
  s.hip_height_m = p.real("hip_height");
  s.hip_bob_m = p.real("hip_bob");
  s.swing_clearance_m = p.real("swing_clearance");
  s.landing_speed_mps = p.real("landing_speed");
  s.torso_pitch_rad = p.real("torso_pitch");
  s.stance_toe_angle_rad = p.real("stance_toe_angle");
  s.stance_ball_angle_rad = p.real("stance_ball_angle");
  s.min_knee_flexion_rad = p.real("min_knee_flexion");
  const std::vector<double>& q0 = p.realList("initial_posture");
  for (int j = 0; j < kPlannedDof; ++j) s.initial_posture[j] = q0[j];
  s.first_stance = stanceFromString(p.text("first_stance"));
  return s;
}

std::vector<double> steadyPivots(int steps, double step_length_m) {
  std::vector<double> x(steps + 1);
  for (int k = 0; k < steps; ++k) x[k] = k * step_length_m;
  x[steps] = x[steps - 1];  // the last half step brings the swing foot beside the stance foot
  return x;
}

std::vector<double> gatherPivots(int steps, double step_length_m) {
  std::vector<double> x(steps + 1);
  for (int k = 0; k <= steps; ++k) x[k] = ((k + 1) / 2) * step_length_m;
  return x;
}

std::unique_ptr<PlannedGait> makeSteadyGait(const RobotDescription& robot, const GaitSettings& settings) {
  requireNineLinkStructure(robot, "steady");
  return std::make_unique<PlannedGait>(robot, settings, &steadyPivots);
}

std::unique_ptr<PlannedGait> makeGatherGait(const RobotDescription& robot, const GaitSettings& settings) {
  requireNineLinkStructure(robot, "gather");
  if (settings.steps % 2 != 0)
    throw ParameterError("steps = " + std::to_string(settings.steps) +
                         " is odd; gather needs an even number of steps (each step out is followed by one that "
                         "brings the legs together)");
  return std::make_unique<PlannedGait>(robot, settings, &gatherPivots);
}

void registerBuiltinGaits(GaitRegistry& registry, const RobotDescription& robot) {
  registerBuiltinGaits(registry, RobotModel::make(robot));
}

void registerBuiltinGaits(GaitRegistry& registry, std::shared_ptr<const RobotModel> model) {
  // The factories share the constant model: a registry may outlive the caller's reference.
  const RobotDescription& robot = model->description();
  registry.add({"steady",
                "Fig. 3(b): a first half step, then the swing leg passes the stance leg every step; a last half step "
                "brings the legs together (robots with the nine-link robot's structure)",
                commonGaitParameters(),
                [model](const ParameterSet& p) -> std::unique_ptr<Gait> {
                  return makeSteadyGait(model->description(), gaitSettingsFrom(p));
                }});
  registry.add({"gather",
                "Fig. 3(a): one leg steps forward, the other joins it (legs together after every second step; robots with the "
                "nine-link robot's structure)",
                commonGaitParameters(),
                [model](const ParameterSet& p) -> std::unique_ptr<Gait> {
                  return makeGatherGait(model->description(), gaitSettingsFrom(p));
                }});
  // hold: any robot; its default posture is the robot file's standing_posture (zeros without one).
  std::vector<double> standing = robot.standing_posture_rad;
  if (standing.empty()) standing.assign(std::max(1, robot.dof()), 0.0);
  registry.add({"hold", "one single-support step holding a constant posture (any robot): the actuated joints stay, "
                        "the passive stance contact moves by its own dynamics",
                {realListParameter("posture", postureText(standing), "rad",
                                   "q0..q(n-1), the posture held and the start at rest (default: the robot file's "
                                   "standing_posture)",
                                   -1, -7.0, 7.0),
                 realParameter("duration", 1.0, "s", "how long the posture is held", 1e-3, 1e4),
                 textParameter("stance", "right", enumChoices(kStanceNames), "leg in stance")},
                [model](const ParameterSet& p) -> std::unique_ptr<Gait> {
                  const RobotDescription& robot = model->description();
                  const std::vector<double>& q = p.realList("posture");
                  // Refused here, before a VectorN (capacity kMaxDof) holds it: the list is any length.
                  if (static_cast<int>(q.size()) != robot.dof())
                    throw ParameterError("gait 'hold': posture has " + std::to_string(q.size()) + " angles; robot '" +
                                         robot.name + "' (" + robot.source + ") has " + std::to_string(robot.dof()) +
                                         " joints");
                  return std::make_unique<PostureHold>(
                      robot, Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())),
                      p.real("duration"), stanceFromString(p.text("stance")));
                }});
  // hzd: a periodic gait for the zero dynamics from its gait file (any robot it was designed for).
  registry.add({"hzd",
                "a periodic gait designed for the zero dynamics (`biped gait optimize`): virtual constraints on the "
                "phase theta(q), the reference follows the measured state, the stance contact stays passive",
                {textParameter("file", "gaits/periodic/" + robot.name + ".toml", {},
                               "gait file written by `biped gait optimize` (relative paths: from the working directory, "
                               "else from the source tree; default: the robot's shipped gait)"),
                 integerParameter("steps", 10, "number of steps to walk", 1, 100000),
                 textParameter("start", "orbit", {"orbit", "rest"},
                               "orbit: start on the periodic orbit just after an impact, at the fixed point's velocity; "
                               "rest: released at rest on the step's surface where the centre of mass has just passed "
                               "the contact, reaching the orbit by the multiplier per step (docs/gaits.md)")},
                [model](const ParameterSet& p) -> std::unique_ptr<Gait> {
                  const std::string path = gaitFilePath(p.text("file"));
                  if (path.empty()) throw ParameterError("gait 'hzd': file is required (a gait file of `biped gait optimize`)");
                  try {
                    return std::make_unique<ZeroDynamicsGait>(
                        model, readGaitFile(path, model->description()), static_cast<int>(p.integer("steps")), path,
                        p.text("start") == "rest" ? ZeroDynamicsGait::Start::Rest : ZeroDynamicsGait::Start::Orbit);
                  } catch (const ParameterError&) {
                    throw;
                  } catch (const std::exception& e) {
                    throw ParameterError(std::string("gait 'hzd': ") + e.what());
                  }
                }});
}

std::string gaitFilePath(const std::string& path) {
  namespace fs = std::filesystem;
  // The file as given, else the shipped one (a path under the data folder or a bare name); an empty
  // or unknown path is left to the gait file reader, which names the parameter.
  if (path.empty() || fs::exists(path)) return path;
  return shippedFile(DataFileKind::GaitFile, path).value_or(path);
}

void registerBuiltinGaits(GaitRegistry& registry) {
  registerBuiltinGaits(registry, loadRobotDescription(defaultRobotPath()));
}

}  // namespace biped::gaits
