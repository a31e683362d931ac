#include "biped/model/robot_description.hpp"

#include "biped/model/chain_geometry.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/text_file.hpp"

#include "biped/support/toml_keys.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <fstream>
#include <set>
#include <sstream>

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

std::string defaultRobotPath() { return dataPath("biped/robots/nine_link.toml"); }
std::string rabbitRobotPath() { return dataPath("biped/robots/rabbit.toml"); }

int RobotDescription::linkIndex(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int RobotDescription::jointIndex(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

namespace {

// The physically sensible ranges of a robot file's numbers (docs/robot-file.md, "Numbers").
constexpr double kMaxGravity = 1000.0;     // m/s^2
constexpr double kMaxMass = 1e5;           // kg, per link
constexpr double kMaxLinkLength = 100.0;   // m
constexpr double kMaxInertia = 1e5;        // kg m^2
constexpr double kMaxTorque = 1e9;         // N m
constexpr double kMaxFriction = 1e6;       // N m s/rad, N m, rad/s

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
    return constant(t.get(key), prefix + key);
  }

  // The one numeric check (biped/support/numeric_check.hpp): finite and within [lo, hi] (or (lo, hi]).
  double ranged(double v, const std::string& key, double lo, double hi, LowerBound lower = LowerBound::Inclusive) const {
    try {
      return requireFinite(v, source_, "key '" + key + "'", lo, hi, lower);
    } catch (const NumericInputError& e) {
      throw RobotFileError(e.what());
    }
  }

  // Positive and at most `hi` (the physically sensible ranges: docs/robot-file.md, "Numbers").
  double positive(const toml::table& t, const std::string& prefix, const std::string& key, double hi) const {
    const double v = constant(t.get(key), prefix + key, 0.0, hi, LowerBound::Exclusive);
    if (!(v > 0.0)) fail(prefix + key, "must be positive, got " + shortestText(v) + "; valid: " + rangeText(0.0, hi, LowerBound::Exclusive));
    return v;
  }

  double constant(const toml::table& t, const std::string& prefix, const std::string& key, double lo, double hi) const {
    return constant(t.get(key), prefix + key, lo, hi);
  }

  double constant(const toml::node* n, const std::string& key, double lo = -kMaxLength, double hi = kMaxLength,
                  LowerBound lower = LowerBound::Inclusive) const {
    const double v = expression(n, key, false)(0.0);
    // positive() and nonNegative() say "must be positive" / "must not be negative" themselves.
    if (std::isfinite(v) && lo == 0.0 && v <= 0.0) return v;
    return ranged(v, key, lo, hi, lower);
  }

  double nonNegative(const toml::table& t, const std::string& prefix, const std::string& key, double hi) const {
    if (!t.get(key)) return 0.0;
    const double v = constant(t, prefix, key, 0.0, hi);
    if (v < 0.0) fail(prefix + key, "must not be negative, got " + shortestText(v) + "; valid: " + rangeText(0.0, hi));
    return v;
  }

  // A time expression, finite at t = 0 (a constant "1/0" is refused here, not as a state that is
  // not finite in the middle of a run).
  TimeExpression finiteExpression(const toml::table& t, const std::string& prefix, const std::string& key) const {
    TimeExpression e = expression(t, prefix, key, true);
    const double v0 = e(0.0);
    if (!std::isfinite(v0)) fail(prefix + key, "'" + e.text() + "' is " + shortestText(v0) + " at t = 0; it must be finite");
    return e;
  }

  static constexpr double kMaxLength = 100.0;  // m, also the bound of angles in rad

  Point2 point(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return Point2::Zero();
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2) fail(prefix + key, "must be a point [x, y] in metres (numbers or constant expressions)");
    return Point2(constant(a->get(0), prefix + key + "[0]"), constant(a->get(1), prefix + key + "[1]"));
  }

  std::string text(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(prefix + key, "missing");
    const auto v = n->value<std::string>();
    if (!v || v->empty()) fail(prefix + key, "must be a non-empty string");
    return *v;
  }

  bool boolean(const toml::table& t, const std::string& prefix, const std::string& key, bool fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(prefix + key, "must be a boolean: true or false");
    return n->as_boolean()->get();
  }

  const std::string& source() const { return source_; }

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

  r.onlyKeys(root, "", {"name", "gravity", "standing_posture", "links", "joints", "contacts", "mirror", "friction",
                        "actual_model"});
  // The name picks the robot's gains files (controllers/gains/<name>.toml): required.
  d.name = r.text(root, "", "name");
  d.gravity_mps2 = root.get("gravity") ? r.positive(root, "", "gravity", kMaxGravity) : 9.81;

  // Links, by name; stored below in the order of the joints that carry them.
  const toml::table& links = r.table(root, "", "links");
  if (links.empty()) r.fail("links", "must name at least one link");
  std::map<std::string, LinkData> by_name;
  for (const auto& [key, node] : links) {
    const std::string name(key.str());
    const std::string prefix = "links." + name + ".";
    if (!node.is_table()) r.fail("links." + name, "must be a table");
    const toml::table& lt = *node.as_table();
    r.onlyKeys(lt, prefix, {"mass_nominal", "mass_actual", "length", "com", "inertia"});
    LinkData l;
    l.name = name;
    l.mass_nominal_kg = r.positive(lt, prefix, "mass_nominal", kMaxMass);
    l.mass_actual_kg = r.finiteExpression(lt, prefix, "mass_actual");
    l.length_m = r.positive(lt, prefix, "length", kMaxLinkLength);
    if (!lt.get("com")) r.fail(prefix + "com", "missing: the centre of mass [x, y] in the link frame, m");
    l.com_m = r.point(lt, prefix, "com");
    l.inertia_kgm2 = r.positive(lt, prefix, "inertia", kMaxInertia);
    by_name.emplace(name, std::move(l));
  }
  if (by_name.size() > static_cast<std::size_t>(kMaxDof))
    r.fail("links", "has " + std::to_string(by_name.size()) + " links; at most " + std::to_string(kMaxDof) +
                        " are supported (kMaxDof, biped/model/types.hpp)");

  // Joints in coordinate order, each carrying its child link.
  const toml::node* jn = root.get("joints");
  const toml::array* joints = jn ? jn->as_array() : nullptr;
  if (!joints || joints->empty() || !joints->is_array_of_tables())
    r.fail("joints", "missing: an array of tables [[joints]], one per link, from the stance contact outwards");
  if (joints->size() != by_name.size())
    r.fail("joints", "has " + std::to_string(joints->size()) + " joints for " + std::to_string(by_name.size()) +
                         " links; every link has exactly one joint (its proximal one)");
  std::map<std::string, int> link_position;
  for (std::size_t i = 0; i < joints->size(); ++i) {
    const std::string where = "joints[" + std::to_string(i) + "]";
    const std::string prefix = where + ".";
    const toml::table& jt = *joints->get(i)->as_table();
    r.onlyKeys(jt, prefix, {"name", "parent", "child", "at", "sign", "offset", "actuated", "limits", "torque_limit",
                            "viscous_nominal", "coulomb_nominal", "viscous_actual", "coulomb_actual", "disturbance"});
    JointData j;
    j.name = r.text(jt, prefix, "name");
    if (d.jointIndex(j.name) >= 0) r.fail(prefix + "name", "'" + j.name + "' names two joints; joint names are unique");
    const std::string child = r.text(jt, prefix, "child");
    const auto link = by_name.find(child);
    if (link == by_name.end()) r.fail(prefix + "child", "'" + child + "' is not a link of [links]");
    if (link_position.count(child)) r.fail(prefix + "child", "link '" + child + "' is already the child of another joint");
    const std::string parent = r.text(jt, prefix, "parent");
    if (i == 0) {
      if (parent != "ground")
        r.fail(prefix + "parent", "the first joint is the stance contact: its parent must be \"ground\"");
      if (jt.get("at") && r.point(jt, prefix, "at").norm() != 0.0)
        r.fail(prefix + "at", "the contact joint is at the ground origin: [0, 0] or omitted");
    } else {
      const auto p = link_position.find(parent);
      if (p == link_position.end())
        r.fail(prefix + "parent", "'" + parent + "' must be the child of an earlier joint (joints are listed from the "
                                  "stance contact outwards, parents first)");
      j.parent = p->second;
      j.attach_m = r.point(jt, prefix, "at");
    }
    if (jt.get("sign")) {
      const double sign = r.constant(jt, prefix, "sign");
      if (sign != 1.0 && sign != -1.0) r.fail(prefix + "sign", "must be 1 or -1");
      j.sign = sign;
    }
    if (jt.get("offset")) j.offset_rad = r.constant(jt, prefix, "offset");
    j.actuated = r.boolean(jt, prefix, "actuated", i != 0);
    if (i == 0 && j.actuated)
      r.fail(prefix + "actuated", "the stance contact is a passive pin (false); an actuated stance toe is the scenario "
                                  "key stance_toe = \"actuated\"");
    if (i != 0 && !j.actuated)
      r.fail(prefix + "actuated", "only the stance contact (the first joint) may be passive; the control laws "
                                  "need every other joint actuated");
    if (const toml::node* ln = jt.get("limits")) {
      const toml::array* a = ln->as_array();
      if (!a || a->size() != 2) r.fail(prefix + "limits", "must be [lower, upper] in rad");
      j.lower_rad = r.constant(a->get(0), prefix + "limits[0]");
      j.upper_rad = r.constant(a->get(1), prefix + "limits[1]");
      if (!(j.lower_rad < j.upper_rad)) r.fail(prefix + "limits", "lower must be below upper");
    }
    if (jt.get("torque_limit")) j.torque_limit_Nm = r.positive(jt, prefix, "torque_limit", kMaxTorque);
    j.viscous_nominal_Nms = r.nonNegative(jt, prefix, "viscous_nominal", kMaxFriction);
    j.coulomb_nominal_Nm = r.nonNegative(jt, prefix, "coulomb_nominal", kMaxFriction);
    j.viscous_actual_Nms = r.nonNegative(jt, prefix, "viscous_actual", kMaxFriction);
    j.coulomb_actual_Nm = r.nonNegative(jt, prefix, "coulomb_actual", kMaxFriction);
    if (jt.get("disturbance")) j.disturbance_Nm = r.finiteExpression(jt, prefix, "disturbance");
    link_position[child] = static_cast<int>(i);
    d.links.push_back(link->second);
    d.joints.push_back(std::move(j));
  }
  const auto linkAt = [&](const std::string& key, const std::string& name) {
    const int index = d.linkIndex(name);
    if (index < 0) r.fail(key, "'" + name + "' is not a link of [links]");
    return index;
  };

  // Contact points, one per leg; the reference stance is the leg whose contact carries joint 0.
  const toml::table& contacts = r.table(root, "", "contacts");
  r.onlyKeys(contacts, "contacts.", {"right", "left"});
  bool reference_found = false;
  for (const Stance leg : {Stance::Right, Stance::Left}) {
    const std::string key = toString(leg);
    const std::string prefix = "contacts." + key + ".";
    if (!contacts.get(key)) r.fail("contacts." + key, "missing: the " + key + " leg's contact point {link, at}");
    const toml::table& ct = r.table(contacts, "contacts.", key);
    ContactData& c = d.contacts[leg == Stance::Right ? 0 : 1];
    r.onlyKeys(ct, prefix, {"link", "at", "point"});
    if (ct.get("point")) c.point = r.text(ct, prefix, "point");
    c.link = linkAt(prefix + "link", r.text(ct, prefix, "link"));
    c.at_m = r.point(ct, prefix, "at");
    if (c.link == 0 && c.at_m.norm() == 0.0) {
      d.reference_stance = leg;
      reference_found = true;
    }
  }
  if (!reference_found)
    r.fail("contacts", "one leg's contact must be the root of the tree: the origin [0, 0] of the first joint's child "
                       "link '" + d.links[0].name + "'");

  // Left/right pairs; unpaired links are their own mirror images.
  d.mirror.resize(d.links.size());
  for (std::size_t i = 0; i < d.mirror.size(); ++i) d.mirror[i] = static_cast<int>(i);
  if (const toml::node* mn = root.get("mirror")) {
    if (!mn->is_table()) r.fail("mirror", "must be a table");
    const toml::table& mt = *mn->as_table();
    r.onlyKeys(mt, "mirror.", {"links"});
    const toml::array* pairs = mt.get("links") ? mt.get("links")->as_array() : nullptr;
    if (!pairs) r.fail("mirror.links", "must be an array of [right, left] link-name pairs");
    std::set<int> seen;
    for (std::size_t k = 0; k < pairs->size(); ++k) {
      const std::string key = "mirror.links[" + std::to_string(k) + "]";
      const toml::array* pair = pairs->get(k)->as_array();
      if (!pair || pair->size() != 2 || !pair->get(0)->is_string() || !pair->get(1)->is_string())
        r.fail(key, "must be a pair of link names [\"right_...\", \"left_...\"]");
      const int a = linkAt(key, pair->get(0)->as_string()->get());
      const int b = linkAt(key, pair->get(1)->as_string()->get());
      if (a == b || seen.count(a) || seen.count(b)) r.fail(key, "each link may appear in one pair only");
      seen.insert(a);
      seen.insert(b);
      d.mirror[a] = b;
      d.mirror[b] = a;
    }
  }

  if (const toml::node* fn = root.get("friction")) {
    if (!fn->is_table()) r.fail("friction", "must be a table");
    const toml::table& ft = *fn->as_table();
    r.onlyKeys(ft, "friction.", {"coulomb_velocity"});
    if (ft.get("coulomb_velocity")) d.coulomb_velocity_radps = r.positive(ft, "friction.", "coulomb_velocity", kMaxFriction);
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
    if (at.get("mass_floor")) d.mass_floor_kg = r.positive(at, "actual_model.", "mass_floor", kMaxMass);
    d.mass_rate_term = r.boolean(at, "actual_model.", "mass_rate_term", false);
  }
  if (const toml::node* sn = root.get("standing_posture")) {
    const toml::array* a = sn->as_array();
    if (!a || static_cast<int>(a->size()) != d.dof())
      r.fail("standing_posture", "must be a list of " + std::to_string(d.dof()) + " angles (rad), one per joint");
    for (std::size_t i = 0; i < a->size(); ++i)
      d.standing_posture_rad.push_back(r.constant(a->get(i), "standing_posture[" + std::to_string(i) + "]"));
  }
  checkMirrorImage(d);
  return d;
}

RobotDescription loadRobotDescription(const std::string& path) {
  std::optional<std::string> text;
  try {
    text = readConfigurationFile(path);
  } catch (const TextFileError& e) {
    throw RobotFileError(std::string(e.what()) + " (robot file)");
  }
  if (!text) throw RobotFileError(path + ": cannot open robot file");
  return parseRobotDescription(*text, path);
}

}  // namespace biped
