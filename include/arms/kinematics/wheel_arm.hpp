// SPDX-License-Identifier: MIT
//! @file
//! Arm 1 (the wheel arm): two parallel pitch joints place the active wheel,
//! theta13 steers it about the shank axis. Closed-form IK (both knee
//! branches), FK with the wheel's heading, and the analytic Jacobian.
//! See docs/kinematics.md for the structure and the sentences it rests on.
//!
//! ## Model (mount frame M: origin on the first pitch axis, y_M = the pitch axes)
//! phi_j = axis_sign_j theta_j + zero_offset_j, s = phi1 + phi2 (the shank angle).
//! @code
//!   wheel centre  p_M = (-l1 sin phi1 - l2 sin s,  lateral_offset,  -l1 cos phi1 - l2 cos s)
//!   steering axis w = (sin s, 0, cos s)                (shank, pointing from the wheel up)
//!   rolling dir.  f = R_w(phi3) (cos s, 0, -sin s) = (cos phi3 cos s, sin phi3, -cos phi3 sin s)
//!   axle          a = (-sin phi3 cos s, cos phi3, sin phi3 sin s)
//!   heading       psi = atan2(f_y, f_x) = atan2(sin phi3, cos phi3 cos s)   (in the mount x-y plane)
//! @endcode
//! phi = 0: shank straight down, wheel rolling along +x_M; positive phi3 turns it to +y_M.
//! The steering axis passes through the wheel centre, so steering does not move
//! the centre (the spring between theta13 and the wheel, paper Sec. II, is not modelled).
//!
//! ## Inverse (proof sketch)
//! The centre lies in the plane y_M = lateral_offset: a target off that plane
//! is projected onto it (status kUnreachable, `error` = the distance). (x, z)
//! is the planar two-link problem (branch bit 0: phi2 <= 0). Then psi is
//! reached iff (sin phi3, cos phi3 cos s) is a positive multiple of (sin psi, cos psi),
//! which phi3 = atan2(|cos s| sin psi, sgn(cos s) cos psi) satisfies (the unique solution with the requested
//! direction, not its reverse). Singular: cos s = 0 (shank horizontal): the
//! rolling direction is then vertical or +-y_M only, phi3 = +-pi/2 by the sign
//! of sin psi, `singular`, heading_error reports the rest.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "arms/kinematics/arctan2.hpp"
#include "arms/kinematics/arm_geometry.hpp"
#include "arms/kinematics/detail/joint_angles.hpp"
#include "arms/kinematics/detail/joint_range.hpp"
#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/planar_two_link.hpp"

namespace arms::kinematics {

//! The IK target of Arm 1: the wheel centre and the wheel's heading.
template <typename Scalar = double>
struct WheelTarget {
  Eigen::Matrix<Scalar, 3, 1> position = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< wheel centre, torso frame, m
  Scalar heading = Scalar(0);  ///< rolling direction's angle in the mount x-y plane from x_M towards y_M, rad
};

//! Closed-form kinematics of Arm 1.
template <typename Scalar = double>
class WheelArm {
 public:
  using Parameters = WheelArmParameters<Scalar>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Jacobian = Eigen::Matrix<Scalar, 4, 3>;  ///< rows: centre x, y, z (m), heading (rad)
  using Target = WheelTarget<Scalar>;
  using Result = IkResult<Scalar, 3>;
  static constexpr int kBranches = 2;  ///< bit 0: phi2 <= 0

  //! Everything FK gives for Arm 1.
  struct Pose {
    Vector3 centre;   ///< wheel centre, torso frame, m
    Vector3 rolling;  ///< unit rolling direction (theta_w > 0 drives the wheel along it), torso frame
    Vector3 axle;     ///< unit axle direction, torso frame
    Scalar heading;   ///< atan2 of the rolling direction in the mount x-y plane, rad
  };

  WheelArm() = default;
  //! @param parameters must validate() to kNone (not checked here)
  explicit WheelArm(const Parameters& parameters) noexcept : p_(parameters) {}

  [[nodiscard]] const Parameters& parameters() const noexcept { return p_; }

  //! Wheel centre, rolling direction, axle and heading for joint angles `q`, rad.
  [[nodiscard]] Pose fk_pose(const Vector3& q) const noexcept {
    using std::cos;
    using std::sin;
    const Vector3 phi = geometric(q);
    const Scalar s = phi[0] + phi[1];
    const Scalar ss = sin(s), cs = cos(s), s3 = sin(phi[2]), c3 = cos(phi[2]);
    Pose pose;
    pose.centre = p_.mount_position + p_.mount_rotation * centre_mount(phi);
    pose.rolling = p_.mount_rotation * Vector3(c3 * cs, s3, -c3 * ss);
    pose.axle = p_.mount_rotation * Vector3(-s3 * cs, c3, s3 * ss);
    pose.heading = detail::arctan2(s3, c3 * cs);
    return pose;
  }

  //! The IK target that `q` reaches (centre and heading): what ik() reads.
  [[nodiscard]] Target fk(const Vector3& q) const noexcept {
    const Pose pose = fk_pose(q);
    return {pose.centre, pose.heading};
  }

  //! The wheel's ground contact point, torso frame, m: the lowest point of the
  //! wheel rim along `down` (unit vector, torso frame; (0, 0, -1) on level ground).
  [[nodiscard]] Vector3 contact(const Vector3& q, const Vector3& down) const noexcept {
    const Pose pose = fk_pose(q);
    Vector3 in_plane = down - down.dot(pose.axle) * pose.axle;
    const Scalar n = in_plane.norm();
    if (!(n > Scalar(0))) return pose.centre;  // the wheel lies flat: it touches with its side
    return pose.centre + (p_.wheel_radius / n) * in_plane;
  }

  //! d(centre, heading)/dq: rows x, y, z in m/rad (torso frame), heading in rad/rad.
  //! The heading row is zero where the heading is undefined (rolling direction vertical).
  [[nodiscard]] Jacobian jacobian(const Vector3& q) const noexcept {
    using std::cos;
    using std::sin;
    const Vector3 phi = geometric(q);
    const Scalar s = phi[0] + phi[1];
    const Scalar ss = sin(s), cs = cos(s), s3 = sin(phi[2]), c3 = cos(phi[2]);
    const Scalar s1 = sin(phi[0]), c1 = cos(phi[0]);
    Matrix3 jm = Matrix3::Zero();
    jm(0, 0) = -p_.thigh * c1 - p_.shank * cs;
    jm(2, 0) = p_.thigh * s1 + p_.shank * ss;
    jm(0, 1) = -p_.shank * cs;
    jm(2, 1) = p_.shank * ss;
    Jacobian jac = Jacobian::Zero();
    jac.template topRows<3>() = p_.mount_rotation * jm;
    // psi = atan2(A, B), A = sin phi3, B = cos phi3 cos s.
    const Scalar a = s3, b = c3 * cs;
    const Scalar n2 = a * a + b * b;
    if (n2 > Scalar(0)) {
      const Scalar dpsi_ds = s3 * c3 * ss / n2;
      jac(3, 0) = dpsi_ds;
      jac(3, 1) = dpsi_ds;
      jac(3, 2) = cs / n2;
    }
    for (int j = 0; j < 3; ++j) jac.col(j) *= p_.axis_sign[static_cast<std::size_t>(j)];
    return jac;
  }

  //! Joint angles that put the wheel centre at `target.position` with heading `target.heading`.
  //! @param current the present joint angles, rad (tie-breaker between the two branches)
  //! @param preferred_branch 0 or 1 to take it when feasible, else kClosestBranch
  [[nodiscard]] Result ik(const Target& target, const Vector3& current,
                          std::uint8_t preferred_branch = kClosestBranch) const noexcept {
    return ik(target, current, preferred_branch, true);
  }

 private:
  // The body of ik(). `pull_far` is false only in the call on the pulled-in target below: the
  // pulled point's span can round to just above the threshold (a fused multiply-add in
  // origin + rel * (far / span), which GCC contracts by default on aarch64 and Cortex-M, did so:
  // an endless recursion), and that call must not pull again: ik() recurses one level at most.
  [[nodiscard]] Result ik(const Target& target, const Vector3& current, std::uint8_t preferred_branch,
                          bool pull_far) const noexcept {
    Result out;
    if (!detail::all_finite(target.position) || !std::isfinite(target.heading) || !detail::all_finite(current)) {
      out.q = detail::clamp_into(detail::all_finite(current) ? current : Vector3::Zero().eval(), p_.angle_min,
                                 p_.angle_max);
      out.status = IkStatus::kInvalidTarget;
      out.error = std::numeric_limits<Scalar>::infinity();
      out.heading_error = std::numeric_limits<Scalar>::infinity();
      return out;
    }
    // A target so far that its squares overflow (1e200: r^2 = inf, then inf * 0 = NaN): solve for the
    // point in the same direction from the mount at a distance no arm reaches (1e6 x its size), then
    // report the distance to the real target, formed without overflow (capped at the largest finite).
    {
      const Vector3 rel = target.position - p_.mount_position;
      const Scalar span = rel.cwiseAbs().maxCoeff();
      const Scalar far = Scalar(1e6) * std::fmax(Scalar(1), std::fabs(p_.lateral_offset) + p_.thigh + p_.shank + p_.wheel_radius);
      if (pull_far && span > far) {
        Target pulled = target;
        pulled.position = p_.mount_position + rel * (far / span);
        Result near = ik(pulled, current, preferred_branch, false);
        if (near.status == IkStatus::kOk) near.status = IkStatus::kUnreachable;
        const Vector3 miss = fk(near.q).position - target.position;
        const Scalar worst = miss.cwiseAbs().maxCoeff();
        near.error = worst > Scalar(0) ? std::fmin(worst * (miss / worst).norm(), std::numeric_limits<Scalar>::max())
                                       : Scalar(0);
        return near;
      }
    }
    using std::cos;
    using std::sin;
    const Scalar scale = p_.thigh + p_.shank + std::fabs(p_.lateral_offset);
    const Scalar tolerance = std::sqrt(std::numeric_limits<Scalar>::epsilon()) * scale;
    const Scalar angle_tolerance = std::sqrt(std::numeric_limits<Scalar>::epsilon());
    const Vector3 pm = p_.mount_rotation.transpose() * (target.position - p_.mount_position);
    const Vector3 phi_now = geometric(current);
    const detail::PlanarTwoLink<Scalar> planar = detail::planar_two_link(pm[0], pm[2], p_.thigh, p_.shank, phi_now[0]);
    const Scalar sin_psi = sin(target.heading), cos_psi = cos(target.heading);
    Vector3 candidate[kBranches];
    bool singular = planar.singular;
    for (int b = 0; b < kBranches; ++b) {
      // phi3 = atan2(|cos s| sin psi, sgn(cos s) cos psi): branch-free in the sign (a data-dependent jump).
      const Scalar cs = planar.cos_shank[b];
      Scalar phi3;
      if (std::fabs(cs) > std::numeric_limits<Scalar>::epsilon()) {
        phi3 = detail::arctan2(std::fabs(cs) * sin_psi, std::copysign(Scalar(1), cs) * cos_psi);
      } else {
        phi3 = std::copysign(detail::kPi<Scalar> / Scalar(2), sin_psi);
        singular = true;
      }
      candidate[b] = Vector3(detail::to_joint(planar.a[b], p_.axis_sign[0], p_.zero_offset[0]),
                             detail::to_joint(planar.b[b], p_.axis_sign[1], p_.zero_offset[1]),
                             detail::to_joint(phi3, p_.axis_sign[2], p_.zero_offset[2]));
    }
    out.singular = singular;
    const Vector3 reached_mount(planar.x, p_.lateral_offset, planar.z);
    const bool projected = planar.projected || std::fabs(pm[1] - p_.lateral_offset) > tolerance;
    int best = detail::choose_branch(candidate, kBranches, p_.angle_min, p_.angle_max, current, preferred_branch,
                                     out.feasible_branches);
    if (best >= 0) {
      out.q = candidate[best];
      out.branch = static_cast<std::uint8_t>(best);
      out.error = (reached_mount - pm).norm();
      // Away from the singularity phi3 reaches the heading exactly (to rounding).
      out.heading_error = singular ? heading_error(out.q, target.heading) : Scalar(0);
      out.status = (projected && out.error > tolerance) || std::fabs(out.heading_error) > angle_tolerance
                       ? IkStatus::kUnreachable
                       : IkStatus::kOk;
      return out;
    }
    // No branch inside the limits: clamp each, keep the nearest centre (then the nearest heading).
    std::pair<Scalar, Scalar> cost;
    best = detail::nearest_clamped(
        candidate, kBranches, p_.angle_min, p_.angle_max,
        [&](const Vector3& q) {
          const Target reached = fk(q);
          return std::pair<Scalar, Scalar>((reached.position - target.position).norm(),
                                           std::fabs(detail::wrap_angle(reached.heading - target.heading)));
        },
        out.q, cost);
    out.branch = static_cast<std::uint8_t>(best);
    out.error = cost.first;
    out.heading_error = heading_error(out.q, target.heading);
    out.status = IkStatus::kJointLimit;
    return out;
  }

 public:
  //! Geometric angles phi (rad) from joint angles: phi_j = axis_sign_j theta_j + zero_offset_j.
  [[nodiscard]] Vector3 geometric(const Vector3& q) const noexcept {
    return detail::geometric_angles(q, p_.axis_sign, p_.zero_offset);
  }

 private:
  [[nodiscard]] Vector3 centre_mount(const Vector3& phi) const noexcept {
    using std::cos;
    using std::sin;
    const Scalar s = phi[0] + phi[1];
    return Vector3(-p_.thigh * sin(phi[0]) - p_.shank * sin(s), p_.lateral_offset,
                   -p_.thigh * cos(phi[0]) - p_.shank * cos(s));
  }

  [[nodiscard]] Scalar heading_error(const Vector3& q, Scalar heading) const noexcept {
    const Vector3 phi = geometric(q);
    const Scalar reached = detail::arctan2(std::sin(phi[2]), std::cos(phi[2]) * std::cos(phi[0] + phi[1]));
    return detail::wrap_angle(reached - heading);
  }

  Parameters p_{};
};

using WheelArmParametersd = WheelArmParameters<double>;
using WheelArmParametersf = WheelArmParameters<float>;
using WheelArmd = WheelArm<double>;
using WheelArmf = WheelArm<float>;
using WheelTargetd = WheelTarget<double>;
using WheelTargetf = WheelTarget<float>;

}  // namespace arms::kinematics
