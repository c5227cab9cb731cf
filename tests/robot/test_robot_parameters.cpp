// SPDX-License-Identifier: MIT
// robot/robot_parameters.hpp: the ARMS defaults, every validation error with its cause, the
// IK's joint ranges derived from the motors' limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "arms/robot/robot_parameters.hpp"
#include "support/robot_fixtures.hpp"

namespace {

using arms::robot::kJointCount;
using Angles = arms::test::RobotAngles;
using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;
using arms::test::command_for;
using arms::test::Plants;
using arms::test::random_angles;
using arms::test::standing_angles;

TEST(RobotParameters, ArmsDefaultsAreValidAndTableI) {
  const auto p = arms::robot::arms_robot<double>();
  const auto r = arms::robot::validate(p);
  EXPECT_TRUE(r.ok()) << to_string(r.error) << " at " << r.index;
  EXPECT_DOUBLE_EQ(p.trajectory_period(), 0.0005);
  EXPECT_DOUBLE_EQ(p.controller_period(), 0.00025);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(p.joints[j].limits.angle_max, arms::robot::kArmsJoints[j].limits.angle_max);
    EXPECT_EQ(p.joints[j].limits.torque_max, arms::robot::kArmsJoints[j].limits.torque_max);
  }
  EXPECT_TRUE(arms::robot::validate(arms::robot::arms_robot<float>()).ok());
}

TEST(RobotParameters, EachErrorNamesItsCause) {
  using arms::robot::RobotConfigError;
  {
    auto p = arms::robot::arms_robot<double>();
    std::swap(p.joints[5].limits.angle_min, p.joints[5].limits.angle_max);  // inverted limits
    const auto r = arms::robot::validate(p);
    EXPECT_EQ(r.error, RobotConfigError::kJointInvalid);
    EXPECT_EQ(r.index, 5u);
    EXPECT_EQ(r.joint_error, arms::JointConfigError::kTrajectoryInvalid);
    EXPECT_EQ(r.trajectory_error, arms::ConfigError::kAngleRangeEmpty);
  }
  {
    auto p = arms::robot::arms_robot<double>();
    p.period = -0.0005;  // non-positive sample time: every motor's, reported at the first
    EXPECT_EQ(arms::robot::validate(p).error, RobotConfigError::kJointInvalid);
    EXPECT_EQ(arms::robot::validate(p).index, 0u);
    EXPECT_EQ(arms::robot::validate(p).trajectory_error, arms::ConfigError::kSamplePeriodNotPositive);
  }
  {
    auto p = arms::robot::arms_robot<double>();
    p.joints[2].gains.M = std::numeric_limits<double>::quiet_NaN();
    const auto r = arms::robot::validate(p);
    EXPECT_EQ(r.index, 2u);
    EXPECT_EQ(r.joint_error, arms::JointConfigError::kControllerInvalid);
    EXPECT_EQ(r.controller_error, arms::PsmcConfigError::kNotANumber);
  }
  {
    auto p = arms::robot::arms_robot<double>();
    p.decimation = 0;
    EXPECT_EQ(arms::robot::validate(p).error, RobotConfigError::kDecimationInvalid);
  }
  {
    auto p = arms::robot::arms_robot<double>();
    p.kinematics.arm3.thigh = -0.1;
    const auto r = arms::robot::validate(p);
    EXPECT_EQ(r.error, RobotConfigError::kKinematicsInvalid);
    EXPECT_EQ(r.index, 2u);
    EXPECT_EQ(r.geometry_error, arms::kinematics::GeometryError::kLengthNotPositive);
  }
  for (int c = 0; c < 4; ++c) {
    auto p = arms::robot::arms_robot<double>();
    if (c == 0) p.encoder.range_margin = -1;
    if (c == 1) p.encoder.jump_factor = 1;
    if (c == 2) p.encoder.hold_samples = -1;
    if (c == 3) p.encoder.recovery_samples = 0;
    EXPECT_EQ(arms::robot::validate(p).error, RobotConfigError::kEncoderCheckInvalid) << c;
  }
  {
    auto p = arms::robot::arms_robot<double>();
    p.stale.lost_samples = 2;
    EXPECT_EQ(arms::robot::validate(p).error, RobotConfigError::kStaleCheckInvalid);
  }
}

// The IK's joint ranges are the motors' limits: with the ARMS defaults they equal Table I's
// (the standalone arms_whole_body(), built from Table I), so the IK is unchanged.
TEST(RobotParameters, IkRangesAreTheMotorsLimits) {
  const auto p = arms::robot::arms_robot<double>();
  const auto g = p.ik_geometry();
  const auto table = arms::robot::arms_whole_body<double>();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(g.arm1.angle_min[i], table.arm1.angle_min[i]) << i;
    EXPECT_EQ(g.arm1.angle_max[i], table.arm1.angle_max[i]) << i;
    EXPECT_EQ(g.arm2.angle_min[i], table.arm2.angle_min[i]) << i;
    EXPECT_EQ(g.arm2.angle_max[i], table.arm2.angle_max[i]) << i;
    EXPECT_EQ(g.arm3.angle_min[i], table.arm3.angle_min[i]) << i;
    EXPECT_EQ(g.arm3.angle_max[i], table.arm3.angle_max[i]) << i;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(g.arm4.angle_min[i], table.arm4.angle_min[i]) << i;
    EXPECT_EQ(g.arm4.angle_max[i], table.arm4.angle_max[i]) << i;
  }
  // Every arm joint's range is its motor's (robot::Joint order, the arms' joints one to one).
  const double* lo[11] = {&g.arm1.angle_min[0], &g.arm1.angle_min[1], &g.arm1.angle_min[2], &g.arm2.angle_min[0],
                          &g.arm2.angle_min[1], &g.arm2.angle_min[2], &g.arm3.angle_min[0], &g.arm3.angle_min[1],
                          &g.arm3.angle_min[2], &g.arm4.angle_min[0], &g.arm4.angle_min[1]};
  for (std::size_t j = 0; j < 11; ++j) {
    EXPECT_NEAR(*lo[j], std::fmax(p.joints[j].limits.angle_min, -M_PI), 1e-15) << j;
  }
}

// One edit narrows a joint for the trajectory and the IK; an arm's range narrows the IK only
// (on purpose); an arm's range set wider than the motor's is refused, naming the motor.
TEST(RobotParameters, KinematicRangeFollowsTheMotorAndMayOnlyNarrowIt) {
  auto p = arms::robot::arms_robot<double>();
  p.joints[4].limits.angle_max = 0.5;  // theta22, narrowed only on the motor
  ASSERT_TRUE(arms::robot::validate(p).ok());
  EXPECT_EQ(p.ik_geometry().arm2.angle_max[1], 0.5);
  p.kinematics.arm2.angle_max[1] = 0.4;  // narrower still, for the IK only
  ASSERT_TRUE(arms::robot::validate(p).ok());
  EXPECT_EQ(p.ik_geometry().arm2.angle_max[1], 0.4);
  p.kinematics.arm2.angle_max[1] = 0.6;  // set explicitly wider than the motor's 0.5
  auto r = arms::robot::validate(p);
  EXPECT_EQ(r.error, arms::robot::RobotConfigError::kKinematicsLimitsWider);
  EXPECT_EQ(r.index, 4u);
  p = arms::robot::arms_robot<double>();
  p.kinematics.arm3.angle_min[0] = -1.0;  // theta31: Table I's -30 deg = -0.52 rad
  r = arms::robot::validate(p);
  EXPECT_EQ(r.error, arms::robot::RobotConfigError::kKinematicsLimitsWider);
  EXPECT_EQ(r.index, 6u);
  // A motor range that leaves nothing of the IK's [-pi, pi]: an empty range for the arm.
  p = arms::robot::arms_robot<double>();
  p.joints[9].limits.angle_min = 4.0;
  p.joints[9].limits.angle_max = 5.0;
  r = arms::robot::validate(p);
  EXPECT_EQ(r.error, arms::robot::RobotConfigError::kKinematicsInvalid);
  EXPECT_EQ(r.index, 3u);
  EXPECT_EQ(r.geometry_error, arms::kinematics::GeometryError::kAngleRangeEmpty);
  // A NaN arm range is refused as given, not hidden by the cut to the motor's limits.
  p = arms::robot::arms_robot<double>();
  p.kinematics.arm1.angle_min[2] = std::numeric_limits<double>::quiet_NaN();
  r = arms::robot::validate(p);
  EXPECT_EQ(r.error, arms::robot::RobotConfigError::kKinematicsInvalid);
  EXPECT_EQ(r.geometry_error, arms::kinematics::GeometryError::kNotFinite);
}

// T, N and the hold are the robot's: every motor's single-joint configuration carries them.
TEST(RobotParameters, RatesAndHoldAreTheRobots) {
  auto p = arms::robot::arms_robot<double>();
  p.period = 0.001;
  p.decimation = 4;
  p.hold = arms::ReferenceHold::kZeroOrder;
  p.joints[3].w1 = 2.0;
  p.joints[3].mode = arms::TrajectoryMode::kPaper;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto c = p.joint_config(j);
    EXPECT_EQ(c.trajectory.period, 0.001);
    EXPECT_EQ(c.decimation, 4);
    EXPECT_EQ(c.hold, arms::ReferenceHold::kZeroOrder);
    EXPECT_EQ(c.controller_period(), 0.00025);
    EXPECT_EQ(c.trajectory.w1, j == 3 ? 2.0 : 1.0);
    EXPECT_EQ(c.trajectory.mode, j == 3 ? arms::TrajectoryMode::kPaper : arms::TrajectoryMode::kNoOvershoot);
    EXPECT_EQ(c.limits.angle_max, p.joints[j].limits.angle_max);
    EXPECT_EQ(c.gains.M, p.joints[j].gains.M);
  }
  EXPECT_EQ(p.controller_period(), 0.00025);
  EXPECT_TRUE(arms::robot::validate(p).ok());
}

// validate(p, start): a non-finite start angle names its motor; the parameters' own errors come first.
TEST(RobotParameters, StartAnglesAreChecked) {
  auto p = arms::robot::arms_robot<double>();
  Angles start = standing_angles();
  EXPECT_TRUE(arms::robot::validate(p, start).ok());
  start[10] = std::numeric_limits<double>::infinity();
  auto r = arms::robot::validate(p, start);
  EXPECT_EQ(r.error, arms::robot::RobotConfigError::kStartNotFinite);
  EXPECT_EQ(r.index, 10u);
  p.decimation = 0;
  EXPECT_EQ(arms::robot::validate(p, start).error, arms::robot::RobotConfigError::kDecimationInvalid);
}

// The wheel frame: 0 (off, the default) or a power of two in [2 T vmax, continuous_range() / 4]
// (float: 26 rad / 4 = 6.5, so 4 is the largest; 2 T vmax = 0.063 rad, so 0.125 the smallest)
// for a wheel without angle limits.
TEST(RobotParameters, WheelFrameIsOffOrAPowerOfTwoInItsRange) {
  using E = arms::robot::RobotConfigError;
  auto p = arms::robot::arms_robot<float>();
  EXPECT_EQ(p.wheel_frame, 0.0f);
  const auto error_with = [&](float q) {
    auto c = p;
    c.wheel_frame = q;
    return arms::robot::validate(c).error;
  };
  for (const float q : {4.0f, 2.0f, 1.0f, 0.125f}) EXPECT_EQ(error_with(q), E::kNone) << q;
  for (const float q : {8.0f, 3.0f, 0.0625f, -4.0f, std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity()}) {
    EXPECT_EQ(error_with(q), E::kWheelFrameInvalid) << q;
  }
  auto limited = p;
  limited.wheel_frame = 4.0f;
  limited.joints[arms::robot::kWheelIndex].limits.angle_max = 20.0f;
  EXPECT_EQ(arms::robot::validate(limited).error, E::kWheelFrameInvalid);
  auto d = arms::robot::arms_robot<double>();
  d.wheel_frame = 1 << 28;  // double: continuous_range() is 3.5e9 rad
  EXPECT_TRUE(arms::robot::validate(d).ok());
}

// Every error has its own description.
TEST(RobotParameters, EveryErrorHasADescription) {
  using E = arms::robot::RobotConfigError;
  std::set<std::string> seen;
  for (const E e : {E::kNone, E::kNotConfigured, E::kDecimationInvalid, E::kJointInvalid, E::kKinematicsInvalid,
                    E::kEncoderCheckInvalid, E::kStaleCheckInvalid, E::kKinematicsLimitsWider, E::kStartNotFinite,
                    E::kWheelFrameInvalid}) {
    const std::string text = to_string(e);
    EXPECT_NE(text, "unknown error");
    EXPECT_TRUE(seen.insert(text).second) << text;
  }
}

}  // namespace
