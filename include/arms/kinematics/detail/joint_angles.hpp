// SPDX-License-Identifier: MIT
//! @file
//! The angle conventions the arms share: pi, wrapping into [-pi, pi], joint angles from geometric
//! angles and back (phi = sign theta + offset), and the finiteness check of an angle vector.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace arms::kinematics::detail {

template <typename Scalar>
inline constexpr Scalar kPi = Scalar(3.14159265358979323846);

//! `angle` wrapped into [-pi, pi].
template <typename Scalar>
[[nodiscard]] inline Scalar wrap_angle(Scalar angle) noexcept {
  if (angle >= -kPi<Scalar> && angle <= kPi<Scalar>) return angle;
  constexpr Scalar two_pi = Scalar(2) * kPi<Scalar>;
  // The IK's angles are sums of at most three atan2 results and offsets: one or two
  // turns away at most, handled without the (slow) remainder.
  if (angle > kPi<Scalar> && angle <= Scalar(3) * kPi<Scalar>) {
    angle -= two_pi;
  } else if (angle < -kPi<Scalar> && angle >= Scalar(-3) * kPi<Scalar>) {
    angle += two_pi;
  } else {
    angle = std::remainder(angle, two_pi);
  }
  if (angle > kPi<Scalar>) angle = kPi<Scalar>;  // rounding may land just past pi
  if (angle < -kPi<Scalar>) angle = -kPi<Scalar>;
  return angle;
}

template <typename Scalar, int N>
[[nodiscard]] inline bool all_finite(const Eigen::Matrix<Scalar, N, 1>& v) noexcept {
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

//! Joint angle from a geometric angle: theta = wrap(sign (phi - offset)). Inverse of phi = sign theta + offset.
template <typename Scalar>
[[nodiscard]] inline Scalar to_joint(Scalar phi, Scalar sign, Scalar offset) noexcept {
  return wrap_angle(sign * (phi - offset));
}

//! Geometric angles phi_j = sign_j theta_j + offset_j of joint angles `q` (every arm's convention).
template <typename Scalar, int N, std::size_t M>
[[nodiscard]] inline Eigen::Matrix<Scalar, N, 1> geometric_angles(const Eigen::Matrix<Scalar, N, 1>& q,
                                                                   const std::array<Scalar, M>& sign,
                                                                   const std::array<Scalar, M>& offset) noexcept {
  static_assert(static_cast<std::size_t>(N) == M, "one sign and offset per joint");
  Eigen::Matrix<Scalar, N, 1> phi;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    phi[i] = sign[k] * q[i] + offset[k];
  }
  return phi;
}

}  // namespace arms::kinematics::detail
