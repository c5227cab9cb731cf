// SPDX-License-Identifier: MIT
// robot/robot_trajectory.hpp: the trajectory rate's reactions to targets (unreachable,
// past a joint limit, non-finite, beyond the wheel's resolution), against the arms' own IK.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/leg_arm.hpp"
#include "arms/robot/robot_trajectory.hpp"
#include "support/robot_fixtures.hpp"
#include "support/test_config.hpp"

namespace {

using arms::robot::kJointCount;
namespace fault = arms::robot::fault;
using Angles = arms::test::RobotAngles;
using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;
using arms::test::command_for;
using arms::test::Plants;
using arms::test::random_angles;
using arms::test::standing_angles;

TEST(RobotTrajectory, UnreachableTargetCommandsTheNearestReachableAnswer) {
  const auto p = arms::robot::arms_robot<double>();
  arms::robot::RobotTrajectory<double> traj(p, standing_angles());
  auto cmd = command_for(standing_angles());
  cmd.arm2 = Vector3(0.05, -2.0, -0.2);  // 2 m away: outside the workspace
  const auto& frame = traj.step(cmd);
  const arms::kinematics::LegArm<double> arm2(p.ik_geometry().arm2);
  const Angles s = standing_angles();
  const auto ik = arm2.ik(cmd.arm2, Vector3(s[3], s[4], s[5]));
  ASSERT_EQ(ik.status, arms::kinematics::IkStatus::kUnreachable);
  EXPECT_EQ(traj.arm_status()[1], arms::kinematics::IkStatus::kUnreachable);
  for (std::size_t j = 3; j < 6; ++j) {
    EXPECT_TRUE(frame.faults[j] & fault::kTargetUnreachable);
    EXPECT_EQ(traj.joint_command()[j], ik.q[static_cast<Eigen::Index>(j - 3)]);
    EXPECT_GE(traj.joint_command()[j], p.joints[j].limits.angle_min);
    EXPECT_LE(traj.joint_command()[j], p.joints[j].limits.angle_max);
  }
  for (std::size_t j : {0u, 1u, 2u, 6u, 7u, 8u, 9u, 10u, 11u}) EXPECT_EQ(frame.faults[j], 0) << j;
}

TEST(RobotTrajectory, JointLimitTargetsAreFlagged) {
  // Targets the IK reaches only outside the joint limits (found by search, checked with the arm's
  // own IK): the controller commands the IK's clamped answer and flags kTargetJointLimit.
  const auto p = arms::robot::arms_robot<double>();
  const Angles s = standing_angles();
  const arms::kinematics::LegArm<double> arm2(p.ik_geometry().arm2);
  std::mt19937_64 rng(arms::test::kSeed + 7);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  int found = 0;
  for (int i = 0; i < 20000 && found < 20; ++i) {
    const Vector3 target(u(rng), u(rng), u(rng));
    const auto ik = arm2.ik(target, Vector3(s[3], s[4], s[5]));
    if (ik.status != arms::kinematics::IkStatus::kJointLimit) continue;
    ++found;
    arms::robot::RobotTrajectory<double> traj(p, s);
    auto cmd = command_for(s);
    cmd.arm2 = target;
    const auto& frame = traj.step(cmd);
    for (std::size_t j = 3; j < 6; ++j) {
      EXPECT_TRUE(frame.faults[j] & fault::kTargetJointLimit);
      EXPECT_EQ(traj.joint_command()[j], ik.q[static_cast<Eigen::Index>(j - 3)]);
    }
  }
  EXPECT_GT(found, 0);
}

// The wheel has no angle limits: a command beyond its resolution range is refused and held
// (kBeyondResolution), in double (DBL_MAX would make the reference NaN) and in float (beyond
// 26 rad T^2 amax is below the rounding and the reference would stall).
TEST(RobotTrajectory, WheelCommandBeyondResolutionIsHeld) {
  {
    const auto p = arms::robot::arms_robot<double>();
    EXPECT_GT(p.continuous_range(11), 1e9);
    EXPECT_EQ(p.continuous_range(4), std::numeric_limits<double>::infinity());
    arms::robot::RobotTrajectory<double> traj(p, standing_angles());
    auto cmd = command_for(standing_angles());
    cmd.wheel_angle = std::numeric_limits<double>::max();
    for (int k = 0; k < 10; ++k) {
      const auto& frame = traj.step(cmd);
      EXPECT_TRUE(frame.faults[11] & fault::kBeyondResolution);
      EXPECT_EQ(frame.current[11], 0.0);
    }
  }
  {
    const auto p = arms::robot::arms_robot<float>();
    const float range = p.continuous_range(11);
    // The rule: T^2 amax is 16 float ulps of the range.
    EXPECT_NEAR(static_cast<double>(range), 0.0005 * 0.0005 * 200.0 / (16.0 * 1.1920929e-7), 1e-3);
    std::array<float, kJointCount> start{};
    for (std::size_t j = 0; j < kJointCount; ++j) start[j] = static_cast<float>(standing_angles()[j]);
    arms::robot::RobotTrajectory<float> traj(p, start);
    auto cmd = command_for(standing_angles()).cast<float>();
    cmd.wheel_angle = 2.0f * range;
    const auto& frame = traj.step(cmd);
    EXPECT_TRUE(frame.faults[11] & fault::kBeyondResolution);
    EXPECT_EQ(traj.joint_command()[11], 0.0f);
    cmd.wheel_angle = 0.5f * range;  // inside: taken
    (void)traj.step(cmd);
    EXPECT_EQ(traj.joint_command()[11], 0.5f * range);
  }
}

// One edit narrows a joint for the IK too: the motor's limit. A target that needs theta22 beyond
// the narrowed limit is answered inside it (kTargetJointLimit), by the arm's own IK with the
// narrowed range (the oracle: a LegArm built by hand with that range).
TEST(RobotTrajectory, NarrowedMotorLimitNarrowsTheIk) {
  auto p = arms::robot::arms_robot<double>();
  const double narrowed = 0.5;
  p.joints[4].limits.angle_max = narrowed;  // theta22, Table I: 110 deg
  ASSERT_TRUE(arms::robot::validate(p).ok());
  auto by_hand = arms::robot::arms_arm2<double>();
  by_hand.angle_max[1] = narrowed;
  const arms::kinematics::LegArm<double> arm2(by_hand);
  Angles goal = standing_angles();
  goal[4] = 1.0;  // beyond the narrowed limit, inside Table I's
  const auto cmd = command_for(goal);
  const Angles s = standing_angles();
  const auto ik = arm2.ik(cmd.arm2, Vector3(s[3], s[4], s[5]));
  arms::robot::RobotTrajectory<double> traj(p, s);
  const auto& frame = traj.step(cmd);
  for (std::size_t j = 3; j < 6; ++j) {
    EXPECT_EQ(traj.joint_command()[j], ik.q[static_cast<Eigen::Index>(j - 3)]) << j;
  }
  EXPECT_LE(traj.joint_command()[4], narrowed);
  EXPECT_EQ(traj.arm_status()[1], ik.status);
  EXPECT_EQ(static_cast<bool>(frame.faults[4] & fault::kTargetJointLimit),
            ik.status == arms::kinematics::IkStatus::kJointLimit);
  // The narrowing mattered: Table I's range gives theta22 = 1.0 for this target.
  const arms::kinematics::LegArm<double> wide(arms::robot::arms_arm2<double>());
  EXPECT_NEAR(wide.ik(cmd.arm2, Vector3(s[3], s[4], s[5])).q[1], 1.0, 1e-9);
}

TEST(RobotTrajectory, DefaultConstructedIsNotConfigured) {
  arms::robot::RobotTrajectory<double> traj;
  EXPECT_EQ(traj.config().error, arms::robot::RobotConfigError::kNotConfigured);
  const auto& frame = traj.step(command_for(standing_angles()));
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(frame.faults[j], fault::kNotConfigured);
}

TEST(RobotTrajectory, NonFiniteWheelCommandHoldsTheWheel) {
  const auto p = arms::robot::arms_robot<double>();
  arms::robot::RobotTrajectory<double> traj(p, standing_angles());
  auto cmd = command_for(standing_angles());
  cmd.wheel_angle = 1.0;
  (void)traj.step(cmd);
  cmd.wheel_angle = std::numeric_limits<double>::infinity();
  const auto& frame = traj.step(cmd);
  EXPECT_EQ(traj.joint_command()[11], 1.0);
  EXPECT_TRUE(frame.faults[11] & fault::kTargetInvalid);
  EXPECT_TRUE(std::isfinite(frame.current[11]));
}

}  // namespace
