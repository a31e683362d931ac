#include "biped/model/robot_description.hpp"
#include "biped/support/text_file.hpp"

#include "biped/support/toml_keys.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#ifndef BIPED_SOURCE_DIR
#error "BIPED_SOURCE_DIR must be defined by the build"
#endif

namespace biped {

std::string toString(MassPolicy p) {
  switch (p) {
    case MassPolicy::Error: return "error";
    case MassPolicy::Clamp: return "clamp";
    case MassPolicy::Allow: return "allow";
  }
  return "?";
}

MassPolicy massPolicyFromString(const std::string& text) {
  if (text == "error") return MassPolicy::Error;
  if (text == "clamp") return MassPolicy::Clamp;
  if (text == "allow") return MassPolicy::Allow;
  throw std::invalid_argument("mass policy '" + text + "' is not valid; valid: error, clamp, allow");
}

std::string defaultRobotPath() { return std::string(BIPED_SOURCE_DIR) + "/biped/robots/nine_link.toml"; }

namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw RobotFileError(source_ + ": key '" + key + "': " + what);
  }

  // Rejects keys that the format does not know, so a typo never silently falls back to a default.
  void onlyKeys(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const {
    if (const auto unknown = findUnknownKey(t, allowed)) fail(prefix + unknown->key, unknown->message);
  }

  const toml::table& table(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(prefix + key, "missing table");
    if (!n->is_table()) fail(prefix + key, "must be a table");
    return *n->as_table();
  }

  // A number, or a string holding an expression. `allow_t`: whether it may depend on time.
  TimeExpression expression(const toml::node* n, const std::string& key, bool allow_t) const {
    if (!n) fail(key, "missing");
    if (n->is_integer()) return TimeExpression(static_cast<double>(n->as_integer()->get()));
    if (n->is_floating_point()) return TimeExpression(n->as_floating_point()->get());
    if (!n->is_string())
      fail(key, std::string("must be a number or an expression string") + (allow_t ? " of t" : " (constant)"));
    const std::string text = n->as_string()->get();
    try {
      TimeExpression e(text);
      if (!allow_t && !e.isConstant()) fail(key, "'" + text + "' depends on t; this value must be a constant");
      return e;
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
  }

  TimeExpression expression(const toml::table& t, const std::string& prefix, const std::string& key,
                            bool allow_t) const {
    return expression(t.get(key), prefix + key, allow_t);
  }

  double constant(const toml::table& t, const std::string& prefix, const std::string& key) const {
    return expression(t, prefix, key, false)(0.0);
  }

  double positive(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const double v = constant(t, prefix, key);
    if (!(v > 0.0)) fail(prefix + key, "must be positive, got " + std::to_string(v));
    return v;
  }

  std::array<double, kDof> nineNumbers(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const toml::node* n = t.get(key);
    std::array<double, kDof> out{};
    if (!n) return out;  // friction defaults to zero
    const toml::array* a = n->as_array();
    if (!a || a->size() != kDof) fail(prefix + key, "must be an array of 9 numbers (one per joint)");
    for (std::size_t i = 0; i < kDof; ++i) {
      const auto v = (*a)[i].value<double>();
      if (!v) fail(prefix + key + "[" + std::to_string(i) + "]", "must be a number");
      if (*v < 0.0) fail(prefix + key + "[" + std::to_string(i) + "]", "must not be negative");
      out[i] = *v;
    }
    return out;
  }

 private:
  std::string source_;
};

}  // namespace

RobotDescription parseRobotDescription(const std::string& toml_text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": not valid TOML: " << e.description();
    throw RobotFileError(os.str());
  }
  const Reader r(source);
  RobotDescription d;
  d.source = source;

  r.onlyKeys(root, "", {"name", "gravity", "links", "friction", "disturbance", "actual_model"});
  d.name = root["name"].value_or(std::string("unnamed"));
  d.gravity_mps2 = root.get("gravity") ? r.positive(root, "", "gravity") : 9.81;

  const toml::table& links = r.table(root, "", "links");
  std::set<std::string> names(kLinkNames.begin(), kLinkNames.end());
  r.onlyKeys(links, "links.", names);
  for (int i = 0; i < kLinks; ++i) {
    const std::string name = kLinkNames[i];
    const std::string prefix = "links." + name + ".";
    if (!links.get(name)) r.fail("links." + name, "missing link; the nine links are right_toe, right_foot, "
                                                  "right_leg, right_thigh, torso, left_thigh, left_leg, left_foot, left_toe");
    const toml::table& lt = r.table(links, "links.", name);
    r.onlyKeys(lt, prefix, {"mass_nominal", "mass_actual", "length", "com_distance", "inertia"});
    LinkData& l = d.links[i];
    l.name = name;
    l.mass_nominal_kg = r.positive(lt, prefix, "mass_nominal");
    l.mass_actual_kg = r.expression(lt, prefix, "mass_actual", true);
    l.length_m = r.positive(lt, prefix, "length");
    l.com_distance_m = r.constant(lt, prefix, "com_distance");
    if (l.com_distance_m < 0.0 || l.com_distance_m > l.length_m)
      r.fail(prefix + "com_distance", "must lie on the link, in [0, length]");
    l.inertia_kgm2 = r.positive(lt, prefix, "inertia");
  }

  if (const toml::node* fn = root.get("friction")) {
    if (!fn->is_table()) r.fail("friction", "must be a table");
    const toml::table& ft = *fn->as_table();
    r.onlyKeys(ft, "friction.", {"joints", "coulomb_velocity", "viscous_nominal", "coulomb_nominal",
                                 "viscous_actual", "coulomb_actual"});
    if (const toml::node* jn = ft.get("joints")) {
      const toml::array* a = jn->as_array();
      bool ok = a && a->size() == kDof;
      for (std::size_t i = 0; ok && i < kDof; ++i) ok = (*a)[i].value<std::string>() == std::string(kJointNames[i]);
      if (!ok)
        r.fail("friction.joints", "must list the joints in this order: contact, right_ball, right_ankle, "
                                  "right_knee, right_hip, left_hip, left_knee, left_ankle, left_ball");
    }
    if (ft.get("coulomb_velocity")) d.coulomb_velocity_radps = r.positive(ft, "friction.", "coulomb_velocity");
    d.friction_nominal.viscous_Nms = r.nineNumbers(ft, "friction.", "viscous_nominal");
    d.friction_nominal.coulomb_Nm = r.nineNumbers(ft, "friction.", "coulomb_nominal");
    d.friction_actual.viscous_Nms = r.nineNumbers(ft, "friction.", "viscous_actual");
    d.friction_actual.coulomb_Nm = r.nineNumbers(ft, "friction.", "coulomb_actual");
  }

  if (const toml::node* dn = root.get("disturbance")) {
    if (!dn->is_table()) r.fail("disturbance", "must be a table");
    const toml::table& dt = *dn->as_table();
    r.onlyKeys(dt, "disturbance.", {"torques"});
    const toml::array* a = dt.get("torques") ? dt.get("torques")->as_array() : nullptr;
    if (!a || a->size() != kDof)
      r.fail("disturbance.torques", "must be an array of 9 numbers or expressions of t (joints 0..8, N m)");
    for (std::size_t i = 0; i < kDof; ++i) {
      d.disturbance_Nm[i] = r.expression(a->get(i), "disturbance.torques[" + std::to_string(i) + "]", true);
    }
  }

  if (const toml::node* an = root.get("actual_model")) {
    if (!an->is_table()) r.fail("actual_model", "must be a table");
    const toml::table& at = *an->as_table();
    r.onlyKeys(at, "actual_model.", {"mass_policy", "mass_floor", "mass_rate_term"});
    if (const toml::node* pn = at.get("mass_policy")) {
      const auto p = pn->value<std::string>();
      if (!p) r.fail("actual_model.mass_policy", "must be a string: \"error\", \"clamp\" or \"allow\"");
      try {
        d.mass_policy = massPolicyFromString(*p);
      } catch (const std::invalid_argument& e) {
        r.fail("actual_model.mass_policy", e.what());
      }
    }
    if (at.get("mass_floor")) d.mass_floor_kg = r.positive(at, "actual_model.", "mass_floor");
    if (const toml::node* rn = at.get("mass_rate_term")) {
      if (!rn->is_boolean()) r.fail("actual_model.mass_rate_term", "must be a boolean: true or false");
      d.mass_rate_term = rn->as_boolean()->get();
    }
  }
  return d;
}

RobotDescription loadRobotDescription(const std::string& path) {
  const std::optional<std::string> text = readTextFile(path);
  if (!text) throw RobotFileError(path + ": cannot open robot file");
  return parseRobotDescription(*text, path);
}

}  // namespace biped
