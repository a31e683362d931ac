// The actual plant as the closed loop sees it: a state (q, qdot, t) on one stance's tree that is
// advanced over a control sample with the joint torque held (zero-order hold), and restarted on
// the other stance after an impact. Two backends integrate the same plant equation
//   Mbar(q, t) qdd + Cbar + Gbar + Fbar + tau_d(t) = tau        (docs/model.md)
// Simbody (simbody_plant.hpp: the MobilizedBody tree with ActualPlantForce, error-controlled
// RK-Merson) and the closed form (closed_form_plant.hpp: BipedDynamics with fixed-step RK4).
// Touchdown, impact and the exchange stay with the caller, shared by both.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/robot_description.hpp"

#include <memory>
#include <stdexcept>
#include <chrono>
#include <string>

namespace biped {

// The integrator gave up for a reason other than the model (what() says what and when).
class PlantStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An advance ran past the deadline set by setWallDeadline (the closed loop's max_wall_time).
class WallTimeExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PlantBackend {
 public:
  virtual ~PlantBackend() = default;

  // A backend whose advance can take unbounded wall time (Simbody's error-controlled steps
  // shrinking on a diverging state) checks the clock inside it and throws WallTimeExceeded past
  // `deadline`; the default (fixed-cost advances) ignores it, the caller checks between samples.
  virtual void setWallDeadline(std::chrono::steady_clock::time_point deadline) { (void)deadline; }

  // Starts the plant, or restarts it after an impact, on `stance`'s tree.
  virtual void setState(Stance stance, const VectorN& q, const VectorN& qdot, double t) = 0;
  virtual double time() const = 0;
  virtual const VectorN& q() const = 0;
  virtual const VectorN& qdot() const = 0;
  // The current stance's dynamics (over the shared model the plant was made with); the reference
  // stays valid for the backend's lifetime.
  virtual const BipedDynamics& dynamics() const = 0;
  // Integrates from time() to t_next > time() with tau held. Throws UnphysicalModelError (the
  // actual model cannot be integrated there) or PlantStopped.
  virtual void advance(const VectorN& tau, double t_next) = 0;
  // The actual acceleration at time(), q(), qdot() with tau applied: the start of the interval
  // the next advance(tau, ...) integrates. Throws UnphysicalModelError like advance. The default
  // evaluates the closed form of the plant equation; a backend that needs this acceleration
  // anyway (RK4's first stage) overrides it to compute it once. `known`: what the caller has at
  // q(), qdot() (the closed loop's sample: the trigonometry and the nominal terms).
  virtual void startAcceleration(const VectorN& tau, KnownAtState known, VectorN& qdd);
};

enum class PlantKind { Simbody, ClosedForm };
inline constexpr std::array<EnumName<PlantKind>, 2> kPlantKindNames{
    {{PlantKind::Simbody, "simbody"}, {PlantKind::ClosedForm, "closed-form"}}};
std::string toString(PlantKind k);                       // "simbody" | "closed-form"
PlantKind plantKindFromString(const std::string& text);  // throws std::invalid_argument naming the valid values

struct PlantOptions {
  double simbody_accuracy = 1e-7;  // Simbody RK-Merson, relative, within each sample
  int closed_form_substeps = 1;    // RK4 steps per advance
};

std::unique_ptr<PlantBackend> makePlant(PlantKind kind, const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                                        const PlantOptions& options);

}  // namespace biped
