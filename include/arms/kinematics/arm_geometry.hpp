// SPDX-License-Identifier: MIT
//! @file
//! The geometry of the four kinds of ARMS arms as plain data: each arm's
//! parameter struct (lengths, mount, axis signs, zero offsets, joint ranges)
//! with its validate(), and the aggregate of the four. No solver: the closed
//! forms (wheel_arm.hpp, leg_arm.hpp, pan_tilt_arm.hpp, whole_body.hpp)
//! include this header, and so can code that only carries the parameters (the
//! robot's configuration, robot/robot_parameters.hpp). The ARMS values are
//! robot/arms_geometry.hpp.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "arms/kinematics/geometry_error.hpp"

namespace arms::kinematics {

//! Geometry and joint limits of Arm 1. An aggregate: every number a user with the CAD model would change.
template <typename Scalar = double>
struct WheelArmParameters {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Vector3 mount_position = Vector3::Zero();     ///< a point of the first pitch axis, torso frame, m
  Matrix3 mount_rotation = Matrix3::Identity();  ///< mount frame axes in the torso frame (y = pitch axes)
  Scalar lateral_offset = Scalar(0);  ///< offset of the arm's plane from the mount origin along y_M, m
  Scalar thigh = Scalar(0.2);         ///< first to second pitch axis, m (> 0)
  Scalar shank = Scalar(0.2);         ///< second pitch axis to the wheel centre along the steering axis, m (> 0)
  Scalar wheel_radius = Scalar(0.05);  ///< m (> 0): the contact point is a radius below the centre
  std::array<Scalar, 3> axis_sign{{1, 1, 1}};    ///< +1 or -1: phi_j = axis_sign_j theta_j + zero_offset_j
  std::array<Scalar, 3> zero_offset{{0, 0, 0}};  ///< rad
  std::array<Scalar, 3> angle_min{{-1, -1, -1}};  ///< rad (>= -pi)
  std::array<Scalar, 3> angle_max{{1, 1, 1}};     ///< rad (<= pi)

  //! Checks every field; never throws or allocates.
  [[nodiscard]] GeometryError validate() const noexcept {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(mount_position[i])) return GeometryError::kNotFinite;
    }
    if (!std::isfinite(lateral_offset) || !std::isfinite(thigh) || !std::isfinite(shank) ||
        !std::isfinite(wheel_radius)) {
      return GeometryError::kNotFinite;
    }
    if (!(thigh > Scalar(0)) || !(shank > Scalar(0)) || !(wheel_radius > Scalar(0))) {
      return GeometryError::kLengthNotPositive;
    }
    return detail::check_mount_and_joints(*this);
  }

  template <typename Other>
  [[nodiscard]] WheelArmParameters<Other> cast() const noexcept {
    WheelArmParameters<Other> out;
    detail::cast_mount_and_joints<Other>(*this, out);
    out.lateral_offset = static_cast<Other>(lateral_offset);
    out.thigh = static_cast<Other>(thigh);
    out.shank = static_cast<Other>(shank);
    out.wheel_radius = static_cast<Other>(wheel_radius);
    return out;
  }
};

//! Geometry and joint limits of an abduction + pitch + pitch arm (ARMS Arms 2 and 3).
//! An aggregate: every number a user with the CAD model would change.
template <typename Scalar = double>
struct LegArmParameters {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Vector3 mount_position = Vector3::Zero();     ///< a point of the abduction axis in the torso frame, m
  Matrix3 mount_rotation = Matrix3::Identity();  ///< mount frame axes in the torso frame (x = abduction axis)
  Scalar hip_offset = Scalar(0);   ///< signed offset of the pitch plane along the abducted y_M, m
  Scalar thigh = Scalar(0.2);      ///< first pitch axis to second pitch axis, m (> 0)
  Scalar shank = Scalar(0.2);      ///< second pitch axis to the foot, m (> 0)
  std::array<Scalar, 3> axis_sign{{1, 1, 1}};    ///< +1 or -1: phi_j = axis_sign_j theta_j + zero_offset_j
  std::array<Scalar, 3> zero_offset{{0, 0, 0}};  ///< rad
  std::array<Scalar, 3> angle_min{{-1, -1, -1}};  ///< joint angle lower limits, rad (>= -pi)
  std::array<Scalar, 3> angle_max{{1, 1, 1}};     ///< joint angle upper limits, rad (<= pi)

  //! Checks every field; never throws or allocates.
  [[nodiscard]] GeometryError validate() const noexcept {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(mount_position[i])) return GeometryError::kNotFinite;
    }
    if (!std::isfinite(hip_offset) || !std::isfinite(thigh) || !std::isfinite(shank)) {
      return GeometryError::kNotFinite;
    }
    if (!(thigh > Scalar(0)) || !(shank > Scalar(0))) return GeometryError::kLengthNotPositive;
    return detail::check_mount_and_joints(*this);
  }

  //! The same parameters in another scalar type.
  template <typename Other>
  [[nodiscard]] LegArmParameters<Other> cast() const noexcept {
    LegArmParameters<Other> out;
    detail::cast_mount_and_joints<Other>(*this, out);
    out.hip_offset = static_cast<Other>(hip_offset);
    out.thigh = static_cast<Other>(thigh);
    out.shank = static_cast<Other>(shank);
    return out;
  }
};

//! The mirror image of `arm` in the torso's x-z plane (y -> -y): Arm 3 from Arm 2.
//! @note Mirrored joint 1 angles are negated (theta31 = -theta21 gives the
//!       mirrored foot; Table I: theta21 in [-90, 30] deg, theta31 in [-30, 90] deg),
//!       joints 2 and 3 are equal. FK(mirrored, (-q1, q2, q3)) = diag(1, -1, 1) FK(arm, q),
//!       bit for bit (every product only changes sign).
template <typename Scalar>
[[nodiscard]] LegArmParameters<Scalar> mirrored(const LegArmParameters<Scalar>& arm) noexcept {
  LegArmParameters<Scalar> out = arm;
  const Eigen::Matrix<Scalar, 3, 1> m(Scalar(1), Scalar(-1), Scalar(1));
  out.mount_position = m.cwiseProduct(arm.mount_position);
  out.mount_rotation = m.asDiagonal() * arm.mount_rotation * m.asDiagonal();
  out.hip_offset = -arm.hip_offset;
  out.zero_offset[0] = -arm.zero_offset[0];
  out.angle_min[0] = -arm.angle_max[0];
  out.angle_max[0] = -arm.angle_min[0];
  return out;
}

//! Geometry and joint limits of a yaw + pitch arm (ARMS Arm 4). An aggregate.
template <typename Scalar = double>
struct PanTiltArmParameters {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Vector3 mount_position = Vector3::Zero();     ///< a point of the yaw axis, torso frame, m
  Matrix3 mount_rotation = Matrix3::Identity();  ///< mount frame axes in the torso frame (z = yaw axis)
  Scalar shoulder_offset = Scalar(0);  ///< mount origin to the pitch axis along z_M, m (any sign)
  Scalar link_length = Scalar(0.25);   ///< pitch axis to the end-effector point, m (> 0)
  std::array<Scalar, 2> axis_sign{{1, 1}};    ///< +1 or -1: phi_j = axis_sign_j theta_j + zero_offset_j
  std::array<Scalar, 2> zero_offset{{0, 0}};  ///< rad
  std::array<Scalar, 2> angle_min{{-1, -1}};  ///< rad (>= -pi)
  std::array<Scalar, 2> angle_max{{1, 1}};    ///< rad (<= pi)

  //! Checks every field; never throws or allocates.
  [[nodiscard]] GeometryError validate() const noexcept {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(mount_position[i])) return GeometryError::kNotFinite;
    }
    if (!std::isfinite(shoulder_offset) || !std::isfinite(link_length)) return GeometryError::kNotFinite;
    if (!(link_length > Scalar(0))) return GeometryError::kLengthNotPositive;
    return detail::check_mount_and_joints(*this);
  }

  template <typename Other>
  [[nodiscard]] PanTiltArmParameters<Other> cast() const noexcept {
    PanTiltArmParameters<Other> out;
    detail::cast_mount_and_joints<Other>(*this, out);
    out.shoulder_offset = static_cast<Other>(shoulder_offset);
    out.link_length = static_cast<Other>(link_length);
    return out;
  }
};

//! The four arms' parameters (torso frame). robot::arms_whole_body() gives the ARMS defaults.
template <typename Scalar = double>
struct WholeBodyParameters {
  WheelArmParameters<Scalar> arm1{};
  LegArmParameters<Scalar> arm2{};
  LegArmParameters<Scalar> arm3{};
  PanTiltArmParameters<Scalar> arm4{};

  //! The first error of the four arms' validate(), kNone if all are valid.
  [[nodiscard]] GeometryError validate() const noexcept {
    if (const GeometryError e = arm1.validate(); e != GeometryError::kNone) return e;
    if (const GeometryError e = arm2.validate(); e != GeometryError::kNone) return e;
    if (const GeometryError e = arm3.validate(); e != GeometryError::kNone) return e;
    return arm4.validate();
  }

  template <typename Other>
  [[nodiscard]] WholeBodyParameters<Other> cast() const noexcept {
    return {arm1.template cast<Other>(), arm2.template cast<Other>(), arm3.template cast<Other>(),
            arm4.template cast<Other>()};
  }
};

}  // namespace arms::kinematics
