#include "biped/model/chain_geometry.hpp"

#include "biped/model/angle_map_kernels.hpp"
#include "biped/model/fixed_size.hpp"

#include <Eigen/LU>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace biped {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The tree position of the other stance that holds the mirror image of position p's link: the
// mirror map read as a permutation of tree positions (the same for both stances).
int mirrorPosition(const RobotDescription& robot, int p) { return robot.mirror[p]; }

// Whether the link at reference position a changes direction at a stance exchange: links on the
// path from the stance contact to the swing contact are traversed from the other end once the
// swing contact is the pivot, unless the path only touches them at their proximal joint (the
// torso, whose proximal end is the hip both legs hang on).
std::array<bool, kMaxDof> reversedAtExchange(const RobotDescription& robot) {
  std::array<bool, kMaxDof> reversed{};
  const ContactData& swing = robot.contact(otherStance(robot.reference_stance));
  int below = -1;  // the path's link after `a`, -1 for the contact link itself
  for (int a = swing.link; a >= 0; below = a, a = robot.joints[a].parent) {
    const Point2 exit = below < 0 ? swing.at_m : robot.joints[below].attach_m;
    reversed[a] = exit.norm() > 0.0;
  }
  return reversed;
}

// The joint of the reference tree between the physical links `a` and `b` (either way round).
int jointBetween(const RobotDescription& robot, int a, int b) {
  if (robot.joints[b].parent == a) return b;
  if (robot.joints[a].parent == b) return a;
  throw RobotFileError(robot.source + ": key 'mirror.links': links " + robot.links[a].name + " and " +
                       robot.links[b].name + " are mirror images of adjacent links but are not joined; the mirror "
                       "map must pair the links of the two legs in the same order");
}

void setPointRow(MatrixN& along, MatrixN& across, int row, const MatrixN& base_along, const MatrixN& base_across,
                 int base_row) {
  if (base_row < 0) {
    along.row(row).setZero();
    across.row(row).setZero();
  } else {
    along.row(row) = base_along.row(base_row);
    across.row(row) = base_across.row(base_row);
  }
}

// The exchange map q' = P q + c (see the header), from the tree's structure and the mirror map.
void buildExchangeMap(const RobotDescription& robot, ChainModel& c) {
  const int n = c.n;
  const MatrixN a = angleMap(c);
  const std::array<bool, kMaxDof> reversed = reversedAtExchange(robot);
  // phi'_p = phi_sigma(p) + pi [reversed]: the link now at p was at sigma(p).
  const auto newAngleRow = [&](int p) -> RowN { return a.row(mirrorPosition(robot, p)); };
  const auto newAngleOffset = [&](int p) {
    const int s = mirrorPosition(robot, p);
    return c.angle_offset_rad[s] + (reversed[s] ? kPi : 0.0);
  };
  c.exchange_map = MatrixN::Zero(n, n);
  c.exchange_offset_rad = VectorN::Zero(n);
  c.exchange_map.row(0) = newAngleRow(0);
  c.exchange_offset_rad[0] = c.angle_offset_rad[mirrorPosition(robot, 0)];
  c.exchange_turn_rad = reversed[mirrorPosition(robot, 0)] ? kPi : 0.0;
  for (int p = 1; p < n; ++p) {
    const int parent = c.parent[p];
    // q'_p = sign_p (phi'_p - phi'_parent - offset_p)
    c.exchange_map.row(p) = c.angle_sign[p] * (newAngleRow(p) - newAngleRow(parent));
    double offset = c.angle_sign[p] * (newAngleOffset(p) - newAngleOffset(parent) - c.joint_offset_rad[p]);
    // A whole number of turns is no change of the joint angle: keep the constant in (-pi, pi]
    // and exactly zero when it is a multiple of 2 pi (the relabelling is then exact).
    offset -= 2.0 * kPi * std::round(offset / (2.0 * kPi));
    if (std::abs(offset) < 1e-12) offset = 0.0;
    c.exchange_offset_rad[p] = offset;
  }
}

}  // namespace

VectorN absoluteAngles(const ChainModel& chain, const VectorN& q) {
  return angleMapTimes(chain, q) + chain.angle_offset_rad;
}

VectorN angleMapTimes(const ChainModel& chain, const VectorN& x) {
  return dispatchSize(chain.n, [&](auto size) { return VectorN(angle_map::times<decltype(size)::value>(chain, x)); });
}

VectorN angleMapTransposeTimes(const ChainModel& chain, const VectorN& v) {
  return dispatchSize(chain.n,
                      [&](auto size) { return VectorN(angle_map::transposeTimes<decltype(size)::value>(chain, v)); });
}

void angleMapCongruence(const ChainModel& chain, const MatrixN& x, MatrixN& out) {
  dispatchSize(chain.n, [&](auto size) { angle_map::congruence<decltype(size)::value>(chain, x, out); });
}

ChainModel buildChainModel(const RobotDescription& robot, Stance stance) {
  const int n = robot.dof();
  ChainModel c;
  c.stance = stance;
  c.n = n;
  const bool mirrored = stance != robot.reference_stance;
  c.angle_sign = VectorN::Zero(n);
  c.joint_offset_rad = VectorN::Zero(n);
  c.angle_offset_rad = VectorN::Zero(n);
  c.length_m = VectorN::Zero(n);
  c.inertia_kgm2 = VectorN::Zero(n);
  c.mass_nominal_kg = VectorN::Zero(n);
  c.armature_kgm2 = VectorN::Zero(n);
  c.com_along = c.com_across = MatrixN::Zero(n, n);
  c.joint_along = c.joint_across = MatrixN::Zero(n, n);
  c.end_along = c.end_across = MatrixN::Zero(n, n);
  for (int p = 0; p < n; ++p) {
    const LinkData& link = robot.links[p];  // the geometry of position p: the reference tree's
    const JointData& joint = robot.joints[p];
    c.parent[p] = joint.parent;
    c.physical_link[p] = mirrored ? mirrorPosition(robot, p) : p;
    c.physical_joint[p] = !mirrored || p == 0 ? p
                                              : jointBetween(robot, mirrorPosition(robot, joint.parent),
                                                             mirrorPosition(robot, p));
    c.armature_kgm2[p] = robot.joints[c.physical_joint[p]].reflectedInertia_kgm2();
    c.angle_sign[p] = joint.sign;
    c.joint_offset_rad[p] = joint.offset_rad;
    c.angle_offset_rad[p] = (joint.parent < 0 ? 0.0 : c.angle_offset_rad[joint.parent]) + joint.offset_rad;
    c.length_m[p] = link.length_m;
    c.inertia_kgm2[p] = link.inertia_kgm2;
    c.mass_nominal_kg[p] = link.mass_nominal_kg;
    // Proximal joint: the parent's proximal point plus the attachment in the parent's frame.
    setPointRow(c.joint_along, c.joint_across, p, c.joint_along, c.joint_across, joint.parent);
    if (joint.parent >= 0) {
      c.joint_along(p, joint.parent) += joint.attach_m.x();
      c.joint_across(p, joint.parent) += joint.attach_m.y();
    }
    setPointRow(c.com_along, c.com_across, p, c.joint_along, c.joint_across, p);
    c.com_along(p, p) += link.com_m.x();
    c.com_across(p, p) += link.com_m.y();
    setPointRow(c.end_along, c.end_across, p, c.joint_along, c.joint_across, p);
    c.end_along(p, p) += link.length_m;
  }
  const ContactData& swing = robot.contact(otherStance(robot.reference_stance));
  c.swing_contact_link = swing.link;
  c.swing_contact = c.joint(swing.link);
  c.swing_contact.along[swing.link] += swing.at_m.x();
  c.swing_contact.across[swing.link] += swing.at_m.y();
  // A paired link is on the stance leg when it lies below the first unpaired link (the torso).
  int trunk = -1;
  for (int p = 0; p < n && trunk < 0; ++p)
    if (robot.mirror[p] == p) trunk = p;
  for (int p = 0; p < n; ++p) {
    bool below_trunk = false;
    for (int a = trunk; a >= 0 && !below_trunk; a = robot.joints[a].parent) below_trunk = a == p;
    c.part[p] = robot.mirror[p] == p ? 't' : below_trunk ? 's' : 'w';
  }
  c.has_across = !c.com_across.isZero(0.0) || !c.joint_across.isZero(0.0) || !c.swing_contact.across.isZero(0.0);
  // A(i, j) = sign_j for j = i and every ancestor j of i.
  c.angle_map = MatrixN::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    if (c.parent[i] >= 0) c.angle_map.row(i) = c.angle_map.row(c.parent[i]);
    c.angle_map(i, i) = c.angle_sign[i];
  }
  c.sign_outer = c.angle_sign * c.angle_sign.transpose();
  c.is_chain = true;
  for (int p = 1; p < n; ++p) c.is_chain = c.is_chain && c.parent[p] == p - 1;
  buildExchangeMap(robot, c);
  return c;
}

namespace {

// Forward kinematics and point Jacobians at compile-time size N (fixed_size.hpp).
template <int N>
struct Kinematics {
  using Vec = VecT<N>;
  using Mat = MatT<N>;
  using Jac = Eigen::Matrix<double, 2, N, Eigen::ColMajor, 2, kMaxOf<N>>;

  const ChainModel& chain;
  Vec cs, sn;

  Kinematics(const ChainModel& c, const VectorN& q) : Kinematics(c, Vec(absoluteAngles(c, q)), AbsoluteAngles{}) {}
  Kinematics(const ChainModel& c, const AngleTrig& trig) : chain(c), cs(trig.cs), sn(trig.sn) {}

 private:
  struct AbsoluteAngles {};
  Kinematics(const ChainModel& c, const Vec& phi, AbsoluteAngles) : chain(c), cs(phi.array().cos()), sn(phi.array().sin()) {}

 public:
  Point2 at(const MatrixN& along, const MatrixN& across, int row) const {
    Point2 p(fixedRow<N>(along, row).dot(cs), fixedRow<N>(along, row).dot(sn));
    if (chain.has_across) p += Point2(-fixedRow<N>(across, row).dot(sn), fixedRow<N>(across, row).dot(cs));
    return p;
  }

  Point2 at(const PointCoefficients& point) const {
    if (point.along.size() != cs.size() || point.across.size() != cs.size())
      throw std::invalid_argument("a point's coefficients have " + std::to_string(point.along.size()) + " entries for " +
                                  std::to_string(cs.size()) + " links");
    // Strided like a row of a matrix, so the sums run in the same order as the rows' above.
    using Row = Eigen::Map<const RowT<N>, 0, Eigen::InnerStride<>>;
    const Row along(point.along.data(), 1, point.along.size(), Eigen::InnerStride<>(1));
    const Row across(point.across.data(), 1, point.across.size(), Eigen::InnerStride<>(1));
    Point2 p(along.dot(cs), along.dot(sn));
    if (chain.has_across) p += Point2(-across.dot(sn), across.dot(cs));
    return p;
  }

  Jacobian2N jacobian(const PointCoefficients& point) const {
    // d/dphi_k of along_k u(phi_k) + across_k v(phi_k) = along_k v(phi_k) - across_k u(phi_k).
    Jac dp_dphi(2, chain.n);
    for (int k = 0; k < chain.n; ++k) {
      dp_dphi(0, k) = -point.along[k] * sn[k];
      dp_dphi(1, k) = point.along[k] * cs[k];
      if (chain.has_across) {
        dp_dphi(0, k) -= point.across[k] * cs[k];
        dp_dphi(1, k) -= point.across[k] * sn[k];
      }
    }
    return Jac(dp_dphi * fixedView<N>(chain.angle_map));
  }
};

}  // namespace

Point2 pointPosition(const ChainModel& chain, const PointCoefficients& point, const VectorN& q) {
  return dispatchSize(chain.n, [&](auto size) { return Kinematics<decltype(size)::value>(chain, q).at(point); });
}

namespace {

template <int N>
Posture postureOf(const Kinematics<N>& k, PostureParts parts) {
  const ChainModel& chain = k.chain;
  Posture out;
  out.n = chain.n;
  for (int i = 0; i < chain.n; ++i) {
    out.joint[i] = k.at(chain.joint_along, chain.joint_across, i);
    if (parts == PostureParts::JointsAndContact) continue;
    out.end[i] = k.at(chain.end_along, chain.end_across, i);
    out.com[i] = k.at(chain.com_along, chain.com_across, i);
  }
  out.swing_contact = k.at(chain.swing_contact);
  out.part = chain.part;
  return out;
}

}  // namespace

void absoluteAngleTrig(const ChainModel& chain, const VectorN& q, AngleTrig& out) {
  dispatchSize(chain.n, [&](auto size) {
    const Kinematics<decltype(size)::value> k(chain, q);
    out.cs = k.cs;
    out.sn = k.sn;
  });
}

Posture forwardKinematics(const ChainModel& chain, const VectorN& q, PostureParts parts) {
  return dispatchSize(chain.n, [&](auto size) { return postureOf(Kinematics<decltype(size)::value>(chain, q), parts); });
}

Posture forwardKinematics(const ChainModel& chain, const AngleTrig& trig, PostureParts parts) {
  return dispatchSize(chain.n,
                      [&](auto size) { return postureOf(Kinematics<decltype(size)::value>(chain, trig), parts); });
}

Jacobian2N pointJacobian(const ChainModel& chain, const PointCoefficients& point, const VectorN& q) {
  return dispatchSize(chain.n, [&](auto size) { return Kinematics<decltype(size)::value>(chain, q).jacobian(point); });
}

Point2 pointBiasAcceleration(const ChainModel& chain, const PointCoefficients& point, const VectorN& q,
                             const VectorN& qdot) {
  return dispatchSize(chain.n, [&](auto size) {
    constexpr int N = decltype(size)::value;
    const VecT<N> phi = absoluteAngles(chain, q);
    const VecT<N> w = fixedView<N>(chain.angle_map) * fixedView<N>(qdot);
    Point2 acc = Point2::Zero();
    for (int k = 0; k < chain.n; ++k) {
      const Point2 u(std::cos(phi[k]), std::sin(phi[k]));
      acc -= point.along[k] * w[k] * w[k] * u;
      if (chain.has_across) acc -= point.across[k] * w[k] * w[k] * Point2(-u.y(), u.x());
    }
    return acc;
  });
}

int hipLink(const ChainModel& chain) {
  int hip = 0;
  while (hip + 1 < chain.n && chain.part[hip] != 't') ++hip;
  return hip;
}

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

void exchangeStance(const ChainModel& chain, const VectorN& q, const VectorN& qdot, VectorN& q_new,
                    VectorN& qdot_new) {
  const int n = chain.n;
  VectorN qn(n), qdn(n);
  for (int p = 1; p < n; ++p) {
    // Rows 1.. of P are sparse integer rows: sum them term by term so that a plain relabelling
    // (one +-1 entry, zero offset) is exact.
    double angle = 0.0, rate = 0.0;
    for (int k = 0; k < n; ++k) {
      const double coefficient = chain.exchange_map(p, k);
      if (coefficient == 0.0) continue;
      angle += coefficient * q[k];
      rate += coefficient * qdot[k];
    }
    qn[p] = angle + chain.exchange_offset_rad[p];
    qdn[p] = rate;
  }
  // Row 0 reads the new pivot link's direction: a dense row of A, summed like A's own products.
  dispatchSize(n, [&](auto size) {
    constexpr int N = decltype(size)::value;
    const auto row = fixedRow<N>(chain.exchange_map, 0);
    // phi'_0 = sign_0 q'_0 + offset_0 (for the nine-link robot sign 1 and offset 0: exact).
    const double phi0 = row.dot(fixedView<N>(q)) + chain.exchange_offset_rad[0] + chain.exchange_turn_rad;
    qn[0] = wrapAngle(chain.angle_sign[0] * (phi0 - chain.joint_offset_rad[0]));
    qdn[0] = chain.angle_sign[0] * row.dot(fixedView<N>(qdot));
  });
  q_new = qn;
  qdot_new = qdn;
}

void exchangeStanceTorque(const ChainModel& chain, const VectorN& tau, VectorN& tau_new) {
  MatrixN velocity_map = chain.exchange_map;  // qdot' = V qdot (exchangeStance's rates)
  velocity_map.row(0) *= chain.angle_sign[0];
  VectorN actuators = tau;
  actuators[0] = 0.0;
  tau_new = velocity_map.transpose().partialPivLu().solve(actuators);
  tau_new[0] = 0.0;  // exactly: the solve leaves round-off where the algebra has a zero
}

void checkMirrorImage(const RobotDescription& robot) {
  const int n = robot.dof();
  for (int i = 0; i < n; ++i) {
    const LinkData& a = robot.links[i];
    const LinkData& b = robot.links[robot.mirror[i]];
    const auto differ = [](double x, double y) { return std::abs(x - y) > 1e-12 * std::max(std::abs(x), std::abs(y)); };
    const char* what = differ(a.length_m, b.length_m)               ? "length"
                       : differ(a.mass_nominal_kg, b.mass_nominal_kg) ? "mass_nominal"
                       : differ(a.inertia_kgm2, b.inertia_kgm2)       ? "inertia"
                                                                      : nullptr;
    if (what)
      throw RobotFileError(robot.source + ": key 'links." + b.name + "." + what + "': differs from its mirror image " +
                           a.name + "'s; the legs' nominal models must be mirror images (docs/robot-file.md)");
  }
  const ChainModel from = buildChainModel(robot, robot.reference_stance);
  const ChainModel to = buildChainModel(robot, otherStance(robot.reference_stance));
  // A few fixed, generic postures (no random generator: loading a file is deterministic).
  for (int trial = 0; trial < 3; ++trial) {
    VectorN q(n), qdot(n);
    for (int i = 0; i < n; ++i) q[i] = 0.3 + 0.7 * std::sin(1.3 * i + 2.1 * trial);
    qdot.setZero();
    VectorN q2, qdot2;
    exchangeStance(from, q, qdot, q2, qdot2);
    const Posture old_posture = forwardKinematics(from, q);
    const Posture new_posture = forwardKinematics(to, q2);
    const Point2 shift = old_posture.swing_contact;  // the new pivot, in the old frame
    const auto fail = [&](int p, const std::string& what, double distance) {
      std::ostringstream os;
      os << robot.source << ": key 'mirror.links': at a stance exchange the " << what << " of link "
         << robot.links[to.physical_link[p]].name << " moves by " << distance
         << " m; the legs must be mirror images and the mirror map must pair their links (docs/robot-file.md)";
      throw RobotFileError(os.str());
    };
    for (int p = 0; p < n; ++p) {
      const int link = to.physical_link[p];
      const double com_error = (new_posture.com[p] + shift - old_posture.com[link]).norm();
      if (com_error > 1e-9) fail(p, "centre of mass", com_error);
      const Point2 old_joint = p == 0 ? shift : old_posture.joint[to.physical_joint[p]];
      const double joint_error = (new_posture.joint[p] + shift - old_joint).norm();
      if (joint_error > 1e-9) fail(p, "proximal joint", joint_error);
    }
    const double contact_error = (new_posture.swing_contact + shift).norm();
    if (contact_error > 1e-9) fail(to.swing_contact_link, "contact point", contact_error);
  }
}

}  // namespace biped
