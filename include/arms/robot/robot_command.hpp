// SPDX-License-Identifier: MIT
//! @file
//! What the motion generator hands the robot controller every trajectory
//! period T (the paper's Fig. 3: position commands alpha_i^cmd of the four
//! arms in the torso frame, plus the wheel): one struct, so that a scenario,
//! a generator and the controller agree on units and frames.
#pragma once

#include "arms/config.hpp"

#include <cmath>

#include <Eigen/Core>

#include "arms/kinematics/wheel_arm.hpp"

namespace arms::robot {

//! The alpha_i^cmd of the four arms (torso frame Sigma_B: x forward, y left,
//! z up, origin at the torso centre) and the wheel's angle command.
template <typename Scalar = double>
struct RobotCommand {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  //! Arm 1: the wheel centre (m) and the wheel's heading (rad, in Arm 1's mount
  //! x-y plane; kinematics::WheelArm::ik() turns it into theta13).
  kinematics::WheelTarget<Scalar> arm1{};
  Vector3 arm2 = Vector3::Zero();  ///< Arm 2's foot, m
  Vector3 arm3 = Vector3::Zero();  ///< Arm 3's foot, m
  Vector3 arm4 = Vector3::Zero();  ///< Arm 4's end-effector point, m (reachable: on the arm's sphere)
  //! theta_w, the active wheel's angle command, rad (the integral of the
  //! wheel rate; unbounded: for long drives in float turn on the wheel's moving
  //! frame, RobotParameters::wheel_frame, and give it relative to
  //! RobotController::wheel_offset()).
  Scalar wheel_angle = Scalar(0);

  //! true when every component is finite.
  [[nodiscard]] bool finite() const noexcept {
    return arm1.position.allFinite() && std::isfinite(arm1.heading) && arm2.allFinite() && arm3.allFinite() &&
           arm4.allFinite() && std::isfinite(wheel_angle);
  }

  template <typename Other>
  [[nodiscard]] RobotCommand<Other> cast() const noexcept {
    RobotCommand<Other> out;
    out.arm1.position = arm1.position.template cast<Other>();
    out.arm1.heading = static_cast<Other>(arm1.heading);
    out.arm2 = arm2.template cast<Other>();
    out.arm3 = arm3.template cast<Other>();
    out.arm4 = arm4.template cast<Other>();
    out.wheel_angle = static_cast<Other>(wheel_angle);
    return out;
  }
};

}  // namespace arms::robot
