// Example controller plugin: joint-space PD control with nominal gravity compensation,
//   tau_l = G_l(q) + Kp_l (q_d,l - q_l) + Kd_l (q_d,l' - q_l'),  l = 1..8,
// and tau_0 = 0 with the paper's passive toe, or, when the model says the stance toe is actuated,
// the shared joint-0 law's torque (biped::stanceToeTorque of controllers/underactuation.hpp).
// It is a template for writing plugins (docs/controllers.md), not a law from the paper: it
// needs no model of the inertia, so it shows how far a model-light law gets on the same gait.
// Built standalone (CMakeLists.txt beside this file) or by the project's build; loaded with
// `biped simulate --plugin example_pd.so --controller pd_gravity ...`.
#include "controllers/plugin_api.hpp"

#include <optional>
#include <stdexcept>

namespace {

using biped::ActuatedVector;
using biped::kActuated;

class PdGravityController : public biped::Controller {
 public:
  PdGravityController(const ActuatedVector& kp, const ActuatedVector& kd, const biped::StanceToeGains& toe)
      : kp_(kp), kd_(kd), toe_(toe) {}

  void reset(const biped::NominalModel& model, bool /*first_run: no state*/) override { model_ = model; }

  biped::Vector9 computeTorque(const biped::ControlInput& in) override {
    if (!model_) throw std::logic_error("controller 'pd_gravity': computeTorque called before reset");
    biped::DynamicsTerms terms;
    model_->terms(in.q, in.qdot, terms);
    const biped::JointReference& r = in.reference;
    biped::Vector9 tau;
    tau.tail<kActuated>() = terms.G.tail<kActuated>() +
                            kp_.cwiseProduct(r.q.tail<kActuated>() - in.q.tail<kActuated>()) +
                            kd_.cwiseProduct(r.qdot.tail<kActuated>() - in.qdot.tail<kActuated>());
    tau[0] = biped::stanceToeTorque(terms, model_->stanceToe(), toe_, in, tau.tail<kActuated>());
    return tau;
  }

  const std::vector<std::string>& diagnosticNames() const override { return no_diagnostics_; }
  void diagnostics(std::vector<double>& values) const override { values.clear(); }

 private:
  ActuatedVector kp_, kd_;
  biped::StanceToeGains toe_;
  std::optional<biped::NominalModel> model_;
  std::vector<std::string> no_diagnostics_;
};

ActuatedVector actuatedList(const biped::ParameterSet& p, const std::string& name) {
  const std::vector<double>& v = p.realList(name);  // eight entries: the spec says so
  return Eigen::Map<const ActuatedVector>(v.data());
}

}  // namespace

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry) {
  registry.add({"pd_gravity",
                "example plugin: PD with nominal gravity compensation, tau_l = G_l + Kp e_l + Kd e_l'",
                {biped::realListParameter("Kp", "3000,3000,3000,3000,3000,3000,3000,3000", "N m/rad",
                                          "proportional gains, joints q1..q8", kActuated, 0.0),
                 biped::realListParameter("Kd", "100,100,100,100,100,100,100,100", "N m s/rad",
                                          "derivative gains, joints q1..q8", kActuated, 0.0),
                 biped::realParameter("toe_kp", 10000, "1/s^2", "actuated stance toe only: kp of the joint-0 law", 0.0),
                 biped::realParameter("toe_kd", 500, "1/s", "actuated stance toe only: kd of the joint-0 law", 0.0)},
                [](const biped::ParameterSet& p) -> std::unique_ptr<biped::Controller> {
                  return std::make_unique<PdGravityController>(actuatedList(p, "Kp"), actuatedList(p, "Kd"),
                                                               biped::StanceToeGains{p.real("toe_kp"), p.real("toe_kd")});
                }});
}
