// SPDX-License-Identifier: MIT
//! @file
//! Arms 2 and 3 (the general-purpose, series-elastic arms): an abduction
//! joint followed by two parallel pitch joints. Closed-form IK with all four
//! branches, FK and the analytic Jacobian. Arm 3 is the mirror image of
//! Arm 2 (mirrored()); see docs/kinematics.md for the structure and why.
//!
//! ## Model (mount frame M: origin on the abduction axis, x_M = that axis)
//! Geometric angles phi_j = axis_sign_j theta_j + zero_offset_j. With
//! X = -l1 sin(phi2) - l2 sin(phi2 + phi3), Z = -l1 cos(phi2) - l2 cos(phi2 + phi3)
//! (the planar two-link of planar_two_link.hpp, d = hip_offset):
//! @code
//!   p_M = R_x(phi1) (X, d, Z)          p_B = mount_position + mount_rotation p_M
//! @endcode
//! phi = 0: the leg hangs straight down (-z_M), offset d sideways.
//!
//! ## Inverse (proof sketch)
//! R_x(phi1) keeps x and rotates (y, z): the foot's distance r from the x_M
//! axis satisfies r^2 = d^2 + Z^2, so Z = -+sqrt(r^2 - d^2) (branch bit 1:
//! 0 foot below the pitch axis, Z <= 0; 1 above) and
//! phi1 = atan2(p_z, p_y) - atan2(Z, d). X = p_x. The planar inverse gives
//! (phi2, phi3) with branch bit 0 (0: phi3 >= 0, 1: phi3 <= 0).
//! Unreachable targets: r < |d| is lifted radially onto r = |d| (Z = 0), then
//! (X, Z) is scaled onto the annulus |l1 - l2| <= rho <= l1 + l2 at the same
//! abduction: the nearest reachable point in the leg plane that contains the
//! (lifted) target, so `error` is that distance. With d = 0 that is the exact
//! nearest point of the spherical shell.
//! Singular: r = 0 with d = 0 (the foot on the abduction axis): phi1 is kept
//! at its current value (`singular`).
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "arms/detail/exact_compare.hpp"
#include "arms/kinematics/arctan2.hpp"
#include "arms/kinematics/arm_geometry.hpp"
#include "arms/kinematics/detail/joint_angles.hpp"
#include "arms/kinematics/detail/joint_range.hpp"
#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/planar_two_link.hpp"

namespace arms::kinematics {

//! Closed-form kinematics of an abduction + pitch + pitch arm. Stateless apart from its parameters.
template <typename Scalar = double>
class LegArm {
 public:
  using Parameters = LegArmParameters<Scalar>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Result = IkResult<Scalar, 3>;
  static constexpr int kBranches = 4;  ///< bit 0: knee phi3 <= 0; bit 1: foot above the pitch axis

  LegArm() = default;
  //! @param parameters must validate() to kNone (not checked here: check once at start-up)
  explicit LegArm(const Parameters& parameters) noexcept : p_(parameters) {}

  [[nodiscard]] const Parameters& parameters() const noexcept { return p_; }

  //! Foot position in the torso frame, m, for joint angles `q`, rad.
  [[nodiscard]] Vector3 fk(const Vector3& q) const noexcept {
    return p_.mount_position + p_.mount_rotation * fk_mount(geometric(q));
  }

  //! d(foot position in the torso frame)/dq, m/rad (column j: joint j).
  [[nodiscard]] Matrix3 jacobian(const Vector3& q) const noexcept {
    const Vector3 phi = geometric(q);
    using std::cos;
    using std::sin;
    const Scalar s1 = sin(phi[0]), c1 = cos(phi[0]);
    const Scalar s2 = sin(phi[1]), c2 = cos(phi[1]);
    const Scalar s23 = sin(phi[1] + phi[2]), c23 = cos(phi[1] + phi[2]);
    const Scalar x = -p_.thigh * s2 - p_.shank * s23;
    const Scalar z = -p_.thigh * c2 - p_.shank * c23;
    const Scalar d = p_.hip_offset;
    Matrix3 jm;
    // dp/dphi1 = dR_x/dphi1 (X, d, Z).
    jm(0, 0) = Scalar(0);
    jm(1, 0) = -s1 * d - c1 * z;
    jm(2, 0) = c1 * d - s1 * z;
    // dp/dphi2 = R_x (dX, 0, dZ) with dX/dphi2 = Z, dZ/dphi2 = -X.
    jm(0, 1) = z;
    jm(1, 1) = s1 * x;
    jm(2, 1) = -c1 * x;
    // dp/dphi3: dX = -l2 cos(phi2 + phi3), dZ = l2 sin(phi2 + phi3).
    const Scalar dx3 = -p_.shank * c23;
    const Scalar dz3 = p_.shank * s23;
    jm(0, 2) = dx3;
    jm(1, 2) = -s1 * dz3;
    jm(2, 2) = c1 * dz3;
    for (int j = 0; j < 3; ++j) jm.col(j) *= p_.axis_sign[static_cast<std::size_t>(j)];
    return p_.mount_rotation * jm;
  }

  //! Joint angles that put the foot at `target` (torso frame, m).
  //! @param current the present joint angles, rad: the tie-breaker between branches and the value of an
  //!        undetermined joint
  //! @param preferred_branch a branch (0..3) to take when it is feasible, else kClosestBranch
  //! @return angles inside the limits (always finite), the status, the branch and the position error
  [[nodiscard]] Result ik(const Vector3& target, const Vector3& current,
                          std::uint8_t preferred_branch = kClosestBranch) const noexcept {
    return ik(target, current, preferred_branch, true);
  }

 private:
  // The body of ik(). `pull_far` is false only in the call on the pulled-in target below: the
  // pulled point's span can round to just above the threshold (a fused multiply-add in
  // origin + rel * (far / span), which GCC contracts by default on aarch64 and Cortex-M, did so:
  // an endless recursion), and that call must not pull again: ik() recurses one level at most.
  [[nodiscard]] Result ik(const Vector3& target, const Vector3& current, std::uint8_t preferred_branch,
                          bool pull_far) const noexcept {
    Result out;
    if (!detail::all_finite(target) || !detail::all_finite(current)) {
      out.q = detail::clamp_into(detail::all_finite(current) ? current : Vector3::Zero().eval(), p_.angle_min,
                                 p_.angle_max);
      out.status = IkStatus::kInvalidTarget;
      out.error = std::numeric_limits<Scalar>::infinity();
      return out;
    }
    // A target so far that its squares overflow (1e200: r^2 = inf, then inf * 0 = NaN): solve for the
    // point in the same direction from the mount at a distance no arm reaches (1e6 x its size), then
    // report the distance to the real target, formed without overflow (capped at the largest finite).
    {
      const Vector3 rel = target - p_.mount_position;
      const Scalar span = rel.cwiseAbs().maxCoeff();
      const Scalar far = Scalar(1e6) * std::fmax(Scalar(1), std::fabs(p_.hip_offset) + p_.thigh + p_.shank);
      if (pull_far && span > far) {
        Result near = ik(p_.mount_position + rel * (far / span), current, preferred_branch, false);
        if (near.status == IkStatus::kOk) near.status = IkStatus::kUnreachable;
        const Vector3 miss = fk(near.q) - target;
        const Scalar worst = miss.cwiseAbs().maxCoeff();
        near.error = worst > Scalar(0) ? std::fmin(worst * (miss / worst).norm(), std::numeric_limits<Scalar>::max())
                                       : Scalar(0);
        return near;
      }
    }
    using std::sqrt;
    const Vector3 pm = p_.mount_rotation.transpose() * (target - p_.mount_position);
    const Vector3 phi_now = geometric(current);
    const Scalar d = p_.hip_offset;
    const Scalar scale = std::fabs(d) + p_.thigh + p_.shank;
    const Scalar tolerance = sqrt(std::numeric_limits<Scalar>::epsilon()) * scale;
    Scalar py = pm[1], pz = pm[2];
    Scalar r2 = py * py + pz * pz;
    bool singular = false;
    bool projected = false;
    Scalar lift2 = Scalar(0);
    if (r2 < d * d) {  // inside the cylinder the hip offset sweeps: lift onto it
      const Scalar r = sqrt(r2);
      projected = std::fabs(d) - r > tolerance;
      lift2 = (std::fabs(d) - r) * (std::fabs(d) - r);
      if (r > Scalar(0)) {
        py *= std::fabs(d) / r;
        pz *= std::fabs(d) / r;
      } else {  // on the axis: keep the current abduction
        py = d * std::cos(phi_now[0]);
        pz = d * std::sin(phi_now[0]);
      }
      r2 = d * d;
    }
    const Scalar z2 = r2 - d * d > Scalar(0) ? r2 - d * d : Scalar(0);  // Z^2
    const Scalar zabs = sqrt(z2);
    const Scalar axis_angle = detail::arctan2(pz, py);
    const Scalar offset_angle = detail::arctan2(zabs, d);  // atan2(Z, d) for Z = +zabs; atan2(-zabs, d) = -offset_angle
    if (!(r2 > Scalar(0))) singular = true;       // d == 0 and the foot on the abduction axis
    Vector3 candidate[kBranches];
    Scalar planar_error2[2];  // squared distance moved by the planar projection, per abduction branch
    // Both abduction branches have the same planar distance rho^2 = X^2 + Z^2, so they share
    // cos b, sin b and beta; only psi = atan2(-X, -Z) differs: psi(Z = +zabs) = +-pi - psi(Z = -zabs).
    // rho^2 from Z^2, not from zabs: the planar angles need not wait for the sqrt.
    const detail::PlanarTwoLink<Scalar> planar =
        detail::planar_two_link(pm[0], -zabs, pm[0] * pm[0] + z2, p_.thigh, p_.shank, phi_now[1]);
    projected = projected || planar.projected;
    singular = singular || planar.singular;
    const Scalar psi_down = Scalar(0.5) * (planar.a[0] + planar.a[1]);
    const Scalar beta = Scalar(0.5) * (planar.a[1] - planar.a[0]);
    // The target on the pitch axis itself (X = Z = 0): planar_two_link chose the point from the
    // current angle; both abduction branches then use that same planar answer.
    const bool same_planar = planar.singular || (arms::detail::exactly_equal(pm[0], Scalar(0)) &&
                                                   arms::detail::exactly_equal(zabs, Scalar(0)));
    for (int up = 0; up < 2; ++up) {
      const Scalar phi1 = singular && !(r2 > Scalar(0)) ? phi_now[0] : axis_angle - (up ? offset_angle : -offset_angle);
      Scalar a[2] = {planar.a[0], planar.a[1]};
      Scalar zr = planar.z;
      if (up && !same_planar) {
        const Scalar psi_up = std::copysign(detail::kPi<Scalar>, -pm[0]) - psi_down;
        a[0] = psi_up - beta;
        a[1] = psi_up + beta;
        zr = -planar.z;
      }
      const Scalar z = up ? zabs : -zabs;
      planar_error2[up] = (pm[0] - planar.x) * (pm[0] - planar.x) + (z - zr) * (z - zr);
      for (int knee = 0; knee < 2; ++knee) {
        const int b = knee | (up << 1);
        candidate[b] = joint(Vector3(phi1, a[knee], planar.b[knee]));
      }
    }
    // Feasible branches, then the choice.
    int best = detail::choose_branch(candidate, kBranches, p_.angle_min, p_.angle_max, current, preferred_branch,
                                     out.feasible_branches);
    out.singular = singular;
    if (best >= 0) {
      out.q = candidate[best];
      out.branch = static_cast<std::uint8_t>(best);
      // The lift onto the cylinder is along y of the leg plane, the planar move within it: orthogonal.
      out.error = sqrt(lift2 + planar_error2[best >> 1]);
      out.status = projected && out.error > tolerance ? IkStatus::kUnreachable : IkStatus::kOk;
      return out;
    }
    // No branch inside the limits: clamp each and keep the one whose foot is nearest the target.
    std::pair<Scalar, Scalar> cost;
    best = detail::nearest_clamped(
        candidate, kBranches, p_.angle_min, p_.angle_max,
        [&](const Vector3& q) { return std::pair<Scalar, Scalar>((fk(q) - target).norm(), Scalar(0)); }, out.q, cost);
    out.branch = static_cast<std::uint8_t>(best);
    out.error = cost.first;
    out.status = IkStatus::kJointLimit;
    return out;
  }

 public:
  //! Geometric angles phi (rad) from joint angles theta: phi_j = axis_sign_j theta_j + zero_offset_j.
  [[nodiscard]] Vector3 geometric(const Vector3& q) const noexcept {
    return detail::geometric_angles(q, p_.axis_sign, p_.zero_offset);
  }

 private:
  [[nodiscard]] Vector3 joint(const Vector3& phi) const noexcept {
    return Vector3(detail::to_joint(phi[0], p_.axis_sign[0], p_.zero_offset[0]),
                   detail::to_joint(phi[1], p_.axis_sign[1], p_.zero_offset[1]),
                   detail::to_joint(phi[2], p_.axis_sign[2], p_.zero_offset[2]));
  }

  [[nodiscard]] Vector3 fk_mount(const Vector3& phi) const noexcept {
    using std::cos;
    using std::sin;
    const Scalar s1 = sin(phi[0]), c1 = cos(phi[0]);
    const Scalar x = -p_.thigh * sin(phi[1]) - p_.shank * sin(phi[1] + phi[2]);
    const Scalar z = -p_.thigh * cos(phi[1]) - p_.shank * cos(phi[1] + phi[2]);
    const Scalar d = p_.hip_offset;
    return Vector3(x, c1 * d - s1 * z, s1 * d + c1 * z);
  }

  Parameters p_{};
};

using LegArmParametersd = LegArmParameters<double>;
using LegArmParametersf = LegArmParameters<float>;
using LegArmd = LegArm<double>;
using LegArmf = LegArm<float>;

}  // namespace arms::kinematics
