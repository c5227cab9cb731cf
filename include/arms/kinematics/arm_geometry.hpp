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

namespace arms::kinematics {

//! Why an arm's parameters were rejected. `kNone` means valid.
enum class GeometryError : std::uint8_t {
  kNone = 0,               ///< valid
  kNotFinite,              ///< a length, offset, mount entry or limit is NaN or infinite
  kLengthNotPositive,      ///< a link length or the wheel radius is <= 0 (or < 0 where 0 is allowed)
  kAxisSignInvalid,        ///< an axis sign is neither +1 nor -1
  kMountNotRotation,       ///< the mount rotation is not orthonormal with determinant +1 (to 1e-6)
  kAngleRangeEmpty,        ///< a joint has angle_min >= angle_max
  kAngleRangeTooWide,      ///< a joint range is wider than [-pi, pi] (the IK wraps angles into it)
};

//! A short English description of `error`.
[[nodiscard]] constexpr const char* to_string(GeometryError error) noexcept {
  switch (error) {
    case GeometryError::kNone: return "valid";
    case GeometryError::kNotFinite: return "a parameter is NaN or infinite";
    case GeometryError::kLengthNotPositive: return "link lengths and the wheel radius must be positive";
    case GeometryError::kAxisSignInvalid: return "axis signs must be +1 or -1";
    case GeometryError::kMountNotRotation: return "the mount rotation must be a rotation matrix";
    case GeometryError::kAngleRangeEmpty: return "angle_min must be less than angle_max";
    case GeometryError::kAngleRangeTooWide: return "joint ranges must lie inside [-pi, pi]";
  }
  return "unknown error";
}

namespace detail {

template <typename Scalar>
inline constexpr Scalar kPi = Scalar(3.14159265358979323846);

//! Checks a joint range [lo, hi] for the IK (finite, non-empty, inside [-pi, pi]).
template <typename Scalar>
[[nodiscard]] inline GeometryError check_range(Scalar lo, Scalar hi) noexcept {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return GeometryError::kNotFinite;
  if (!(lo < hi)) return GeometryError::kAngleRangeEmpty;
  // A little slack: Table I's +-180 deg converted to rad may round past pi in float.
  const Scalar slack = Scalar(4) * std::numeric_limits<Scalar>::epsilon();
  if (lo < -kPi<Scalar> - slack || hi > kPi<Scalar> + slack) return GeometryError::kAngleRangeTooWide;
  return GeometryError::kNone;
}

//! kNone when `s` is exactly +1 or -1 (|s| neither below nor above 1: exact, without a
//! floating-point ==, so the header stays clean under -Wfloat-equal; NaN fails both).
template <typename Scalar>
[[nodiscard]] inline GeometryError check_sign(Scalar s) noexcept {
  const Scalar m = std::fabs(s);
  return (m >= Scalar(1) && m <= Scalar(1)) ? GeometryError::kNone : GeometryError::kAxisSignInvalid;
}

template <typename Scalar>
[[nodiscard]] inline GeometryError check_rotation(const Eigen::Matrix<Scalar, 3, 3>& r) noexcept {
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(r.data()[i])) return GeometryError::kNotFinite;
  }
  const Scalar orthogonality = (r.transpose() * r - Eigen::Matrix<Scalar, 3, 3>::Identity()).cwiseAbs().maxCoeff();
  const Scalar det = r(0, 0) * (r(1, 1) * r(2, 2) - r(1, 2) * r(2, 1)) -
                     r(0, 1) * (r(1, 0) * r(2, 2) - r(1, 2) * r(2, 0)) +
                     r(0, 2) * (r(1, 0) * r(2, 1) - r(1, 1) * r(2, 0));
  if (!(orthogonality <= Scalar(1e-6)) || !(det > Scalar(0))) return GeometryError::kMountNotRotation;
  return GeometryError::kNone;
}

//! The checks every arm's parameters share: the mount rotation, and per joint
//! the zero offset, the axis sign and the limits. `Params` is one of the
//! *ArmParameters structs (same member names).
template <typename Params>
[[nodiscard]] inline GeometryError check_mount_and_joints(const Params& p) noexcept {
  if (const GeometryError e = check_rotation(p.mount_rotation); e != GeometryError::kNone) return e;
  for (std::size_t j = 0; j < p.zero_offset.size(); ++j) {
    if (!std::isfinite(p.zero_offset[j])) return GeometryError::kNotFinite;
    if (const GeometryError e = check_sign(p.axis_sign[j]); e != GeometryError::kNone) return e;
    if (const GeometryError e = check_range(p.angle_min[j], p.angle_max[j]); e != GeometryError::kNone) return e;
  }
  return GeometryError::kNone;
}

//! Copies the members every arm's parameters share into another scalar type.
template <typename Other, typename In, typename Out>
inline void cast_mount_and_joints(const In& in, Out& out) noexcept {
  out.mount_position = in.mount_position.template cast<Other>();
  out.mount_rotation = in.mount_rotation.template cast<Other>();
  for (std::size_t j = 0; j < in.zero_offset.size(); ++j) {
    out.axis_sign[j] = static_cast<Other>(in.axis_sign[j]);
    out.zero_offset[j] = static_cast<Other>(in.zero_offset[j]);
    out.angle_min[j] = static_cast<Other>(in.angle_min[j]);
    out.angle_max[j] = static_cast<Other>(in.angle_max[j]);
  }
}

}  // namespace detail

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
