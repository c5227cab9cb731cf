// SPDX-License-Identifier: MIT
//! @file
//! What every closed-form IK of the kinematics/ area returns: the joint angles, a status, which
//! solution branch was taken and how far the answer is from the target.
#pragma once

#include "arms/config.hpp"

#include <cstdint>

#include <Eigen/Core>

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

}  // namespace arms::kinematics
