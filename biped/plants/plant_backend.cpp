#include "biped/plants/plant_backend.hpp"

#include "biped/plants/closed_form_plant.hpp"
#include "biped/plants/simbody_plant.hpp"

namespace biped {

std::string toString(PlantKind k) { return k == PlantKind::Simbody ? "simbody" : "closed-form"; }

PlantKind plantKindFromString(const std::string& text) {
  if (text == "simbody") return PlantKind::Simbody;
  if (text == "closed-form") return PlantKind::ClosedForm;
  throw std::invalid_argument("plant '" + text + "' is not valid; valid: simbody, closed-form");
}

void PlantBackend::startAcceleration(const VectorN& tau, VectorN& qdd) {
  const BipedDynamics& dyn = dynamics();
  dyn.actualAcceleration(dyn.actualInstant(time()), q(), qdot(), tau, qdd);
}

std::unique_ptr<PlantBackend> makePlant(PlantKind kind, const RobotDescription& robot, UncertaintyLevels levels,
                                        const PlantOptions& options) {
  if (kind == PlantKind::Simbody) return std::make_unique<SimbodyPlant>(robot, levels, options.simbody_accuracy);
  return std::make_unique<ClosedFormRk4Plant>(robot, levels, options.closed_form_substeps);
}

}  // namespace biped
