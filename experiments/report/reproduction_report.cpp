// report.md of `biped reproduce` and the walk picture. Every number and every statement of the
// report is computed from the runs' summaries and resolved configurations: nothing in here
// knows what the result of the paper's scenario is.
#include "experiments/report/reproduction_report.hpp"

#include "biped/model/chain_geometry.hpp"
#include "experiments/engine/scenario.hpp"
#include "experiments/report/svg_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

namespace biped {

namespace {

using Json = nlohmann::ordered_json;

// Four significant digits: the precision of every number in the tables (tests compare with it).
std::string sci(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

std::string num(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// A number or a comma-separated list of numbers with at most ten significant digits (computed
// values such as a gait's fitted posture, shortest in the echo, can carry 17); other text as it is.
std::string tidy(const std::string& s) {
  std::string out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') return s;
    char b[48];
    std::snprintf(b, sizeof b, "%.10g", v);
    out += (out.empty() ? "" : ",") + std::string(b);
  }
  return out.empty() ? s : out;
}

std::string text(const Json& v) { return v.is_string() ? tidy(v.get<std::string>()) : v.dump(); }


double at(const Json& summary, const char* key, int joint) { return summary.at(key).at(joint - 1).get<double>(); }

// The robot's joint count n, from a summary's per-actuated-joint lists.
int jointCount(const Json& summary) { return static_cast<int>(summary.at("rms_error").size()) + 1; }

struct Extremum {
  double value = -std::numeric_limits<double>::infinity();
  int joint = 0;
};

Extremum worst(const Json& summary, const char* key) {
  Extremum e;
  for (int j = 1; j < jointCount(summary); ++j)
    if (at(summary, key, j) > e.value) e = {at(summary, key, j), j};
  return e;
}

Extremum peakTorque(const Json& summary) {
  Extremum e;
  for (int j = 1; j < jointCount(summary); ++j) {
    const double v = summary.at("peak_abs_torque").at(j).get<double>();
    if (v > e.value) e = {v, j};
  }
  return e;
}

double gammaRatio(const Json& summary, int joint) {
  const double g = at(summary, "rms_gamma", joint);
  return g > 0 ? at(summary, "rms_gamma_minus_gamma_hat", joint) / g : std::numeric_limits<double>::quiet_NaN();
}

const Json& configuration(const ReproducedRun& r) { return r.summary.at("configuration"); }

// A scenario-level key, once if every run has the same value, else per run.
std::string scenarioValue(const std::vector<ReproducedRun>& runs, const std::string& key, const std::string& unit = "") {
  std::set<std::string> values;
  for (const auto& r : runs) values.insert(text(configuration(r).at(key)));
  const std::string suffix = unit.empty() ? "" : " " + unit;
  if (values.size() == 1) return "`" + *values.begin() + "`" + suffix;
  std::string out;
  for (const auto& r : runs) out += (out.empty() ? "" : "; ") + r.controller + ": `" + text(configuration(r).at(key)) + "`" + suffix;
  return out;
}

std::vector<double> jointValues(const RobotDescription& robot, double JointData::*value) {
  std::vector<double> out;
  for (const JointData& joint : robot.joints) out.push_back(joint.*value);
  return out;
}

std::string list(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ", ") + num(x);
  return "[" + out + "]";
}

// A number of a summary, or "-" when it is null (no sample, no violation).
std::string sciOrDash(const Json& v) { return v.is_null() ? "-" : sci(v.get<double>()); }
std::string numOrDash(const Json& v) { return v.is_null() ? "-" : num(v.get<double>()); }

// The stance contact against what the ground can supply (summary "contact").
void contactTable(std::ostringstream& md, const std::vector<ReproducedRun>& runs) {
  md << "Stance contact (the ground's force on the stance toe tip, F = sum_i m_i a_com_i + m g of the actual plant at every "
        "sample; friction coefficient mu "
     << scenarioValue(runs, "friction_coefficient") << ", min normal force " << scenarioValue(runs, "min_normal_force", "N")
     << ", contact limits " << scenarioValue(runs, "contact_limits")
     << " (stop: the first violation ends the run with its status; record: it is only reported)):\n\n"
     << "| controller | min F_y (N) | at t (s) | peak abs F_x / F_y | at t (s) | samples beyond the limits | touchdowns beyond "
        "the limits | first violation |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const Json& c = r.summary.at("contact");
    md << "| " << r.controller << " | " << sciOrDash(c.at("min_normal_force")) << " | " << numOrDash(c.at("min_normal_force_time"))
       << " | " << sciOrDash(c.at("peak_friction_ratio")) << " | " << numOrDash(c.at("peak_friction_ratio_time")) << " | "
       << c.at("violating_samples").get<long>() << " | " << c.at("violating_touchdowns").get<int>() << " | "
       << (c.at("first_violation").is_null() ? std::string("none")
                                             : "`" + c.at("first_violation").get<std::string>() + "` at t = " +
                                                   num(c.at("first_violation_time").get<double>()) + " s")
       << " |\n";
  }
  md << "\n";
  for (const auto& r : runs) {
    const Json& c = r.summary.at("contact");
    if (!c.at("first_violation").is_null())
      md << "- " << r.controller << ": first beyond the contact limits: " << c.at("first_violation_text").get<std::string>()
         << ".\n";
  }
  md << "\n";
}

void resultsTables(std::ostringstream& md, const std::vector<ReproducedRun>& runs) {
  md << "## Results\n\n"
     << "Per joint (errors are actual minus desired over the whole run; RMS(Gamma - Gamma_hat)/RMS(Gamma) is 1 when the "
        "observer removes none of the uncertainty, 0 when it is exact; `-` for a controller without observer):\n\n"
     << "| controller | joint | RMS error (rad) | max abs error (rad) | peak abs torque (N m) | RMS Gamma (rad/s^2) | "
        "RMS(Gamma - Gamma_hat)/RMS(Gamma) |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs)
    for (int j = 1; j < jointCount(r.summary); ++j)
      md << "| " << r.controller << " | q" << j << " | " << sci(at(r.summary, "rms_error", j)) << " | "
         << sci(at(r.summary, "max_abs_error", j)) << " | " << sci(r.summary.at("peak_abs_torque").at(j).get<double>())
         << " | " << sci(at(r.summary, "rms_gamma", j)) << " | " << (!r.has_network ? "-" : std::isfinite(gammaRatio(r.summary, j)) ? sci(gammaRatio(r.summary, j)) : "n/a (Gamma = 0)")
         << " |\n";
  md << "\nPer run (q0 is the stance-toe angle, stance toe " << scenarioValue(runs, "stance_toe")
     << " (passive: tau0 = 0, as in the paper; actuated: the extension's toe moment tau0); the planned q0 is the gait's; "
        "peak abs torque over tau1..tau8):\n\n"
     << "| controller | status | steps completed | touchdowns | fell | end time (s) | q0 planned at end (rad) | q0 actual at "
        "end (rad) | RMS q0 - q0_d (rad) | max abs q0 - q0_d (rad) | worst RMS error (rad) | peak abs torque (N m) | "
        "peak abs toe moment tau0 (N m) | clamped links | wall time (s) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const Json& s = r.summary;
    const Extremum w = worst(s, "rms_error");
    const Extremum p = peakTorque(s);
    std::string clamped;
    for (const auto& l : s.at("clamped_links")) clamped += (clamped.empty() ? "" : ", ") + l.get<std::string>();
    md << "| " << r.controller << " | " << s.at("status").get<std::string>() << " | " << s.at("steps_completed").get<int>()
       << " | " << s.at("touchdowns").size() << " | "
       << (s.at("fell").get<bool>() ? "yes, t = " + num(s.at("fall_time").get<double>()) + " s" : std::string("no")) << " | "
       << num(s.at("end_time").get<double>()) << " | " << num(r.q0_planned_end) << " | " << num(r.q0_end) << " | "
       << sci(s.at("stance_toe_angle").at("rms_actual_minus_planned").get<double>()) << " | "
       << sci(s.at("stance_toe_angle").at("max_abs_actual_minus_planned").get<double>()) << " | " << sci(w.value) << " (q"
       << w.joint << ") | " << sci(p.value) << " (q" << p.joint << ") | " << sci(s.at("peak_abs_torque").at(0).get<double>())
       << " | " << (clamped.empty() ? "none" : clamped) << " | "
       << num(s.at("wall_time").get<double>()) << " |\n";
  }
  md << "\n";
  for (const auto& r : runs) {
    const Json& s = r.summary;
    md << "- " << r.controller << ": status `" << s.at("status").get<std::string>() << "`";
    if (!s.at("error").get<std::string>().empty()) md << ": " << s.at("error").get<std::string>();
    md << ".\n";
  }
  md << "\n";
  contactTable(md, runs);
  if (std::none_of(runs.begin(), runs.end(), [](const ReproducedRun& r) { return !r.summary.at("touchdowns").empty(); })) {
    md << "No run has a touchdown.\n\n";
    return;
  }
  md << "Touchdowns (the swing toe tip reaching the ground; x of the toe tip in the world, planned by the gait; the old "
        "stance toe's vertical velocity right after the impact, which must be positive for it to leave the ground; whether "
        "the impulse on the new contact lies in the friction cone):\n\n"
     << "| controller | step | t (s) | planned t (s) | t - planned (s) | x (m) | planned x (m) | x - planned (m) | old toe "
        "v_y after impact (m/s) | impulse in friction cone |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs)
    for (const auto& td : r.summary.at("touchdowns")) {
      const double t = td.at("t").get<double>(), pt = td.at("planned_t").get<double>();
      const double x = td.at("x").get<double>(), px = td.at("planned_x").get<double>();
      md << "| " << r.controller << " | " << td.at("step").get<int>() << " | " << num(t) << " | " << num(pt) << " | "
         << sci(t - pt) << " | " << num(x) << " | " << num(px) << " | " << sci(x - px) << " | "
         << sci(td.at("old_contact_velocity_y").get<double>()) << " | "
         << (td.at("impulse_in_friction_cone").get<bool>() ? "yes" : "no") << " |\n";
    }
  md << "\n";
}

const ReproducedRun* runNamed(const std::vector<ReproducedRun>& runs, const std::string& name) {
  for (const auto& r : runs)
    if (r.controller == name) return &r;
  return nullptr;
}

// With ctc_matched (CTC at the backstepping law's poles) among the runs, the error ratios split
// into what the gains do (ctc against ctc_matched) and what the method does at equal poles.
void gainsAgainstMethod(std::ostringstream& md, const std::vector<ReproducedRun>& runs) {
  const ReproducedRun* matched = runNamed(runs, "ctc_matched");
  if (!matched) return;
  const Json& p = configuration(*matched).at("controller").at("parameters");
  const double m = worst(matched->summary, "rms_error").value;
  md << "- Gains against method: `ctc_matched` is CTC with Kp = K1 K2 + 1, Kd = K1 + K2 from K1 = `" << text(p.at("K1"))
     << "`, K2 = `" << text(p.at("K2"))
     << "`, so that on the nominal model its error obeys e'' + (K1 + K2) e' + (K1 K2 + 1) e = 0, the backstepping "
        "law's. Worst-joint RMS error relative to `ctc_matched` ("
     << sci(m) << " rad):";
  for (const auto& r : runs)
    if (&r != matched) md << " " << r.controller << " " << num(worst(r.summary, "rms_error").value / m) << ";";
  md << " a factor between `ctc` and `ctc_matched` is the gains', a factor between `ctc_matched` and `backstepping` or "
        "`iabc` is the method's at equal closed-loop poles (between `backstepping` and `iabc`, the SRWNN's).\n";
}

// Ratios and differences between every pair of runs, the observer's effect and the stance toe,
// phrased from the numbers.
void findings(std::ostringstream& md, const std::vector<ReproducedRun>& runs) {
  md << "## Findings (computed from the runs above)\n\n";
  for (const auto& r : runs) {
    const Json& s = r.summary;
    md << "- " << r.controller << ": the run ended with status `" << s.at("status").get<std::string>() << "` at t = "
       << num(s.at("end_time").get<double>()) << " s after " << s.at("steps_completed").get<int>() << " completed step(s) and "
       << s.at("touchdowns").size() << " touchdown(s)" << (s.at("fell").get<bool>() ? ", and the robot fell" : ", without a fall")
       << ". The stance-toe angle q0 went from " << num(r.q0_start) << " to " << num(r.q0_end) << " rad while the plan went from "
       << num(r.q0_planned_start) << " to " << num(r.q0_planned_end) << " rad";
    const double drift = r.q0_end - r.q0_planned_end;
    if (std::abs(drift) > 1e-3)
      md << ": the robot rotated " << num(std::abs(drift)) << " rad "
         << (drift > 0 ? "counter-clockwise about the toe tip (backwards, against the walking direction +x)"
                       : "clockwise about the toe tip (forwards, in the walking direction +x)")
         << " more than planned";
    md << ".\n";
  }
  for (std::size_t a = 0; a < runs.size(); ++a)
    for (std::size_t b = a + 1; b < runs.size(); ++b) {
      const Json &sa = runs[a].summary, &sb = runs[b].summary;
      const Extremum wa = worst(sa, "rms_error"), wb = worst(sb, "rms_error");
      const double ratio = wa.value / wb.value;
      md << "- " << runs[a].controller << "'s worst-joint RMS error (" << sci(wa.value) << " rad, q" << wa.joint << ") ";
      if (ratio >= 1.1)
        md << "is " << num(ratio) << " times " << runs[b].controller << "'s";
      else if (ratio <= 1 / 1.1)
        md << "is " << num(1 / ratio) << " times smaller than " << runs[b].controller << "'s";
      else
        md << "differs from " << runs[b].controller << "'s by " << num(100 * (ratio - 1)) << "%";
      Extremum lo{std::numeric_limits<double>::infinity(), 1}, hi;
      for (int j = 1; j < jointCount(sa); ++j) {
        const double q = at(sa, "rms_error", j) / at(sb, "rms_error", j);
        if (q < lo.value) lo = {q, j};
        if (q > hi.value) hi = {q, j};
      }
      md << " (" << sci(wb.value) << " rad, q" << wb.joint << "); joint by joint, the ratio of their RMS errors ranges from "
         << num(lo.value) << " (q" << lo.joint << ") to " << num(hi.value) << " (q" << hi.joint << ").\n";
    }
  gainsAgainstMethod(md, runs);
  for (const auto& r : runs) {
    if (!r.has_network) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int defined = 0;
    for (int j = 1; j < jointCount(r.summary); ++j) {
      const double q = gammaRatio(r.summary, j);
      if (!std::isfinite(q)) continue;  // no uncertainty on that joint: nothing to estimate
      lo = std::min(lo, q), hi = std::max(hi, q), ++defined;
    }
    const Json& p = configuration(r).at("controller").at("parameters");
    md << "- " << r.controller << "'s SRWNN observers";
    if (defined == 0) {
      md << ": the true uncertainty Gamma is zero on every joint, so there is nothing to estimate.\n";
      continue;
    }
    md << ": RMS(Gamma - Gamma_hat)/RMS(Gamma) lies between " << num(lo) << " and " << num(hi) << " over the "
       << defined << " joints with Gamma != 0 (adaptation gains lambda = "
       << (p.contains("lambda") ? text(p.at("lambda")) : "?") << "): ";
    if (lo >= 1)
      md << "on no joint does the estimate remove any of the uncertainty.\n";
    else
      md << "at best the estimate removes " << num(100 * (1 - lo)) << "% of the RMS uncertainty of a joint.\n";
  }
  for (const auto& r : runs) {
    const Extremum p = peakTorque(r.summary);
    md << "- " << r.controller << ": peak absolute torque " << num(p.value) << " N m (q" << p.joint << ") at t = "
       << num(r.peak_torque_time) << " s.\n";
  }
  md << "\n";
}

// The runs against the robot file's torque limits and the floor, and what they cost: per joint
// the limit and each run's peak applied torque, per run the mechanical cost of transport
// (positive joint work over the nominal weight times the distance walked) and the friction margin.
void limitsAndCost(std::ostringstream& md, const std::vector<ReproducedRun>& runs, const ReportContext& c) {
  const int n = jointCount(runs.front().summary);
  const ChainModel chain = buildChainModel(c.robot, c.robot.reference_stance);
  const double weight_N = chain.mass_nominal_kg.sum() * c.robot.gravity_mps2;
  md << "## Limits and cost\n\n"
     << "Torque limits of the robot file `" << dataRelativePath(c.robot.source) << "` (\"none\": it gives none), "
     << "actuator limits " << scenarioValue(runs, "actuator_limits") << "; each run's largest applied torque, and its "
     << "share of the limit:\n\n| joint | torque limit (N m) |";
  for (const auto& r : runs) md << " " << r.controller << " (N m) |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < runs.size(); ++i) md << "---|";
  md << "\n";
  for (int j = 1; j < n; ++j) {
    const Json& limit = runs.front().summary.at("actuators").at("torque_limit").at(j);
    md << "| " << c.robot.joints[j].name << " (q" << j << ") | " << (limit.is_null() ? "none" : num(limit.get<double>()))
       << " |";
    for (const auto& r : runs) {
      const double peak = r.summary.at("peak_abs_torque").at(j).get<double>();
      md << " " << num(peak);
      if (!limit.is_null()) md << " (" << num(100 * peak / limit.get<double>()) << " %)";
      md << " |";
    }
    md << "\n";
  }
  md << "\nThe mechanical cost of transport is the positive work of every joint (the applied torque times the "
        "joint speed, held over each control interval) over the nominal weight ("
     << num(weight_N) << " N) times the distance from the first stance contact to the last touchdown; the friction "
        "margin is the floor's mu less the run's peak |F_x| / F_y.\n\n"
     << "| controller | steps | distance (m) | positive work (J) | cost of transport | peak abs F_x / F_y | friction margin "
        "| samples saturated |\n|---|---|---|---|---|---|---|---|\n";
  const double mu = runs.front().summary.at("ground").at("friction_coefficient").get<double>();
  for (const auto& r : runs) {
    const Json& s = r.summary;
    double work = 0.0;
    for (const auto& w : s.at("positive_work")) work += w.get<double>();
    const Json& touchdowns = s.at("touchdowns");
    const double distance = touchdowns.empty() ? 0.0 : touchdowns.back().at("x").get<double>();
    const Json& ratio = s.at("contact").at("peak_friction_ratio");
    long saturated = 0;
    for (const auto& k : s.at("actuators").at("saturated_samples")) saturated += k.get<long>();
    md << "| " << r.controller << " | " << s.at("steps_completed").get<int>() << " | " << num(distance) << " | "
       << num(work) << " | " << (distance > 0 ? num(work / (weight_N * distance)) : std::string("-")) << " | "
       << numOrDash(ratio) << " | " << (ratio.is_null() ? std::string("-") : num(mu - ratio.get<double>())) << " | "
       << saturated << " |\n";
  }
  md << "\n";
}

void choices(std::ostringstream& md, const std::vector<ReproducedRun>& runs, const ReportContext& c) {
  const bool paper_robot = c.robot.name == "nine_link";
  md << "## Choices where the paper is silent (from the resolved configurations)\n\n"
     << "- Uncertainty level alpha = " << scenarioValue(runs, "alpha") << ", disturbance scale beta = "
     << scenarioValue(runs, "beta")
     << (paper_robot ? " (1: Table 1 and Section 4's tau_d as printed).\n"
                     : " (1: the robot file's actual model and disturbance).\n")
     << (paper_robot ? "- Negative Table 1 masses" : "- Negative actual masses") << ": mass policy "
     << scenarioValue(runs, "mass_policy") << ", floor "
     << scenarioValue(runs, "mass_floor", "kg") << "; links clamped during the run: ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string clamped;
    for (const auto& l : runs[i].summary.at("clamped_links")) clamped += (clamped.empty() ? "" : ", ") + l.get<std::string>();
    md << (i ? "; " : "") << runs[i].controller << ": " << (clamped.empty() ? "none" : clamped);
  }
  md << ".\n"
     << "- Mode " << scenarioValue(runs, "mode") << "; duration " << scenarioValue(runs, "duration", "s")
     << " (negative: the gait's duration plus the touchdown grace); touchdown grace "
     << scenarioValue(runs, "touchdown_grace", "s") << "; fall tolerance " << scenarioValue(runs, "fall_tolerance", "m")
     << "; joint speed limit " << scenarioValue(runs, "max_joint_speed", "rad/s") << ".\n"
     << "- Controller sample period " << scenarioValue(runs, "sample_period", "s")
     << " (zero-order hold); integrator " << scenarioValue(runs, "integrator") << ", relative accuracy "
     << scenarioValue(runs, "integrator_accuracy") << ".\n"
     << "- Joint friction (robot file `" << dataRelativePath(c.robot.source) << "`): viscous nominal "
     << list(jointValues(c.robot, &JointData::viscous_nominal_Nms)) << " N m s/rad, actual "
     << list(jointValues(c.robot, &JointData::viscous_actual_Nms)) << "; Coulomb nominal "
     << list(jointValues(c.robot, &JointData::coulomb_nominal_Nm)) << " N m, actual "
     << list(jointValues(c.robot, &JointData::coulomb_actual_Nm)) << ", smoothed over "
     << num(c.robot.coulomb_velocity_radps) << " rad/s.\n"
     << "- Disturbance tau_d on joints 0.." << c.robot.dof() - 1 << " (N m, times beta):";
  for (const JointData& joint : c.robot.joints)
    md << " `" << (joint.disturbance_Nm.isConstant() ? num(joint.disturbance_Nm(0.0)) : joint.disturbance_Nm.text()) << "`";
  md << ".\n- Stance contact (the paper models none: its toe is a pin): friction coefficient mu "
     << scenarioValue(runs, "friction_coefficient") << ", min normal force " << scenarioValue(runs, "min_normal_force", "N")
     << ", contact limits " << scenarioValue(runs, "contact_limits") << ".\n";
  md << "- Seed (SRWNN initial weights) " << scenarioValue(runs, "seed") << ".\n";
  std::set<std::string> gaits;
  for (const auto& r : runs) gaits.insert(configuration(r).at("gait").dump());
  for (const auto& g : gaits) {
    const Json gait = Json::parse(g);
    md << "- Gait `" << gait.at("name").get<std::string>() << "`:";
    for (const auto& [k, v] : gait.at("parameters").items()) md << " " << k << " = `" << text(v) << "`;";
    md << "\n";
  }
  // Every scenario key as the runs resolved it, from the one key table (those named above too).
  md << "- Every scenario key (docs/experiments.md):";
  for (const ScenarioKey& k : scenarioKeyTable())
    if (k.echo) md << " " << k.name << " " << scenarioValue(runs, k.name, k.type == ScenarioKey::Type::Real ? k.unit : "") << ";";
  md << "\n";
  for (const auto& r : runs) {
    if (!r.has_network) continue;
    const Json& p = configuration(r).at("controller").at("parameters");
    auto value = [&](const char* k) { return p.contains(k) ? "`" + text(p.at(k)) + "`" : std::string("(not a parameter)"); };
    md << "- SRWNN observers of " << r.controller << ": gradient " << value("derivative") << ", robust modification "
       << value("robust_modification") << " (sigma " << value("sigma") << ", weight bound " << value("weight_bound")
       << "), dilation floor " << value("d_floor") << ", initial weights uniform in " << value("init_weight_range")
       << " with d in (0, " << value("init_d_max") << "] and theta " << value("init_theta") << ", seed " << value("seed")
       << ", at a stance exchange " << value("on_exchange") << " (docs/controllers.md).\n";
  }
  md << "\nController parameters as resolved (defaults from the robot's gains files in controllers/gains/ and the code, then overrides):\n\n";
  for (const auto& r : runs) {
    md << "- " << r.controller << ":";
    for (const auto& [k, v] : configuration(r).at("controller").at("parameters").items()) md << " " << k << " = `" << text(v) << "`;";
    md << "\n";
  }
  md << "\n";
}

}  // namespace

ReproducedRun reproducedRun(const std::string& controller, const nlohmann::ordered_json& summary,
                            const SimulationResult& result) {
  ReproducedRun r;
  r.controller = controller;
  r.summary = summary;
  r.has_network = result.control_outputs.weight_norms;
  if (!result.records.empty()) {
    r.q0_planned_start = result.records.front().q_d[0];
    r.q0_start = result.records.front().q[0];
    r.q0_planned_end = result.records.back().q_d[0];
    r.q0_end = result.records.back().q[0];
    double peak = -1.0;
    for (const SampleRecord& s : result.records) {
      const double m = s.tau.tail(s.tau.size() - 1).cwiseAbs().maxCoeff();
      if (m > peak) peak = m, r.peak_torque_time = s.t;
    }
  }
  return r;
}

std::string reproductionReport(const std::vector<ReproducedRun>& runs, const ReportContext& c) {
  if (runs.empty()) throw std::invalid_argument("reproduction report: no runs");
  std::ostringstream md;
  md << "# Reproduction of Section 4\n\n"
     << "Yoo, Park and Choi, *Robust Control of Planar Biped Robots in Single Support Phase Using Intelligent Adaptive "
        "Backstepping Technique*, Section 4: ";
  // The uncertainty levels of the runs (they differ by controller only): 1 is the robot file's
  // actual model and disturbance, 0 the nominal model.
  const auto& first = configuration(runs.front());
  std::ostringstream levels;
  levels << "at the uncertainty levels alpha = " << first.value("alpha", 1.0) << ", beta = " << first.value("beta", 1.0)
         << " (1: the actual model and disturbance, 0: the nominal model)";
  if (c.robot.name == "nine_link")
    md << "the nine-link biped of Table 1 with its actual (time-varying) masses and the disturbance tau_d " << levels.str()
       << ", controlled by";
  else
    md << "the experiment of the paper's Section 4 on robot `" << c.robot.name << "` (`" << dataRelativePath(c.robot.source)
       << "`) with its actual model and disturbance " << levels.str() << ", controlled by";
  for (std::size_t i = 0; i < runs.size(); ++i) md << (i ? ", " : " ") << "`" << runs[i].controller << "`";
  md << " on scenario `" << dataRelativePath(c.scenario_file) << "`. The paper gives no numbers; everything below is measured by this "
        "workbench.\n\n";
  resultsTables(md, runs);
  findings(md, runs);
  limitsAndCost(md, runs, c);
  md << "## Figures\n\n";
  for (const auto& f : c.figures)
    md << "**" << f.at("caption").get<std::string>() << ".**\n\n![" << f.at("caption").get<std::string>() << "]("
       << f.at("file").get<std::string>() << ")\n\n";
  for (std::size_t i = 0; i < c.walk_pictures.size() && i < runs.size(); ++i)
    md << "**The walk under " << runs[i].controller
       << ": stick figures of the actual posture in world coordinates at the interval given in the picture and at the end "
          "(darker is later; right leg dark blue, left leg orange, the stance leg thick), hip and swing-toe paths planned "
          "(grey) and actual (black, red), the planned posture at the end (faint).**\n\n![walk "
       << runs[i].controller << "](" << c.walk_pictures[i] << ")\n\n";
  if (!c.walk_animations.empty()) {
    md << "Animated walks (self-contained HTML pages: play, pause, speed, time slider; the actual and the planned posture):";
    for (std::size_t i = 0; i < c.walk_animations.size(); ++i)
      md << (i ? "," : "") << " [" << c.walk_animations[i].substr(c.walk_animations[i].rfind('/') + 1) << "](./"
         << c.walk_animations[i] << ")";  // "./": a page to open, not one of the report's figures
    md << ".\n\n";
  }
  choices(md, runs, c);
  md << "## How to reproduce\n\n```sh\n" << c.command << "\n```\n\n";
  md << "Overrides on the command line: " << (c.overrides.empty() ? "none" : "");
  for (std::size_t i = 0; i < c.overrides.size(); ++i) md << (i ? ", " : "") << "`" << c.overrides[i] << "`";
  md << ". Scenario file `" << dataRelativePath(c.scenario_file) << "`:\n\n```toml\n" << c.scenario_text
     << (c.scenario_text.empty() || c.scenario_text.back() == '\n' ? "" : "\n") << "```\n\n"
     << "Each run's samples and summary are in `<controller>/timeseries.csv` and `<controller>/summary.json` next to this "
        "report:";
  for (const auto& r : runs) md << " `" << r.controller << "/`";
  md << ".\n\n## Resolved configurations\n\n";
  for (const auto& r : runs) md << "`" << r.controller << "`:\n\n```json\n" << configuration(r).dump(1) << "\n```\n\n";
  return md.str();
}

double walkFigureInterval(double span_s, int max_figures) {
  if (max_figures < 2) throw std::invalid_argument("walk picture: max_figures must be at least 2");
  for (double interval : {0.01, 0.02, 0.025, 0.05, 0.1, 0.2, 0.25, 0.4, 0.5, 1.0, 2.0, 2.5, 5.0})
    if (span_s / interval < max_figures) return interval;
  return std::ceil(span_s / (max_figures - 1));
}

void writeWalkSvg(const SimulationResult& result, const RobotDescription& robot, const std::string& title,
                  const std::string& path, int max_figures) {
  if (result.records.empty()) throw std::invalid_argument("walk picture " + path + ": the run has no samples");
  const ChainModel right = buildChainModel(robot, Stance::Right);
  const ChainModel left = buildChainModel(robot, Stance::Left);
  auto posture = [&](const SampleRecord& s, const VectorN& q) { return forwardKinematics(s.stance == Stance::Right ? right : left, q); };
  // The hip: the proximal joint of the first unpaired link (the torso).
  const int hip = hipLink(right);
  // The window holds every point of every sample, planned and actual.
  double x_min = 0, x_max = 0, y_max = 0;
  for (const SampleRecord& s : result.records)
    for (const VectorN* q : {&s.q, &s.q_d}) {
      const Posture p = posture(s, *q);
      for (int l = 0; l < p.n; ++l)
        for (const Point2& pt : {p.joint[l], p.end[l]}) {
          const Point2 w = pt + s.pivot_world;
          x_min = std::min(x_min, w.x()), x_max = std::max(x_max, w.x()), y_max = std::max(y_max, w.y());
        }
    }
  // Axes in metres left and below the window, the title above it, the legend under the axes.
  const double wx_min = x_min - 0.25, wx_max = std::max(x_max + 0.25, x_min + 1.5), wy_min = -0.08, wy_max = y_max + 0.15;
  const double ppm = 300.0, plot_width_px = (wx_max - wx_min) * ppm;
  const double legend_column_px = 290;
  const int legend_columns = std::max(1, std::min(3, static_cast<int>(plot_width_px / legend_column_px)));
  const int legend_rows = (9 + legend_columns - 1) / legend_columns;
  SvgMargins margins;
  margins.left = 62, margins.right = 16, margins.top = 30, margins.bottom = 50 + 17.0 * legend_rows + 24;
  SvgCanvas canvas(wx_min, wx_max, wy_min, wy_max, ppm, margins);
  canvas.axes();
  canvas.ground(0.0);
  // A 0.1 m scale bar in the top right corner of the window (0.5 m on a long walk).
  const double bar = wx_max - wx_min > 3.0 ? 0.5 : 0.1;
  canvas.scaleBar({wx_max - 0.06 - bar, wy_max - 0.06}, bar);
  const char *planned_path = "#aaaaaa", *hip_path = "#000000", *toe_path = "#c00000";
  // Paths from about 300 segments a step's worth of picture: finer adds bytes, not detail.
  const std::size_t stride = std::max<std::size_t>(1, result.records.size() / 300);
  for (std::size_t i = stride; i < result.records.size(); i += stride) {
    const SampleRecord &a = result.records[i - stride], &b = result.records[i];
    const Posture pa = posture(a, a.q_d), pb = posture(b, b.q_d), qa = posture(a, a.q), qb = posture(b, b.q);
    canvas.line(pa.joint[hip] + a.pivot_world, pb.joint[hip] + b.pivot_world, planned_path, 1.5);
    canvas.line(qa.joint[hip] + a.pivot_world, qb.joint[hip] + b.pivot_world, hip_path, 1.0);
    if (a.stance != b.stance) continue;  // the swing toe becomes the stance toe at an exchange
    canvas.line(pa.swing_contact + a.pivot_world, pb.swing_contact + b.pivot_world, planned_path, 1.5, 1.0, "5 3");
    canvas.line(qa.swing_contact + a.pivot_world, qb.swing_contact + b.pivot_world, toe_path, 1.0);
  }
  // Each physical leg keeps its colour across stance exchanges: right dark blue, left orange.
  const auto swapped = [](const SampleRecord& s) { return s.stance == Stance::Left; };
  const SampleRecord& last = result.records.back();
  canvas.stickFigure(posture(last, last.q_d), last.pivot_world, 0.2, false, false, swapped(last));
  const double t0 = result.records.front().t, span = last.t - t0;
  const double interval = walkFigureInterval(span, max_figures);
  const int figures = static_cast<int>(std::floor(span / interval + 1e-9)) + 1;  // t0, t0 + interval, ...
  std::size_t i = 0;
  for (int k = 0; k <= figures; ++k) {
    // The last figure is the last sample, unless a regular one falls within a fifth of an interval of it.
    const double t = k < figures ? t0 + k * interval : last.t;
    if (k == figures && last.t - (t0 + (figures - 1) * interval) < 0.2 * interval) break;
    while (i + 1 < result.records.size() && result.records.row(i).t() < t - 1e-12) ++i;
    const SampleRecord& s = result.records[i];
    canvas.stickFigure(posture(s, s.q), s.pivot_world, 0.3 + 0.7 * (span > 0 ? (s.t - t0) / span : 1.0), false, false,
                       swapped(s));
  }
  char every[64];
  std::snprintf(every, sizeof every, "; a figure every %g ms", 1e3 * interval);
  canvas.textAtPixels(margins.left, 20, title + every, 13);
  // The legend: what each colour and line is (the stick figures' links, joints, paths, ground).
  auto entry = [](std::string label, std::string colour, double width, double opacity = 1.0, std::string dash = "",
                  double marker = 0) {
    SvgLegendEntry e;
    e.label = std::move(label), e.colour = std::move(colour), e.width_px = width, e.opacity = opacity;
    e.dash = std::move(dash), e.marker_px = marker;
    return e;
  };
  const std::vector<SvgLegendEntry> legend = {
      entry("right leg (thick: stance)", SvgCanvas::stanceColour(), 4),
      entry("left leg (thin: swing)", SvgCanvas::swingColour(), 2),
      entry("torso", SvgCanvas::torsoColour(), 6),
      entry("joint (actual postures: light early, dark late)", SvgCanvas::stanceColour(), 0, 1.0, "", 3),
      entry("planned posture at the end", SvgCanvas::stanceColour(), 4, 0.2),
      entry("hip path, actual", hip_path, 1.0),
      entry("swing-toe path, actual", toe_path, 1.0),
      entry("planned paths: hip, toe (dashed)", planned_path, 1.5),
      entry("ground (y = 0)", "#7a6a53", 2.0)};
  canvas.legend(legend, margins.left, margins.top + (wy_max - wy_min) * ppm + 50, legend_columns, legend_column_px);
  canvas.save(path);
}

}  // namespace biped
