// The engine's closed loop against two loops doing the same work (issue 24 item 1): the paper's
// single-support step (0.8 s, gait steady) of the nominal nine-link robot under computed-torque
// control with the passive toe (eq. (37)), zero-order hold at 0.25 ms, a fourth-order Runge-Kutta
// step per sample. As real-time factors (simulated s per CPU s, one core):
//   engine  simulateClosedLoop, as `biped simulate --controller ctc --set alpha=0 --set beta=0
//           --set mode=single-support --set plant=closed-form` runs it (monitors, records, metrics);
//           and the paper's scenario the same way (iabc, alpha = beta = 1: the uncertain plant);
//           and the first without its time series (keep_samples = false, as sweeps run): what
//           recording every sample costs;
//   direct  the same written directly on the project's kernels, nothing else: the gait's sample,
//           the sample's trigonometry once and the nominal M, C, G, F from it
//           (absoluteAngleTrig, BipedDynamics::nominal), torqueWithPassiveToe, and RK4 of
//           M qdd = tau - C - G - F with the plant's Cholesky kernel (FixedCholesky) per stage,
//           the sample's terms serving the first stage too (as the engine's do on the nominal
//           plant): this design's limit for the motion alone;
//   direct with outputs  the same plus what the CLI run computes from every sample besides the
//           motion, written directly too: the fall check on the joints' and swing contact's
//           heights, the ground's force, the tracking and contact metrics, and a time series of
//           t, q, q_d, qdot, qdot_d, tau and the force in one buffer allocated per run;
//   mujoco  the same law on MuJoCo's M, bias and passive forces (mj_forward, mj_fullM) and
//           MuJoCo's RK4 (mj_step) as the plant, on the nine-link MJCF that `biped export` writes.
// Each loop's final state is checked against the engine's (counter `final_q_difference`, rad):
// the three do the same work. Run: scripts/bench_reference_loops.sh (interleaved rounds, ratios).
#include "biped/model/fixed_cholesky.hpp"
#include "biped/model/robot_export.hpp"
#include "controllers/underactuation.hpp"
#include "experiments/engine/session.hpp"

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

using namespace biped;

namespace {

constexpr double kPeriod = 2.5e-4;  // s, paper.toml's sample_period

// The engine's run, prepared as `biped simulate` prepares it: the same work (nominal plant, CTC),
// or the paper's scenario (IABC on the uncertain plant, alpha = beta = 1).
struct EngineRun {
  Session session;
  Scenario scenario;
  PreparedRun prepared;
  explicit EngineRun(bool paper = false, bool keep_samples = true) : scenario(loadScenario(paperScenarioPath())) {
    for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
             {"controller", paper ? "iabc" : "ctc"}, {"gait", "steady"}, {"alpha", paper ? "1" : "0"},
             {"beta", paper ? "1" : "0"}, {"mode", "single-support"}, {"plant", "closed-form"},
             {"plant_substeps", "1"}, {"sample_period", "0.00025"}})
      applyScenarioSetting(scenario, key, value);
    scenario.simulation.keep_samples = keep_samples;
    prepared = session.prepare(scenario);
  }
  SimulationResult run() const {
    return simulateClosedLoop(prepared.robot, scenario.levels, *prepared.gait, *prepared.controller, scenario.simulation);
  }
};

const EngineRun& engine() {
  static const EngineRun e;
  return e;
}

VectorN gains(const char* name) {
  std::istringstream in(engine().prepared.configuration["controller"]["parameters"][name].get<std::string>());
  VectorN g(8);
  for (int i = 0; i < 8; ++i) {
    in >> g[i];
    in.ignore(1);
  }
  return g;
}

// The engine's final state, for the check of the other loops.
const VectorN& engineFinalQ() {
  static const VectorN q = [] {
    const SimulationResult r = engine().run();
    if (r.status != RunStatus::Ok) throw std::runtime_error("the engine's run ended with " + toString(r.status));
    return r.records.back().q;
  }();
  return q;
}

// The computed-torque command of the actuated joints: u = qdd_d + Kd e' + Kp e.
VectorN ctcCommand(const gaits::GaitSample& r, const VectorN& q, const VectorN& qdot, const VectorN& kp, const VectorN& kd) {
  return r.qddot_d.tail(8) + kd.cwiseProduct(r.qdot_d.tail(8) - qdot.tail(8)) + kp.cwiseProduct(r.q_d.tail(8) - q.tail(8));
}

int samplesOfTheStep(const gaits::Gait& gait) { return static_cast<int>(std::lround(gait.stepDuration(0) / kPeriod)); }

enum class EngineCase { CtcNominal, CtcNominalNoRecords, IabcPaper };

void engineLoop(benchmark::State& st, EngineCase which) {
  static const EngineRun paper_run(true), no_records(false, false);
  const EngineRun& e = which == EngineCase::IabcPaper ? paper_run
                       : which == EngineCase::CtcNominalNoRecords ? no_records
                                                                  : engine();
  double simulated_s = 0.0;
  for (auto _ : st) {
    const SimulationResult r = e.run();
    simulated_s += r.end_time;
    benchmark::DoNotOptimize(r.metrics);
  }
  st.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}

// What the CLI run computes from a sample besides the motion, for the direct loop with outputs.
struct DirectOutputs {
  static constexpr int kRow = 1 + 5 * 9 + 2;  // t, q, q_d, qdot, qdot_d, tau, contact force
  std::vector<double> rows;
  Eigen::Matrix<double, 9, 1> sum_sq_error = Eigen::Matrix<double, 9, 1>::Zero(), max_error = sum_sq_error,
                              peak_torque = sum_sq_error;
  double min_normal_force_N = std::numeric_limits<double>::infinity(), peak_friction_ratio = 0.0;
  bool fell = false;

  // samples = 0: the motion alone, nothing kept.
  explicit DirectOutputs(int samples) {
    if (samples > 0) rows.reserve(static_cast<std::size_t>(samples + 1) * kRow);
  }
  void fallCheck(const Posture& posture, double tolerance_m) {
    for (int i = 0; i < 9; ++i) fell = fell || posture.joint[i].y() < -tolerance_m;
    fell = fell || posture.swing_contact.y() < -tolerance_m;
  }
  void add(double t, const VectorN& q, const VectorN& qdot, const gaits::GaitSample& r, const VectorN& tau,
           const Point2& force_N) {
    for (int j = 0; j < 9; ++j) {
      const double error = q[j] - r.q_d[j];
      sum_sq_error[j] += error * error;
      max_error[j] = std::max(max_error[j], std::abs(error));
      peak_torque[j] = std::max(peak_torque[j], std::abs(tau[j]));
    }
    min_normal_force_N = std::min(min_normal_force_N, force_N.y());
    peak_friction_ratio = std::max(peak_friction_ratio, std::abs(force_N.x()) / force_N.y());
    rows.push_back(t);
    for (const VectorN* v : {&q, &r.q_d, &qdot, &r.qdot_d, &tau}) rows.insert(rows.end(), v->data(), v->data() + 9);
    rows.push_back(force_N.x());
    rows.push_back(force_N.y());
  }
};

enum class DirectCase { MotionOnly, WithOutputs };

void directLoop(benchmark::State& st, DirectCase which) {
  const EngineRun& e = engine();
  const gaits::Gait& gait = *e.prepared.gait;
  const BipedDynamics dynamics(e.prepared.robot, gait.stance(0), e.scenario.levels);
  const VectorN kp = gains("Kp"), kd = gains("Kd");
  const int samples = samplesOfTheStep(gait);
  const bool outputs = which == DirectCase::WithOutputs;
  const ActualMasses masses = dynamics.actualMasses(0.0);
  BipedDynamics::ContactScratch scratch;
  AngleTrig trig;
  DynamicsTerms terms(9);
  FixedCholesky<9> cholesky;
  VectorN q(9), qdot(9);
  const auto solve = [&](const VectorN& tau, VectorN& qdd) {
    cholesky.compute(fixedView<9>(terms.M));
    cholesky.solve(VectorN(tau - terms.C - terms.G - terms.F), qdd);
  };
  const auto acceleration = [&](const VectorN& at_q, const VectorN& at_qdot, const VectorN& tau, VectorN& qdd) {
    dynamics.nominal(at_q, at_qdot, terms);
    solve(tau, qdd);
  };
  double simulated_s = 0.0;
  for (auto _ : st) {
    const gaits::GaitSample start = gait.sample(0, 0.0);
    q = start.q_d;
    qdot = start.qdot_d;
    VectorN k1q(9), k1v(9), k2q(9), k2v(9), k3q(9), k3v(9), k4q(9), k4v(9);
    DirectOutputs out(outputs ? samples : 0);
    for (int k = 0; k <= samples; ++k) {
      const gaits::GaitSample r = gait.sample(0, k * kPeriod);
      absoluteAngleTrig(dynamics.chain(), q, trig);  // the sample's, for the terms and the outputs
      dynamics.nominal(trig, qdot, terms);
      if (outputs)
        out.fallCheck(dynamics.posture(trig, PostureParts::JointsAndContact), e.scenario.simulation.fall_tolerance_m);
      const VectorN tau = torqueWithPassiveToe(terms, ctcCommand(r, q, qdot, kp, kd)).tau;
      solve(tau, k1v);  // the terms at the sample: RK4's first stage
      if (outputs) out.add(k * kPeriod, q, qdot, r, tau, dynamics.contactForce(masses, trig, qdot, k1v, scratch));
      if (k == samples) break;
      k1q = qdot;
      k2q = qdot + 0.5 * kPeriod * k1v;
      acceleration(q + 0.5 * kPeriod * k1q, k2q, tau, k2v);
      k3q = qdot + 0.5 * kPeriod * k2v;
      acceleration(q + 0.5 * kPeriod * k2q, k3q, tau, k3v);
      k4q = qdot + kPeriod * k3v;
      acceleration(q + kPeriod * k3q, k4q, tau, k4v);
      q += kPeriod / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      qdot += kPeriod / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    simulated_s += samples * kPeriod;
    if (out.fell) throw std::runtime_error("the direct loop's robot fell");
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(out);
  }
  st.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  st.counters["final_q_difference"] = (q - engineFinalQ()).cwiseAbs().maxCoeff();
}

void mujocoLoop(benchmark::State& st) {
  const EngineRun& e = engine();
  const gaits::Gait& gait = *e.prepared.gait;
  const std::string path = std::filesystem::temp_directory_path() / ("bench_reference_loops_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(path) << exportMjcf(e.prepared.robot->description(), gait.stance(0));
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(path);
  if (!m) {
    st.SkipWithError((std::string("MuJoCo cannot load the exported MJCF: ") + error).c_str());
    return;
  }
  m->opt.timestep = kPeriod;
  m->opt.integrator = mjINT_RK4;
  mjData* d = mj_makeData(m);
  const VectorN kp = gains("Kp"), kd = gains("Kd");
  const int samples = samplesOfTheStep(gait);
  DynamicsTerms terms(9);
  VectorN q(9), qdot(9);
  Eigen::Matrix<double, 9, 9, Eigen::RowMajor> full;
  double simulated_s = 0.0;
  for (auto _ : st) {
    mj_resetData(m, d);
    const gaits::GaitSample start = gait.sample(0, 0.0);
    for (int i = 0; i < 9; ++i) d->qpos[i] = start.q_d[i], d->qvel[i] = start.qdot_d[i];
    for (int k = 0; k <= samples; ++k) {
      mj_forward(m, d);
      for (int i = 0; i < 9; ++i) q[i] = d->qpos[i], qdot[i] = d->qvel[i];
      mj_fullM(m, full.data(), d->qM);
      terms.M = full;
      for (int i = 0; i < 9; ++i) terms.C[i] = d->qfrc_bias[i], terms.G[i] = 0.0, terms.F[i] = -d->qfrc_passive[i];
      const gaits::GaitSample r = gait.sample(0, k * kPeriod);
      const VectorN tau = torqueWithPassiveToe(terms, ctcCommand(r, q, qdot, kp, kd)).tau;
      if (k == samples) break;
      for (int i = 0; i < 9; ++i) d->qfrc_applied[i] = tau[i];
      mj_step(m, d);
    }
    simulated_s += samples * kPeriod;
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  st.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  st.counters["final_q_difference"] = (q - engineFinalQ()).cwiseAbs().maxCoeff();
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace

BENCHMARK_CAPTURE(engineLoop, ctc_nominal, EngineCase::CtcNominal)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(engineLoop, ctc_nominal_no_records, EngineCase::CtcNominalNoRecords)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(engineLoop, iabc_paper, EngineCase::IabcPaper)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(directLoop, motion_only, DirectCase::MotionOnly)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(directLoop, with_outputs, DirectCase::WithOutputs)->Unit(benchmark::kMillisecond);
BENCHMARK(mujocoLoop)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
