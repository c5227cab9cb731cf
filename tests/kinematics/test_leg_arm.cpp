// SPDX-License-Identifier: MIT
// Tests of the abduction + pitch + pitch arm (Arms 2 and 3): FK(IK(x)) == x,
// IK(FK(q)) == q, the Jacobian against central differences, the exact
// mirror of Arm 2 and Arm 3, singular / boundary / unreachable / joint-limit
// targets and NaN input. Oracles: FK itself (an independent formula from IK),
// finite differences, Eigen::AngleAxis compositions and brute-force nearest points.
#include "arms/kinematics/leg_arm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "arms/robot/arms_geometry.hpp"
#include "support/test_config.hpp"

namespace {

using arms::kinematics::IkStatus;
using arms::kinematics::LegArmd;
using arms::kinematics::LegArmParametersd;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

Vector3d random_q(const LegArmParametersd& p, std::mt19937_64& rng) {
  Vector3d q;
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    q[j] = std::uniform_real_distribution<double>(p.angle_min[k], p.angle_max[k])(rng);
  }
  return q;
}

bool inside(const LegArmParametersd& p, const Vector3d& q) {
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (!(q[j] >= p.angle_min[k] && q[j] <= p.angle_max[k])) return false;
  }
  return true;
}

// An FK written differently from the header: Eigen rotations about the axes.
Vector3d fk_oracle(const LegArmParametersd& p, const Vector3d& q) {
  const double phi1 = p.axis_sign[0] * q[0] + p.zero_offset[0];
  const double phi2 = p.axis_sign[1] * q[1] + p.zero_offset[1];
  const double phi3 = p.axis_sign[2] * q[2] + p.zero_offset[2];
  const Eigen::Matrix3d r1 = Eigen::AngleAxisd(phi1, Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d r2 = Eigen::AngleAxisd(phi2, Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r3 = Eigen::AngleAxisd(phi3, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d pm = r1 * (Vector3d(0, p.hip_offset, 0) + r2 * (Vector3d(0, 0, -p.thigh) +
                                                                 r3 * Vector3d(0, 0, -p.shank)));
  return p.mount_position + p.mount_rotation * pm;
}

// A non-trivial geometry: tilted mount, signs, offsets (everything a CAD model may change).
LegArmParametersd odd_geometry() {
  LegArmParametersd p = arms::robot::arms_arm2();
  p.mount_rotation = (Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  p.mount_position = Vector3d(0.1, -0.2, 0.05);
  p.hip_offset = 0.03;
  p.thigh = 0.21;
  p.shank = 0.17;
  p.axis_sign = {-1.0, 1.0, -1.0};
  p.zero_offset = {0.1, -0.2, 0.3};
  return p;
}

class LegArmParam : public ::testing::TestWithParam<int> {
 protected:
  LegArmParametersd params() const {
    switch (GetParam()) {
      case 0: return arms::robot::arms_arm2();
      case 1: return arms::robot::arms_arm3();
      default: return odd_geometry();
    }
  }
};

TEST_P(LegArmParam, ParametersValidate) { EXPECT_EQ(params().validate(), arms::kinematics::GeometryError::kNone); }

TEST_P(LegArmParam, FkMatchesRotationComposition) {
  const LegArmParametersd p = params();
  const LegArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 1);
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector3d q = random_q(p, rng);
    ASSERT_LT((arm.fk(q) - fk_oracle(p, q)).norm(), 1e-14);
  }
}

// FK(IK(x)) == x over random reachable targets (x = FK of random angles inside the limits),
// starting from unrelated random current angles.
TEST_P(LegArmParam, FkOfIkReachesRandomReachableTargets) {
  const LegArmParametersd p = params();
  const LegArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 2);
  double worst = 0;
  const long n = arms::test::scaled(100000);
  for (long i = 0; i < n; ++i) {
    const Vector3d target = arm.fk(random_q(p, rng));
    const Vector3d current = random_q(p, rng);
    const auto r = arm.ik(target, current);
    ASSERT_EQ(r.status, IkStatus::kOk) << i;
    ASSERT_TRUE(inside(p, r.q)) << r.q.transpose();
    ASSERT_NE(r.feasible_branches & (1u << r.branch), 0u);
    const double error = (arm.fk(r.q) - target).norm();
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-9) << i;
    ASSERT_LT(r.error, 1e-9);
  }
  RecordProperty("worst_fk_ik_error_m", std::to_string(worst));
  std::printf("leg arm %d: %ld targets, worst |FK(IK(x)) - x| = %.3g m\n", GetParam(), n, worst);
}

// IK(FK(q)) with current = q returns q (the closest feasible branch is q's own).
TEST_P(LegArmParam, IkOfFkReturnsTheSameAngles) {
  const LegArmParametersd p = params();
  const LegArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 3);
  double worst = 0;
  for (long i = 0; i < arms::test::scaled(100000); ++i) {
    const Vector3d q = random_q(p, rng);
    const auto r = arm.ik(arm.fk(q), q);
    ASSERT_EQ(r.status, IkStatus::kOk);
    // Near the stretched knee the branches merge and the knee angle is only
    // determined to ~sqrt(eps); away from it the answer is q itself.
    const double phi3 = arm.geometric(q)[2];
    if (std::fabs(std::sin(phi3)) > 1e-4) {
      worst = std::max(worst, (r.q - q).cwiseAbs().maxCoeff());
      ASSERT_LT((r.q - q).cwiseAbs().maxCoeff(), 1e-9) << q.transpose() << " -> " << r.q.transpose();
    } else {
      ASSERT_LT((arm.fk(r.q) - arm.fk(q)).norm(), 1e-9);
    }
  }
  std::printf("leg arm %d: worst |IK(FK(q)) - q| = %.3g rad\n", GetParam(), worst);
}

// Each feasible branch, when preferred, is taken and reaches the target.
TEST_P(LegArmParam, EveryFeasibleBranchReachesTheTarget) {
  const LegArmParametersd p = params();
  const LegArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 4);
  int branch_seen[4] = {0, 0, 0, 0};
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const Vector3d target = arm.fk(random_q(p, rng));
    const auto r = arm.ik(target, Vector3d::Zero());
    for (std::uint8_t b = 0; b < 4; ++b) {
      if (!(r.feasible_branches & (1u << b))) continue;
      const auto rb = arm.ik(target, Vector3d::Zero(), b);
      ASSERT_EQ(rb.branch, b);
      ASSERT_TRUE(inside(p, rb.q));
      ASSERT_LT((arm.fk(rb.q) - target).norm(), 1e-9);
      ++branch_seen[b];
    }
  }
  for (int b = 0; b < 4; ++b) EXPECT_GT(branch_seen[b], 0) << "branch " << b << " never feasible";
}

TEST_P(LegArmParam, JacobianMatchesCentralDifferences) {
  const LegArmParametersd p = params();
  const LegArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 5);
  const double h = 1e-6;
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector3d q = random_q(p, rng);
    const Eigen::Matrix3d j = arm.jacobian(q);
    for (int c = 0; c < 3; ++c) {
      Vector3d dq = Vector3d::Zero();
      dq[c] = h;
      const Vector3d fd = (arm.fk(q + dq) - arm.fk(q - dq)) / (2 * h);
      ASSERT_LT((j.col(c) - fd).norm(), 1e-8) << "column " << c;
    }
  }
}

// Targets outside the workspace: a status, angles inside the limits, and the
// reported error is the true distance of FK(q) from the target.
TEST_P(LegArmParam, RandomUnreachableTargetsGiveFiniteAnglesInsideTheLimits) {
  const LegArmParametersd p = params();
  const LegArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 6);
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  int unreachable = 0, limited = 0;
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const Vector3d target(box(rng), box(rng), box(rng));
    const auto r = arm.ik(target, random_q(p, rng));
    ASSERT_TRUE(r.q.allFinite());
    ASSERT_TRUE(inside(p, r.q));
    ASSERT_NEAR(r.error, (arm.fk(r.q) - target).norm(), 1e-9);
    if (r.status == IkStatus::kUnreachable) ++unreachable;
    if (r.status == IkStatus::kJointLimit) ++limited;
    if (r.status == IkStatus::kOk) {
      ASSERT_LT(r.error, 1e-9);
    }
    if (r.status != IkStatus::kOk) {
      ASSERT_GT(r.error, 0.0);
    }
  }
  EXPECT_GT(unreachable, 0);
  EXPECT_GT(limited, 0);
}

INSTANTIATE_TEST_SUITE_P(Arms, LegArmParam, ::testing::Values(0, 1, 2));

// Without joint limits and with d = 0 the workspace is a spherical shell about
// the hip: the answer to an outside target is the nearest point of the shell.
TEST(LegArm, UnreachableTargetGoesToTheNearestPointOfTheShell) {
  LegArmParametersd p = arms::robot::arms_arm2();
  p.hip_offset = 0;
  p.angle_min = {-kPi, -kPi, -kPi};
  p.angle_max = {kPi, kPi, kPi};
  const LegArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 7);
  std::normal_distribution<double> normal;
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector3d dir = Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double reach = p.thigh + p.shank;
    const double distance = std::uniform_real_distribution<double>(1.01 * reach, 3 * reach)(rng);
    const Vector3d target = p.mount_position + distance * dir;
    const auto r = arm.ik(target, Vector3d::Zero());
    ASSERT_EQ(r.status, IkStatus::kUnreachable);
    ASSERT_LT((arm.fk(r.q) - (p.mount_position + reach * dir)).norm(), 1e-9);
    ASSERT_NEAR(r.error, distance - reach, 1e-9);
  }
}

TEST(LegArm, FullyStretchedAndFoldedTargets) {
  const LegArmParametersd p = arms::robot::arms_arm2();
  const LegArmd arm(p);
  for (const double q1 : {-1.5, -0.5, 0.0, 0.5}) {
    for (const double q2 : {-1.9, -0.7, 0.0, 1.2, 1.9}) {
      const Vector3d q(q1, q2, 0.0);  // stretched knee: both knee branches coincide
      const auto r = arm.ik(arm.fk(q), Vector3d(0.1, 0.1, 0.1));
      EXPECT_EQ(r.status, IkStatus::kOk);
      EXPECT_LT((arm.fk(r.q) - arm.fk(q)).norm(), 1e-12);
      EXPECT_LT((r.q - q).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
  // Exactly at full reach along the leg's straight-down direction.
  const Vector3d down = p.mount_position + Vector3d(0, p.hip_offset, -(p.thigh + p.shank));
  const auto r = arm.ik(down, Vector3d::Zero());
  EXPECT_EQ(r.status, IkStatus::kOk);
  EXPECT_LT((arm.fk(r.q) - down).norm(), 1e-12);
  EXPECT_LT(r.q.cwiseAbs().maxCoeff(), 1e-6);
  // Beyond full reach straight down (in the leg's plane): projected onto the stretched leg.
  const Vector3d beyond = p.mount_position + Vector3d(0, p.hip_offset, -0.5);
  const auto rb = arm.ik(beyond, Vector3d::Zero());
  EXPECT_EQ(rb.status, IkStatus::kUnreachable);
  EXPECT_NEAR(rb.error, 0.5 - (p.thigh + p.shank), 1e-12);
  EXPECT_LT((arm.fk(rb.q) - down).norm(), 1e-12);
}

// d = 0 and the target on the abduction axis: the abduction is undetermined and kept.
TEST(LegArm, TargetOnTheAbductionAxisKeepsTheCurrentAbduction) {
  LegArmParametersd p = arms::robot::arms_arm2();
  p.hip_offset = 0;
  const LegArmd arm(p);
  for (const double q1 : {-1.2, -0.3, 0.4}) {
    const Vector3d target = p.mount_position + Vector3d(0.25, 0, 0);
    const auto r = arm.ik(target, Vector3d(q1, 0.0, 0.0));
    EXPECT_TRUE(r.singular);
    EXPECT_EQ(r.status, IkStatus::kOk);
    EXPECT_DOUBLE_EQ(r.q[0], q1);
    EXPECT_LT((arm.fk(r.q) - target).norm(), 1e-12);
  }
  // The mount point itself (inside the annulus hole, l1 == l2 folds onto it exactly).
  const auto r = arm.ik(p.mount_position, Vector3d(0.2, 0.3, 0.0));
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_TRUE(inside(p, r.q));
  EXPECT_NEAR(r.error, (arm.fk(r.q) - p.mount_position).norm(), 1e-12);
}

// With d != 0: a target inside the cylinder the hip offset sweeps (on the axis itself too).
TEST(LegArm, TargetInsideTheHipOffsetCylinder) {
  const LegArmParametersd p = arms::robot::arms_arm2();
  const LegArmd arm(p);
  for (const double x : {-0.25, 0.25}) {
    const Vector3d target = p.mount_position + Vector3d(x, 0, 0);
    const auto r = arm.ik(target, Vector3d(-0.2, 0.3, 0.4));
    EXPECT_TRUE(r.q.allFinite());
    EXPECT_TRUE(inside(p, r.q));
    EXPECT_NE(r.status, IkStatus::kOk);
    EXPECT_NEAR(r.error, (arm.fk(r.q) - target).norm(), 1e-12);
    EXPECT_NEAR(r.error, std::fabs(p.hip_offset), 1e-9);  // lifted onto the cylinder, nothing else
  }
}

TEST(LegArm, JointLimitTargetsAreClampedAndReported) {
  const LegArmParametersd p = arms::robot::arms_arm2();
  const LegArmd arm(p);
  // The foot far to the inside (+y) needs theta21 well beyond its 30 deg inward limit.
  LegArmParametersd wide = p;
  wide.angle_min = {-kPi, -kPi, -kPi};
  wide.angle_max = {kPi, kPi, kPi};
  const Vector3d target = LegArmd(wide).fk(Vector3d(1.4, 0.2, 0.3));
  const auto r = arm.ik(target, Vector3d::Zero());
  EXPECT_EQ(r.status, IkStatus::kJointLimit);
  EXPECT_EQ(r.feasible_branches, 0u);
  EXPECT_TRUE(inside(p, r.q));
  EXPECT_GT(r.error, 0.01);
  EXPECT_NEAR(r.error, (arm.fk(r.q) - target).norm(), 1e-12);
}

TEST(LegArm, NonFiniteInputIsRejected) {
  const LegArmd arm(arms::robot::arms_arm2());
  const double nan = std::nan("");
  const auto r = arm.ik(Vector3d(nan, 0, 0), Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(r.status, IkStatus::kInvalidTarget);
  EXPECT_EQ(r.q, Vector3d(0.1, 0.2, 0.3));
  const auto r2 = arm.ik(Vector3d(0, 0, -0.3), Vector3d(nan, 0, 0));
  EXPECT_EQ(r2.status, IkStatus::kInvalidTarget);
  EXPECT_TRUE(r2.q.allFinite());
  const auto r3 = arm.ik(Vector3d(0, std::numeric_limits<double>::infinity(), 0), Vector3d::Zero());
  EXPECT_EQ(r3.status, IkStatus::kInvalidTarget);
}

// Arm 3 is the exact mirror image of Arm 2: same foot mirrored in y for (-q1, q2, q3).
TEST(LegArm, Arm3MirrorsArm2Exactly) {
  const LegArmParametersd p2 = arms::robot::arms_arm2();
  const LegArmParametersd p3 = arms::robot::arms_arm3();
  const LegArmd arm2(p2), arm3(p3);
  const Eigen::Vector3d m(1, -1, 1);
  std::mt19937_64 rng(arms::test::kSeed + 8);
  for (long i = 0; i < arms::test::scaled(100000); ++i) {
    const Vector3d q = random_q(p2, rng);
    const Vector3d qm(-q[0], q[1], q[2]);
    ASSERT_TRUE(inside(p3, qm));
    ASSERT_EQ(arm3.fk(qm), m.cwiseProduct(arm2.fk(q))) << q.transpose();
    // d/dq of the mirrored foot: rows mirrored in y, the first column negated (q1 -> -q1).
    ASSERT_EQ(arm3.jacobian(qm), m.asDiagonal() * arm2.jacobian(q) * Vector3d(-1, 1, 1).asDiagonal());
    const auto r2 = arm2.ik(arm2.fk(q), q);
    const auto r3 = arm3.ik(m.cwiseProduct(arm2.fk(q)), qm);
    ASSERT_EQ(r2.branch, r3.branch);
    ASSERT_LT((Vector3d(-r3.q[0], r3.q[1], r3.q[2]) - r2.q).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(LegArm, FloatAgreesWithDouble) {
  const LegArmParametersd p = arms::robot::arms_arm2();
  const LegArmd arm(p);
  const arms::kinematics::LegArmf armf(p.cast<float>());
  std::mt19937_64 rng(arms::test::kSeed + 9);
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector3d q = random_q(p, rng);
    const Vector3d target = arm.fk(q);
    const auto r = armf.ik(target.cast<float>(), q.cast<float>());
    ASSERT_EQ(r.status, IkStatus::kOk);
    ASSERT_LT((arm.fk(r.q.cast<double>()) - target).norm(), 2e-6);
  }
}

TEST(LegArm, ValidateRejectsBadParameters) {
  using arms::kinematics::GeometryError;
  LegArmParametersd p = arms::robot::arms_arm2();
  p.thigh = 0;
  EXPECT_EQ(p.validate(), GeometryError::kLengthNotPositive);
  p = arms::robot::arms_arm2();
  p.axis_sign[1] = 0.5;
  EXPECT_EQ(p.validate(), GeometryError::kAxisSignInvalid);
  p = arms::robot::arms_arm2();
  p.mount_rotation(0, 1) = 0.5;
  EXPECT_EQ(p.validate(), GeometryError::kMountNotRotation);
  p = arms::robot::arms_arm2();
  p.mount_rotation = -Eigen::Matrix3d::Identity();
  EXPECT_EQ(p.validate(), GeometryError::kMountNotRotation);
  p = arms::robot::arms_arm2();
  p.angle_min[2] = p.angle_max[2];
  EXPECT_EQ(p.validate(), GeometryError::kAngleRangeEmpty);
  p = arms::robot::arms_arm2();
  p.angle_max[0] = 4.0;
  EXPECT_EQ(p.validate(), GeometryError::kAngleRangeTooWide);
  p = arms::robot::arms_arm2();
  p.hip_offset = std::nan("");
  EXPECT_EQ(p.validate(), GeometryError::kNotFinite);
}

}  // namespace
