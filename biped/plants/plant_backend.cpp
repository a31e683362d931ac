#include "biped/plants/plant_backend.hpp"

#include "biped/plants/closed_form_plant.hpp"
#include "biped/plants/simbody_plant.hpp"

namespace biped {

std::string toString(PlantKind k) { return enumName(kPlantKindNames, k); }

PlantKind plantKindFromString(const std::string& text) { return parseEnum(kPlantKindNames, text, "plant"); }

void PlantBackend::startAcceleration(const VectorN& tau, KnownAtState known, VectorN& qdd) {
  const BipedDynamics& dyn = dynamics();
  dyn.actualAcceleration(dyn.actualInstant(time()), q(), qdot(), tau, qdd, known);
}

std::unique_ptr<PlantBackend> makePlant(PlantKind kind, const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                                        const PlantOptions& options) {
  if (kind == PlantKind::Simbody) return std::make_unique<SimbodyPlant>(robot, levels, options.simbody_accuracy);
  return std::make_unique<ClosedFormRk4Plant>(robot, levels, options.closed_form_substeps);
}

}  // namespace biped
