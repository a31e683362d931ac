// The kinematic chain of the nine-link biped as read from the stance toe tip, for either leg in
// stance: which physical link sits at each chain position, where its centre of mass is, the
// paper's relative angles q0..q8 as absolute link directions, forward kinematics, and the
// relabelling of coordinates when the stance leg changes.
//
// Conventions (docs/model.md, from shared/reference/conventions.md): x forward, y up, angles
// counter-clockwise from +x; phi_i is the direction of chain link i from its proximal to its
// distal point. Every link direction is affine in q, phi = A q + b, with a constant A; every
// point of interest is a constant combination of the unit vectors u(phi_k) = (cos, sin). That
// structure is what makes the closed-form dynamics of planar_dynamics.hpp cheap.
#pragma once

#include "biped/model/robot_description.hpp"
#include "biped/model/types.hpp"

#include <array>

namespace biped {

// Number of points reported by forward kinematics: joints 0..8 (4 and 5 are both the hip)
// and the swing toe tip.
inline constexpr int kPoints = 10;
inline constexpr int kSwingToeTip = 9;  // index of the swing toe tip among the points

using PointCoefficients = Eigen::Matrix<double, kPoints, kDof>;

struct ChainModel {
  Stance stance = Stance::Right;
  std::array<int, kLinks> physical_link{};  // chain position -> physical link (0-based, Table 1 order)
  std::array<int, kDof> physical_joint{};   // chain joint -> physical joint (kJointNames)
  Vector9 length_m = Vector9::Zero();
  Vector9 com_offset_m = Vector9::Zero();  // centre of mass from the proximal joint, along the link
  Vector9 inertia_kgm2 = Vector9::Zero();
  Vector9 mass_nominal_kg = Vector9::Zero();
  // com_i = sum_k com_coeff(i, k) u(phi_k); point_j = sum_k point_coeff(j, k) u(phi_k).
  Matrix9 com_coeff = Matrix9::Zero();
  PointCoefficients point_coeff = PointCoefficients::Zero();
  Eigen::Matrix<double, 1, kDof> head_coeff = Eigen::Matrix<double, 1, kDof>::Zero();  // torso's far end
};

ChainModel buildChainModel(const RobotDescription& robot, Stance stance);

// phi = A q + b (conventions.md). A is constant and lower triangular: A(i, j) = s_j (+-1) for
// j <= i, so A = L diag(s) with L the lower-triangular matrix of ones.
const Matrix9& angleMap();
const Vector9& angleOffset();
Vector9 absoluteAngles(const Vector9& q);
// Products with A by its structure (prefix and suffix sums, no multiplications), for the
// closed-form dynamics' per-evaluation work: A x, A^T v and A^T X A.
Vector9 angleMapTimes(const Vector9& x);
Vector9 angleMapTransposeTimes(const Vector9& v);
void angleMapCongruence(const Matrix9& x, Matrix9& out);

struct Posture {
  std::array<Point2, kPoints> points;  // joints 0..8, swing toe tip
  std::array<Point2, kLinks> com;      // chain links 1..9
  Point2 head;                         // distal end of the torso
};
Posture forwardKinematics(const ChainModel& chain, const Vector9& q);

// Jacobian d p / d q (2 x 9) of the point sum_k coeff_k u(phi_k), and the velocity-product term
// (d/dt J) qdot, for impact maps and inverse kinematics.
Eigen::Matrix<double, 2, kDof> pointJacobian(const Eigen::Matrix<double, 1, kDof>& coeff, const Vector9& q);
Point2 pointBiasAcceleration(const Eigen::Matrix<double, 1, kDof>& coeff, const Vector9& q, const Vector9& qdot);

// Relabelling at a stance exchange: the old swing toe tip becomes the pivot and the chain is read
// from the other end (conventions.md): q' = (phi_9 + pi, q8, q7, -q6, -q5, -q4, -q3, q2, q1),
// q'_0 wrapped to (-pi, pi]. Velocities map with the same (linear) relation. The function is its
// own inverse up to the 2 pi wrap of q0.
void exchangeStance(const Vector9& q, const Vector9& qdot, Vector9& q_new, Vector9& qdot_new);

// Wraps an angle to (-pi, pi].
double wrapAngle(double a);

}  // namespace biped
