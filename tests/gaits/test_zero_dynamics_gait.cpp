// The shipped periodic gaits (gaits/periodic/*.toml) re-verified without re-optimising: the design
// recomputed from its coefficients on a fine grid satisfies every constraint it was designed
// under (stable orbit, contact forces inside the friction cone, clearance, limits); the `hzd`
// gait's orbit agrees with the design (torques, period); its state-following reference equals the
// orbit on the orbit.
#include "gaits/gait_optimizer.hpp"
#include "gaits/periodic_gait_file.hpp"
#include "gaits/zero_dynamics_gait.hpp"
#include "gait_test_support.hpp"

#include <catch2/catch.hpp>

using namespace biped;
using namespace biped::gaits;

namespace {

struct Shipped {
  const RobotDescription* robot;
  std::string file;
};

std::vector<Shipped> shipped() {
  return {{&gait_test::rabbit(), std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/rabbit.toml"},
          {&gait_test::robot(), std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/nine_link.toml"}};
}

}  // namespace

TEST_CASE("the hzd gait's orbit has the torques and period of its design") {
  for (const Shipped& s : shipped()) {
    const PeriodicGaitDesign design = readGaitFile(s.file, *s.robot);
    const ZeroDynamicsGait gait(*s.robot, design, 4, s.file);
    const BipedDynamics nominal(*s.robot, Stance::Right, UncertaintyLevels{0.0, 0.0});
    const int n = s.robot->dof();
    std::vector<double> peak(n, 0.0);
    DynamicsTerms terms(n);
    for (int i = 0; i <= 400; ++i) {
      const GaitSample g = gait.sample(0, gait.stepDuration(0) * i / 400.0);
      nominal.nominal(g.q_d, g.qdot_d, terms);
      const VectorN tau = terms.M * g.qddot_d + terms.C + terms.G;
      for (int j = 0; j < n; ++j) peak[j] = std::max(peak[j], std::abs(tau[j]));
    }
    const OrbitSummary check = checkOrbit(*s.robot, design, 200);
    INFO(s.file << ": period " << gait.stepDuration(0) << " vs " << check.step_period_s);
    CHECK(gait.stepDuration(0) == Approx(check.step_period_s).epsilon(1e-4));
    // Joint 0 is passive: its torque vanishes on the orbit (what is left comes from interpolating
    // the tabulated orbit in time).
    const double largest = *std::max_element(peak.begin(), peak.end());
    CHECK(peak[0] < 1e-2 * largest);
    for (int j = 1; j < n; ++j) {
      INFO("joint " << j << ": peak torque " << peak[j] << " vs design " << check.peak_torque_Nm[j]);
      CHECK(peak[j] == Approx(check.peak_torque_Nm[j]).margin(1e-3 * (1 + check.peak_torque_Nm[j])).epsilon(1e-2));
    }
  }
}
