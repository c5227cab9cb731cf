// SPDX-License-Identifier: MIT
// Tests of Arm 1 (wheel arm): FK(IK(x)) == x for centre and heading, IK(FK(q))
// == q, the rolling direction against an Eigen::AngleAxis construction, the
// Jacobian (position and heading rows) against central differences, the
// ground contact, singular (shank horizontal), unreachable and NaN targets.
#include "arms/kinematics/wheel_arm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "arms/robot/arms_geometry.hpp"
#include "support/test_config.hpp"

namespace {

using arms::kinematics::IkStatus;
using arms::kinematics::WheelArmd;
using arms::kinematics::WheelArmParametersd;
using arms::kinematics::WheelTargetd;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

Vector3d random_q(const WheelArmParametersd& p, std::mt19937_64& rng) {
  Vector3d q;
  for (std::size_t j = 0; j < 3; ++j) {
    q[static_cast<int>(j)] = std::uniform_real_distribution<double>(p.angle_min[j], p.angle_max[j])(rng);
  }
  return q;
}

bool inside(const WheelArmParametersd& p, const Vector3d& q) {
  for (std::size_t j = 0; j < 3; ++j) {
    const double v = q[static_cast<int>(j)];
    if (!(v >= p.angle_min[j] && v <= p.angle_max[j])) return false;
  }
  return true;
}

WheelArmParametersd odd_geometry() {
  WheelArmParametersd p = arms::robot::arms_arm1();
  p.mount_rotation = Eigen::AngleAxisd(-0.4, Vector3d(0.2, 1, -0.5).normalized()).toRotationMatrix();
  p.mount_position = Vector3d(0.3, 0.02, -0.05);
  p.lateral_offset = 0.015;
  p.thigh = 0.2;
  p.shank = 0.15;
  p.axis_sign = {1.0, -1.0, -1.0};
  p.zero_offset = {-0.1, 0.2, 0.05};
  return p;
}

// Independent FK: chain of Eigen rotations; rolling direction = local x after the steering rotation.
struct OraclePose {
  Vector3d centre, rolling, axle;
};
OraclePose fk_oracle(const WheelArmParametersd& p, const Vector3d& q) {
  const double phi1 = p.axis_sign[0] * q[0] + p.zero_offset[0];
  const double phi2 = p.axis_sign[1] * q[1] + p.zero_offset[1];
  const double phi3 = p.axis_sign[2] * q[2] + p.zero_offset[2];
  const Eigen::Matrix3d r1 = Eigen::AngleAxisd(phi1, Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r12 = r1 * Eigen::AngleAxisd(phi2, Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r123 = r12 * Eigen::AngleAxisd(phi3, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d pm = r1 * Vector3d(0, p.lateral_offset, -p.thigh) + r12 * Vector3d(0, 0, -p.shank);
  return {p.mount_position + p.mount_rotation * pm, p.mount_rotation * r123.col(0), p.mount_rotation * r123.col(1)};
}

class WheelArmParam : public ::testing::TestWithParam<int> {
 protected:
  WheelArmParametersd params() const { return GetParam() == 0 ? arms::robot::arms_arm1() : odd_geometry(); }
};

TEST_P(WheelArmParam, FkMatchesRotationComposition) {
  const WheelArmParametersd p = params();
  ASSERT_EQ(p.validate(), arms::kinematics::GeometryError::kNone);
  const WheelArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 11);
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector3d q = random_q(p, rng);
    const auto pose = arm.fk_pose(q);
    const OraclePose o = fk_oracle(p, q);
    ASSERT_LT((pose.centre - o.centre).norm(), 1e-14);
    ASSERT_LT((pose.rolling - o.rolling).norm(), 1e-14);
    ASSERT_LT((pose.axle - o.axle).norm(), 1e-14);
    // Heading: the rolling direction's angle in the mount x-y plane.
    const Vector3d fm = p.mount_rotation.transpose() * o.rolling;
    ASSERT_NEAR(std::remainder(pose.heading - std::atan2(fm[1], fm[0]), 2 * kPi), 0.0, 1e-12);
  }
}

TEST_P(WheelArmParam, FkOfIkReachesRandomReachableTargets) {
  const WheelArmParametersd p = params();
  const WheelArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 12);
  double worst = 0, worst_heading = 0;
  const long n = arms::test::scaled(100000);
  for (long i = 0; i < n; ++i) {
    const WheelTargetd target = arm.fk(random_q(p, rng));
    const auto r = arm.ik(target, random_q(p, rng));
    ASSERT_EQ(r.status, IkStatus::kOk) << i;
    ASSERT_TRUE(inside(p, r.q));
    const WheelTargetd reached = arm.fk(r.q);
    const double error = (reached.position - target.position).norm();
    const double herr = std::fabs(std::remainder(reached.heading - target.heading, 2 * kPi));
    worst = std::max(worst, error);
    worst_heading = std::max(worst_heading, herr);
    ASSERT_LT(error, 1e-9);
    ASSERT_LT(herr, 1e-9);
  }
  std::printf("wheel arm %d: %ld targets, worst |FK(IK(x)) - x| = %.3g m, heading %.3g rad\n", GetParam(), n, worst,
              worst_heading);
}

TEST_P(WheelArmParam, IkOfFkReturnsTheSameAngles) {
  const WheelArmParametersd p = params();
  const WheelArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 13);
  for (long i = 0; i < arms::test::scaled(100000); ++i) {
    const Vector3d q = random_q(p, rng);
    const auto r = arm.ik(arm.fk(q), q);
    ASSERT_EQ(r.status, IkStatus::kOk);
    const double phi2 = arm.geometric(q)[1];
    const double cs = std::cos(arm.geometric(q)[0] + phi2);
    if (std::fabs(std::sin(phi2)) > 1e-4 && std::fabs(cs) > 1e-3) {
      ASSERT_LT((r.q - q).cwiseAbs().maxCoeff(), 1e-9) << q.transpose() << " -> " << r.q.transpose();
    }
  }
}

TEST_P(WheelArmParam, JacobianMatchesCentralDifferences) {
  const WheelArmParametersd p = params();
  const WheelArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 14);
  const double h = 1e-6;
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector3d q = random_q(p, rng);
    if (std::fabs(std::cos(arm.geometric(q)[0] + arm.geometric(q)[1])) < 1e-2) continue;  // heading ill-conditioned
    const auto j = arm.jacobian(q);
    for (int c = 0; c < 3; ++c) {
      Vector3d dq = Vector3d::Zero();
      dq[c] = h;
      const WheelTargetd plus = arm.fk(q + dq), minus = arm.fk(q - dq);
      const Vector3d fd = (plus.position - minus.position) / (2 * h);
      const double fdh = std::remainder(plus.heading - minus.heading, 2 * kPi) / (2 * h);
      ASSERT_LT((j.col(c).head<3>() - fd).norm(), 1e-8);
      ASSERT_NEAR(j(3, c), fdh, 1e-6 * std::max(1.0, std::fabs(fdh)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, WheelArmParam, ::testing::Values(0, 1));

TEST(WheelArm, ContactIsOneRadiusBelowAnUprightWheel) {
  const WheelArmParametersd p = arms::robot::arms_arm1();
  const WheelArmd arm(p);
  // Shank vertical (phi1 + phi2 = 0): the axle is horizontal for any steering angle.
  for (const double steer : {-2.0, -0.5, 0.0, 1.0, 3.0}) {
    const Vector3d q(0.6, -0.6, steer);
    const Vector3d c = arm.contact(q, Vector3d(0, 0, -1));
    EXPECT_LT((c - (arm.fk(q).position - Vector3d(0, 0, p.wheel_radius))).norm(), 1e-15);
    EXPECT_NEAR(arm.fk(q).heading, steer, 1e-15);
  }
  // Tilted shank: the contact is on the rim, in the wheel plane, as low as possible.
  std::mt19937_64 rng(arms::test::kSeed + 15);
  for (long i = 0; i < arms::test::scaled(2000); ++i) {
    const Vector3d q = random_q(p, rng);
    const auto pose = arm.fk_pose(q);
    const Vector3d c = arm.contact(q, Vector3d(0, 0, -1));
    ASSERT_NEAR((c - pose.centre).norm(), p.wheel_radius, 1e-12);
    ASSERT_NEAR((c - pose.centre).dot(pose.axle), 0.0, 1e-12);
    // No rim point is lower: sample the rim.
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * kPi * k / 16;
      const Vector3d rim = pose.centre + p.wheel_radius * (std::cos(a) * pose.rolling +
                                                           std::sin(a) * pose.axle.cross(pose.rolling));
      ASSERT_GE(rim[2], c[2] - 1e-12);
    }
  }
}

TEST(WheelArm, HorizontalShankIsSingularForTheHeading) {
  const WheelArmd arm(arms::robot::arms_arm1());
  // phi1 + phi2 = pi/2: the shank points backwards horizontally; heading +-90 deg only.
  const Vector3d q(kPi / 2, 0.0, 0.3);
  WheelTargetd target = arm.fk(q);
  target.heading = 0.4;
  const auto r = arm.ik(target, q);
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_LT(r.error, 1e-12);
  const WheelTargetd reached = arm.fk(r.q);
  EXPECT_NEAR(std::fabs(r.heading_error), std::fabs(std::remainder(reached.heading - 0.4, 2 * kPi)), 1e-9);
  // Exactly horizontal in floating point is rare; either the singular branch or an exact heading.
  if (r.singular) {
    EXPECT_NE(r.status, IkStatus::kOk);
  }
  EXPECT_TRUE(arm.jacobian(q).allFinite());
}

TEST(WheelArm, OffPlaneAndOutOfReachTargetsAreProjected) {
  const WheelArmParametersd p = arms::robot::arms_arm1();
  const WheelArmd arm(p);
  WheelTargetd target = arm.fk(Vector3d(0.3, 0.4, 0.2));
  target.position[1] += 0.05;  // off the arm's plane
  const auto r = arm.ik(target, Vector3d::Zero());
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_NEAR(r.error, 0.05, 1e-12);
  EXPECT_NEAR((arm.fk(r.q).position - target.position).norm(), 0.05, 1e-12);
  // Far below: the stretched arm straight down.
  const WheelTargetd far{p.mount_position + Vector3d(0, 0, -1.0), 0.0};
  const auto rf = arm.ik(far, Vector3d::Zero());
  EXPECT_EQ(rf.status, IkStatus::kUnreachable);
  EXPECT_NEAR(rf.error, 1.0 - p.thigh - p.shank, 1e-12);
  EXPECT_LT(rf.q.cwiseAbs().maxCoeff(), 1e-7);
  // Random points: never NaN, inside the limits, the error is the true distance.
  std::mt19937_64 rng(arms::test::kSeed + 16);
  std::uniform_real_distribution<double> box(-1, 1);
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const WheelTargetd t{Vector3d(box(rng), box(rng), box(rng)), 3 * box(rng)};
    const auto ri = arm.ik(t, random_q(p, rng));
    ASSERT_TRUE(ri.q.allFinite());
    ASSERT_TRUE(inside(p, ri.q));
    ASSERT_NEAR(ri.error, (arm.fk(ri.q).position - t.position).norm(), 1e-9);
  }
}

TEST(WheelArm, NonFiniteInputIsRejected) {
  const WheelArmd arm(arms::robot::arms_arm1());
  const auto r = arm.ik(WheelTargetd{Vector3d(0.2, 0, -0.3), std::nan("")}, Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(r.status, IkStatus::kInvalidTarget);
  EXPECT_EQ(r.q, Vector3d(0.1, 0.2, 0.3));
}

}  // namespace
