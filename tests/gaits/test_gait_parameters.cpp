// Choosing a gait by name with typed parameters: the registry, the defaults, the footstep
// layouts of the two patterns, and an error naming the parameter and the limit for every
// request the legs cannot fulfil.
#include "gait_test_support.hpp"

#include "biped/support/parameters.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace biped;
using namespace biped::gaits;

namespace {

// The message of the ParameterError that creating the gait throws ("" if none).
std::string errorOf(const std::string& name, const std::map<std::string, std::string>& overrides) {
  try {
    gait_test::make(name, overrides);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the registry offers steady, gather and hold, and an unknown name lists the valid ones") {
  const GaitRegistry& reg = gait_test::registry();
  CHECK(reg.contains("steady"));
  CHECK(reg.contains("gather"));
  CHECK(reg.contains("hold"));
  try {
    reg.create("stroll", {});
    FAIL("an unknown gait was created");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    CHECK(message.find("stroll") != std::string::npos);
    CHECK(message.find("steady") != std::string::npos);
    CHECK(message.find("gather") != std::string::npos);
    CHECK(message.find("hold") != std::string::npos);
  }
  // The default-robot overload registers the same gaits.
  GaitRegistry other("gait");
  registerBuiltinGaits(other);
  CHECK(other.create("steady", {})->stepCount() == reg.create("steady", {})->stepCount());
  CHECK(other.create("hold", {})->at(0.0).q_d == reg.create("hold", {})->at(0.0).q_d);
}

TEST_CASE("every parameter is documented with a default and a range") {
  for (const RobotDescription* robot : gait_test::shippedRobots()) {
    const GaitRegistry reg = gait_test::registryFor(*robot);
    for (const auto& entry : reg.entries()) {
      INFO(robot->name << ", " << entry.name);
      CHECK(!entry.summary.empty());
      for (const ParameterSpec& spec : entry.parameters) {
        INFO(spec.name);
        CHECK(!spec.doc.empty());
        CHECK(!spec.default_value.empty());
        if (spec.kind == ParameterSpec::Kind::Real || spec.kind == ParameterSpec::Kind::Integer) {
          CHECK(spec.min > -1e299);
          CHECK(spec.max < 1e299);
        }
      }
      const ParameterSet defaults = reg.resolve(entry.name, {});
      if (entry.name == "hold")
        CHECK(defaults.real("duration") > 0.0);
      else
        CHECK(defaults.integer("steps") >= 4);
    }
  }
}

TEST_CASE("overrides change the plan as documented") {
  const auto gait = gait_test::make("steady", {{"steps", "4"}, {"step_length", "0.25"}, {"step_time", "0.6"}});
  CHECK(gait->stepCount() == 4);
  CHECK(gait->duration() == Approx(2.4));
  CHECK(gait->stepDuration(2) == Approx(0.6));
  CHECK(gait->pivot(2).x() == Approx(0.5));
  CHECK(gait->stance(0) == Stance::Right);
  CHECK(gait->stance(1) == Stance::Left);
  const auto left_first = gait_test::make("gather", {{"first_stance", "left"}});
  CHECK(left_first->stance(0) == Stance::Left);
  CHECK((left_first->at(0.0).q_d - gait_test::paperInitialVector()).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("steady: half step, passing steps, half step, gather: out and together") {
  CHECK(steadyPivots(5, 0.3) == std::vector<double>{0.0, 0.3, 0.6, 0.8999999999999999, 1.2, 1.2});
  CHECK(gatherPivots(4, 0.3) == std::vector<double>{0.0, 0.3, 0.3, 0.6, 0.6});
  // In the steady pattern the swing toe passes the stance toe in every step but the first and
  // the last; in the gather pattern it never passes it.
  for (const std::string& name : gait_test::patterns()) {
    const auto gait = gait_test::make(name);
    for (int k = 0; k < gait->stepCount(); ++k) {
      INFO(name << ", step " << k);
      const double T = gait->stepDuration(k);
      const double start = gait->cartesian(k, 0.0).swing_toe_tip.x() - gait->pivot(k).x();
      const double end = gait->cartesian(k, T).swing_toe_tip.x() - gait->pivot(k).x();
      const bool passes = start < -1e-9 && end > 1e-9;
      const bool first_or_last = k == 0 || k == gait->stepCount() - 1;
      CHECK(passes == (name == "steady" && !first_or_last));
    }
    // Legs together at the end.
    const int last = gait->stepCount() - 1;
    CHECK(gait->pivot(last + 1).x() == gait->pivot(last).x());
  }
}

TEST_CASE("each unreachable request gets an error naming the parameter and the limit") {
  for (const std::string& name : gait_test::patterns()) {
    INFO(name);
    const std::string too_long = errorOf(name, {{"step_length", "0.9"}});
    CHECK(too_long.find("step_length") != std::string::npos);
    CHECK(too_long.find("at most") != std::string::npos);
    // Reachable at touchdown but not on the way there: the swing foot reaches ahead of the hip
    // before it lands. The error names the largest step that works.
    const std::string reaching = errorOf(name, {{"step_length", "0.47"}});
    CHECK(reaching.find("over-stretches") != std::string::npos);
    CHECK(reaching.find("step_length is at most") != std::string::npos);

    const std::string too_high = errorOf(name, {{"hip_height", "1.1"}});
    CHECK(too_high.find("hip_height") != std::string::npos);
    CHECK(too_high.find("at most") != std::string::npos);

    // Too low a hip folds the legs beyond the documented ankle and knee limits.
    const std::string too_low = errorOf(name, {{"hip_height", "0.5"}});
    CHECK(too_low.find("planning limits") != std::string::npos);
    CHECK(too_low.find("hip_height") != std::string::npos);

    // Out of the declared ranges: caught by the parameter resolution, naming key and range.
    const std::string no_time = errorOf(name, {{"step_time", "0"}});
    CHECK(no_time.find("step_time") != std::string::npos);
    CHECK(no_time.find("valid") != std::string::npos);
    CHECK(errorOf(name, {{"steps", "1"}}).find("steps") != std::string::npos);
    CHECK(errorOf(name, {{"gait_speed", "1"}}).find("gait_speed") != std::string::npos);
    const std::string upward = errorOf(name, {{"landing_speed", "-0.05"}});
    CHECK(upward.find("landing_speed") != std::string::npos);
    CHECK(upward.find("valid") != std::string::npos);
    CHECK(errorOf(name, {{"landing_speed", "fast"}}).find("landing_speed") != std::string::npos);

    // An initial posture whose swing toe tip is off the ground.
    const std::string lifted = errorOf(name, {{"initial_posture", "1.92, 1.92, 1.57, 0, 0, 0.3, 0, 1.57, 1.92"}});
    CHECK(lifted.find("initial_posture") != std::string::npos);
  }
  const std::string odd = errorOf("gather", {{"steps", "5"}});
  CHECK(odd.find("steps") != std::string::npos);
  CHECK(odd.find("even") != std::string::npos);
  // Requests inside the limits are accepted.
  CHECK(errorOf("steady", {{"step_length", "0.42"}}).empty());
  CHECK(errorOf("gather", {{"step_length", "0.45"}}).empty());
}
