#include "biped/model/robot_description.hpp"

#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_import.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/toml_reader.hpp"

#include <cmath>
#include <map>
#include <set>

namespace biped {

std::string toString(MassPolicy p) { return enumName(kMassPolicyNames, p); }

MassPolicy massPolicyFromString(const std::string& text) { return parseEnum(kMassPolicyNames, text, "mass policy"); }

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
constexpr double kMaxGearRatio = 1e4;      // rotor rate / joint rate
constexpr double kMaxLength = 100.0;       // m, also the bound of angles in rad

// A number, or a string holding an expression. `allow_t`: whether it may depend on time.
TimeExpression expression(const TomlValue& v, bool allow_t) {
  if (v.isNumber()) return TimeExpression(v.number());
  if (v.kind() != TomlValue::Kind::String)
    v.fail(std::string("must be a number or an expression string") + (allow_t ? " of t" : " (constant)"));
  const std::string text = v.string();
  try {
    TimeExpression e(text);
    if (!allow_t && !e.isConstant()) v.fail("'" + text + "' depends on t; this value must be a constant");
    return e;
  } catch (const std::invalid_argument& e) {
    v.fail(e.what());
  }
}

// A number or constant expression within [lo, hi] ((lo, hi] with LowerBound::Exclusive).
double constant(const TomlValue& v, double lo = -kMaxLength, double hi = kMaxLength,
                LowerBound lower = LowerBound::Inclusive) {
  if (v.isNumber()) return v.number(lo, hi, lower);
  return v.inRange(expression(v, false)(0.0), lo, hi, lower);
}

// Masses, lengths, inertias, gravity, limits of torque and friction velocity: (0, hi].
double positive(const TomlValue& v, double hi) { return constant(v, 0.0, hi, LowerBound::Exclusive); }

// Friction and rotor inertia: optional, 0 when absent.
double nonNegative(const TomlTable& t, const std::string& key, double hi) {
  const std::optional<TomlValue> v = t.find(key);
  return v ? constant(*v, 0.0, hi) : 0.0;
}

// A time expression, finite at t = 0 (a constant "1/0" is refused here, not as a state that is
// not finite in the middle of a run).
TimeExpression finiteExpression(const TomlValue& v) {
  TimeExpression e = expression(v, true);
  const double v0 = e(0.0);
  if (!std::isfinite(v0)) v.fail("'" + e.text() + "' is " + shortestText(v0) + " at t = 0; it must be finite");
  return e;
}

// The elements of an array; none for another value, which the caller's check of the shape
// refuses in the file format's words ("[x, y]", "[lower, upper]").
std::vector<TomlValue> elementsOf(const TomlValue& v) {
  return v.kind() == TomlValue::Kind::Array ? v.array() : std::vector<TomlValue>{};
}

Point2 point(const TomlValue& v) {
  const std::vector<TomlValue> xy = elementsOf(v);
  if (xy.size() != 2) v.fail("must be a point [x, y] in metres (numbers or constant expressions)");
  return Point2(constant(xy[0]), constant(xy[1]));
}

// Optional points are the origin when absent.
Point2 pointOrOrigin(const TomlTable& t, const std::string& key) {
  const std::optional<TomlValue> v = t.find(key);
  return v ? point(*v) : Point2::Zero();
}

std::string name(const TomlValue& v) {
  const std::string text = v.string();
  if (text.empty()) v.fail("must be a non-empty string");
  return text;
}

bool booleanOr(const TomlTable& t, const std::string& key, bool fallback) {
  const std::optional<TomlValue> v = t.find(key);
  return v ? v->boolean() : fallback;
}

LinkData readLink(const std::string& link_name, const TomlTable& lt) {
  lt.allowOnly({"mass_nominal", "mass_actual", "length", "com", "inertia"});
  LinkData l;
  l.name = link_name;
  l.mass_nominal_kg = positive(lt.value("mass_nominal"), kMaxMass);
  l.mass_actual_kg = finiteExpression(lt.value("mass_actual"));
  l.length_m = positive(lt.value("length"), kMaxLinkLength);
  if (!lt.has("com")) lt.failAt("com", "missing: the centre of mass [x, y] in the link frame, m");
  l.com_m = point(lt.value("com"));
  l.inertia_kgm2 = positive(lt.value("inertia"), kMaxInertia);
  return l;
}

// Links by name; the description stores them in the order of the joints that carry them.
std::map<std::string, LinkData> readLinks(const TomlTable& root) {
  const TomlTable links = root.table("links");
  if (links.empty()) links.fail("must name at least one link");
  std::map<std::string, LinkData> by_name;
  for (const auto& [link_name, value] : links.entries()) by_name.emplace(link_name, readLink(link_name, value.table()));
  if (by_name.size() > static_cast<std::size_t>(kMaxDof))
    links.fail("has " + std::to_string(by_name.size()) + " links; at most " + std::to_string(kMaxDof) +
               " are supported (kMaxDof, biped/model/types.hpp)");
  return by_name;
}

// Joint i's place in the tree: its name, its child link (returned), its parent link (joint 0: the
// ground, at its origin) and where it sits on it. `link_position`: the joint of each link so far.
std::string readJointPlace(const TomlTable& jt, std::size_t i, const std::map<std::string, LinkData>& by_name,
                           const std::map<std::string, int>& link_position, const RobotDescription& d, JointData& j) {
  j.name = name(jt.value("name"));
  if (d.jointIndex(j.name) >= 0) jt.failAt("name", "'" + j.name + "' names two joints; joint names are unique");
  const std::string child = name(jt.value("child"));
  if (!by_name.count(child)) jt.failAt("child", "'" + child + "' is not a link of [links]");
  if (link_position.count(child)) jt.failAt("child", "link '" + child + "' is already the child of another joint");
  const std::string parent = name(jt.value("parent"));
  if (i == 0) {
    if (parent != "ground") jt.failAt("parent", "the first joint is the stance contact: its parent must be \"ground\"");
    if (pointOrOrigin(jt, "at").norm() != 0.0)
      jt.failAt("at", "the contact joint is at the ground origin: [0, 0] or omitted");
    return child;
  }
  const auto p = link_position.find(parent);
  if (p == link_position.end())
    jt.failAt("parent", "'" + parent + "' must be the child of an earlier joint (joints are listed from the stance "
                        "contact outwards, parents first)");
  j.parent = p->second;
  j.attach_m = pointOrOrigin(jt, "at");
  return child;
}

// The joint's drive: the rotor inertia and gear ratio of its motor. A passive joint has none, so
// a rotor there is an error rather than a number nothing would use.
void readDrive(const TomlTable& jt, JointData& j) {
  for (const char* key : {"rotor_inertia", "gear_ratio"})
    if (const std::optional<TomlValue> v = jt.find(key); v && !j.actuated)
      v->fail("the stance contact is a passive pin without a motor; rotor_inertia and gear_ratio belong to "
              "actuated joints");
  j.rotor_inertia_kgm2 = nonNegative(jt, "rotor_inertia", kMaxInertia);
  if (const std::optional<TomlValue> ratio = jt.find("gear_ratio")) j.gear_ratio = positive(*ratio, kMaxGearRatio);
}

// Joint i's numbers: angle convention, actuation, limits, friction, drive and disturbance.
void readJointNumbers(const TomlTable& jt, std::size_t i, JointData& j) {
  if (const std::optional<TomlValue> sign = jt.find("sign")) {
    j.sign = constant(*sign);
    if (j.sign != 1.0 && j.sign != -1.0) sign->fail("must be 1 or -1");
  }
  if (const std::optional<TomlValue> offset = jt.find("offset")) j.offset_rad = constant(*offset);
  j.actuated = booleanOr(jt, "actuated", i != 0);
  if (i == 0 && j.actuated)
    jt.failAt("actuated", "the stance contact is a passive pin (false); an actuated stance toe is the scenario key "
                          "stance_toe = \"actuated\"");
  if (i != 0 && !j.actuated)
    jt.failAt("actuated", "only the stance contact (the first joint) may be passive; the control laws need every "
                          "other joint actuated");
  if (const std::optional<TomlValue> limits = jt.find("limits")) {
    const std::vector<TomlValue> bounds = elementsOf(*limits);
    if (bounds.size() != 2) limits->fail("must be [lower, upper] in rad");
    j.lower_rad = constant(bounds[0]);
    j.upper_rad = constant(bounds[1]);
    if (!(j.lower_rad < j.upper_rad)) limits->fail("lower must be below upper");
  }
  if (const std::optional<TomlValue> torque = jt.find("torque_limit")) j.torque_limit_Nm = positive(*torque, kMaxTorque);
  j.viscous_nominal_Nms = nonNegative(jt, "viscous_nominal", kMaxFriction);
  j.coulomb_nominal_Nm = nonNegative(jt, "coulomb_nominal", kMaxFriction);
  j.viscous_actual_Nms = nonNegative(jt, "viscous_actual", kMaxFriction);
  j.coulomb_actual_Nm = nonNegative(jt, "coulomb_actual", kMaxFriction);
  readDrive(jt, j);
  if (const std::optional<TomlValue> disturbance = jt.find("disturbance")) j.disturbance_Nm = finiteExpression(*disturbance);
}

// Joints in coordinate order, each carrying its child link (stored in the same order).
void readJoints(const TomlTable& root, const std::map<std::string, LinkData>& by_name, RobotDescription& d) {
  const std::vector<TomlTable> joints = root.has("joints") ? root.tables("joints") : std::vector<TomlTable>{};
  if (joints.empty())
    root.failAt("joints", "missing: an array of tables [[joints]], one per link, from the stance contact outwards");
  if (joints.size() != by_name.size())
    root.failAt("joints", "has " + std::to_string(joints.size()) + " joints for " + std::to_string(by_name.size()) +
                              " links; every link has exactly one joint (its proximal one)");
  std::map<std::string, int> link_position;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const TomlTable& jt = joints[i];
    jt.allowOnly({"name", "parent", "child", "at", "sign", "offset", "actuated", "limits", "torque_limit",
                  "viscous_nominal", "coulomb_nominal", "viscous_actual", "coulomb_actual", "rotor_inertia",
                  "gear_ratio", "disturbance"});
    JointData j;
    const std::string child = readJointPlace(jt, i, by_name, link_position, d, j);
    readJointNumbers(jt, i, j);
    link_position[child] = static_cast<int>(i);
    d.links.push_back(by_name.at(child));
    d.joints.push_back(std::move(j));
  }
}

int linkNamed(const TomlValue& v, const std::string& link_name, const RobotDescription& d) {
  const int index = d.linkIndex(link_name);
  if (index < 0) v.fail("'" + link_name + "' is not a link of [links]");
  return index;
}

// Contact points, one per leg; the reference stance is the leg whose contact carries joint 0.
void readContacts(const TomlTable& root, RobotDescription& d) {
  const TomlTable contacts = root.table("contacts");
  contacts.allowOnly({"right", "left"});
  bool reference_found = false;
  for (const Stance leg : {Stance::Right, Stance::Left}) {
    const std::string key = toString(leg);
    if (!contacts.has(key)) contacts.failAt(key, "missing: the " + key + " leg's contact point {link, at}");
    const TomlTable ct = contacts.table(key);
    ct.allowOnly({"link", "at", "point"});
    ContactData& c = d.contacts[leg == Stance::Right ? 0 : 1];
    if (const std::optional<TomlValue> what = ct.find("point")) c.point = name(*what);
    const TomlValue link = ct.value("link");
    c.link = linkNamed(link, name(link), d);
    c.at_m = pointOrOrigin(ct, "at");
    if (c.link == 0 && c.at_m.norm() == 0.0) {
      d.reference_stance = leg;
      reference_found = true;
    }
  }
  if (!reference_found)
    contacts.fail("one leg's contact must be the root of the tree: the origin [0, 0] of the first joint's child link '" +
                  d.links[0].name + "'");
}

// Left/right pairs; unpaired links are their own mirror images.
void readMirror(const TomlTable& root, RobotDescription& d) {
  d.mirror.resize(d.links.size());
  for (std::size_t i = 0; i < d.mirror.size(); ++i) d.mirror[i] = static_cast<int>(i);
  const std::optional<TomlTable> mt = root.findTable("mirror");
  if (!mt) return;
  mt->allowOnly({"links"});
  const TomlValue pairs = mt->value("links");
  if (pairs.kind() != TomlValue::Kind::Array) pairs.fail("must be an array of [right, left] link-name pairs");
  std::set<int> seen;
  for (const TomlValue& pair : pairs.array()) {
    const std::vector<TomlValue> names = elementsOf(pair);
    if (names.size() != 2 || names[0].kind() != TomlValue::Kind::String || names[1].kind() != TomlValue::Kind::String)
      pair.fail("must be a pair of link names [\"right_...\", \"left_...\"]");
    const int a = linkNamed(pair, names[0].string(), d);
    const int b = linkNamed(pair, names[1].string(), d);
    if (a == b || seen.count(a) || seen.count(b)) pair.fail("each link may appear in one pair only");
    seen.insert(a);
    seen.insert(b);
    d.mirror[a] = b;
    d.mirror[b] = a;
  }
}

void readFriction(const TomlTable& root, RobotDescription& d) {
  const std::optional<TomlTable> ft = root.findTable("friction");
  if (!ft) return;
  ft->allowOnly({"coulomb_velocity"});
  if (const std::optional<TomlValue> v = ft->find("coulomb_velocity")) d.coulomb_velocity_radps = positive(*v, kMaxFriction);
}

void readActualModel(const TomlTable& root, RobotDescription& d) {
  const std::optional<TomlTable> at = root.findTable("actual_model");
  if (!at) return;
  at->allowOnly({"mass_policy", "mass_floor", "mass_rate_term"});
  if (const std::optional<TomlValue> policy = at->find("mass_policy")) {
    if (policy->kind() != TomlValue::Kind::String) policy->fail("must be a string: \"error\", \"clamp\" or \"allow\"");
    try {
      d.mass_policy = massPolicyFromString(policy->string());
    } catch (const std::invalid_argument& e) {
      policy->fail(e.what());
    }
  }
  if (const std::optional<TomlValue> floor = at->find("mass_floor")) d.mass_floor_kg = positive(*floor, kMaxMass);
  d.mass_rate_term = booleanOr(*at, "mass_rate_term", false);
}

void readStandingPosture(const TomlTable& root, RobotDescription& d) {
  const std::optional<TomlValue> posture = root.find("standing_posture");
  if (!posture) return;
  const std::vector<TomlValue> angles = elementsOf(*posture);
  if (static_cast<int>(angles.size()) != d.dof())
    posture->fail("must be a list of " + std::to_string(d.dof()) + " angles (rad), one per joint");
  for (const TomlValue& angle : angles) d.standing_posture_rad.push_back(constant(angle));
}

RobotDescription readRobot(const TomlTable& root) {
  root.allowOnly({"name", "gravity", "standing_posture", "links", "joints", "contacts", "mirror", "friction",
                  "actual_model"});
  RobotDescription d;
  d.source = root.source();
  // The name picks the robot's gains files (controllers/gains/<name>.toml): required, and a name,
  // not a path (a "../" in it would read a gains file outside the data folder).
  d.name = name(root.value("name"));
  if (d.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") != std::string::npos ||
      d.name.front() == '.')
    root.value("name").fail("'" + d.name + "' is not a robot name: letters, digits, '_', '-' and '.' only, not starting "
                            "with '.' (it names the gains files controllers/gains/<name>.toml)");
  if (const std::optional<TomlValue> gravity = root.find("gravity")) d.gravity_mps2 = positive(*gravity, kMaxGravity);
  readJoints(root, readLinks(root), d);
  readContacts(root, d);
  readMirror(root, d);
  readFriction(root, d);
  readActualModel(root, d);
  readStandingPosture(root, d);
  checkMirrorImage(d);
  return d;
}

}  // namespace

RobotDescription parseRobotDescription(const std::string& toml_text, const std::string& source) {
  return withTomlErrorsAs<RobotFileError>([&] { return readRobot(parseToml(toml_text, source)); });
}

RobotDescription loadRobotDescription(const std::string& path) {
  if (isForeignModelFile(path)) return parseRobotDescription(importRobotFile(path, {}), path);
  return withTomlErrorsAs<RobotFileError>([&] {
    const std::optional<TomlTable> root = readTomlFile(path);
    if (!root) throw TomlInputError(path + ": cannot open robot file");
    return readRobot(*root);
  });
}

}  // namespace biped
