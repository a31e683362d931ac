#include "biped/model/chain_geometry.hpp"

#include <cmath>

namespace biped {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Column signs of A: q1 and q2 are interior angles measured clockwise (conventions.md).
constexpr std::array<double, kDof> kAngleSign = {1, -1, -1, 1, 1, 1, 1, 1, 1};

Matrix9 makeAngleMap() {
  Matrix9 a = Matrix9::Zero();
  for (int i = 0; i < kDof; ++i)
    for (int j = 0; j <= i; ++j) a(i, j) = kAngleSign[j];
  return a;
}

Vector9 makeAngleOffset() {
  Vector9 b;
  b << 0, kPi, kPi, kPi, kPi, 0, 0, 0, -kPi;
  return b;
}

// Chain position p (0-based) -> physical link. With the left leg in stance the chain starts at
// the left toe: positions 0..3 are links 8..5, the torso stays, positions 5..8 are links 3..0.
int physicalIndex(Stance stance, int p) { return stance == Stance::Right || p == 4 ? p : 8 - p; }
// Chain joint j -> physical joint; joint 0 (ground contact) has no side.
int physicalJoint(Stance stance, int j) { return stance == Stance::Right || j == 0 ? j : 9 - j; }

}  // namespace

const Matrix9& angleMap() {
  static const Matrix9 a = makeAngleMap();
  return a;
}

const Vector9& angleOffset() {
  static const Vector9 b = makeAngleOffset();
  return b;
}

Vector9 absoluteAngles(const Vector9& q) { return angleMapTimes(q) + angleOffset(); }

Vector9 angleMapTimes(const Vector9& x) {
  Vector9 y;
  double sum = 0.0;
  for (int i = 0; i < kDof; ++i) {
    sum += kAngleSign[i] * x[i];
    y[i] = sum;
  }
  return y;
}

Vector9 angleMapTransposeTimes(const Vector9& v) {
  Vector9 y;
  double sum = 0.0;
  for (int j = kDof - 1; j >= 0; --j) {
    sum += v[j];
    y[j] = kAngleSign[j] * sum;
  }
  return y;
}

void angleMapCongruence(const Matrix9& x, Matrix9& out) {
  // (L^T X L)(j, k) = sum_{i >= j, l >= k} X(i, l): suffix sums along the rows, then down the
  // columns; then the signs s_j s_k.
  Matrix9 rows;
  rows.col(kDof - 1) = x.col(kDof - 1);
  for (int k = kDof - 2; k >= 0; --k) rows.col(k) = x.col(k) + rows.col(k + 1);
  out.row(kDof - 1) = rows.row(kDof - 1);
  for (int j = kDof - 2; j >= 0; --j) out.row(j) = rows.row(j) + out.row(j + 1);
  for (int k = 0; k < kDof; ++k)
    for (int j = 0; j < kDof; ++j) out(j, k) *= kAngleSign[j] * kAngleSign[k];
}

ChainModel buildChainModel(const RobotDescription& robot, Stance stance) {
  ChainModel c;
  c.stance = stance;
  for (int p = 0; p < kLinks; ++p) {
    const LinkData& l = robot.links[physicalIndex(stance, p)];
    c.physical_link[p] = physicalIndex(stance, p);
    c.physical_joint[p] = physicalJoint(stance, p);
    c.length_m[p] = l.length_m;
    // Stance side and torso: d from the proximal joint; swing side runs the other way.
    c.com_offset_m[p] = p <= 4 ? l.com_distance_m : l.length_m - l.com_distance_m;
    c.inertia_kgm2[p] = l.inertia_kgm2;
    c.mass_nominal_kg[p] = l.mass_nominal_kg;
  }
  // Proximal points: chain joints 0..4 along the stance leg, then the swing leg hangs on the hip
  // (proximal end of the torso), not on the torso's far end.
  std::array<Eigen::Matrix<double, 1, kDof>, kLinks> proximal;
  proximal[0].setZero();
  for (int p = 1; p < kLinks; ++p) {
    const int parent = p == 5 ? 3 : p - 1;  // link 6 (index 5) starts where link 5 (torso) starts
    proximal[p] = proximal[parent];
    if (p != 5) proximal[p](p - 1) += c.length_m[p - 1];
    else proximal[p](3) += c.length_m[3];
  }
  for (int p = 0; p < kLinks; ++p) {
    c.com_coeff.row(p) = proximal[p];
    c.com_coeff(p, p) += c.com_offset_m[p];
  }
  // Joint points 0..8 are the proximal points of the chain links 1..9 (joint 4 and 5: hip).
  for (int j = 0; j < kLinks; ++j) c.point_coeff.row(j) = proximal[j];
  c.point_coeff.row(kSwingToeTip) = proximal[8];
  c.point_coeff(kSwingToeTip, 8) += c.length_m[8];
  c.head_coeff = proximal[4];
  c.head_coeff(4) += c.length_m[4];
  return c;
}

Posture forwardKinematics(const ChainModel& chain, const Vector9& q) {
  const Vector9 phi = absoluteAngles(q);
  const Vector9 cs = phi.array().cos();
  const Vector9 sn = phi.array().sin();
  Posture out;
  for (int j = 0; j < kPoints; ++j) out.points[j] = {chain.point_coeff.row(j).dot(cs), chain.point_coeff.row(j).dot(sn)};
  for (int i = 0; i < kLinks; ++i) out.com[i] = {chain.com_coeff.row(i).dot(cs), chain.com_coeff.row(i).dot(sn)};
  out.head = {chain.head_coeff.dot(cs), chain.head_coeff.dot(sn)};
  return out;
}

Eigen::Matrix<double, 2, kDof> pointJacobian(const Eigen::Matrix<double, 1, kDof>& coeff, const Vector9& q) {
  const Vector9 phi = absoluteAngles(q);
  Eigen::Matrix<double, 2, kDof> dp_dphi;
  for (int k = 0; k < kDof; ++k) {
    dp_dphi(0, k) = -coeff(k) * std::sin(phi[k]);
    dp_dphi(1, k) = coeff(k) * std::cos(phi[k]);
  }
  return dp_dphi * angleMap();
}

Point2 pointBiasAcceleration(const Eigen::Matrix<double, 1, kDof>& coeff, const Vector9& q, const Vector9& qdot) {
  const Vector9 phi = absoluteAngles(q);
  const Vector9 w = angleMap() * qdot;
  Point2 a = Point2::Zero();
  for (int k = 0; k < kDof; ++k) a -= coeff(k) * w[k] * w[k] * Point2(std::cos(phi[k]), std::sin(phi[k]));
  return a;
}

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

void exchangeStance(const Vector9& q, const Vector9& qdot, Vector9& q_new, Vector9& qdot_new) {
  const Matrix9& a = angleMap();
  const double phi9 = a.row(8).dot(q) + angleOffset()[8];
  const double phi9_dot = a.row(8).dot(qdot);
  // Interior ankle and ball angles keep their sign; knee and hip angles flip (conventions.md).
  constexpr std::array<double, kDof> sign = {1, 1, 1, -1, -1, -1, -1, 1, 1};
  Vector9 qn, qdn;
  qn[0] = wrapAngle(phi9 + kPi);
  qdn[0] = phi9_dot;
  for (int j = 1; j < kDof; ++j) {
    qn[j] = sign[j] * q[9 - j];
    qdn[j] = sign[j] * qdot[9 - j];
  }
  q_new = qn;
  qdot_new = qdn;
}

}  // namespace biped
