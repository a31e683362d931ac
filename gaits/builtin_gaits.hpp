// The built-in walking patterns of the paper's Fig. 3, registered by name with their typed,
// documented parameters (biped/support/registry.hpp), and the footstep layouts that distinguish them:
//   steady (Fig. 3(b)): a first half step, then the swing leg passes the stance leg every step,
//                       a last half step brings the legs together;
//   gather (Fig. 3(a)): one leg steps forward, the other joins it, and so on.
#pragma once

#include "biped/support/registry.hpp"
#include "biped/dynamics/robot_model.hpp"
#include "gaits/gait.hpp"
#include "gaits/planned_gait.hpp"
#include "gaits/posture_hold.hpp"

#include <memory>
#include <vector>

namespace biped::gaits {

using GaitRegistry = Registry<Gait>;

// Adds `steady` and `gather`, planned for `robot` (link lengths from its description; they refuse
// a robot without the nine-link robot's structure when made), and `hold` (any robot).
void registerBuiltinGaits(GaitRegistry& registry, std::shared_ptr<const RobotModel> robot);
void registerBuiltinGaits(GaitRegistry& registry, const RobotDescription& robot);
// The same for the shipped robot (biped/robots/nine_link.toml).
void registerBuiltinGaits(GaitRegistry& registry);

// The parameters both patterns share, with defaults and ranges (docs/gaits.md).
std::vector<ParameterSpec> commonGaitParameters();
// Reads them into settings; throws ParameterError for malformed values.
GaitSettings gaitSettingsFrom(const ParameterSet& parameters);

// World x of each step's pivot (steps + 1 values; the last is where the final swing toe lands).
// steady: 0, L, 2L, ..., (n-1)L, (n-1)L.   gather (n even): 0, L, L, 2L, 2L, ..., n/2 L.
std::vector<double> steadyPivots(int steps, double step_length_m);
std::vector<double> gatherPivots(int steps, double step_length_m);

// A gait file path as the `hzd` gait resolves it: as given when it exists or is absolute, else
// from the source tree's root (so shipped gaits, "gaits/periodic/rabbit.toml", load from anywhere).
std::string gaitFilePath(const std::string& path);

std::unique_ptr<PlannedGait> makeSteadyGait(const RobotDescription& robot, const GaitSettings& settings);
std::unique_ptr<PlannedGait> makeGatherGait(const RobotDescription& robot, const GaitSettings& settings);

}  // namespace biped::gaits
