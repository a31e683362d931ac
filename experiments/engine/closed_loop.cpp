#include "experiments/engine/closed_loop.hpp"

#include "biped/dynamics/generic_scalar_dynamics.hpp"
#include "biped/dynamics/impact_map.hpp"
#include "biped/support/number_text.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

namespace biped {

std::string toString(SimulationSettings::Mode m) {
  return m == SimulationSettings::Mode::Walk ? "walk" : "single-support";
}

SimulationSettings::Mode simulationModeFromString(const std::string& text) {
  if (text == "walk") return SimulationSettings::Mode::Walk;
  if (text == "single-support") return SimulationSettings::Mode::SingleSupport;
  throw std::invalid_argument("mode '" + text + "' is not valid; valid: walk, single-support");
}

std::string toString(SimulationSettings::ContactLimits c) {
  return c == SimulationSettings::ContactLimits::Stop ? "stop" : "record";
}

SimulationSettings::ContactLimits contactLimitsFromString(const std::string& text) {
  if (text == "stop") return SimulationSettings::ContactLimits::Stop;
  if (text == "record") return SimulationSettings::ContactLimits::Record;
  throw std::invalid_argument("contact_limits '" + text + "' is not valid; valid: stop, record");
}

namespace {

// Thrown inside the loop to end a run with status "error"; what() says what and when.
struct RunStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string at(double t) {
  std::ostringstream os;
  os.precision(6);
  os << " at t = " << t << " s";
  return os.str();
}

// Running sums for the summary metrics, so sweeps need not keep the samples.
struct MetricsAccumulator {
  explicit MetricsAccumulator(int dof)
      : sum_sq_error(VectorN::Zero(dof)), max_error(VectorN::Zero(dof)), peak_torque(VectorN::Zero(dof)),
        sum_sq_gamma(VectorN::Zero(dof)), sum_sq_gamma_error(VectorN::Zero(dof)), max_weight_norm(VectorN::Zero(dof)) {}
  VectorN sum_sq_error, max_error, peak_torque;
  VectorN sum_sq_gamma, sum_sq_gamma_error;
  VectorN max_weight_norm;
  long n = 0;

  // ||W_hat_j|| of the sample (NaN propagates: a diverged network shows as NaN, not as a bound).
  void addWeightNorm(int j, double norm) {
    if (!(norm <= max_weight_norm[j])) max_weight_norm[j] = norm;
  }

  void add(const VectorN& error, const VectorN& tau, const VectorN& gamma, const VectorN& gamma_hat) {
    sum_sq_error += error.cwiseAbs2();
    max_error = max_error.cwiseMax(error.cwiseAbs());
    peak_torque = peak_torque.cwiseMax(tau.cwiseAbs());
    sum_sq_gamma += gamma.cwiseAbs2();
    sum_sq_gamma_error += (gamma - gamma_hat).cwiseAbs2();
    ++n;
  }

  JointMetrics result() const {
    JointMetrics m;
    if (n == 0) {
      m.rms_error = m.max_error = m.peak_torque = m.rms_gamma = m.rms_gamma_error = VectorN::Zero(sum_sq_error.size());
      m.max_weight_norm = max_weight_norm;
      return m;
    }
    m.rms_error = (sum_sq_error / n).cwiseSqrt();
    m.max_error = max_error;
    m.peak_torque = peak_torque;
    m.rms_gamma = (sum_sq_gamma / n).cwiseSqrt();
    m.rms_gamma_error = (sum_sq_gamma_error / n).cwiseSqrt();
    m.max_weight_norm = max_weight_norm;
    return m;
  }
};

// The ground's force on the stance contact (N, world x forward, y up) from the actual plant at one
// sample: the rate of the total linear momentum plus the weight, F = sum_i m_i a_com_i + m g y^,
// with the actual masses at t and the actual acceleration qdd with tau held. The masses are
// taken as constant over the instant: with time-varying masses (Table 1's m1, m3) the
// momentum's rate would also carry sum_i (dm_i/dt) v_com_i, which is not included (the paper's
// plant equation has no such term either unless robot.mass_rate_term).
//
// `md` needs only what generic::contactForce reads, the mass-weighted centre of mass h = A^T m,
// h~ = B^T m of the distribution (planar_dynamics.cpp; A, B: the centre-of-mass coefficient rows):
// filled here from the masses, K and S left empty. (BipedDynamics::actualInstant fills all of it
// and also evaluates the disturbance expressions, twice the cost, 0.25 us a sample.)
Point2 contactForce(const ChainModel& chain, const ActualMasses& masses, MassDistribution& md, double gravity_mps2,
                    const VectorN& q, const VectorN& qdot, const VectorN& qdd) {
  md.h.noalias() = chain.com_along.transpose() * masses.kg;
  if (chain.has_across) md.h_across.noalias() = chain.com_across.transpose() * masses.kg;
  const generic::Trig<double> trig = generic::trig<double>(chain, q);
  const generic::Vec2<double> f =
      generic::contactForce<double>(chain, md, masses.kg.sum(), gravity_mps2, trig, qdot, qdd);
  return Point2(f[0], f[1]);
}

// The contact checks of every sample and touchdown and their metrics (ContactMetrics). A
// violation's text is composed once, at the first violation (with "stop", the one that ends the run).
class ContactMonitor {
 public:
  explicit ContactMonitor(const SimulationSettings& settings) : settings_(settings) {}

  // The violation of a sample's force, nullptr when none.
  const char* sample(double t, int step, const Point2& f) {
    if (!sampled_ || f.y() < m_.min_normal_force_N) {
      m_.min_normal_force_N = f.y();
      m_.min_normal_force_time = t;
    }
    sampled_ = true;
    if (f.y() > 0.0 && std::abs(f.x()) / f.y() > m_.peak_friction_ratio) {
      m_.peak_friction_ratio = std::abs(f.x()) / f.y();
      m_.peak_friction_ratio_time = t;
    }
    const double mu = settings_.friction_coefficient;
    const char* kind = f.y() < settings_.min_normal_force_N ? "lift-off" : std::abs(f.x()) > mu * f.y() ? "slip" : nullptr;
    if (!kind) return nullptr;
    ++m_.violating_samples;
    if (m_.first_violation.empty()) {
      std::ostringstream os;
      if (kind[0] == 'l')
        os << "stance contact would lift off in step " << step << ": normal force F_y = " << f.y()
           << " N is below min_normal_force " << settings_.min_normal_force_N << " N (F_x = " << f.x() << " N)";
      else
        os << "stance contact would slip in step " << step << ": friction ratio |F_x|/F_y = " << std::abs(f.x()) / f.y()
           << " exceeds friction_coefficient " << mu << " (F_x = " << f.x() << " N, F_y = " << f.y() << " N)";
      os << at(t);
      violation(kind, t, os.str());
    }
    return kind;
  }

  // The violation of a touchdown (impulse outside the friction cone, old contact not lifting),
  // nullptr when none; sets the record's flags.
  const char* touchdown(TouchdownRecord& td, const ImpactResult& impact) {
    const double mu = settings_.friction_coefficient;
    const Point2& p = impact.impulse_Ns;
    td.old_contact_velocity_y = impact.base_velocity.y();
    td.impulse_in_friction_cone = p.y() > 0.0 && std::abs(p.x()) <= mu * p.y();
    const char* kind = !td.impulse_in_friction_cone ? "impact-slip" : td.old_contact_velocity_y <= 0.0 ? "no-lift-off" : nullptr;
    if (!kind) return nullptr;
    ++m_.violating_touchdowns;
    if (m_.first_violation.empty()) {
      std::ostringstream os;
      os << "touchdown of step " << td.step << ": ";
      if (kind[0] == 'i') {
        os << "the impulse on the new contact (" << p.x() << ", " << p.y() << ") N s is outside the friction cone: ";
        if (p.y() > 0.0)
          os << "|L_x|/L_y = " << std::abs(p.x()) / p.y() << " exceeds friction_coefficient " << mu;
        else
          os << "its normal part L_y = " << p.y() << " N s is not positive";
      } else {
        os << "the old stance contact does not leave the ground: its vertical velocity after the impact is "
           << td.old_contact_velocity_y << " m/s (must be > 0)";
      }
      os << at(td.t);
      violation(kind, td.t, os.str());
    }
    return kind;
  }

  bool stops() const { return settings_.contact_limits == SimulationSettings::ContactLimits::Stop; }
  const ContactMetrics& metrics() const { return m_; }

 private:
  void violation(const char* kind, double t, std::string text) {
    m_.first_violation = kind;
    m_.first_violation_time = t;
    m_.first_violation_text = std::move(text);
  }

  const SimulationSettings& settings_;
  ContactMetrics m_;
  bool sampled_ = false;
};

}  // namespace

bool stoppedShortOfResult(const SimulationResult& r) {
  return r.status == "error" || r.status == "wall-time-limit" || r.status == "timeseries-limit";
}

RunEnd runEnd(const gaits::Gait& gait, const SimulationSettings& settings) {
  if (settings.duration_s > 0) return {settings.duration_s, settings.duration_s};
  if (settings.mode != SimulationSettings::Mode::Walk) return {gait.stepDuration(0), gait.stepDuration(0)};
  // A gait that follows the state sets its own pace (a walk started from rest, or slowed by
  // uncertainty, takes longer than the orbit's period per step): the run ends at the last
  // touchdown, with ten times the planned duration as a cap.
  const double planned = gait.duration() + settings.touchdown_grace_s;
  return {planned, gait.stateDependent() ? 10.0 * gait.duration() + settings.touchdown_grace_s : planned};
}

SimulationResult simulateClosedLoop(const RobotDescription& robot, UncertaintyLevels levels, const gaits::Gait& gait,
                                    Controller& controller, const SimulationSettings& settings) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimulationResult result;
  for (const LinkData& link : robot.links) result.link_names.push_back(link.name);
  const bool walk = settings.mode == SimulationSettings::Mode::Walk;
  const double h = settings.sample_period_s;
  const double end_time = runEnd(gait, settings).latest_s;
  double phase_end_time = -1.0;  // state-following gait: when this step's phase reached 1

  PlantOptions plant_options;
  plant_options.simbody_accuracy = settings.integrator_accuracy;
  plant_options.closed_form_substeps = settings.plant_substeps;
  const std::unique_ptr<PlantBackend> plant = makePlant(settings.plant, robot, levels, plant_options);
  const bool wall_limited = settings.max_wall_time_s > 0.0;
  const auto wall_deadline =
      wall_limited ? wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(settings.max_wall_time_s))
                   : std::chrono::steady_clock::time_point::max();
  plant->setWallDeadline(wall_deadline);

  int step = 0;
  double step_start = 0.0;
  Point2 pivot_world = gait.pivot(0);
  {
    const gaits::GaitSample start = gait.sample(0, 0.0);
    plant->setState(gait.stance(0), start.q_d, start.qdot_d, 0.0);
  }
  controller.reset(NominalModel(plant->dynamics(), settings.stance_toe), true);
  result.diagnostic_names = controller.diagnosticNames();
  std::vector<double> diagnostics(result.diagnostic_names.size(), 0.0);
  // Where the observer's estimates are among the diagnostics, for RMS(Gamma - Gamma_hat).
  const int n = robot.dof();
  std::array<int, kMaxDof> gamma_hat_index, weight_norm_index;
  gamma_hat_index.fill(-1);
  weight_norm_index.fill(-1);
  for (std::size_t i = 0; i < result.diagnostic_names.size(); ++i)
    for (int j = 1; j < n; ++j) {
      if (result.diagnostic_names[i] == "Gamma_hat" + std::to_string(j)) gamma_hat_index[j] = static_cast<int>(i);
      if (result.diagnostic_names[i] == "W_norm" + std::to_string(j)) weight_norm_index[j] = static_cast<int>(i);
    }

  MetricsAccumulator metrics(n);
  ContactMonitor contact(settings);
  const char* contact_stop = nullptr;  // the violation that ends the run (contact_limits "stop")
  const std::string swing_point = "swing " + robot.contact(otherStance(robot.reference_stance)).point;
  // One allocation up front rather than a growing vector copied and paged in during the run.
  if (settings.keep_samples)
    result.records.reserve(static_cast<std::size_t>(
                               std::min(1e6, end_time / h / std::max(1, settings.record_every))) + 2);  // at most 1e6 up front
  long samples_in_step = 0;  // since this step's first sample: record_every keeps that one always
  ControlInput in;
  UncertaintyTerms uncertainty;
  VectorN qdd_actual;
  MassDistribution contact_distribution;  // its centre-of-mass part, for the contact force
  long k = 0;
  double t = 0.0;
  try {
    for (;; ++k) {
      t = k * h;
      in.t = t;
      in.dt = result.samples == 0 ? 0.0 : h;  // time since the controller's previous sample
      in.q = plant->q();
      in.qdot = plant->qdot();
      const BipedDynamics& dyn = plant->dynamics();

      if (wall_limited && std::chrono::steady_clock::now() > wall_deadline) {
        result.status = "wall-time-limit";
        std::ostringstream os;
        os << "the run took more than max_wall_time = " << settings.max_wall_time_s << " s of wall-clock time" << at(t);
        result.error = os.str();
        break;
      }
      if (!in.q.allFinite() || !in.qdot.allFinite()) throw RunStopped("state is not finite" + at(t));
      int fastest = 0;
      if (in.qdot.cwiseAbs().maxCoeff(&fastest) > settings.max_joint_speed_radps) {
        std::ostringstream os;
        os << "joint " << fastest << " speed " << in.qdot[fastest] << " rad/s exceeds max_joint_speed "
           << settings.max_joint_speed_radps << " rad/s" << at(t);
        throw RunStopped(os.str());
      }

      const Posture posture = dyn.posture(in.q, PostureParts::JointsAndContact);
      const ChainModel& chain = dyn.chain();
      const Point2 tip = posture.swing_contact;
      // The reference, sampled once per sample; how far the step has come is the time for a
      // time-based gait and the phase variable for one that follows the state (zero_dynamics_gait.hpp).
      const bool state_gait = gait.stateDependent();
      const gaits::GaitSample ref = state_gait ? gait.sampleAtState(step, t - step_start, in.q, in.qdot, dyn)
                                               : gait.sample(step, t - step_start);
      const double phase = state_gait ? ref.phase : (t - step_start) / gait.stepDuration(step);
      if (walk && phase > 0.5 && tip.y() <= 0.0) {
        const Point2 tip_velocity = pointJacobian(chain, chain.swing_contact, in.q) * in.qdot;
        if (tip_velocity.y() < 0.0) {
          TouchdownRecord td;
          td.step = step;
          td.t = t;
          td.planned_t = step_start + gait.stepDuration(step);
          td.x_world = pivot_world.x() + tip.x();
          td.planned_x = gait.pivot(step + 1).x();
          const ActualMasses masses = dyn.actualMasses(t);
          const ImpactResult impact = touchdownImpact(chain, masses.kg, in.q, in.qdot);
          td.impulse_Ns = impact.impulse_Ns;
          const char* impact_violation = contact.touchdown(td, impact);
          result.touchdowns.push_back(td);
          ++result.steps_completed;
          if (impact_violation && contact.stops()) {
            contact_stop = impact_violation;  // the toe did land: the touchdown counts, the impact is not physical
            break;
          }
          if (step + 1 == gait.stepCount()) break;  // the walk is over
          VectorN q_new, qdot_new;
          exchangeStance(chain, in.q, impact.qdot_plus, q_new, qdot_new);
          // The new pivot is on the ground: the toe tip's height at detection (under one
          // sample's travel) is dropped.
          pivot_world = Point2(td.x_world, 0.0);
          ++step;
          step_start = t;
          phase_end_time = -1.0;
          samples_in_step = 0;
          plant->setState(gait.stance(step), q_new, qdot_new, t);
          controller.reset(NominalModel(plant->dynamics(), settings.stance_toe), false);
          --k;  // redo this sample on the new stance
          continue;
        }
      }
      // Late: past the planned end by touchdown_grace (a time-based gait), or touchdown_grace after
      // the phase reached the step's end (a state-following gait, whose steps have no planned time).
      if (state_gait && phase >= 1.0 && phase_end_time < 0.0) phase_end_time = t;
      const bool late = state_gait ? phase_end_time >= 0.0 && t - phase_end_time > settings.touchdown_grace_s
                                   : t - step_start > gait.stepDuration(step) + settings.touchdown_grace_s;
      if (walk && late) {
        result.status = "no-touchdown";
        std::ostringstream os;
        os << "step " << step << " did not touch down within touchdown_grace " << settings.touchdown_grace_s << " s of "
           << (state_gait ? "its phase reaching the step's end" : "its planned end") << " (" << swing_point << " "
           << tip.y() << " m above ground)" << at(t);
        result.error = os.str();
        break;
      }
      // Every joint but the pivot, then the swing contact point.
      for (int j = 1; j <= n; ++j) {
        const Point2& point = j < n ? posture.joint[j] : posture.swing_contact;
        if (point.y() < -settings.fall_tolerance_m) {
          result.fell = true;
          result.fall_time = t;
          result.fall_point = j == n ? swing_point : "joint " + std::to_string(j);
          break;
        }
      }
      if (result.fell) {
        result.status = "fell";
        result.error = result.fall_point + " below the ground" + at(t);
        break;
      }

      in.reference.q = ref.q_d;
      in.reference.qdot = ref.qdot_d;
      in.reference.qddot = ref.qddot_d;
      const VectorN tau = controller.computeTorque(in);
      if (tau.size() != n)
        throw RunStopped("the controller returned " + std::to_string(tau.size()) + " torques for " + std::to_string(n) +
                         " joints" + at(t));
      controller.diagnostics(diagnostics);
      // The actual acceleration at the sample with tau held: the first stage of the advance
      // below, computed once.
      plant->startAcceleration(tau, qdd_actual);
      dyn.uncertaintyFromAcceleration(in.q, in.qdot, tau, qdd_actual, uncertainty);
      const ActualMasses masses = dyn.actualMasses(t);
      const Point2 contact_force =
          contactForce(chain, masses, contact_distribution, robot.gravity_mps2, in.q, in.qdot, qdd_actual);
      const char* contact_violation = contact.sample(t, step, contact_force);
      // Only the clamp policy can clamp; the other policies would have thrown in startAcceleration().
      if (robot.mass_policy == MassPolicy::Clamp) {
        for (int p = 0; p < n; ++p)
          if (masses.clamped_mask & (1u << p))
            result.clamped_links_mask |= static_cast<std::uint16_t>(1u << chain.physical_link[p]);
      }

      VectorN gamma_hat = VectorN::Zero(n);
      for (int j = 1; j < n; ++j)
        if (gamma_hat_index[j] >= 0) gamma_hat[j] = diagnostics[gamma_hat_index[j]];
      VectorN gamma = uncertainty.Gamma;
      gamma[0] = 0.0;  // joint 0 has no observer
      metrics.add(in.q - ref.q_d, tau, gamma, gamma_hat);
      for (int j = 1; j < n; ++j)
        if (weight_norm_index[j] >= 0) metrics.addWeightNorm(j, diagnostics[weight_norm_index[j]]);
      ++result.samples;
      // The metrics above use every sample; the records every record_every-th, the first of
      // each step (the post-impact state, for the Poincare iterates), the last when the run
      // reaches its duration, and a sample that ends it at a contact limit.
      const bool last_sample = t + 0.5 * h >= end_time || (contact_violation && contact.stops());
      const bool record =
          settings.keep_samples && (samples_in_step++ % std::max(1, settings.record_every) == 0 || last_sample);
      if (record && settings.max_records > 0 && static_cast<long>(result.records.size()) >= settings.max_records) {
        result.status = "timeseries-limit";
        result.error = "the time series reached its limit of " + std::to_string(settings.max_records) +
                       " rows (max_timeseries_bytes)" + at(t) + ", past the planned end " +
                       shortestText(runEnd(gait, settings).planned_s) + " s; raise record_every or max_timeseries_bytes";
        break;
      }
      if (record) {
        SampleRecord r;
        r.t = t;
        r.step = step;
        r.stance = gait.stance(step);
        r.q = in.q;
        r.q_d = ref.q_d;
        r.qdot = in.qdot;
        r.qdot_d = ref.qdot_d;
        r.tau = tau;
        r.gamma = uncertainty.Gamma;
        r.diagnostics = diagnostics;
        r.pivot_world = pivot_world;
        r.contact_force_N = contact_force;
        result.records.push_back(std::move(r));
      }
      // The violating sample is recorded (its force is in the time series), then the run ends.
      if (contact_violation && contact.stops()) {
        contact_stop = contact_violation;
        break;
      }

      if (t + 0.5 * h >= end_time) break;
      // Zero-order hold: tau is held over [t, t + h].
      plant->advance(tau, (k + 1) * h);
    }
  } catch (const WallTimeExceeded& e) {
    result.status = "wall-time-limit";
    result.error = "the run took more than max_wall_time = " + shortestText(settings.max_wall_time_s) +
                   " s of wall-clock time: " + e.what();
  } catch (const UnphysicalModelError& e) {
    result.status = "error";
    result.error = std::string("unphysical actual model: ") + e.what();
  } catch (const PlantStopped& e) {
    result.status = "error";
    result.error = e.what();
  } catch (const RunStopped& e) {
    result.status = "error";
    result.error = e.what();
  } catch (const std::exception& e) {
    result.status = "error";
    result.error = std::string(e.what()) + at(t);
  }
  if (contact_stop && result.status == "ok") {
    result.status = contact_stop;
    result.error = contact.metrics().first_violation_text;
  }
  result.end_time = t;
  result.metrics = metrics.result();
  result.contact = contact.metrics();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace biped
