// SPDX-License-Identifier: MIT
//! @file
//! Arm 4 (the manipulation arm on top of the torso): yaw theta41 about the
//! mount's z axis, then pitch theta42. Closed-form IK (both branches), FK
//! with the end-effector orientation, and the analytic Jacobian.
//!
//! ## Model (mount frame M: origin on the yaw axis, z_M = the yaw axis)
//! phi_j = axis_sign_j theta_j + zero_offset_j.
//! @code
//!   pointing u_M = R_z(phi1) R_y(phi2) x = (cos phi1 cos phi2, sin phi1 cos phi2, -sin phi2)
//!   tip      p_M = (0, 0, h) + l u_M        h = shoulder_offset, l = link_length
//!   orientation R_B = mount_rotation R_z(phi1) R_y(phi2)  (x = pointing direction)
//! @endcode
//! phi = 0 points along +x_M; positive pitch points down.
//!
//! ## Inverse (proof sketch)
//! Two joints reach the sphere |p_M - (0, 0, h)| = l; the direction
//! u = (p_M - (0, 0, h)) / |.| fixes the angles up to one flip:
//! branch 0 phi2 = atan2(-u_z, |u_xy|) in [-pi/2, pi/2], phi1 = atan2(u_y, u_x);
//! branch 1 phi2' = pi - phi2, phi1' = phi1 + pi (same u). A target off the
//! sphere is projected radially onto it (the nearest point; kUnreachable).
//! Singular: u vertical (on the yaw axis): phi1 is kept at its current value;
//! the target at the shoulder itself: the current direction is kept.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "arms/kinematics/arctan2.hpp"
#include "arms/kinematics/arm_geometry.hpp"
#include "arms/kinematics/detail/joint_angles.hpp"
#include "arms/kinematics/detail/joint_range.hpp"
#include "arms/kinematics/ik_status.hpp"

namespace arms::kinematics {

//! Closed-form kinematics of a yaw + pitch arm.
template <typename Scalar = double>
class PanTiltArm {
 public:
  using Parameters = PanTiltArmParameters<Scalar>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Jacobian = Eigen::Matrix<Scalar, 6, 2>;  ///< rows: tip velocity (m/rad), then angular velocity (rad/rad)
  using Result = IkResult<Scalar, 2>;
  static constexpr int kBranches = 2;  ///< bit 0: flipped over (|phi2| > pi/2 side)

  //! FK of Arm 4.
  struct Pose {
    Vector3 position;   ///< end-effector point, torso frame, m
    Vector3 pointing;   ///< unit pointing direction (the end-effector x axis), torso frame
    Matrix3 rotation;   ///< end-effector orientation in the torso frame (columns: its x, y, z axes)
  };

  PanTiltArm() = default;
  //! @param parameters must validate() to kNone (not checked here)
  explicit PanTiltArm(const Parameters& parameters) noexcept : p_(parameters) {}

  [[nodiscard]] const Parameters& parameters() const noexcept { return p_; }

  //! The pitch axis point (the centre of the reachable sphere), torso frame, m.
  [[nodiscard]] Vector3 shoulder() const noexcept {
    return p_.mount_position + p_.shoulder_offset * p_.mount_rotation.col(2);
  }

  //! End-effector position in the torso frame, m.
  [[nodiscard]] Vector3 fk(const Vector2& q) const noexcept {
    return shoulder() + p_.link_length * (p_.mount_rotation * pointing_mount(geometric(q)));
  }

  //! Position, pointing direction and orientation of the end-effector.
  [[nodiscard]] Pose fk_pose(const Vector2& q) const noexcept {
    using std::cos;
    using std::sin;
    const Vector2 phi = geometric(q);
    const Scalar s1 = sin(phi[0]), c1 = cos(phi[0]), s2 = sin(phi[1]), c2 = cos(phi[1]);
    Matrix3 rm;  // R_z(phi1) R_y(phi2)
    rm << c1 * c2, -s1, c1 * s2,  //
        s1 * c2, c1, s1 * s2,     //
        -s2, Scalar(0), c2;
    Pose pose;
    pose.rotation = p_.mount_rotation * rm;
    pose.pointing = pose.rotation.col(0);
    pose.position = shoulder() + p_.link_length * pose.pointing;
    return pose;
  }

  //! Tip velocity (rows 0-2, m/rad) and angular velocity (rows 3-5, rad/rad) per joint, torso frame.
  [[nodiscard]] Jacobian jacobian(const Vector2& q) const noexcept {
    using std::cos;
    using std::sin;
    const Vector2 phi = geometric(q);
    const Scalar s1 = sin(phi[0]), c1 = cos(phi[0]), s2 = sin(phi[1]), c2 = cos(phi[1]);
    const Scalar l = p_.link_length;
    Eigen::Matrix<Scalar, 6, 2> jm;
    jm.col(0) << -l * s1 * c2, l * c1 * c2, Scalar(0), Scalar(0), Scalar(0), Scalar(1);
    jm.col(1) << -l * c1 * s2, -l * s1 * s2, -l * c2, -s1, c1, Scalar(0);
    Jacobian jac;
    jac.template topRows<3>() = p_.mount_rotation * jm.template topRows<3>();
    jac.template bottomRows<3>() = p_.mount_rotation * jm.template bottomRows<3>();
    jac.col(0) *= p_.axis_sign[0];
    jac.col(1) *= p_.axis_sign[1];
    return jac;
  }

  //! Joint angles that put the end-effector at `target` (torso frame, m).
  //! @param current present angles, rad  @param preferred_branch 0, 1 or kClosestBranch
  [[nodiscard]] Result ik(const Vector3& target, const Vector2& current,
                          std::uint8_t preferred_branch = kClosestBranch) const noexcept {
    return ik(target, current, preferred_branch, true);
  }

 private:
  // The body of ik(). `pull_far` is false only in the call on the pulled-in target below: the
  // pulled point's span can round to just above the threshold (a fused multiply-add in
  // origin + rel * (far / span), which GCC contracts by default on aarch64 and Cortex-M, did so:
  // an endless recursion), and that call must not pull again: ik() recurses one level at most.
  [[nodiscard]] Result ik(const Vector3& target, const Vector2& current, std::uint8_t preferred_branch,
                          bool pull_far) const noexcept {
    if (!detail::all_finite(target) || !detail::all_finite(current)) return invalid(current);
    // A target so far that its squares overflow (1e200): the same direction from the shoulder at a
    // distance no arm reaches (1e6 x its size), then the distance to the real target without overflow.
    {
      const Vector3 rel = target - shoulder();
      const Scalar span = rel.cwiseAbs().maxCoeff();
      const Scalar far = Scalar(1e6) * std::fmax(Scalar(1), std::fabs(p_.shoulder_offset) + p_.link_length);
      if (pull_far && span > far) {
        Result near = ik(shoulder() + rel * (far / span), current, preferred_branch, false);
        if (near.status == IkStatus::kOk) near.status = IkStatus::kUnreachable;
        const Vector3 miss = fk(near.q) - target;
        const Scalar worst = miss.cwiseAbs().maxCoeff();
        near.error = worst > Scalar(0) ? std::fmin(worst * (miss / worst).norm(), std::numeric_limits<Scalar>::max())
                                       : Scalar(0);
        return near;
      }
    }
    const Vector3 v = p_.mount_rotation.transpose() * (target - shoulder());
    const Scalar rho = v.norm();
    Result out;
    if (!(rho > Scalar(0))) {  // at the shoulder: every direction is equally near
      out = ik_direction_mount(pointing_mount(geometric(current)), current, preferred_branch);
      out.singular = true;
    } else {
      out = ik_direction_mount(v / rho, current, preferred_branch);
    }
    if (out.status == IkStatus::kJointLimit) {
      out.error = (fk(out.q) - target).norm();
      return out;
    }
    out.error = std::fabs(rho - p_.link_length);
    const Scalar tolerance = std::sqrt(std::numeric_limits<Scalar>::epsilon()) * p_.link_length;
    if (out.error > tolerance) out.status = IkStatus::kUnreachable;
    return out;
  }

 public:
  //! Joint angles that point the end-effector along `direction` (torso frame; any length > 0).
  //! `error` is then the angle between the reached and the requested direction, rad.
  [[nodiscard]] Result ik_direction(const Vector3& direction, const Vector2& current,
                                    std::uint8_t preferred_branch = kClosestBranch) const noexcept {
    // Scaled by its largest component first: the norm of a direction of 1e200 (or 1e-200) would
    // overflow (underflow) though the direction is valid.
    const Scalar span = detail::all_finite(direction) ? direction.cwiseAbs().maxCoeff() : Scalar(0);
    if (!detail::all_finite(direction) || !detail::all_finite(current) || !(span > Scalar(0))) {
      return invalid(current);
    }
    const Vector3 u = p_.mount_rotation.transpose() * (direction / span).normalized();
    Result out = ik_direction_mount(u, current, preferred_branch);
    if (out.status == IkStatus::kJointLimit) {
      const Vector3 reached = pointing_mount(geometric(out.q));
      out.error = detail::arctan2(reached.cross(u).norm(), reached.dot(u));
    }
    return out;
  }

  [[nodiscard]] Vector2 geometric(const Vector2& q) const noexcept {
    return Vector2(p_.axis_sign[0] * q[0] + p_.zero_offset[0], p_.axis_sign[1] * q[1] + p_.zero_offset[1]);
  }

 private:
  [[nodiscard]] static Vector3 pointing_mount(const Vector2& phi) noexcept {
    using std::cos;
    using std::sin;
    const Scalar c2 = cos(phi[1]);
    return Vector3(cos(phi[0]) * c2, sin(phi[0]) * c2, -sin(phi[1]));
  }

  [[nodiscard]] Result invalid(const Vector2& current) const noexcept {
    Result out;
    out.q = detail::clamp_into(detail::all_finite(current) ? current : Vector2::Zero().eval(), p_.angle_min,
                               p_.angle_max);
    out.status = IkStatus::kInvalidTarget;
    out.error = std::numeric_limits<Scalar>::infinity();
    return out;
  }

  //! Both branches for the unit direction `u` (mount frame); error is left 0 unless kJointLimit.
  [[nodiscard]] Result ik_direction_mount(const Vector3& u, const Vector2& current,
                                          std::uint8_t preferred_branch) const noexcept {
    Result out;
    const Scalar horizontal = std::sqrt(u[0] * u[0] + u[1] * u[1]);  // u is a unit vector: no overflow, no hypot
    const Scalar phi2 = detail::arctan2(-u[2], horizontal);
    Scalar phi1;
    if (horizontal > std::numeric_limits<Scalar>::epsilon()) {
      phi1 = detail::arctan2(u[1], u[0]);
    } else {  // pointing along the yaw axis: yaw is free
      phi1 = geometric(current)[0];
      out.singular = true;
    }
    Vector2 candidate[kBranches];
    candidate[0] = Vector2(detail::to_joint(phi1, p_.axis_sign[0], p_.zero_offset[0]),
                           detail::to_joint(phi2, p_.axis_sign[1], p_.zero_offset[1]));
    candidate[1] = Vector2(detail::to_joint(phi1 + detail::kPi<Scalar>, p_.axis_sign[0], p_.zero_offset[0]),
                           detail::to_joint(detail::kPi<Scalar> - phi2, p_.axis_sign[1], p_.zero_offset[1]));
    int best = detail::choose_branch(candidate, kBranches, p_.angle_min, p_.angle_max, current, preferred_branch,
                                     out.feasible_branches);
    if (best >= 0) {
      out.q = candidate[best];
      out.branch = static_cast<std::uint8_t>(best);
      out.status = IkStatus::kOk;
      return out;
    }
    // Neither branch inside the limits: clamp both, keep the direction nearest u (largest cosine).
    std::pair<Scalar, Scalar> cost;
    best = detail::nearest_clamped(
        candidate, kBranches, p_.angle_min, p_.angle_max,
        [&](const Vector2& q) { return std::pair<Scalar, Scalar>(-pointing_mount(geometric(q)).dot(u), Scalar(0)); },
        out.q, cost);
    out.branch = static_cast<std::uint8_t>(best);
    out.status = IkStatus::kJointLimit;
    return out;
  }

  Parameters p_{};
};

using PanTiltArmParametersd = PanTiltArmParameters<double>;
using PanTiltArmParametersf = PanTiltArmParameters<float>;
using PanTiltArmd = PanTiltArm<double>;
using PanTiltArmf = PanTiltArm<float>;

}  // namespace arms::kinematics
