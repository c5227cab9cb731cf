// SPDX-License-Identifier: MIT
//! @file
//! The ARMS defaults of the four arm models (kinematics/arm_geometry.hpp's
//! structs): Table I's joint limits (robot/arms_joints.hpp) and an ASSUMED geometry (the paper's dimension figure, Fig. 2(b), is not
//! available). Replace the numbers with the CAD values; nothing else changes.
//!
//! Torso frame Sigma_B (paper Sec. II): origin at the torso centre, x forward,
//! y left, z up. Layout (docs/kinematics.md has the diagram and the reasoning):
//!  * Arm 1 at the front of the torso, in its mid-plane, both placing joints
//!    pitching about y, theta13 steering the wheel about the shank;
//!  * Arm 2 on the right (y < 0), Arm 3 its mirror image on the left; the
//!    abduction axis is x (theta21 < 0 swings Arm 2 outwards, to -y; Table I
//!    allows 90 deg outwards and 30 deg inwards, theta31 the mirror range);
//!  * Arm 4 on top, yaw about z then pitch.
//! Assumed sizes, for a robot whose legs carry it with 10.6-20.8 Nm joints
//! (Table I): links of 0.18 m give 1.9 kg of load per 10.6 Nm knee at a
//! horizontal shank, a 12-15 kg robot on three legs with margin; a 0.06 m
//! wheel radius for an SGM7A-04 (20.1 Nm) wheel; a 0.25 m manipulation link.
#pragma once

#include "arms/config.hpp"

#include <cstddef>

#include <Eigen/Core>

#include "arms/kinematics/arm_geometry.hpp"
#include "arms/robot/arms_joints.hpp"

namespace arms::robot {

namespace detail {
template <typename Scalar>
[[nodiscard]] constexpr Scalar joint_min(Joint joint) noexcept {
  return static_cast<Scalar>(arms_joint(joint).limits.angle_min);
}
template <typename Scalar>
[[nodiscard]] constexpr Scalar joint_max(Joint joint) noexcept {
  return static_cast<Scalar>(arms_joint(joint).limits.angle_max);
}
}  // namespace detail

//! Arm 1 (wheel arm) with Table I's limits for theta11..13 and the assumed geometry.
template <typename Scalar = double>
[[nodiscard]] kinematics::WheelArmParameters<Scalar> arms_arm1() noexcept {
  kinematics::WheelArmParameters<Scalar> p;
  p.mount_position = {Scalar(0.20), Scalar(0), Scalar(-0.03)};  // assumed: front of the torso, m
  p.lateral_offset = Scalar(0);                                  // assumed: in the torso's mid-plane
  p.thigh = Scalar(0.18);                                        // assumed, m
  p.shank = Scalar(0.18);                                        // assumed, m (to the wheel centre)
  p.wheel_radius = Scalar(0.06);                                 // assumed, m
  const Joint joints[3] = {Joint::kTheta11, Joint::kTheta12, Joint::kTheta13};
  for (std::size_t j = 0; j < 3; ++j) {
    p.angle_min[j] = detail::joint_min<Scalar>(joints[j]);
    p.angle_max[j] = detail::joint_max<Scalar>(joints[j]);
  }
  return p;
}

//! Arm 2 (right leg arm) with Table I's limits for theta21..23 and the assumed geometry.
template <typename Scalar = double>
[[nodiscard]] kinematics::LegArmParameters<Scalar> arms_arm2() noexcept {
  kinematics::LegArmParameters<Scalar> p;
  p.mount_position = {Scalar(0.05), Scalar(-0.12), Scalar(0)};  // assumed: right side of the torso, m
  p.hip_offset = Scalar(-0.04);                                  // assumed: pitch plane 4 cm further out, m
  p.thigh = Scalar(0.18);                                        // assumed, m
  p.shank = Scalar(0.18);                                        // assumed, m (to the foot)
  const Joint joints[3] = {Joint::kTheta21, Joint::kTheta22, Joint::kTheta23};
  for (std::size_t j = 0; j < 3; ++j) {
    p.angle_min[j] = detail::joint_min<Scalar>(joints[j]);
    p.angle_max[j] = detail::joint_max<Scalar>(joints[j]);
  }
  return p;
}

//! Arm 3 (left leg arm): the mirror image of arms_arm2(). Its joint 1 range is
//! then [-30, 90] deg, Table I's theta31 (checked by the tests).
template <typename Scalar = double>
[[nodiscard]] kinematics::LegArmParameters<Scalar> arms_arm3() noexcept {
  return kinematics::mirrored(arms_arm2<Scalar>());
}

//! Arm 4 (manipulation arm) with Table I's limits for theta41, theta42 and the assumed geometry.
template <typename Scalar = double>
[[nodiscard]] kinematics::PanTiltArmParameters<Scalar> arms_arm4() noexcept {
  kinematics::PanTiltArmParameters<Scalar> p;
  p.mount_position = {Scalar(-0.05), Scalar(0), Scalar(0.06)};  // assumed: top of the torso, m
  p.shoulder_offset = Scalar(0.05);                              // assumed, m
  p.link_length = Scalar(0.25);                                  // assumed, m
  p.angle_min = {detail::joint_min<Scalar>(Joint::kTheta41), detail::joint_min<Scalar>(Joint::kTheta42)};
  p.angle_max = {detail::joint_max<Scalar>(Joint::kTheta41), detail::joint_max<Scalar>(Joint::kTheta42)};
  return p;
}

//! The four ARMS arms (arms_arm1()..arms_arm4()): the whole-body solver's and the robot's defaults.
template <typename Scalar = double>
[[nodiscard]] kinematics::WholeBodyParameters<Scalar> arms_whole_body() noexcept {
  return {arms_arm1<Scalar>(), arms_arm2<Scalar>(), arms_arm3<Scalar>(), arms_arm4<Scalar>()};
}

}  // namespace arms::robot
