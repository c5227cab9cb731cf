// SPDX-License-Identifier: MIT
//! @file
//! Why an arm's parameters were rejected (GeometryError), and the checks and the scalar cast that
//! every arm's parameter struct shares (mount rotation, per-joint offset, axis sign and range).
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "arms/detail/exact_compare.hpp"
#include "arms/kinematics/detail/joint_angles.hpp"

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

//! An axis sign is exactly +1 or -1 (it multiplies angles: any other value scales them).
template <typename Scalar>
[[nodiscard]] inline GeometryError check_sign(Scalar s) noexcept {
  return (arms::detail::exactly_equal(s, Scalar(1)) || arms::detail::exactly_equal(s, Scalar(-1)))
             ? GeometryError::kNone
             : GeometryError::kAxisSignInvalid;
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
}  // namespace arms::kinematics
