// Example controller plugin: PD control in acceleration form with a torque limit,
//   u_l = q_d,l'' + omega_l^2 (q_d,l - q_l) + 2 zeta_l omega_l (q_d,l' - q_l'),  l = 1..n-1,
// mapped to torques by the shared step every acceleration-level law takes
// (biped::torqueWithStanceToe of controllers/underactuation.hpp: eq. (37) keeps tau_0 = 0 with the
// paper's passive toe, the joint-0 law drives an actuated one; tau = M U + C + G + F, nominal
// terms), then each actuated torque clipped to +-max_torque (0: no limit). It shows what a plugin
// needs: parameters with units and ranges, the nominal terms the closed loop hands it in
// ControlInput::nominal, the stance toe honoured, named diagnostics. Why not PD plus gravity alone: with a passive toe a law must
// choose tau_1..n-1 so that the toe row needs no torque; torques chosen joint by joint (the
// previous example, tau = G + Kp e + Kd e') spin the nine-link robot's light toe link within a
// millisecond. One omega suits every joint because the law works in accelerations; omega dt << 1
// keeps the zero-order hold harmless (0.025 at the defaults). A template for writing plugins
// (docs/controllers.md), not a law from the paper.
// Built standalone (CMakeLists.txt beside this file) or by the project's build; loaded with
// `biped simulate --plugin example_pd.so --controller pd_limited ...`.
#include "controllers/plugin_api.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace {

using biped::ActuatedVector;

class PdLimitedController : public biped::Controller {
 public:
  PdLimitedController(const ActuatedVector& omega, const ActuatedVector& zeta, double max_torque,
                      const biped::StanceToeGains& toe)
      : omega_(omega), zeta_(zeta), max_torque_(max_torque), toe_(toe), diagnostic_names_{"clipped_joints"} {}

  void reset(const biped::NominalModel& model, bool /*first_run: no state*/) override {
    const int na = model.dof() - 1;
    for (ActuatedVector* v : {&omega_, &zeta_}) {  // one value applies to every joint
      if (v->size() == 1) *v = ActuatedVector::Constant(na, (*v)[0]);
      if (v->size() != na)
        throw std::invalid_argument("controller 'pd_limited': omega and zeta need one value or one per actuated joint (" +
                                    std::to_string(na) + " for robot '" + model.robot().name + "')");
    }
    model_ = model;
    clipped_ = 0;
  }

  void computeControl(const biped::ControlInput& in, biped::ControlOutput& out) override {
    if (!model_) throw std::logic_error("controller 'pd_limited': computeControl called before reset");
    const int na = model_->dof() - 1;
    const biped::JointReference& r = in.reference;
    const ActuatedVector u = r.qddot.tail(na) + omega_.cwiseAbs2().cwiseProduct(r.q.tail(na) - in.q.tail(na)) +
                             (2.0 * zeta_.cwiseProduct(omega_)).cwiseProduct(r.qdot.tail(na) - in.qdot.tail(na));
    out.tau = biped::torqueWithStanceToe(in.nominal, model_->stanceToe(), toe_, in, u).tau;
    clipped_ = 0;
    if (max_torque_ > 0.0)
      for (int l = 1; l <= na; ++l)
        if (std::abs(out.tau[l]) > max_torque_) out.tau[l] = std::clamp(out.tau[l], -max_torque_, max_torque_), ++clipped_;
  }

  const std::vector<std::string>& diagnosticNames() const override { return diagnostic_names_; }
  void diagnostics(std::vector<double>& values) const override { values.assign({static_cast<double>(clipped_)}); }

 private:
  ActuatedVector omega_, zeta_;
  double max_torque_;
  biped::StanceToeGains toe_;
  std::optional<biped::NominalModel> model_;
  std::vector<std::string> diagnostic_names_;
  int clipped_ = 0;  // actuated torques clipped at the last sample
};

ActuatedVector actuatedList(const biped::ParameterSet& p, const std::string& name) {
  const std::vector<double>& v = p.realList(name);  // one, or one per actuated joint (checked at reset)
  if (v.size() >= static_cast<std::size_t>(biped::kMaxDof))  // more than an ActuatedVector holds
    throw biped::ParameterError("controller 'pd_limited': '" + name + "' has " + std::to_string(v.size()) +
                                " values; a robot has at most " + std::to_string(biped::kMaxDof - 1) + " actuated joints");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry) {
  registry.add({"pd_limited",
                "example plugin: PD in acceleration form, u = q_d'' + omega^2 e + 2 zeta omega e', through eq. (37), "
                "torques clipped to +-max_torque",
                {biped::realListParameter("omega", "50", "rad/s",
                                          "natural frequency of each joint's error (one value, or one per actuated joint)",
                                          -1, 0.0),
                 biped::realListParameter("zeta", "1", "", "damping ratio (one value, or one per actuated joint)", -1, 0.0),
                 biped::realParameter("max_torque", 0.0, "N m", "limit of every actuated torque (0: no limit)", 0.0),
                 biped::realParameter("toe_kp", 10000, "1/s^2", "actuated stance toe only: kp of the joint-0 law", 0.0),
                 biped::realParameter("toe_kd", 500, "1/s", "actuated stance toe only: kd of the joint-0 law", 0.0)},
                [](const biped::ParameterSet& p) -> std::unique_ptr<biped::Controller> {
                  return std::make_unique<PdLimitedController>(actuatedList(p, "omega"), actuatedList(p, "zeta"),
                                                               p.real("max_torque"),
                                                               biped::StanceToeGains{p.real("toe_kp"), p.real("toe_kd")});
                }});
}
