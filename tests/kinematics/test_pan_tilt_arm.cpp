// SPDX-License-Identifier: MIT
// Tests of Arm 4 (yaw + pitch): FK against Eigen::AngleAxis, FK(IK(x)) == x on
// the reachable sphere, IK(FK(q)) == q, both branches, the Jacobian (linear and
// angular) against central differences, the singular vertical pointing, the
// nearest point for off-sphere targets, pointing-direction IK, NaN input.
#include "arms/kinematics/pan_tilt_arm.hpp"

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
using arms::kinematics::PanTiltArmd;
using arms::kinematics::PanTiltArmParametersd;
using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

Vector2d random_q(const PanTiltArmParametersd& p, std::mt19937_64& rng) {
  return {std::uniform_real_distribution<double>(p.angle_min[0], p.angle_max[0])(rng),
          std::uniform_real_distribution<double>(p.angle_min[1], p.angle_max[1])(rng)};
}

bool inside(const PanTiltArmParametersd& p, const Vector2d& q) {
  return q[0] >= p.angle_min[0] && q[0] <= p.angle_max[0] && q[1] >= p.angle_min[1] && q[1] <= p.angle_max[1];
}

PanTiltArmParametersd odd_geometry() {
  PanTiltArmParametersd p = arms::robot::arms_arm4();
  p.mount_rotation = Eigen::AngleAxisd(0.5, Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  p.mount_position = Vector3d(0.01, 0.03, 0.1);
  p.shoulder_offset = -0.02;
  p.link_length = 0.3;
  p.axis_sign = {-1.0, -1.0};
  p.zero_offset = {0.2, -0.1};
  return p;
}

Eigen::Matrix3d rotation_oracle(const PanTiltArmParametersd& p, const Vector2d& q) {
  const double phi1 = p.axis_sign[0] * q[0] + p.zero_offset[0];
  const double phi2 = p.axis_sign[1] * q[1] + p.zero_offset[1];
  return p.mount_rotation * (Eigen::AngleAxisd(phi1, Vector3d::UnitZ()) * Eigen::AngleAxisd(phi2, Vector3d::UnitY()))
                                .toRotationMatrix();
}

class PanTiltParam : public ::testing::TestWithParam<int> {
 protected:
  PanTiltArmParametersd params() const { return GetParam() == 0 ? arms::robot::arms_arm4() : odd_geometry(); }
};

TEST_P(PanTiltParam, FkMatchesRotationComposition) {
  const PanTiltArmParametersd p = params();
  ASSERT_EQ(p.validate(), arms::kinematics::GeometryError::kNone);
  const PanTiltArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 21);
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector2d q = random_q(p, rng);
    const Eigen::Matrix3d r = rotation_oracle(p, q);
    const auto pose = arm.fk_pose(q);
    const Vector3d tip = p.mount_position + p.mount_rotation * Vector3d(0, 0, p.shoulder_offset) + p.link_length * r.col(0);
    ASSERT_LT((pose.rotation - r).cwiseAbs().maxCoeff(), 1e-14);
    ASSERT_LT((pose.position - tip).norm(), 1e-14);
    ASSERT_LT((arm.fk(q) - tip).norm(), 1e-14);
    ASSERT_LT((pose.pointing - r.col(0)).norm(), 1e-14);
  }
}

TEST_P(PanTiltParam, FkOfIkReachesRandomReachableTargets) {
  const PanTiltArmParametersd p = params();
  const PanTiltArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 22);
  double worst = 0;
  const long n = arms::test::scaled(100000);
  for (long i = 0; i < n; ++i) {
    const Vector3d target = arm.fk(random_q(p, rng));
    const auto r = arm.ik(target, random_q(p, rng));
    ASSERT_EQ(r.status, IkStatus::kOk);
    ASSERT_TRUE(inside(p, r.q));
    const double error = (arm.fk(r.q) - target).norm();
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-9);
  }
  std::printf("pan-tilt arm %d: %ld targets, worst |FK(IK(x)) - x| = %.3g m\n", GetParam(), n, worst);
}

TEST_P(PanTiltParam, IkOfFkReturnsTheSameAnglesOrTheFlippedBranch) {
  const PanTiltArmParametersd p = params();
  const PanTiltArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 23);
  int flipped = 0;
  for (long i = 0; i < arms::test::scaled(100000); ++i) {
    const Vector2d q = random_q(p, rng);
    const auto r = arm.ik(arm.fk(q), q);
    ASSERT_EQ(r.status, IkStatus::kOk);
    const double c2 = std::cos(arm.geometric(q)[1]);
    if (std::fabs(c2) > 1e-6) {
      ASSERT_LT((r.q - q).cwiseAbs().maxCoeff(), 1e-9) << q.transpose() << " -> " << r.q.transpose();
    }
    // The other branch, when feasible, reaches the same point.
    const std::uint8_t other = static_cast<std::uint8_t>(1 - r.branch);
    if (r.feasible_branches & (1u << other)) {
      const auto ro = arm.ik(arm.fk(q), q, other);
      ASSERT_EQ(ro.branch, other);
      ASSERT_LT((arm.fk(ro.q) - arm.fk(q)).norm(), 1e-9);
      ++flipped;
    }
  }
  EXPECT_GT(flipped, 0);
}

TEST_P(PanTiltParam, JacobianMatchesCentralDifferences) {
  const PanTiltArmParametersd p = params();
  const PanTiltArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 24);
  const double h = 1e-6;
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector2d q = random_q(p, rng);
    const auto j = arm.jacobian(q);
    for (int c = 0; c < 2; ++c) {
      Vector2d dq = Vector2d::Zero();
      dq[c] = h;
      const Vector3d fd = (arm.fk(q + dq) - arm.fk(q - dq)) / (2 * h);
      ASSERT_LT((j.col(c).head<3>() - fd).norm(), 1e-8);
      // Angular velocity: vee(dR R^T) by central differences.
      const Eigen::Matrix3d dr = (arm.fk_pose(q + dq).rotation - arm.fk_pose(q - dq).rotation) / (2 * h);
      const Eigen::Matrix3d w = dr * arm.fk_pose(q).rotation.transpose();
      ASSERT_LT((j.col(c).tail<3>() - Vector3d(w(2, 1), w(0, 2), w(1, 0))).norm(), 1e-8);
    }
  }
}

TEST_P(PanTiltParam, OffSphereTargetsGoToTheNearestPoint) {
  PanTiltArmParametersd p = params();
  p.angle_min = {-kPi, -kPi};
  p.angle_max = {kPi, kPi};
  const PanTiltArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 25);
  std::normal_distribution<double> normal;
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector3d dir = Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double distance = std::uniform_real_distribution<double>(0.01, 3 * p.link_length)(rng);
    const Vector3d target = arm.shoulder() + distance * dir;
    const auto r = arm.ik(target, Vector2d::Zero());
    const bool on_sphere = std::fabs(distance - p.link_length) < 1e-8;
    ASSERT_EQ(r.status, on_sphere ? IkStatus::kOk : IkStatus::kUnreachable);
    ASSERT_LT((arm.fk(r.q) - (arm.shoulder() + p.link_length * dir)).norm(), 1e-9);
    ASSERT_NEAR(r.error, std::fabs(distance - p.link_length), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, PanTiltParam, ::testing::Values(0, 1));

TEST(PanTiltArm, PointingAlongTheYawAxisKeepsTheCurrentYaw) {
  const PanTiltArmParametersd p = arms::robot::arms_arm4();
  const PanTiltArmd arm(p);
  for (const double yaw : {-2.5, 0.0, 1.0}) {
    const Vector3d up = arm.shoulder() + Vector3d(0, 0, p.link_length);
    const auto r = arm.ik(up, Vector2d(yaw, 0.3));
    EXPECT_TRUE(r.singular);
    EXPECT_EQ(r.status, IkStatus::kOk);
    EXPECT_DOUBLE_EQ(r.q[0], yaw);
    EXPECT_NEAR(r.q[1], -kPi / 2, 1e-12);
    EXPECT_LT((arm.fk(r.q) - up).norm(), 1e-12);
  }
  // Straight down needs +90 deg pitch (inside +-115).
  const Vector3d down = arm.shoulder() - Vector3d(0, 0, p.link_length);
  const auto rd = arm.ik(down, Vector2d(0.4, 0.0));
  EXPECT_EQ(rd.status, IkStatus::kOk);
  EXPECT_LT((arm.fk(rd.q) - down).norm(), 1e-12);
  // The shoulder itself: every direction is as near; the current one is kept.
  const auto rs = arm.ik(arm.shoulder(), Vector2d(0.4, 0.2));
  EXPECT_TRUE(rs.singular);
  EXPECT_EQ(rs.status, IkStatus::kUnreachable);
  EXPECT_LT((rs.q - Vector2d(0.4, 0.2)).norm(), 1e-12);
  EXPECT_NEAR(rs.error, p.link_length, 1e-15);
}

TEST(PanTiltArm, DirectionIkAndJointLimits) {
  PanTiltArmParametersd p = arms::robot::arms_arm4();
  const PanTiltArmd arm(p);
  std::mt19937_64 rng(arms::test::kSeed + 26);
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const Vector2d q = random_q(p, rng);
    const Vector3d dir = arm.fk_pose(q).pointing;
    const auto r = arm.ik_direction(3.0 * dir, q);
    ASSERT_EQ(r.status, IkStatus::kOk);
    ASSERT_LT((arm.fk_pose(r.q).pointing - dir).norm(), 1e-12);
  }
  // Narrow pitch range: pointing straight down is out of reach of both branches.
  p.angle_min[1] = -0.5;
  p.angle_max[1] = 0.5;
  const PanTiltArmd narrow(p);
  const auto r = narrow.ik_direction(Vector3d(0.1, 0, -1), Vector2d::Zero());
  EXPECT_EQ(r.status, IkStatus::kJointLimit);
  EXPECT_TRUE(inside(p, r.q));
  EXPECT_NEAR(r.q[1], 0.5, 1e-15);
  const Vector3d reached = narrow.fk_pose(r.q).pointing;
  EXPECT_NEAR(r.error, std::acos(std::clamp(reached.dot(Vector3d(0.1, 0, -1).normalized()), -1.0, 1.0)), 1e-9);
  const Vector3d t = narrow.shoulder() + p.link_length * Vector3d(0.1, 0, -1).normalized();
  const auto rp = narrow.ik(t, Vector2d::Zero());
  EXPECT_EQ(rp.status, IkStatus::kJointLimit);
  EXPECT_NEAR(rp.error, (narrow.fk(rp.q) - t).norm(), 1e-15);
}

TEST(PanTiltArm, NonFiniteInputIsRejected) {
  const PanTiltArmd arm(arms::robot::arms_arm4());
  const auto r = arm.ik(Vector3d(std::nan(""), 0, 0), Vector2d(0.1, 0.2));
  EXPECT_EQ(r.status, IkStatus::kInvalidTarget);
  EXPECT_EQ(r.q, Vector2d(0.1, 0.2));
  EXPECT_EQ(arm.ik_direction(Vector3d::Zero(), Vector2d::Zero()).status, IkStatus::kInvalidTarget);
}

}  // namespace
