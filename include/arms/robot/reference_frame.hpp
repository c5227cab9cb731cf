// SPDX-License-Identifier: MIT
//! @file
//! What the trajectory rate (RobotTrajectory, every T) hands the servo rate
//! (RobotServo, every Tc): the last two references of every motor and the
//! trajectory side's fault bits. Plain data, so that the servo does not depend
//! on the trajectory side, and it can cross threads through robot::LatestValue.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cstdint>

#include "arms/robot/arms_joints.hpp"
#include "arms/robot/faults.hpp"

namespace arms::robot {

//! The last two references of every motor. Trivially copyable.
template <typename Scalar = double>
struct ReferenceFrame {
  std::uint64_t sequence = 0;                 ///< 0 before the first step, then +1 per trajectory period
  std::array<Scalar, kJointCount> previous{};  ///< theta_ref[k-1], rad
  std::array<Scalar, kJointCount> current{};   ///< theta_ref[k], rad
  std::array<FaultMask, kJointCount> faults{};  ///< robot::fault bits of the trajectory side
};

}  // namespace arms::robot
