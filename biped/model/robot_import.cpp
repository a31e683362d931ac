#include "biped/model/robot_import.hpp"

#include "biped/support/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>

namespace biped {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kAxisTolerance = 1e-9;     // |a x n| of parallel hinge axes
constexpr double kPlaneTolerance_m = 1e-8;  // distance of a point from the plane
constexpr double kMassTolerance = 1e-9;     // relative, of mirror-image links
constexpr double kPi = 3.14159265358979323846;

// A rigid group: bodies welded together (fixed joints, MJCF bodies without joints).
struct Group {
  std::string name;            // its top body's
  std::vector<int> bodies;
  double mass_kg = 0.0;
  Vector3d com = Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // world axes, about com
  std::vector<std::pair<Vector3d, Vector3d>> segments;
};

// A joint between two groups, in the source's direction (parent -> child).
struct Edge {
  const ForeignJoint* joint = nullptr;
  int parent = -1, child = -1;  // group indices; -1: the world
};

class Importer {
 public:
  Importer(const ForeignModel& model, const ImportOptions& options) : m_(model), o_(options) {}
  std::string toml();

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw RobotFileError(m_.source + ": cannot import this " + m_.format + " model: " + what);
  }
  void buildGroups();
  void findBase();
  void checkPlanar();
  void buildTree();
  void inferMirror();
  void placeFrames();
  std::string write() const;

  Vector2d planar(const Vector3d& p) const { return {(p - origin_).dot(e1_), (p - origin_).dot(e2_)}; }
  Vector2d local(int g, const Vector3d& p) const {
    const Vector2d d = planar(p) - frame_origin_[g];
    const double c = std::cos(frame_angle_[g]), s = std::sin(frame_angle_[g]);
    return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  }
  int groupOfBody(const std::string& name) const;
  Vector3d contactPoint(int group) const;
  // The child of a stance-leg link that is next up the leg (towards the hip), or -1.
  int upTheStanceLeg(int g) const {
    for (int c : children_[static_cast<std::size_t>(g)]) {
      if (c == hip_) return c;
      for (const auto& [a, b] : mirror_)
        if (a == c) return c;
    }
    return -1;
  }

  const ForeignModel& m_;
  const ImportOptions& o_;
  std::vector<int> group_of_;  // per body; -1: the world
  std::vector<Group> groups_;
  std::vector<Edge> edges_;
  bool floating_ = false;
  std::vector<std::string> base_joints_;
  int root_ = -1;                 // the stance link's group
  Vector3d stance_contact_ = Vector3d::Zero();
  const ForeignJoint* pin_ = nullptr;  // the source's hinge to the world, if pinned
  Vector3d n_ = Vector3d::UnitZ(), e1_ = Vector3d::UnitX(), e2_ = Vector3d::UnitY(), origin_ = Vector3d::Zero();
  // The tree from the stance link: order (parents first), parent edge per group.
  std::vector<int> order_;
  std::vector<int> parent_group_, parent_edge_;
  std::vector<std::vector<int>> children_;
  std::vector<std::pair<int, int>> mirror_;  // stance-side group, swing-side group
  int swing_leaf_ = -1;
  int hip_ = -1;  // the link both legs hang on
  Vector3d swing_contact_ = Vector3d::Zero();
  std::vector<Vector2d> frame_origin_;
  std::vector<double> frame_angle_, length_;
};

int Importer::groupOfBody(const std::string& name) const {
  for (std::size_t b = 0; b < m_.bodies.size(); ++b)
    if (m_.bodies[b].name == name) return group_of_[b];
  std::string names;
  for (const Group& g : groups_) names += (names.empty() ? "" : ", ") + g.name;
  fail("no body named '" + name + "'; the links are: " + names);
}

void Importer::buildGroups() {
  group_of_.assign(m_.bodies.size(), -1);
  for (std::size_t b = 0; b < m_.bodies.size(); ++b) {
    const ForeignBody& body = m_.bodies[b];
    if (body.joints.empty()) {
      // Welded: to the world (a massless or fixed base), or into its parent's group.
      const int parent_group = body.parent < 0 ? -1 : group_of_[static_cast<std::size_t>(body.parent)];
      group_of_[b] = parent_group;
      if (parent_group < 0 && body.mass_kg > 0)
        fail("body '" + body.name + "' (" + shortestText(body.mass_kg) + " kg) is welded to the world: a robot's mass must move");
      if (parent_group >= 0) groups_[static_cast<std::size_t>(parent_group)].bodies.push_back(static_cast<int>(b));
      continue;
    }
    group_of_[b] = static_cast<int>(groups_.size());
    Group group;
    group.name = body.name;
    group.bodies = {static_cast<int>(b)};
    groups_.push_back(std::move(group));
  }
  for (Group& g : groups_) {
    for (int b : g.bodies) {
      const ForeignBody& body = m_.bodies[static_cast<std::size_t>(b)];
      g.com += body.mass_kg * body.com;
      g.mass_kg += body.mass_kg;
      g.segments.insert(g.segments.end(), body.segments.begin(), body.segments.end());
    }
    if (g.mass_kg > 0) g.com /= g.mass_kg;
    for (int b : g.bodies) {
      const ForeignBody& body = m_.bodies[static_cast<std::size_t>(b)];
      const Vector3d d = body.com - g.com;
      g.inertia += body.inertia + body.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
  }
  for (std::size_t b = 0; b < m_.bodies.size(); ++b) {
    const ForeignBody& body = m_.bodies[b];
    const int parent = body.parent < 0 ? -1 : group_of_[static_cast<std::size_t>(body.parent)];
    for (const ForeignJoint& j : body.joints) edges_.push_back({&j, parent, group_of_[b]});
  }
}

void Importer::findBase() {
  std::vector<const Edge*> to_world;
  for (const Edge& e : edges_)
    if (e.parent < 0) to_world.push_back(&e);
  const bool one_hinge = to_world.size() == 1 && to_world[0]->joint->type == ForeignJoint::Type::Hinge;
  if (!one_hinge) {
    floating_ = true;
    for (const Edge* e : to_world) base_joints_.push_back(e->joint->name);
  }
  std::string base;
  for (const std::string& j : base_joints_) base += (base.empty() ? "" : ", ") + j;
  if (floating_) {
    if (o_.contact.empty())
      fail("it has a floating base (" + base +
           ") and the robot file describes single support, with the stance foot pinned to the ground: give the "
           "stance foot's link with --contact LINK (Python: contact=) and its contact point with --contact-point "
           "SITE or X,Y,Z in that link's frame; the floating base's joints are then replaced by that pin");
    // Every base joint hangs on one group, which becomes an ordinary link of the tree.
    std::set<int> carried;
    for (const Edge* e : to_world) carried.insert(e->child);
    if (carried.size() > 1) fail("the floating base's joints (" + base + ") carry more than one body");
    root_ = groupOfBody(o_.contact);
    if (root_ < 0) fail("--contact '" + o_.contact + "' is welded to the world");
    stance_contact_ = contactPoint(root_);
    edges_.erase(std::remove_if(edges_.begin(), edges_.end(), [](const Edge& e) { return e.parent < 0; }), edges_.end());
  } else {
    pin_ = to_world[0]->joint;
    root_ = to_world[0]->child;
    if (!o_.contact.empty() && groupOfBody(o_.contact) != root_)
      fail("--contact '" + o_.contact + "': the model is pinned to the world by joint '" + pin_->name + "' at link '" +
           groups_[static_cast<std::size_t>(root_)].name + "', which is its stance link");
    stance_contact_ = o_.contact_point.empty() ? pin_->point : contactPoint(root_);
    if ((stance_contact_ - pin_->point).norm() > kPlaneTolerance_m)
      fail("--contact-point is not where joint '" + pin_->name + "' pins the model to the world");
    edges_.erase(std::remove_if(edges_.begin(), edges_.end(), [](const Edge& e) { return e.parent < 0; }), edges_.end());
  }
  for (const Edge& e : edges_)
    if (e.joint->type != ForeignJoint::Type::Hinge)
      fail("joint '" + e.joint->name + "' is not a hinge (revolute or continuous): a planar robot file has hinges only");
}

Vector3d Importer::contactPoint(int group) const {
  const std::string& text = o_.contact_point;
  if (text.empty()) {
    std::string sites;
    for (const auto& [name, site] : m_.sites)
      if (group_of_[static_cast<std::size_t>(site.first)] == group) sites += (sites.empty() ? "" : ", ") + name;
    fail("give the stance contact point with --contact-point: a site of link '" + groups_[static_cast<std::size_t>(group)].name +
         "' (" + (sites.empty() ? "it has none" : sites) + ") or X,Y,Z in the frame of body '" + o_.contact + "'");
  }
  if (const auto it = m_.sites.find(text); it != m_.sites.end()) {
    if (group_of_[static_cast<std::size_t>(it->second.first)] != group)
      fail("--contact-point site '" + text + "' is not on link '" + groups_[static_cast<std::size_t>(group)].name + "'");
    return it->second.second;
  }
  std::stringstream in(text);
  Vector3d p;
  char comma = ',';
  for (int i = 0; i < 3; ++i)
    if (!(in >> p[i]) || (i < 2 && !(in >> comma && comma == ',')))
      fail("--contact-point '" + text + "' is neither a site of the model nor X,Y,Z (three numbers, m)");
  std::string body = o_.contact.empty() ? groups_[static_cast<std::size_t>(group)].name : o_.contact;
  for (const ForeignBody& b : m_.bodies)
    if (b.name == body) return b.origin + b.rotation * p;
  fail("no body named '" + body + "'");
}

void Importer::checkPlanar() {
  const ForeignJoint* reference = pin_;
  for (const Edge& e : edges_)
    if (!reference) reference = e.joint;
  if (!reference) fail("it has no hinge joints");
  n_ = reference->axis.normalized();
  for (const Edge& e : edges_) {
    const double off = e.joint->axis.normalized().cross(n_).norm();
    if (off > kAxisTolerance)
      fail("joint '" + e.joint->name + "' turns about an axis " + shortestText(std::asin(std::min(1.0, off))) +
           " rad from joint '" + reference->name + "''s: every hinge of a planar robot turns about parallel axes");
  }
  const double g = m_.gravity.norm();
  if (!(g > 0)) fail("it has no gravity (" + m_.gravity_note + ")");
  if (std::abs(m_.gravity.dot(n_)) > kAxisTolerance * g)
    fail("gravity (" + m_.gravity_note + ") is not in the plane of motion: it has a component " +
         shortestText(m_.gravity.dot(n_)) + " m/s^2 along the hinge axes");
  e2_ = -m_.gravity / g;
  e2_ -= e2_.dot(n_) * n_;
  e2_.normalize();
  e1_ = e2_.cross(n_);
  origin_ = stance_contact_;
  const auto inPlane = [&](const Vector3d& p, const std::string& what) {
    const double d = (p - origin_).dot(n_);
    if (std::abs(d) > kPlaneTolerance_m)
      fail(what + " is " + shortestText(std::abs(d)) + " m off the plane of motion (through the stance contact, normal to the hinge axes)");
  };
  for (const Edge& e : edges_) inPlane(e.joint->point, "joint '" + e.joint->name + "'");
  for (const Group& gr : groups_) {
    if (!(gr.mass_kg > 0)) fail("link '" + gr.name + "' has no mass; a robot file's links all have mass");
    inPlane(gr.com, "the centre of mass of link '" + gr.name + "'");
  }
}

void Importer::buildTree() {
  const std::size_t n = groups_.size();
  parent_group_.assign(n, -2);
  parent_edge_.assign(n, -1);
  children_.assign(n, {});
  parent_group_[static_cast<std::size_t>(root_)] = -1;
  order_ = {root_};
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const int g = order_[k];
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      const Edge& edge = edges_[e];
      const int other = edge.parent == g ? edge.child : edge.child == g ? edge.parent : -2;
      if (other < 0 || static_cast<int>(e) == parent_edge_[static_cast<std::size_t>(g)]) continue;
      if (parent_group_[static_cast<std::size_t>(other)] != -2) fail("its joints close a loop at link '" + groups_[static_cast<std::size_t>(other)].name + "'");
      parent_group_[static_cast<std::size_t>(other)] = g;
      parent_edge_[static_cast<std::size_t>(other)] = static_cast<int>(e);
      children_[static_cast<std::size_t>(g)].push_back(other);
      order_.push_back(other);
    }
  }
  // Depth first, each joint's subtree right after it (the order MJCF export needs).
  std::vector<int> depth_first;
  const std::function<void(int)> visit = [&](int g) {
    depth_first.push_back(g);
    for (int c : children_[static_cast<std::size_t>(g)]) visit(c);
  };
  visit(root_);
  order_ = depth_first;
  for (std::size_t g = 0; g < n; ++g)
    if (parent_group_[g] == -2) fail("link '" + groups_[g].name + "' is not connected to the stance link");
}

double planarInertia(const Group& g, const Vector3d& n) { return n.dot(g.inertia * n); }

bool sameBody(const Group& a, const Group& b, const Vector3d& n) {
  const auto close = [](double x, double y) { return std::abs(x - y) <= kMassTolerance * std::max(std::abs(x), std::abs(y)); };
  return close(a.mass_kg, b.mass_kg) && close(planarInertia(a, n), planarInertia(b, n));
}

void Importer::inferMirror() {
  const auto name = [&](int g) { return groups_[static_cast<std::size_t>(g)].name; };
  if (!o_.mirror.empty()) {
    for (const auto& [a, b] : o_.mirror) mirror_.emplace_back(groupOfBody(a), groupOfBody(b));
  } else {
    // The hip: the link farthest up the stance leg where another chain of the same links hangs.
    for (std::size_t k = 0; k < order_.size(); ++k) {
      const int hip = order_[k];
      std::vector<int> stance;  // from below the hip down to the stance link
      for (int g = parent_group_[static_cast<std::size_t>(hip)]; g >= 0; g = parent_group_[static_cast<std::size_t>(g)]) stance.push_back(g);
      if (stance.empty() || stance.size() <= mirror_.size()) continue;
      for (int first : children_[static_cast<std::size_t>(hip)]) {
        std::vector<std::pair<int, int>> pairs;
        int at = first;
        for (std::size_t depth = 0; depth < stance.size() && at >= 0; ++depth) {
          if (!sameBody(groups_[static_cast<std::size_t>(stance[depth])], groups_[static_cast<std::size_t>(at)], n_)) break;
          pairs.emplace_back(stance[depth], at);
          if (depth + 1 == stance.size()) break;
          int next = -1;
          for (int c : children_[static_cast<std::size_t>(at)])
            if (sameBody(groups_[static_cast<std::size_t>(stance[depth + 1])], groups_[static_cast<std::size_t>(c)], n_)) next = c;
          at = next;
        }
        if (pairs.size() == stance.size()) mirror_ = pairs;
      }
    }
    if (mirror_.empty())
      fail("no swing leg mirrors the stance leg (a chain from a link up the stance leg whose links have the stance "
           "leg's masses and inertias, in order): name the pairs with --mirror STANCE_LINK:SWING_LINK,...");
  }
  for (const auto& [a, b] : mirror_)
    if (a == root_) swing_leaf_ = b;
  if (swing_leaf_ < 0) fail("--mirror does not pair the stance link '" + name(root_) + "' with a swing-leg link");
  for (const auto& [a, b] : mirror_) {
    const int above = parent_group_[static_cast<std::size_t>(b)];
    if (std::none_of(mirror_.begin(), mirror_.end(), [&](const auto& pair) { return pair.second == above; })) hip_ = above;
  }
  // The swing contact: where the stance contact is on the stance link, carried to its mirror image
  // by the planar rigid motion that maps the stance link's (joint to the hip, centre of mass) onto
  // the swing link's (proximal joint, centre of mass).
  const int up = upTheStanceLeg(root_);
  if (up < 0) fail("the stance link '" + name(root_) + "' carries no joint towards the hip");
  const Vector2d j_s = planar(edges_[static_cast<std::size_t>(parent_edge_[static_cast<std::size_t>(up)])].joint->point);
  const Vector2d j_w = planar(edges_[static_cast<std::size_t>(parent_edge_[static_cast<std::size_t>(swing_leaf_)])].joint->point);
  const Vector2d c_s = planar(groups_[static_cast<std::size_t>(root_)].com) - j_s;
  const Vector2d c_w = planar(groups_[static_cast<std::size_t>(swing_leaf_)].com) - j_w;
  if (c_s.norm() < 1e-9 || c_w.norm() < 1e-9)
    fail("the stance link's centre of mass is at its joint: the swing contact cannot be placed by the mirror image");
  const double turn = std::atan2(c_w.y(), c_w.x()) - std::atan2(c_s.y(), c_s.x());
  const Eigen::Rotation2Dd rotate(turn);
  const Vector2d swing = j_w + rotate * (planar(stance_contact_) - j_s);
  swing_contact_ = origin_ + swing.x() * e1_ + swing.y() * e2_;
}

void Importer::placeFrames() {
  const std::size_t n = groups_.size();
  frame_origin_.assign(n, Vector2d::Zero());
  frame_angle_.assign(n, 0.0);
  length_.assign(n, 0.0);
  std::set<int> stance_path;  // the stance leg below the hip
  for (const auto& [a, b] : mirror_) stance_path.insert(a);
  for (int g : order_) {
    const std::size_t i = static_cast<std::size_t>(g);
    frame_origin_[i] = g == root_ ? planar(stance_contact_) : planar(edges_[static_cast<std::size_t>(parent_edge_[i])].joint->point);
    // The distal point: the swing contact, the next joint up the stance leg, the farthest child
    // joint, the farthest drawn point, or twice the centre of mass.
    std::vector<Vector2d> candidates;
    if (g == swing_leaf_) candidates.push_back(planar(swing_contact_));
    if (stance_path.count(g) && upTheStanceLeg(g) >= 0)
      candidates.push_back(planar(edges_[static_cast<std::size_t>(parent_edge_[static_cast<std::size_t>(upTheStanceLeg(g))])].joint->point));
    const auto farthest = [&](const std::vector<Vector2d>& points) -> std::optional<Vector2d> {
      std::optional<Vector2d> best;
      for (const Vector2d& p : points)
        if ((p - frame_origin_[i]).norm() > 1e-9 && (!best || (p - frame_origin_[i]).norm() > (*best - frame_origin_[i]).norm())) best = p;
      return best;
    };
    std::optional<Vector2d> distal = farthest(candidates);
    if (!distal) {
      std::vector<Vector2d> joints;
      for (int c : children_[i]) joints.push_back(planar(edges_[static_cast<std::size_t>(parent_edge_[static_cast<std::size_t>(c)])].joint->point));
      distal = farthest(joints);
    }
    if (!distal) {
      std::vector<Vector2d> drawn;
      for (const auto& [a, b] : groups_[i].segments) {
        drawn.push_back(planar(a));
        drawn.push_back(planar(b));
      }
      distal = farthest(drawn);
    }
    if (!distal) {
      const Vector2d com = planar(groups_[i].com);
      if ((com - frame_origin_[i]).norm() > 1e-9) distal = frame_origin_[i] + 2.0 * (com - frame_origin_[i]);
    }
    if (!distal) fail("link '" + groups_[i].name + "' has no point away from its joint (no child joint, geometry or offset centre of mass) to give it a length");
    const Vector2d d = *distal - frame_origin_[i];
    frame_angle_[i] = std::atan2(d.y(), d.x());
    length_[i] = d.norm();
  }
}

std::string point(const Vector2d& p) {
  const auto clean = [](double v) { return std::abs(v) < 1e-15 ? 0.0 : v; };
  return "[" + shortestText(clean(p.x())) + ", " + shortestText(clean(p.y())) + "]";
}

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return std::abs(a) < 1e-15 ? 0.0 : a;
}

std::string Importer::write() const {
  std::ostringstream t;
  const auto name = [&](int g) { return groups_[static_cast<std::size_t>(g)].name; };
  t << "# Imported by `biped import` from " << m_.source << " (" << m_.format << ", model '" << m_.name << "').\n"
    << "# The tree is read from the stance contact, " << (floating_ ? "where --contact pins the model (its floating base replaced by joint 0)" : "the model's pin to the world")
    << "; its coordinates are the source's joint coordinates (qpos = q) through each joint's sign and offset.\n"
    << "# Links are the source's bodies (welded bodies merged); frames: origin at the proximal joint of this tree, x towards the distal point.\n"
    << "# Gravity: " << m_.gravity_note << ". The actual masses are the nominal ones (the source has no model uncertainty).\n"
    << "# Mirror image of the legs: " << (o_.mirror.empty() ? "inferred from the structure (equal masses and inertias)" : "given by --mirror")
    << "; the swing contact is the stance contact carried to the mirror link. docs/robot-file.md, \"Importing a robot\".\n\n";
  t << "name = \"" << (o_.name.empty() ? m_.name : o_.name) << "\"\n";
  t << "gravity = " << shortestText(m_.gravity.norm()) << "\n";
  std::vector<const ForeignJoint*> joints;
  joints.push_back(pin_);
  for (std::size_t k = 1; k < order_.size(); ++k)
    joints.push_back(edges_[static_cast<std::size_t>(parent_edge_[static_cast<std::size_t>(order_[k])])].joint);
  if (pin_) {
    std::string posture;
    for (const ForeignJoint* j : joints) {
      const auto it = m_.standing_posture.find(j->name);
      if (it == m_.standing_posture.end()) {
        posture.clear();
        break;
      }
      posture += (posture.empty() ? "" : ", ") + shortestText(it->second);
    }
    if (!posture.empty()) t << "standing_posture = [" << posture << "]\n";
  }
  for (int g : order_) {
    const Group& gr = groups_[static_cast<std::size_t>(g)];
    const double mass = gr.mass_kg;
    t << "\n[links." << gr.name << "]\nmass_nominal = " << shortestText(mass) << "\nmass_actual = " << shortestText(mass)
      << "\nlength = " << shortestText(length_[static_cast<std::size_t>(g)]) << "\ncom = " << point(local(g, gr.com))
      << "\ninertia = " << shortestText(planarInertia(gr, n_)) << "\n";
  }
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const int g = order_[k];
    const ForeignJoint* j = joints[k];
    t << "\n[[joints]]\nname = \"" << (j ? j->name : std::string("contact")) << "\"\n";
    if (k == 0) {
      t << "parent = \"ground\"\nchild = \"" << name(g) << "\"\nactuated = false\n";
      const double s = j ? (j->axis.dot(n_) > 0 ? 1.0 : -1.0) : 1.0;
      if (s < 0) t << "sign = -1\n";
      if (wrapAngle(frame_angle_[static_cast<std::size_t>(g)]) != 0) t << "offset = " << shortestText(wrapAngle(frame_angle_[static_cast<std::size_t>(g)])) << "\n";
      continue;
    }
    const Edge& e = edges_[static_cast<std::size_t>(parent_edge_[static_cast<std::size_t>(g)])];
    const int p = parent_group_[static_cast<std::size_t>(g)];
    const bool reversed = e.child != g;
    const double s = (j->axis.dot(n_) > 0 ? 1.0 : -1.0) * (reversed ? -1.0 : 1.0);
    if (!j->actuated)
      fail("joint '" + j->name + "' has no actuator: in a robot file only the stance contact is passive (add a <motor joint=\"" +
           j->name + "\"/> to the model)");
    t << "parent = \"" << name(p) << "\"\nchild = \"" << name(g) << "\"\nat = " << point(local(p, j->point)) << "\n";
    if (s < 0) t << "sign = -1\n";
    const double offset = wrapAngle(frame_angle_[static_cast<std::size_t>(g)] - frame_angle_[static_cast<std::size_t>(p)]);
    if (offset != 0) t << "offset = " << shortestText(offset) << "\n";
    if (j->limits) t << "limits = [" << shortestText(j->limits->first) << ", " << shortestText(j->limits->second) << "]\n";
    if (j->torque_limit_Nm > 0) t << "torque_limit = " << shortestText(j->torque_limit_Nm) << "\n";
    if (j->armature_kgm2 > 0) t << "rotor_inertia = " << shortestText(j->armature_kgm2) << "   # the source's armature (gear_ratio 1)\n";
    if (j->damping_Nms > 0)
      t << "viscous_nominal = " << shortestText(j->damping_Nms) << "\nviscous_actual = " << shortestText(j->damping_Nms) << "\n";
  }
  t << "\n[contacts.right]\nlink = \"" << name(root_) << "\"\nat = [0, 0]\n";
  t << "\n[contacts.left]\nlink = \"" << name(swing_leaf_) << "\"\nat = " << point(local(swing_leaf_, swing_contact_)) << "\n";
  t << "\n[mirror]\nlinks = [";
  for (std::size_t k = 0; k < mirror_.size(); ++k)
    t << (k ? ", " : "") << "[\"" << name(mirror_[k].first) << "\", \"" << name(mirror_[k].second) << "\"]";
  t << "]\n";
  return t.str();
}

std::string Importer::toml() {
  buildGroups();
  findBase();
  checkPlanar();
  buildTree();
  inferMirror();
  placeFrames();
  std::string text = write();
  try {
    parseRobotDescription(text, m_.source + " (imported)");
  } catch (const std::exception& e) {
    fail(std::string("the robot file it gives is refused by the loader: ") + e.what());
  }
  return text;
}

std::mutex g_readers_mutex;
std::map<std::string, ForeignModelReader>& readers() {
  static std::map<std::string, ForeignModelReader> r;
  return r;
}

std::string extensionOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

std::string importedRobotToml(const ForeignModel& model, const ImportOptions& options) {
  return Importer(model, options).toml();
}

void registerForeignModelReader(const std::string& extension, ForeignModelReader reader) {
  const std::lock_guard<std::mutex> lock(g_readers_mutex);
  readers()[extension] = reader;
}

bool isForeignModelFile(const std::string& path) {
  const std::string ext = extensionOf(path);
  return ext == ".urdf" || ext == ".xml";
}

std::string importRobotFile(const std::string& path, const ImportOptions& options) {
  ForeignModelReader reader = nullptr;
  {
    const std::lock_guard<std::mutex> lock(g_readers_mutex);
    if (const auto it = readers().find(extensionOf(path)); it != readers().end()) reader = it->second;
  }
  if (!reader)
    throw RobotFileError(path + ": a " + extensionOf(path) +
                         " model is read by the biped program and the Python module (built with urdfdom and MuJoCo), "
                         "not by this program; convert it with `biped import " + path + " --out robot.toml`");
  return importedRobotToml(reader(path), options);
}

}  // namespace biped
