// The `hold` gait: one single-support step that holds a constant posture, for any robot. What a
// new robot is first run with (docs/robot-file.md, "Adding a robot"): the controllers keep the
// actuated joints at the posture while the passive stance contact moves by its own dynamics.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "gaits/gait.hpp"

namespace biped::gaits {

class PostureHold : public Gait {
 public:
  // `posture`: one angle per joint of `robot` (throws ParameterError naming the count otherwise).
  PostureHold(const RobotDescription& robot, const VectorN& posture, double duration_s, Stance stance);

  int stepCount() const override { return 1; }
  double stepDuration(int) const override { return duration_s_; }
  Stance stance(int) const override { return stance_; }
  Point2 pivot(int) const override { return Point2::Zero(); }
  GaitSample sample(int step, double s) const override;
  // The hip is the torso's proximal joint; the ankles are reported at the two contact points.
  CartesianSample cartesian(int step, double s) const override;

 private:
  ChainModel chain_;
  VectorN posture_;
  double duration_s_;
  Stance stance_;
};

}  // namespace biped::gaits
