// SPDX-License-Identifier: MIT
//! @file
//! What every closed-form IK of the kinematics/ area returns: the joint
//! angles, a status, which solution branch was taken and how far the answer
//! is from the target. Plus the small angle helpers the arms share (the
//! parameter structs and their checks are kinematics/arm_geometry.hpp).
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "arms/kinematics/arm_geometry.hpp"

namespace arms::kinematics {

//! Outcome of one IK call. The angles are always finite and inside the joint limits.
enum class IkStatus : std::uint8_t {
  kOk = 0,          ///< the target is reached exactly (to rounding) by a branch inside the joint limits
  kUnreachable,     ///< the target is outside the workspace: the answer reaches its projection onto it
  kJointLimit,      ///< no branch reaching the target is inside the joint limits: the answer is the
                    ///< branch, clamped into the limits, whose end point is nearest the target
  kInvalidTarget,   ///< the target has a NaN or infinite component: the current angles are returned
};

//! A short English description of `status`, for logs and command-line tools.
[[nodiscard]] constexpr const char* to_string(IkStatus status) noexcept {
  switch (status) {
    case IkStatus::kOk: return "ok";
    case IkStatus::kUnreachable: return "unreachable";
    case IkStatus::kJointLimit: return "joint_limit";
    case IkStatus::kInvalidTarget: return "invalid_target";
  }
  return "unknown";
}

//! Pass as `preferred_branch` to take the feasible branch closest to the current angles.
inline constexpr std::uint8_t kClosestBranch = 0xFF;

//! The answer of an N-joint IK.
template <typename Scalar, int N>
struct IkResult {
  Eigen::Matrix<Scalar, N, 1> q = Eigen::Matrix<Scalar, N, 1>::Zero();  ///< joint angles, rad, inside the limits
  IkStatus status = IkStatus::kOk;  ///< see IkStatus
  std::uint8_t branch = 0;          ///< the branch taken (each arm documents its bits)
  std::uint8_t feasible_branches = 0;  ///< bit b set: branch b reaches the target inside the limits
  bool singular = false;  ///< a joint was undetermined by the target (kept at its current angle)
  Scalar error = Scalar(0);  ///< distance from FK(q) to the target position, m
  Scalar heading_error = Scalar(0);  ///< Arm 1 only: achieved minus target wheel heading, wrapped, rad
};

namespace detail {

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

template <typename Scalar>
[[nodiscard]] constexpr Scalar clamp(Scalar x, Scalar lo, Scalar hi) noexcept {
  return x < lo ? lo : (x > hi ? hi : x);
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

//! True when every angle of `q` is in [lo, hi] (component-wise).
template <typename Scalar, int N, std::size_t M>
[[nodiscard]] inline bool inside(const Eigen::Matrix<Scalar, N, 1>& q, const std::array<Scalar, M>& lo,
                                 const std::array<Scalar, M>& hi) noexcept {
  static_assert(static_cast<std::size_t>(N) == M, "one limit per joint");
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(q[i] >= lo[k] && q[i] <= hi[k])) return false;
  }
  return true;
}

template <typename Scalar, int N, std::size_t M>
[[nodiscard]] inline Eigen::Matrix<Scalar, N, 1> clamp_into(const Eigen::Matrix<Scalar, N, 1>& q,
                                                             const std::array<Scalar, M>& lo,
                                                             const std::array<Scalar, M>& hi) noexcept {
  static_assert(static_cast<std::size_t>(N) == M, "one limit per joint");
  Eigen::Matrix<Scalar, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out[i] = clamp(q[i], lo[k], hi[k]);
  }
  return out;
}

//! The branch an IK returns when some branch is inside the limits: the
//! preferred one if it is, else the one nearest `current` (squared joint
//! distance); -1 when none is. Sets bit b of `feasible` for every branch b
//! inside the limits.
template <typename Vector, typename Limits>
[[nodiscard]] inline int choose_branch(const Vector* candidate, int count, const Limits& lo, const Limits& hi,
                                       const Vector& current, std::uint8_t preferred,
                                       std::uint8_t& feasible) noexcept {
  int best = -1;
  auto best_cost = std::numeric_limits<typename Vector::Scalar>::infinity();
  for (int b = 0; b < count; ++b) {
    if (!inside(candidate[b], lo, hi)) continue;
    feasible = static_cast<std::uint8_t>(feasible | (1u << b));
    const auto cost = (candidate[b] - current).squaredNorm();
    if (b == preferred) {
      best = b;
      best_cost = -1;  // nothing beats the preferred branch; keep marking the others' bits
    } else if (cost < best_cost) {
      best = b;
      best_cost = cost;
    }
  }
  return best;
}

//! The joint-limit fallback the arms share when no branch is inside the limits: every candidate clamped
//! into [lo, hi], the one with the smallest cost(q) (a pair compared lexicographically: e.g. position
//! error, then heading error) kept in `q`. Returns its index and its cost.
template <typename Vector, typename Limits, typename Cost>
[[nodiscard]] inline int nearest_clamped(const Vector* candidate, int count, const Limits& lo, const Limits& hi,
                                         Cost cost, Vector& q,
                                         std::pair<typename Vector::Scalar, typename Vector::Scalar>& best) noexcept {
  using Scalar = typename Vector::Scalar;
  int index = -1;
  best = {std::numeric_limits<Scalar>::infinity(), std::numeric_limits<Scalar>::infinity()};
  for (int b = 0; b < count; ++b) {
    const Vector clamped = clamp_into(candidate[b], lo, hi);
    const std::pair<Scalar, Scalar> c = cost(clamped);
    if (c.first < best.first || (c.first == best.first && c.second < best.second)) {
      index = b;
      best = c;
      q = clamped;
    }
  }
  return index;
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

}  // namespace detail
}  // namespace arms::kinematics
