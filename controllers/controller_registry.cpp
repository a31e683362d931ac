#include "controllers/controller_registry.hpp"

#include "biped/support/number_text.hpp"
#include "controllers/adaptive_backstepping.hpp"
#include "controllers/computed_torque.hpp"

#include <filesystem>

namespace biped {

namespace {


std::string listText(const ActuatedVector& v) {
  std::string text;
  for (int i = 0; i < v.size(); ++i) text += (i ? "," : "") + shortestText(v[i]);
  return text;
}

ActuatedVector actuatedList(const ParameterSet& p, const std::string& name) {
  const std::vector<double>& values = p.realList(name);  // length checked by the spec
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// The parameter specs have inclusive bounds; these must be strictly positive.
double positiveReal(const ParameterSet& p, const std::string& name, const std::string& owner) {
  const double v = p.real(name);
  if (!(v > 0.0))
    throw ParameterError(owner + ": parameter '" + name + "' = '" + p.asText().at(name) + "' must be > 0");
  return v;
}

// The shared joint-0 law's gains (underactuation.hpp), used only with an actuated stance toe.
std::vector<ParameterSpec> stanceToeParameters(const StanceToeGains& defaults) {
  return {
      realParameter("toe_kp", defaults.kp, "1/s^2",
                    "actuated stance toe only: kp of u_0 = q0d'' + kd (q0d' - q0') + kp (q0d - q0)", 0.0),
      realParameter("toe_kd", defaults.kd, "1/s", "actuated stance toe only: kd of the joint-0 law", 0.0),
  };
}

StanceToeGains stanceToeGains(const ParameterSet& p) { return {p.real("toe_kp"), p.real("toe_kd")}; }

// "joints q1..q4 (stance_knee, ...)": which entry of a per-joint list is which joint.
std::string jointListText(const RobotDescription& robot) {
  std::string names;
  for (int j = 1; j < robot.dof(); ++j) names += (j > 1 ? ", " : "") + robot.joints[j].name;
  return "joints q1..q" + std::to_string(robot.dof() - 1) + " (" + names + ")";
}

std::vector<ParameterSpec> backsteppingParameters(const ControllerGainDefaults& g, const RobotDescription& robot) {
  const int actuated = robot.dof() - 1;
  return {
      realListParameter("K1", listText(g.K1), "1/s",
                        "K1 of eqs. (8), (22): Z2 = Z1' + K1 Z1, " + jointListText(robot) + " (paper: positive definite)",
                        actuated, 0.0),
      realListParameter("K2", listText(g.K2), "1/s", "K2 of eq. (22), " + jointListText(robot) + " (paper: positive definite)",
                        actuated, 0.0),
  };
}

std::vector<ParameterSpec> observerParameters(const ControllerGainDefaults& g, const RobotDescription& robot) {
  const AdaptationSettings a;
  return {
      realListParameter("lambda", listText(g.lambda), "",
                        "adaptation gains lambda_l of eq. (23), one per SRWNN (0 freezes that network), " +
                            jointListText(robot) + "; one value: the same for every network",
                        -1, 0.0),
      realParameter("sigma", g.sigma, "",
                    "leakage gain: sigma of eq. (23) (sigma-modification), or of |Z2| sigma (e-modification); unused "
                    "with projection",
                    0.0),
      textParameter("robust_modification", "sigma", enumChoices(kRobustModificationNames),
                    "robust term of the adaptation law (Remark 1): sigma: -sigma lambda W; e-modification: "
                    "-sigma lambda |Z2| W; projection: no leakage, W kept in ||W|| <= weight_bound"),
      realParameter("weight_bound", a.weight_bound, "",
                    "radius k_w (> 0) of the weight ball K_W (Assumption 3) used by robust_modification = projection",
                    0.0),
      realParameter("d_floor", a.d_floor, "",
                    "lower bound (> 0) of every dilation d_jk, applied at initialization and after each adaptation step",
                    0.0),
      textParameter("derivative", "truncated", enumChoices(kSrwnnDerivativeNames),
                    "dGamma_hat/dW: truncated holds the memory phi_jk(N-1) fixed (docs/controllers.md, \"The SRWNN, "
                    "eqs. (2)-(4)\"); recursive carries the exact sensitivities through the recurrence"),
      integerParameter("seed", 1, "seed of the initial SRWNN weights (std::mt19937_64, all the networks in joint order)",
                       0, 9007199254740992L),
      realListParameter("init_weight_range", shortestText(g.initialization.weight_min) + "," +
                                                 shortestText(g.initialization.weight_max),
                        "", "initial a_k, m_jk, w_j uniform in [min, max]", 2),
      realParameter("init_d_max", g.initialization.d_max, "", "initial d_jk uniform in (0, init_d_max], init_d_max > 0",
                    0.0),
      realParameter("init_theta", g.initialization.theta, "", "initial self-feedback weights theta_jk"),
      textParameter("on_exchange", "keep", {"keep", "reinitialize"},
                    "at a stance exchange: keep what the networks learned (network l stays with chain joint l), or "
                    "go back to the seeded initial weights"),
      textParameter("adaptation_normalization", "none", enumChoices(kAdaptationNormalizationNames),
                    "not the paper's: none: eq. (23) as printed; normalized: the gradient term divided by "
                    "1 + |Theta|^2, W' = lambda Theta Z2 / (1 + |Theta|^2) - leakage"),
      textParameter("input_scaling", "none", enumChoices(kSrwnnInputScalingNames),
                    "not the paper's: none: network inputs (q_l, q_l') raw; joint_range: ((q_l - c_l) / h_l, "
                    "q_l' / h_l) with c_l, h_l the centre and half-width of joint l's limits in the robot file "
                    "(a joint without two finite limits keeps its raw inputs)"),
      realListParameter("output_scale", "1", "rad/s^2",
                        "not the paper's: Gamma_hat_l = s_l y_l (the adaptation uses the gradient s_l Theta_l); one "
                        "factor for every network or one per actuated joint, each > 0; 1: the paper",
                        -1, 0.0),
  };
}

AdaptiveBacksteppingSettings backsteppingSettings(const ParameterSet& p, bool observer) {
  AdaptiveBacksteppingSettings s;
  s.K1 = actuatedList(p, "K1");
  s.K2 = actuatedList(p, "K2");
  s.toe = stanceToeGains(p);
  s.observer = observer;
  if (!observer) return s;
  const std::vector<double>& lambda = p.realList("lambda");
  if (lambda.size() == 1) {
    s.lambda = ActuatedVector::Constant(s.K1.size(), lambda[0]);
  } else {
    if (static_cast<Eigen::Index>(lambda.size()) != s.K1.size())
      throw ParameterError("controller 'iabc': parameter 'lambda' = '" + p.asText().at("lambda") + "' has " +
                           std::to_string(lambda.size()) + " entries; give one value or " +
                           std::to_string(s.K1.size()) + " (a list of " + std::to_string(s.K1.size()) +
                           ", one per actuated joint)");
    s.lambda = actuatedList(p, "lambda");
  }
  s.adaptation.sigma = p.real("sigma");
  s.adaptation.modification = robustModificationFromString(p.text("robust_modification"));
  const std::string owner = "controller 'iabc'";
  s.adaptation.weight_bound = positiveReal(p, "weight_bound", owner);
  s.adaptation.d_floor = positiveReal(p, "d_floor", owner);
  s.derivative = srwnnDerivativeFromString(p.text("derivative"));
  s.seed = static_cast<std::uint64_t>(p.integer("seed"));
  const std::vector<double>& range = p.realList("init_weight_range");
  if (!(range[0] <= range[1]))
    throw ParameterError(owner + ": parameter 'init_weight_range' = '" + p.asText().at("init_weight_range") +
                         "' must be min,max with min <= max");
  s.initialization.weight_min = range[0];
  s.initialization.weight_max = range[1];
  s.initialization.d_max = positiveReal(p, "init_d_max", owner);
  s.initialization.theta = p.real("init_theta");
  s.reinitialize_on_exchange = p.text("on_exchange") == "reinitialize";
  s.adaptation.normalization = adaptationNormalizationFromString(p.text("adaptation_normalization"));
  s.input_scaling = srwnnInputScalingFromString(p.text("input_scaling"));
  const std::vector<double>& scale = p.realList("output_scale");
  if (scale.size() != 1 && static_cast<Eigen::Index>(scale.size()) != s.K1.size())
    throw ParameterError(owner + ": parameter 'output_scale' = '" + p.asText().at("output_scale") + "' has " +
                         std::to_string(scale.size()) + " entries; give one factor or " +
                         std::to_string(s.K1.size()) + " (one per actuated joint)");
  for (double v : scale)
    if (!(v > 0.0))
      throw ParameterError(owner + ": parameter 'output_scale' = '" + p.asText().at("output_scale") +
                           "' must be > 0 (one factor, or one per actuated joint)");
  s.output_scale = actuatedList(p, "output_scale");
  return s;
}

}  // namespace

void registerBuiltinControllers(ControllerRegistry& registry) {
  registerBuiltinControllers(registry, loadRobotDescription(defaultRobotPath()));
}

void registerBuiltinControllers(ControllerRegistry& registry, const RobotDescription& robot, std::string gains_path,
                                std::string stance_toe_gains_path) {
  const bool default_files = gains_path.empty() && stance_toe_gains_path.empty();
  if (gains_path.empty()) gains_path = defaultControllerGainsPath(robot);
  if (stance_toe_gains_path.empty()) stance_toe_gains_path = defaultStanceToeGainsPath(robot);
  // A robot without gains files (a new or imported one) still runs controllers written in Python
  // and plugins; the built-ins are listed, and asking for one says which file it needs.
  if (default_files && !std::filesystem::exists(gains_path) && !std::filesystem::exists(stance_toe_gains_path)) {
    for (const char* name : {"ctc", "iabc", "backstepping", "ctc_matched"}) {
      const std::string message = "controller '" + std::string(name) + "' needs the gains files of robot '" + robot.name +
                                  "', " + gains_path + " and " + stance_toe_gains_path +
                                  ", which do not exist (docs/robot-file.md, \"The gains files\"); write them, or run "
                                  "a controller written in Python or a plugin";
      registry.add({name, "unavailable: robot '" + robot.name + "' has no gains files", {},
                    [message](const ParameterSet&) -> std::unique_ptr<Controller> { throw GainsFileError(message); }});
    }
    return;
  }
  const ControllerGainDefaults g = loadControllerGains(robot, gains_path, stance_toe_gains_path);
  const int actuated = robot.dof() - 1;
  std::vector<ControllerRegistry::Entry> entries;
  std::vector<ParameterSpec> ctc = {
      realListParameter("Kp", listText(g.Kp), "1/s^2", "proportional gains, " + jointListText(robot), actuated, 0.0),
      realListParameter("Kd", listText(g.Kd), "1/s", "derivative gains, " + jointListText(robot), actuated, 0.0)};
  for (ParameterSpec& s : stanceToeParameters(g.toe_ctc)) ctc.push_back(std::move(s));
  entries.push_back({"ctc",
                     "computed-torque control, u = q_d'' + Kd (q_d' - q') + Kp (q_d - q), joint 0 by eq. (37)",
                     ctc,
                     [](const ParameterSet& p) -> std::unique_ptr<Controller> {
                       return std::make_unique<ComputedTorqueController>(
                           ComputedTorqueGains{actuatedList(p, "Kp"), actuatedList(p, "Kd"), stanceToeGains(p)}, "ctc");
                     }});

  std::vector<ParameterSpec> iabc = backsteppingParameters(g, robot);
  for (ParameterSpec& s : observerParameters(g, robot)) iabc.push_back(std::move(s));
  for (ParameterSpec& s : stanceToeParameters(g.toe_iabc)) iabc.push_back(std::move(s));
  std::vector<ParameterSpec> backstepping = backsteppingParameters(g, robot);
  for (ParameterSpec& s : stanceToeParameters(g.toe_iabc)) backstepping.push_back(std::move(s));
  entries.push_back({"iabc",
                     "intelligent adaptive backstepping (eqs. 22, 23, 36-38) with one SRWNN uncertainty observer per "
                     "actuated joint",
                     iabc, [](const ParameterSet& p) -> std::unique_ptr<Controller> {
                       return std::make_unique<AdaptiveBacksteppingController>(backsteppingSettings(p, true));
                     }});

  entries.push_back({"backstepping",
                     "ablation: the iabc law with Gamma_hat = 0 (no SRWNN), eqs. (14), (36)-(38)",
                     backstepping, [](const ParameterSet& p) -> std::unique_ptr<Controller> {
                       return std::make_unique<AdaptiveBacksteppingController>(backsteppingSettings(p, false));
                     }});

  // The same parameters as backstepping's: the matched gains follow iabc's K1, K2 (and a --set of them).
  entries.push_back({"ctc_matched",
                     "computed-torque control at the backstepping law's closed-loop poles: Kp = K1 K2 + 1, "
                     "Kd = K1 + K2 from iabc's K1, K2 (e'' + (K1 + K2) e' + (K1 K2 + 1) e = 0 on the nominal model)",
                     backstepping,
                     [](const ParameterSet& p) -> std::unique_ptr<Controller> {
                       return std::make_unique<ComputedTorqueController>(
                           matchedComputedTorqueGains(actuatedList(p, "K1"), actuatedList(p, "K2"), stanceToeGains(p)),
                           "ctc_matched");
                     }});

  // A default outside its parameter's range (a negative gain in the file) is the file's fault:
  // say so now, not at the first run.
  for (const auto& e : entries) {
    try {
      resolveParameters(e.parameters, {}, "controller '" + e.name + "'");
    } catch (const ParameterError& error) {
      throw GainsFileError(gains_path + " / " + stance_toe_gains_path + ": invalid default: " + error.what());
    }
  }
  for (auto& e : entries) registry.add(std::move(e));
}

}  // namespace biped
