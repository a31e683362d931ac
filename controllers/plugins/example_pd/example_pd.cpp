// Example controller plugin: joint-space PD control with nominal gravity compensation,
//   tau_l = G_l(q) + Kp_l (q_d,l - q_l) + Kd_l (q_d,l' - q_l'),  l = 1..n-1,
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

class PdGravityController : public biped::Controller {
 public:
  PdGravityController(const ActuatedVector& kp, const ActuatedVector& kd, const biped::StanceToeGains& toe)
      : kp_(kp), kd_(kd), toe_(toe) {}

  void reset(const biped::NominalModel& model, bool /*first_run: no state*/) override {
    if (kp_.size() != model.dof() - 1 || kd_.size() != model.dof() - 1)
      throw std::invalid_argument("controller 'pd_gravity': Kp and Kd need one gain per actuated joint (" +
                                  std::to_string(model.dof() - 1) + " for robot '" + model.robot().name + "')");
    model_ = model;
  }

  biped::VectorN computeTorque(const biped::ControlInput& in) override {
    if (!model_) throw std::logic_error("controller 'pd_gravity': computeTorque called before reset");
    const int na = model_->dof() - 1;
    biped::DynamicsTerms terms(model_->dof());
    model_->terms(in.q, in.qdot, terms);
    const biped::JointReference& r = in.reference;
    biped::VectorN tau(model_->dof());
    tau.tail(na) = terms.G.tail(na) + kp_.cwiseProduct(r.q.tail(na) - in.q.tail(na)) +
                   kd_.cwiseProduct(r.qdot.tail(na) - in.qdot.tail(na));
    tau[0] = biped::stanceToeTorque(terms, model_->stanceToe(), toe_, in, tau.tail(na));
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
  const std::vector<double>& v = p.realList(name);  // one per actuated joint, checked at reset
  if (v.size() >= static_cast<std::size_t>(biped::kMaxDof))  // more than an ActuatedVector holds
    throw biped::ParameterError("controller 'pd_gravity': '" + name + "' has " + std::to_string(v.size()) +
                                " gains; a robot has at most " + std::to_string(biped::kMaxDof - 1) + " actuated joints");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry) {
  registry.add({"pd_gravity",
                "example plugin: PD with nominal gravity compensation, tau_l = G_l + Kp e_l + Kd e_l'",
                {biped::realListParameter("Kp", "3000,3000,3000,3000,3000,3000,3000,3000", "N m/rad",
                                          "proportional gains, joints q1..q8 of the nine-link robot (one per actuated joint)", -1, 0.0),
                 biped::realListParameter("Kd", "100,100,100,100,100,100,100,100", "N m s/rad",
                                          "derivative gains, joints q1..q8 (one per actuated joint)", -1, 0.0),
                 biped::realParameter("toe_kp", 10000, "1/s^2", "actuated stance toe only: kp of the joint-0 law", 0.0),
                 biped::realParameter("toe_kd", 500, "1/s", "actuated stance toe only: kd of the joint-0 law", 0.0)},
                [](const biped::ParameterSet& p) -> std::unique_ptr<biped::Controller> {
                  return std::make_unique<PdGravityController>(actuatedList(p, "Kp"), actuatedList(p, "Kd"),
                                                               biped::StanceToeGains{p.real("toe_kp"), p.real("toe_kd")});
                }});
}
