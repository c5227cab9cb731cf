// SPDX-License-Identifier: MIT
//! @file
//! Shared fixtures of the whole-robot tests (tests/robot/test_robot_*.cpp): a standing
//! posture, the command whose IK is given joint angles (FK of every arm: the oracle is the
//! angles themselves), random angles inside the limits and the 12 mock joints.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <random>

#include <Eigen/Core>

#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/wheel_arm.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/robot/robot_command.hpp"
#include "arms/robot/robot_parameters.hpp"
#include "arms/sim/joint_plant.hpp"

namespace arms::test {

using RobotAngles = std::array<double, robot::kJointCount>;

//! A standing posture of the assumed geometry: every arm well inside its limits and workspace.
inline RobotAngles standing_angles() { return {0.3, -0.9, 0.0, -0.2, 0.6, -1.2, 0.2, 0.6, -1.2, 0.0, 0.3, 0.0}; }

//! The command whose IK is `q` (FK of every arm of the ARMS geometry).
inline robot::RobotCommand<double> command_for(const RobotAngles& q) {
  using Vector3 = Eigen::Vector3d;
  const auto k = robot::arms_whole_body<double>();
  robot::RobotCommand<double> c;
  c.arm1 = kinematics::WheelArm<double>(k.arm1).fk(Vector3(q[0], q[1], q[2]));
  c.arm2 = kinematics::LegArm<double>(k.arm2).fk(Vector3(q[3], q[4], q[5]));
  c.arm3 = kinematics::LegArm<double>(k.arm3).fk(Vector3(q[6], q[7], q[8]));
  c.arm4 = kinematics::PanTiltArm<double>(k.arm4).fk(Eigen::Vector2d(q[9], q[10]));
  c.wheel_angle = q[11];
  return c;
}

//! Random angles inside [min + m, max - m] of each joint (the wheel: +-10 rad).
inline RobotAngles random_angles(std::mt19937_64& rng, double m) {
  const auto p = robot::arms_robot<double>();
  RobotAngles q{};
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const auto& l = p.joints[j].limits;
    const double lo = std::isfinite(l.angle_min) ? l.angle_min + m : -10.0;
    const double hi = std::isfinite(l.angle_max) ? l.angle_max - m : 10.0;
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

//! The 12 mock joints: each motor's assumed inertia, some friction and no gravity.
struct Plants {
  std::array<sim::JointPlant<double>, robot::kJointCount> joints;
  explicit Plants(const RobotAngles& start) {
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      sim::JointPlantParams<double> pp;
      pp.inertia = robot::kArmsJoints[j].inertia;
      joints[j] = sim::JointPlant<double>(pp, start[j]);
    }
  }
  [[nodiscard]] RobotAngles angles() const {
    RobotAngles a{};
    for (std::size_t j = 0; j < robot::kJointCount; ++j) a[j] = joints[j].angle();
    return a;
  }
  void step(const RobotAngles& tau) {
    for (std::size_t j = 0; j < robot::kJointCount; ++j) joints[j].step(tau[j]);
  }
};

}  // namespace arms::test
