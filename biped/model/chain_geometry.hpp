// The single-support tree of a robot as read from the stance contact point, for either leg in
// stance: which physical link sits at each position of the tree, where the centres of mass and
// joints are, the coordinates q as absolute link directions, forward kinematics, and the
// relabelling of coordinates when the stance leg changes.
//
// Conventions (docs/model.md, docs/robot-file.md): x forward, y up, angles counter-clockwise
// from +x; phi_i is the direction of tree link i (its frame's x axis). Every link direction is
// affine in q, phi = A q + b with a constant A (A(i, j) = sign_j when link j is link i or one of
// its ancestors); every point of interest is a constant combination of the unit vectors
// u(phi_k) = (cos, sin) and v(phi_k) = (-sin, cos) of the link and its ancestors. That structure
// is what makes the closed-form dynamics of biped/dynamics/planar_dynamics.hpp cheap.
//
// The other stance's tree is the reference tree with every link replaced by its mirror image:
// the same geometry and nominal data at each position, the physical links and joints (and so the
// actual masses, friction and rotors) of the other leg.
#pragma once

#include "biped/model/robot_description.hpp"
#include "biped/model/types.hpp"

#include <array>

namespace biped {

// A point fixed to the robot: point = sum_k along_k u(phi_k) + across_k v(phi_k).
struct PointCoefficients {
  RowN along;
  RowN across;
};

using Jacobian2N = Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxDof>;

struct ChainModel {
  Stance stance = Stance::Right;
  int n = 0;                                 // links = joints = coordinates
  std::array<int, kMaxDof> parent{};         // tree parent of link i, -1: the ground (i = 0 only)
  std::array<int, kMaxDof> physical_link{};  // tree position -> link of the description
  std::array<int, kMaxDof> physical_joint{};  // tree joint -> joint of the description (friction, rotor)
  VectorN angle_sign;        // sign_i of the angle convention
  MatrixN angle_map;         // A, dense (for Jacobians and the impact map; the products use the tree)
  MatrixN sign_outer;        // sign_j sign_k, for A^T X A
  bool is_chain = false;     // parent(i) = i - 1 for every link: the products with A take the short path
  VectorN joint_offset_rad;  // offset_i: phi_i = phi_parent + sign_i q_i + offset_i
  VectorN angle_offset_rad;  // b: phi = A q + b
  VectorN length_m;
  VectorN inertia_kgm2;
  VectorN mass_nominal_kg;
  // Joint i's reflected rotor inertia gear_ratio^2 rotor_inertia, of the physical joint (MuJoCo's
  // armature): added to M(i, i), nominal and actual alike (docs/model.md, "Drives").
  VectorN armature_kgm2;
  // Row i: link i's centre of mass, its proximal joint, its distal point (x = length).
  MatrixN com_along, com_across;
  MatrixN joint_along, joint_across;
  MatrixN end_along, end_across;
  bool has_across = false;   // a point off its link's x axis (the across parts are not all zero)
  PointCoefficients swing_contact;  // the other leg's contact point
  int swing_contact_link = 0;
  // Which part of the robot each tree link is, for pictures: 's' the stance leg, 'w' the swing
  // leg (links with a mirror image), 't' the unpaired links (the torso).
  std::array<char, kMaxDof> part{};
  // At a stance exchange, the other stance's coordinates: q' = P q + c (P integer, q'_0 wrapped
  // to (-pi, pi]), qdot' = P qdot. c_0 = exchange_offset_rad[0] + exchange_turn_rad: the new
  // pivot link's direction offset b and a half turn when that link is read the other way round.
  MatrixN exchange_map;
  VectorN exchange_offset_rad;
  double exchange_turn_rad = 0.0;

  PointCoefficients com(int i) const { return {com_along.row(i), com_across.row(i)}; }
  PointCoefficients joint(int i) const { return {joint_along.row(i), joint_across.row(i)}; }
  PointCoefficients end(int i) const { return {end_along.row(i), end_across.row(i)}; }
};

// Throws RobotFileError when the legs are not mirror images (checkMirrorImage).
ChainModel buildChainModel(const RobotDescription& robot, Stance stance);

// Verifies that exchanging the stance moves no physical point: at random postures, every centre
// of mass, joint and end point of the other stance's tree, read through exchangeStance, is where
// the old tree has the same physical point. Throws RobotFileError naming the link otherwise.
void checkMirrorImage(const RobotDescription& robot);

// phi = A q + b. A as a dense matrix (chain.angle_map, for tests and impact maps), and products
// with A by its tree structure (sums along the tree, no multiplications) for the per-evaluation
// work.
inline const MatrixN& angleMap(const ChainModel& chain) { return chain.angle_map; }
VectorN absoluteAngles(const ChainModel& chain, const VectorN& q);
VectorN angleMapTimes(const ChainModel& chain, const VectorN& x);
VectorN angleMapTransposeTimes(const ChainModel& chain, const VectorN& v);
void angleMapCongruence(const ChainModel& chain, const MatrixN& x, MatrixN& out);  // A^T X A

// cos and sin of the absolute angles phi = A q + b at one configuration: what the kinematics,
// the closed-form terms and the ground's force all start from. The closed loop computes them once
// a sample and hands them to each (ClosedLoopSample::trig); the functions that take q compute
// their own, to the same bits.
struct AngleTrig {
  VectorN cs, sn;
};
void absoluteAngleTrig(const ChainModel& chain, const VectorN& q, AngleTrig& out);

struct Posture {
  int n = 0;
  std::array<Point2, kMaxDof> joint;  // proximal point of link i (joint i)
  std::array<Point2, kMaxDof> end;    // distal point of link i
  std::array<Point2, kMaxDof> com;    // centre of mass of link i
  Point2 swing_contact = Point2::Zero();
  std::array<char, kMaxDof> part{};   // ChainModel::part
};
// Which points forwardKinematics computes: everything, or only the joints and the swing contact
// (what the closed loop watches every sample: touchdown and falls).
enum class PostureParts { All, JointsAndContact };
Posture forwardKinematics(const ChainModel& chain, const VectorN& q, PostureParts parts = PostureParts::All);
Posture forwardKinematics(const ChainModel& chain, const AngleTrig& trig, PostureParts parts = PostureParts::All);
Point2 pointPosition(const ChainModel& chain, const PointCoefficients& point, const VectorN& q);

// Jacobian d p / d q (2 x n) of a point, and the velocity-product term (d/dt J) qdot, for impact
// maps and inverse kinematics.
Jacobian2N pointJacobian(const ChainModel& chain, const PointCoefficients& point, const VectorN& q);
Point2 pointBiasAcceleration(const ChainModel& chain, const PointCoefficients& point, const VectorN& q,
                             const VectorN& qdot);

// Relabelling at a stance exchange: the old swing contact becomes the pivot and the tree is read
// from the other leg. Velocities map with the same (linear) relation; q'_0 is wrapped to
// (-pi, pi]. Exchanging twice is the identity up to the 2 pi wrap of q0.
void exchangeStance(const ChainModel& chain, const VectorN& q, const VectorN& qdot, VectorN& q_new,
                    VectorN& qdot_new);

// The joint torques held through a stance exchange, in the other stance's labels. Generalized
// forces map with the inverse transpose of the velocity map (the power tau . qdot is the same in
// both labellings): tau' = P^-T tau. The ground's moment on the old pivot (tau_0) ends with its
// contact and the new pivot carries none until a controller sets it, so tau_0 is taken as 0 and
// tau'_0 is 0 (rotating the whole robot about the pivot changes q_0 alone in either labelling,
// so no actuator torque maps onto it).
void exchangeStanceTorque(const ChainModel& chain, const VectorN& tau, VectorN& tau_new);

// Wraps an angle to (-pi, pi].
double wrapAngle(double a);

// The tree index of the first unpaired link (the torso), whose proximal joint is the hip; the last
// link when every link has a mirror image.
int hipLink(const ChainModel& chain);

}  // namespace biped
