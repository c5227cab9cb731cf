// SPDX-License-Identifier: MIT
//! @file
//! Whole-body coordination of the four ARMS arms: the
//! torso pose that puts Arm 4's end-effector at a pose in the ground frame
//! while Arms 1-3 keep their ground contacts, and the direct problem the motion
//! generator uses to stand, raise and lower the torso (torso pose -> alpha_i of
//! Arms 1-3 in the torso frame -> joint angles). See docs/kinematics.md.
//!
//! ## Frames and model
//! Ground frame G: flat ground z = 0, z up. Torso pose (x, y, height, yaw, pitch, roll):
//! @code
//!   p_G = t + R p_B,   t = (x, y, height),   R = R_z(yaw) R_y(pitch) R_x(roll)
//! @endcode
//! Contacts of Arms 1-3 are given in G: the wheel's contact point and heading
//! (azimuth of its rolling direction on the ground), the two feet. Arm 1's IK
//! target is the wheel centre = contact + wheel_radius z_G (the zero-camber
//! model: exact while the axle is horizontal; with a camber angle gamma the
//! real lowest rim point lies r sin(gamma) sideways and r (1 - cos gamma) up).
//! The heading fixes theta13: the rolling direction f is perpendicular to the
//! steering axis w and lies in the vertical plane through the heading h, so
//! f = +-(z_G x h) x w (closed form, see torso_ik()).
//!
//! ## Inverse problem: bounded damped Gauss-Newton
//! Arm 4's end-effector pose depends only on the torso pose and theta41,
//! theta42; Arms 1-3 follow the torso in closed form (torso_ik()). So the
//! unknowns are v = (x, y, height, yaw, pitch, roll, theta41, theta42) (8) and
//! the residual r is 6-dimensional: position (3), the pointing error in the
//! plane orthogonal to the current pointing (2), and Arm 1's wheel centre off
//! its arm's plane (1: Arm 1 places the centre in a plane of the torso only, so
//! the contacts leave the torso 5 DOF, not 6). Each iteration takes the
//! weighted minimum-norm damped step dv = W J^T (J W J^T + lambda I)^-1 r
//! (a 6x6 L D L^T on the analytic Jacobian), then moves the torso along Arm 1's
//! plane normal onto that plane (closed form), with theta41/42 clamped to their
//! limits (a joint at its limit and pushed outwards is frozen for the step),
//! and accepts the first of 1, 1/2, ..., 2^-max_halvings times the step whose
//! residual is smaller and whose torso pose Arms 1-3 still reach (torso_ik()
//! kOk); if none is, once more with the torso's weights x 1e-2 (a step made
//! mostly of Arm 4); if that fails too it stops (kClosest).
//! Step projection: when a trial pose breaks an arm (out of reach or past a
//! joint limit), that arm's reach sphere and joint limits are linearised at the
//! iterate (constraints()) and the step is solved again with the ones it would
//! cross held 1 mm / 1 mrad inside (up to 3 extra rows bordering the 6x6 factorisation:
//! a 9x9 system, factorised incrementally); the new
//! step takes that halving's place, and the arm keeps its rows in the later
//! iterations. Without it a path blocked by a leg's workspace ended in kClosest
//! for some reachable targets (docs/kinematics.md has the rates). The
//! iterate is the warm start's nearest solution in the weighted metric, not a
//! global optimum; the rest are paths blocked by limits the linearisation misses.
//! Bound: at most max_iterations x 2 x (max_halvings + 1) torso_ik() calls
//! (defaults 20 and 3: 160, about 0.1 ms) and 6 max_iterations + 3 step
//! solves, each one 6x6 L D L^T plus at most 3 bordered rows (one 9x9 in all); a
//! reached target takes 3 iterations from the near start, 4 from the far one (about 6
//! torso_ik() calls; the measured times are in the README's speed table). The sin/cos of the
//! torso's yaw, of the wheel heading and of Arm 1's shank are carried between calls instead of
//! recomputed (results equal to rounding).
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "arms/detail/exact_compare.hpp"
#include "arms/kinematics/arctan2.hpp"
#include "arms/kinematics/arm_geometry.hpp"
#include "arms/kinematics/detail/bordered_ldlt.hpp"
#include "arms/kinematics/detail/joint_angles.hpp"
#include "arms/kinematics/detail/joint_range.hpp"
#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/wheel_arm.hpp"

namespace arms::kinematics {

//! Number of placing/pointing joints of the four arms (theta11..theta42; the wheel theta_w is not one).
inline constexpr int kArmJointCount = 11;

//! The torso pose in the ground frame (flat ground z = 0, z up). R = R_z(yaw) R_y(pitch) R_x(roll).
template <typename Scalar = double>
struct TorsoPose {
  Scalar x = Scalar(0);        ///< torso origin, ground frame, m
  Scalar y = Scalar(0);        ///< torso origin, ground frame, m
  Scalar height = Scalar(0);   ///< torso origin above the ground, m
  Scalar yaw = Scalar(0);      ///< rad
  Scalar pitch = Scalar(0);    ///< rad (positive: nose down)
  Scalar roll = Scalar(0);     ///< rad (positive: left side up)

  [[nodiscard]] Eigen::Matrix<Scalar, 3, 1> translation() const noexcept { return {x, y, height}; }
  //! R_z(yaw) R_y(pitch) R_x(roll): torso axes in the ground frame.
  [[nodiscard]] Eigen::Matrix<Scalar, 3, 3> rotation() const noexcept {
    Eigen::Matrix<Scalar, 3, 1> pitch_axis;
    return rotation(pitch_axis);
  }
  //! rotation() and, from the same sin/cos of the yaw, the pitch axis R_z(yaw) y_G = (-sin yaw, cos yaw, 0)
  //! (the axis the pitch turns about, in the ground frame; the whole-body Jacobians use it).
  [[nodiscard]] Eigen::Matrix<Scalar, 3, 3> rotation(Eigen::Matrix<Scalar, 3, 1>& pitch_axis) const noexcept {
    using std::cos;
    using std::sin;
    const Scalar cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch), cr = cos(roll), sr = sin(roll);
    Eigen::Matrix<Scalar, 3, 3> r;
    r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
        -sp, cp * sr, cp * cr;
    pitch_axis = {-sy, cy, Scalar(0)};
    return r;
  }
  [[nodiscard]] bool finite() const noexcept {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(height) && std::isfinite(yaw) &&
           std::isfinite(pitch) && std::isfinite(roll);
  }
};

//! Where Arms 1-3 touch the ground, ground frame.
template <typename Scalar = double>
struct GroundContacts {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Vector3 wheel = Vector3::Zero();  ///< Arm 1's wheel contact point, m (its centre is a wheel radius above)
  Scalar wheel_heading = Scalar(0);  ///< azimuth of the wheel's rolling direction on the ground, from x_G to y_G, rad
  Vector3 foot2 = Vector3::Zero();  ///< Arm 2's foot, m
  Vector3 foot3 = Vector3::Zero();  ///< Arm 3's foot, m
};

//! Arm 4's desired end-effector pose, ground frame (5 constraints).
template <typename Scalar = double>
struct EndEffectorTarget {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Vector3 position = Vector3::Zero();  ///< end-effector point, m
  Vector3 pointing = Vector3::UnitX();  ///< pointing direction (any length > 0)
};

//! Why WholeBodySettings were rejected.
enum class WholeBodySettingsError : std::uint8_t {
  kNone = 0,             ///< valid
  kIterationsInvalid,    ///< max_iterations outside [1, 100] or max_halvings outside [0, 10]
  kNotFinite,            ///< a tolerance, the damping or a weight is NaN or infinite
  kNegative,             ///< a tolerance or the damping is <= 0, or a weight < 0
};

//! A short English description of `error`.
[[nodiscard]] constexpr const char* to_string(WholeBodySettingsError error) noexcept {
  switch (error) {
    case WholeBodySettingsError::kNone: return "valid";
    case WholeBodySettingsError::kIterationsInvalid: return "max_iterations must be in [1, 100] and max_halvings in [0, 10]";
    case WholeBodySettingsError::kNotFinite: return "a tolerance, the damping or a weight is NaN or infinite";
    case WholeBodySettingsError::kNegative: return "tolerances and the damping must be > 0, weights >= 0";
  }
  return "unknown error";
}

//! Bounds and weights of WholeBody::solve().
template <typename Scalar = double>
struct WholeBodySettings {
  int max_iterations = 20;  ///< Gauss-Newton iterations, at most (each: up to 6 step solves)
  int max_halvings = 3;     ///< step halvings per attempt (2 per iteration), at most (each: one torso_ik())
  //! Reached when the end-effector is this close, m (default: 1e-10, or 100 eps in float).
  Scalar position_tolerance = std::numeric_limits<Scalar>::epsilon() * Scalar(100) > Scalar(1e-10)
                                  ? std::numeric_limits<Scalar>::epsilon() * Scalar(100)
                                  : Scalar(1e-10);
  Scalar angle_tolerance = position_tolerance;  ///< ... and its pointing this close, rad
  Scalar damping = Scalar(1e-9);  ///< lambda of the damped step, m^2 (keeps J W J^T invertible)
  //! Metric of the minimum-norm step, per unknown (x, y, height in m^2/m^2; yaw, pitch, roll, theta41,
  //! theta42 in rad^2): larger moves that unknown more. 0 freezes it (e.g. yaw, to keep the heading).
  std::array<Scalar, 8> weights{{Scalar(0.001), Scalar(0.001), Scalar(0.001), Scalar(0.01), Scalar(0.01), Scalar(0.01),
                                 Scalar(1), Scalar(1)}};

  [[nodiscard]] WholeBodySettingsError validate() const noexcept {
    if (max_iterations < 1 || max_iterations > 100 || max_halvings < 0 || max_halvings > 10) {
      return WholeBodySettingsError::kIterationsInvalid;
    }
    if (!std::isfinite(position_tolerance) || !std::isfinite(angle_tolerance) || !std::isfinite(damping)) {
      return WholeBodySettingsError::kNotFinite;
    }
    if (!(position_tolerance > Scalar(0)) || !(angle_tolerance > Scalar(0)) || !(damping > Scalar(0))) {
      return WholeBodySettingsError::kNegative;
    }
    for (const Scalar w : weights) {
      if (!std::isfinite(w)) return WholeBodySettingsError::kNotFinite;
      if (!(w >= Scalar(0))) return WholeBodySettingsError::kNegative;
    }
    return WholeBodySettingsError::kNone;
  }
};

//! Outcome of WholeBody::solve(). The angles are always finite and inside the joint limits.
enum class WholeBodyStatus : std::uint8_t {
  kOk = 0,               ///< the end-effector pose is reached (within the tolerances), all contacts held
  kClosest,              ///< not reached within the bound: the best pose found, all contacts held;
                         ///< position_error / pointing_error say how far off
  kContactsUnreachable,  ///< the start pose already violates a contact (and no step repaired it): see contact_error
  kInvalidInput,         ///< a NaN/infinite input or a zero pointing direction: the start is returned
};

[[nodiscard]] constexpr const char* to_string(WholeBodyStatus status) noexcept {
  switch (status) {
    case WholeBodyStatus::kOk: return "ok";
    case WholeBodyStatus::kClosest: return "closest";
    case WholeBodyStatus::kContactsUnreachable: return "contacts_unreachable";
    case WholeBodyStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

//! The direct problem's answer: joint angles of Arms 1-3 for a torso pose (Arm 4's are passed through).
template <typename Scalar = double>
struct PostureResult {
  Eigen::Matrix<Scalar, kArmJointCount, 1> q =
      Eigen::Matrix<Scalar, kArmJointCount, 1>::Zero();  ///< theta11..theta42 (robot::Joint order), rad, in limits
  std::array<IkStatus, 3> arm_status{{IkStatus::kOk, IkStatus::kOk, IkStatus::kOk}};  ///< Arms 1, 2, 3
  IkStatus status = IkStatus::kOk;  ///< the worst of arm_status (kOk < kUnreachable < kJointLimit < kInvalidTarget)
  bool singular = false;            ///< an arm's IK was singular (a joint kept at its current value)
  Scalar contact_error = Scalar(0);  ///< largest distance of a wheel centre / foot from its target, m
  Scalar heading_error = Scalar(0);  ///< |achieved - target| wheel heading on the ground, rad
};

//! The inverse problem's answer.
template <typename Scalar = double>
struct WholeBodyResult {
  TorsoPose<Scalar> pose{};  ///< torso pose, ground frame
  Eigen::Matrix<Scalar, kArmJointCount, 1> q =
      Eigen::Matrix<Scalar, kArmJointCount, 1>::Zero();  ///< theta11..theta42, rad, inside the limits
  WholeBodyStatus status = WholeBodyStatus::kOk;
  std::array<IkStatus, 3> arm_status{{IkStatus::kOk, IkStatus::kOk, IkStatus::kOk}};  ///< Arms 1-3 at `pose`
  Scalar position_error = Scalar(0);  ///< end-effector distance from the target, m
  Scalar pointing_error = Scalar(0);  ///< angle between the reached and the desired pointing, rad
  Scalar contact_error = Scalar(0);   ///< as PostureResult::contact_error, m
  Scalar heading_error = Scalar(0);   ///< as PostureResult::heading_error, rad
  std::uint8_t iterations = 0;        ///< Gauss-Newton iterations used
};

//! Whole-body kinematics of ARMS: direct (torso pose -> joints) and inverse (Arm 4 pose -> torso + joints).
template <typename Scalar = double>
class WholeBody {
 public:
  using Parameters = WholeBodyParameters<Scalar>;
  using Settings = WholeBodySettings<Scalar>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Joints = Eigen::Matrix<Scalar, kArmJointCount, 1>;
  using Pose = TorsoPose<Scalar>;
  using Contacts = GroundContacts<Scalar>;
  using Target = EndEffectorTarget<Scalar>;
  using Posture = PostureResult<Scalar>;
  using Result = WholeBodyResult<Scalar>;

  //! Arm 4's end-effector in the ground frame.
  struct EndEffector {
    Vector3 position;  ///< m
    Vector3 pointing;  ///< unit
  };

  WholeBody() : WholeBody(Parameters{}) {}  ///< generic default arms; robot::arms_whole_body() has the ARMS ones
  //! @param parameters and @param settings must validate() to kNone (not checked here)
  explicit WholeBody(const Parameters& parameters, const Settings& settings = Settings{}) noexcept
      : p_(parameters), s_(settings), arm1_(p_.arm1), arm2_(p_.arm2), arm3_(p_.arm3), arm4_(p_.arm4) {}

  [[nodiscard]] const Parameters& parameters() const noexcept { return p_; }
  [[nodiscard]] const Settings& settings() const noexcept { return s_; }
  [[nodiscard]] const WheelArm<Scalar>& arm1() const noexcept { return arm1_; }
  [[nodiscard]] const LegArm<Scalar>& arm2() const noexcept { return arm2_; }
  [[nodiscard]] const LegArm<Scalar>& arm3() const noexcept { return arm3_; }
  [[nodiscard]] const PanTiltArm<Scalar>& arm4() const noexcept { return arm4_; }

  //! Arm 4's end-effector in the ground frame for torso pose `pose` and theta41, theta42 `q4`.
  [[nodiscard]] EndEffector end_effector(const Pose& pose, const Vector2& q4) const noexcept {
    const Matrix3 r = pose.rotation();
    const typename PanTiltArm<Scalar>::Pose ee = arm4_.fk_pose(q4);
    return {pose.translation() + r * ee.position, r * ee.pointing};
  }

  //! The direct problem: the joint angles of Arms 1-3 that keep `contacts` with the torso at `pose`.
  //! The alpha_i (IK targets in the torso frame) are R^T (c - t), the wheel's with its centre a radius
  //! above the contact; then each arm's closed-form IK. Arm 4's angles are copied from `current`.
  //! @param current the present angles, rad: the branch tie-breaker (closest branch)
  //! @note Cost: three closed-form IKs and one atan2 (the wheel heading).
  [[nodiscard]] Posture torso_ik(const Pose& pose, const Contacts& contacts, const Joints& current) const noexcept {
    const Vector3 h_g(std::cos(contacts.wheel_heading), std::sin(contacts.wheel_heading), Scalar(0));
    ShankTrig shank;
    return torso_ik_rotated(pose, pose.rotation(), contacts, h_g, current, shank);
  }

  //! The inverse problem: a torso pose and all joint angles that put Arm 4's end-effector at `target`
  //! while Arms 1-3 keep `contacts`; else the closest pose found within the bound (header comment).
  //! @param start_pose, @param start_q the warm start (the present pose and angles); Arms 1-3 should reach
  //!        their contacts from `start_pose` (else kContactsUnreachable unless a step repairs it)
  //! @note Cost: at most max_iterations x 2 x (max_halvings + 1) torso_ik() calls and 6 max_iterations + 3
  //!       step solves (one 6x6 factorisation and at most 3 bordered rows each; header comment).
  [[nodiscard]] Result solve(const Contacts& contacts, const Target& target, const Pose& start_pose,
                             const Joints& start_q) const noexcept {
    return solve(contacts, target, start_pose, start_q, true);
  }

 private:
  // The body of solve(). `pull_far` is false only in the call on the pulled-in points below: the
  // pulled point's span can round to just above the threshold (a fused multiply-add in
  // origin + rel * (far / span), which GCC contracts by default on aarch64 and Cortex-M, did so:
  // an endless recursion), and that call must not pull again: solve() recurses one level at most.
  [[nodiscard]] Result solve(const Contacts& contacts, const Target& target, const Pose& start_pose,
                             const Joints& start_q, bool pull_far) const noexcept {
    // Far inputs (any finite value, e.g. 1e200, whose squares overflow): solve with each far point
    // pulled in along its direction from the start pose to 1e6 m (no arm reaches that) and the
    // pointing scaled by its largest component, then report the distances to the real points,
    // formed without overflow (capped at the largest finite).
    if (pull_far && detail::all_finite(target.position) && detail::all_finite(target.pointing) &&
        start_pose.finite() && detail::all_finite(contacts.wheel) && detail::all_finite(contacts.foot2) &&
        detail::all_finite(contacts.foot3)) {
      const Vector3 origin = start_pose.translation();
      constexpr Scalar kFar = Scalar(1e6);
      bool far = false;
      const auto pull = [&](const Vector3& point) noexcept -> Vector3 {
        const Vector3 rel = point - origin;
        const Scalar span = rel.cwiseAbs().maxCoeff();
        if (!(span > kFar)) return point;
        far = true;
        return origin + rel * (kFar / span);
      };
      const auto distance = [](const Vector3& a, const Vector3& b) noexcept {
        const Vector3 miss = a - b;
        const Scalar worst = miss.cwiseAbs().maxCoeff();
        return worst > Scalar(0) ? std::fmin(worst * (miss / worst).norm(), std::numeric_limits<Scalar>::max())
                                 : Scalar(0);
      };
      Target near_target = target;
      Contacts near_contacts = contacts;
      near_target.position = pull(target.position);
      near_contacts.wheel = pull(contacts.wheel);
      near_contacts.foot2 = pull(contacts.foot2);
      near_contacts.foot3 = pull(contacts.foot3);
      const Scalar pointing_span = target.pointing.cwiseAbs().maxCoeff();
      const bool rescale = pointing_span > Scalar(0) && (pointing_span > kFar || pointing_span < Scalar(1) / kFar);
      if (rescale) near_target.pointing = target.pointing / pointing_span;
      if (far || rescale) {
        Result near = solve(near_contacts, near_target, start_pose, start_q, false);
        if (far && near.status == WholeBodyStatus::kOk) near.status = WholeBodyStatus::kClosest;
        const EndEffector reached = end_effector(near.pose, near.q.template segment<2>(9));
        near.position_error = distance(reached.position, target.position);
        // The contacts: the distance to the pulled-in point plus how far it was pulled (triangle
        // inequality; exact to the rounding of the far distance).
        Scalar pulled = Scalar(0);
        pulled = std::fmax(pulled, distance(near_contacts.wheel, contacts.wheel));
        pulled = std::fmax(pulled, distance(near_contacts.foot2, contacts.foot2));
        pulled = std::fmax(pulled, distance(near_contacts.foot3, contacts.foot3));
        if (pulled > Scalar(0)) {
          near.contact_error = std::fmin(near.contact_error + pulled, std::numeric_limits<Scalar>::max());
          if (near.status == WholeBodyStatus::kOk || near.status == WholeBodyStatus::kClosest) {
            near.status = WholeBodyStatus::kContactsUnreachable;
          }
        }
        return near;
      }
    }
    Result out;
    out.pose = start_pose;
    const Scalar pointing_norm = target.pointing.norm();
    if (!detail::all_finite(target.position) || !detail::all_finite(target.pointing) ||
        !(pointing_norm > Scalar(0)) || !start_pose.finite() || !detail::all_finite(start_q) ||
        !finite(contacts)) {
      // The start, clamped into the limits (zeros for NaN angles), with infinite errors.
      out.q = clamp_all(detail::all_finite(start_q) ? start_q : Joints::Zero().eval());
      out.status = WholeBodyStatus::kInvalidInput;
      out.position_error = out.pointing_error = std::numeric_limits<Scalar>::infinity();
      out.contact_error = out.heading_error = std::numeric_limits<Scalar>::infinity();
      return out;
    }
    const Vector3 u_des = target.pointing / pointing_norm;
    const Vector3 centre_g = contacts.wheel + p_.arm1.wheel_radius * Vector3::UnitZ();
    // The per-solve constants and the rotation's trig are computed once and carried with the iterate.
    const Vector3 h_g(std::cos(contacts.wheel_heading), std::sin(contacts.wheel_heading), Scalar(0));
    Vector3 pitch_axis;  // R_z(yaw) y_G of `pose`
    Matrix3 rot = start_pose.rotation(pitch_axis);  // of `pose` (onto_wheel_plane() moves the origin only)
    Pose pose = onto_wheel_plane(start_pose, rot, centre_g);
    ShankTrig shank;  // of posture.q
    Posture posture = torso_ik_rotated(pose, rot, contacts, h_g, start_q, shank);
    Vector2 q4 = posture.q.template segment<2>(9);
    Residual res = residual(pose, rot, q4, target.position, u_des, centre_g);
    bool contacts_ok = posture.status == IkStatus::kOk;
    Scalar worst_contact = posture.contact_error;
    std::uint8_t watch = 0;
    int it = 0;
    for (; it < s_.max_iterations; ++it) {
      if (converged(res)) break;
      if (!res.has_jacobian) add_jacobian(res, q4, pitch_axis);
      bool accepted = false;
      // The arms that blocked a step before (bit a: Arm a + 1) get their reach and joint-limit rows from
      // the start of the iteration; the others only once a trial pose shows them blocking (step()).
      Constraints limits = constraints(pose, rot, pitch_axis, contacts, centre_g, posture.q, watch);
      // Attempt 0: the weighted step. Attempt 1 (only when every scaled step broke a contact or did not
      // descend): the torso's weights x 1e-2, a step made mostly of Arm 4, which moves the legs less.
      for (int attempt = 0; attempt < 2 && !accepted; ++attempt) {
        std::array<Scalar, 8> w = s_.weights;
        if (attempt == 1) {
          for (std::size_t k = 0; k < 6; ++k) w[k] *= Scalar(0.01);
        }
        Vec8 dv = step(res, w, limits);
        // Freeze theta41/42 at a limit the step pushes past (at most two re-solves).
        for (int j = 0; j < 2; ++j) {
          const auto k = static_cast<std::size_t>(j);
          const Scalar next = q4[j] + dv[6 + j];
          if ((next > p_.arm4.angle_max[k] && q4[j] >= p_.arm4.angle_max[k]) ||
              (next < p_.arm4.angle_min[k] && q4[j] <= p_.arm4.angle_min[k])) {
            w[6 + k] = Scalar(0);
            dv = step(res, w, limits);
          }
        }
        Scalar scale = Scalar(1);
        for (int h = 0; h <= s_.max_halvings; ++h) {
          const Pose moved = apply(pose, dv, scale);
          Vector3 trial_pitch_axis;
          const Matrix3 trial_rot = moved.rotation(trial_pitch_axis);
          const Pose trial_pose = onto_wheel_plane(moved, trial_rot, centre_g);
          const Vector2 trial_q4 = detail::clamp_into(Vector2(q4 + scale * dv.template tail<2>()), p_.arm4.angle_min,
                                                      p_.arm4.angle_max);
          const Residual trial = residual(trial_pose, trial_rot, trial_q4, target.position, u_des, centre_g);
          if (!(trial.cost < res.cost)) {
            scale *= Scalar(0.5);
            continue;
          }
          Joints seed = posture.q;
          seed.template segment<2>(9) = trial_q4;
          ShankTrig trial_shank = shank;
          const Posture trial_posture = torso_ik_rotated(trial_pose, trial_rot, contacts, h_g, seed, trial_shank);
          const bool ok = trial_posture.status == IkStatus::kOk;
          // Keep the contacts: only poses Arms 1-3 reach (or, from a bad start, no worse ones: no arm that
          // reached stops reaching, the worst error does not grow).
          bool no_worse = !contacts_ok && trial_posture.contact_error <= worst_contact;
          std::uint8_t blocking = 0;
          for (std::size_t a = 0; a < 3; ++a) {
            if (posture.arm_status[a] == IkStatus::kOk && trial_posture.arm_status[a] != IkStatus::kOk) {
              no_worse = false;
              blocking = static_cast<std::uint8_t>(blocking | (1u << a));
            }
          }
          if (!(ok || no_worse)) {
            // The step projection: an arm the step pushed out of its reach or joint range that had no rows
            // yet gets them, and the next trial (same budget: it takes this halving's place) is the full
            // constrained step; otherwise halve.
            const auto fresh = static_cast<std::uint8_t>(blocking & ~watch);
            if (fresh != 0) {
              watch = static_cast<std::uint8_t>(watch | fresh);
              limits = constraints(pose, rot, pitch_axis, contacts, centre_g, posture.q, watch);
              dv = step(res, w, limits);
              scale = Scalar(1);
            } else {
              scale *= Scalar(0.5);
            }
            continue;
          }
          pose = trial_pose;
          rot = trial_rot;
          pitch_axis = trial_pitch_axis;
          q4 = trial_q4;
          res = trial;
          posture = trial_posture;
          shank = trial_shank;
          contacts_ok = ok;
          worst_contact = trial_posture.contact_error;
          accepted = true;
          break;
        }
      }
      if (!accepted) break;
    }
    out.pose = pose;
    out.q = posture.q;
    out.q.template segment<2>(9) = q4;
    out.arm_status = posture.arm_status;
    out.iterations = static_cast<std::uint8_t>(it);
    out.position_error = res.position_error;
    out.pointing_error = res.pointing_error;
    out.contact_error = posture.contact_error;
    out.heading_error = posture.heading_error;
    out.status = !contacts_ok ? WholeBodyStatus::kContactsUnreachable
                              : (converged(res) ? WholeBodyStatus::kOk : WholeBodyStatus::kClosest);
    return out;
  }

 private:
  using Vec8 = Eigen::Matrix<Scalar, 8, 1>;
  using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
  using Jac = Eigen::Matrix<Scalar, 6, 8>;

  struct Residual {
    Vec6 r;               // position (3), pointing in the tangent plane (2), Arm 1's plane (1)
    Jac jac;              // d(EE position, tangent pointing)/dv
    Scalar position_error;
    Scalar pointing_error;
    Scalar plane_error;   // |r[5]|, m
    Scalar cost;          // |r|^2
    bool has_jacobian;    // jac is filled in
    // residual()'s intermediates for add_jacobian(), ground frame: R, Arm 4's pointing (torso frame),
    // R p_ee, the pointing u, its tangent basis e1 and e2, Arm 1's plane normal, wheel centre - t.
    Matrix3 r_torso;
    Vector3 ee_pointing, rp, u, e1, e2, n_g, lever;
  };

  [[nodiscard]] static IkStatus worst(IkStatus a, IkStatus b) noexcept { return a > b ? a : b; }

  [[nodiscard]] static bool finite(const Contacts& c) noexcept {
    return detail::all_finite(c.wheel) && std::isfinite(c.wheel_heading) && detail::all_finite(c.foot2) &&
           detail::all_finite(c.foot3);
  }

  //! sin and cos of Arm 1's shank angle s = phi11 + phi12 for the angles `for_q1` (theta11, theta12).
  struct ShankTrig {
    Scalar sin_s = Scalar(0), cos_s = Scalar(1);
    Scalar q11 = std::numeric_limits<Scalar>::quiet_NaN(), q12 = std::numeric_limits<Scalar>::quiet_NaN();
  };

  //! torso_ik() with R = pose.rotation() and the wheel heading's direction h_g = (cos, sin, 0) of
  //! contacts.wheel_heading given (the solver has both already: one sincos fewer per call).
  //! `shank`: in, the shank's sin/cos if computed for current's theta11, theta12 (else computed here);
  //! out, those of the angles returned (the solver's next call starts from them: one sincos fewer again).
  [[nodiscard]] Posture torso_ik_rotated(const Pose& pose, const Matrix3& r, const Contacts& contacts,
                                         const Vector3& h_g, const Joints& current,
                                         ShankTrig& shank) const noexcept {
    Posture out;
    out.q = current;
    if (!pose.finite() || !finite(contacts) || !detail::all_finite(current)) {
      out.q = clamp_all(detail::all_finite(current) ? current : Joints::Zero().eval());
      out.arm_status = {IkStatus::kInvalidTarget, IkStatus::kInvalidTarget, IkStatus::kInvalidTarget};
      out.status = IkStatus::kInvalidTarget;
      out.contact_error = std::numeric_limits<Scalar>::infinity();
      out.heading_error = std::numeric_limits<Scalar>::infinity();
      return out;
    }
    const Matrix3 rt = r.transpose();
    const Vector3 t = pose.translation();
    const Vector3 up_b = rt.col(2);  // z_G in the torso frame
    // Arm 1: the centre, then the heading in closed form from the steering axis.
    const Vector3 centre_b = rt * (contacts.wheel - t) + p_.arm1.wheel_radius * up_b;
    const Matrix3& rm = p_.arm1.mount_rotation;
    const Vector3 h_m = rm.transpose() * (rt * h_g);
    const Vector3 m_m = rm.transpose() * up_b.cross(rt * h_g);  // normal of the vertical plane through h
    // First pass with the heading of f for the current steering axis (the centre does not depend on it).
    const Vector3 q1_now = current.template segment<3>(0);
    if (!(arms::detail::exactly_equal(shank.q11, q1_now[0]) &&
          arms::detail::exactly_equal(shank.q12, q1_now[1]))) {  // not cached (NaN never compares equal)
      const Scalar s_now = arm1_.geometric(q1_now)[0] + arm1_.geometric(q1_now)[1];
      shank.sin_s = std::sin(s_now);
      shank.cos_s = std::cos(s_now);
    }
    const Scalar heading_guess = rolling_heading(m_m, h_m, shank.sin_s, shank.cos_s);
    typename WheelArm<Scalar>::Result r1 = arm1_.ik({centre_b, heading_guess}, q1_now);
    // Exact phi3 for the steering axis reached: f = +-(m x w), f_M = (c3 cs, s3, -c3 ss).
    bool heading_exact = false;
    {
      const Vector3 phi = arm1_.geometric(r1.q);
      const Scalar s = phi[0] + phi[1];
      const Scalar ss = std::sin(s), cs = std::cos(s);
      shank = {ss, cs, r1.q[0], r1.q[1]};
      const Vector3 w(ss, Scalar(0), cs);
      Vector3 f = m_m.cross(w);
      if (f.dot(h_m) < Scalar(0)) f = -f;
      if (f.norm() > std::numeric_limits<Scalar>::epsilon() && r1.status != IkStatus::kInvalidTarget) {
        const Scalar phi3 = detail::arctan2(f[1], f[0] * cs - f[2] * ss);
        const Scalar q3 = detail::to_joint(phi3, p_.arm1.axis_sign[2], p_.arm1.zero_offset[2]);
        const Scalar q3c = detail::clamp(q3, p_.arm1.angle_min[2], p_.arm1.angle_max[2]);
        r1.q[2] = q3c;
        heading_exact = arms::detail::exactly_equal(q3c, q3);  // the clamp did not act
        if (!heading_exact && r1.status == IkStatus::kOk) r1.status = IkStatus::kJointLimit;
      } else {
        r1.singular = true;
      }
    }
    const typename LegArm<Scalar>::Result r2 =
        arm2_.ik(rt * (contacts.foot2 - t), current.template segment<3>(3).eval());
    const typename LegArm<Scalar>::Result r3 =
        arm3_.ik(rt * (contacts.foot3 - t), current.template segment<3>(6).eval());
    out.q.template segment<3>(0) = r1.q;
    out.q.template segment<3>(3) = r2.q;
    out.q.template segment<3>(6) = r3.q;
    out.q.template segment<2>(9) =
        detail::clamp_into(current.template segment<2>(9).eval(), p_.arm4.angle_min, p_.arm4.angle_max);
    out.arm_status = {r1.status, r2.status, r3.status};
    out.status = worst(worst(r1.status, r2.status), r3.status);
    out.singular = r1.singular || r2.singular || r3.singular;
    out.contact_error = std::fmax(std::fmax(r1.error, r2.error), r3.error);
    // The constructed f reaches the heading exactly (to rounding) unless clamped or singular.
    out.heading_error = heading_exact ? Scalar(0) : std::fabs(ground_heading(r, r1.q, contacts.wheel_heading));
    if (out.status == IkStatus::kOk && out.heading_error > std::sqrt(std::numeric_limits<Scalar>::epsilon())) {
      out.status = IkStatus::kUnreachable;  // the singular steering axis: heading not reachable
      out.arm_status[0] = IkStatus::kUnreachable;
    }
    return out;
  }


  [[nodiscard]] Joints clamp_all(const Joints& q) const noexcept {
    Joints out = q;
    out.template segment<3>(0) = detail::clamp_into(q.template segment<3>(0).eval(), p_.arm1.angle_min, p_.arm1.angle_max);
    out.template segment<3>(3) = detail::clamp_into(q.template segment<3>(3).eval(), p_.arm2.angle_min, p_.arm2.angle_max);
    out.template segment<3>(6) = detail::clamp_into(q.template segment<3>(6).eval(), p_.arm3.angle_min, p_.arm3.angle_max);
    out.template segment<2>(9) = detail::clamp_into(q.template segment<2>(9).eval(), p_.arm4.angle_min, p_.arm4.angle_max);
    return out;
  }

  //! Mount-frame heading of the rolling direction f = +-(m x w) for shank angle s (w = (sin s, 0, cos s)).
  [[nodiscard]] static Scalar rolling_heading(const Vector3& m_m, const Vector3& h_m, Scalar sin_s,
                                              Scalar cos_s) noexcept {
    const Vector3 w(sin_s, Scalar(0), cos_s);
    Vector3 f = m_m.cross(w);
    if (f.dot(h_m) < Scalar(0)) f = -f;
    return detail::arctan2(f[1], f[0]);
  }

  //! Achieved minus target wheel heading on the ground, wrapped, rad.
  [[nodiscard]] Scalar ground_heading(const Matrix3& r, const Vector3& q1, Scalar heading) const noexcept {
    const Vector3 f = r * arm1_.fk_pose(q1).rolling;
    if (!(std::hypot(f[0], f[1]) > std::numeric_limits<Scalar>::epsilon())) {
      return std::numeric_limits<Scalar>::infinity();
    }
    return detail::wrap_angle(detail::arctan2(f[1], f[0]) - heading);
  }

  [[nodiscard]] bool converged(const Residual& res) const noexcept {
    return res.position_error <= s_.position_tolerance && res.pointing_error <= s_.angle_tolerance &&
           res.plane_error <= s_.position_tolerance;
  }

  [[nodiscard]] static Pose apply(const Pose& pose, const Vec8& dv, Scalar scale) noexcept {
    Pose out = pose;
    out.x += scale * dv[0];
    out.y += scale * dv[1];
    out.height += scale * dv[2];
    out.yaw = detail::wrap_angle(out.yaw + scale * dv[3]);
    out.pitch = detail::wrap_angle(out.pitch + scale * dv[4]);
    out.roll = detail::wrap_angle(out.roll + scale * dv[5]);
    return out;
  }

  //! Residual and its analytic Jacobian. ZYX angular velocities: yaw about z_G, pitch about R_z y,
  //! roll about R_z R_y x; d(R v)/d angle = omega x (R v).
  //! `pose` moved along Arm 1's plane normal so that the wheel centre `centre_g` (ground frame) lies in
  //! that plane: exact in one step (the move changes row 5 of the residual one to one, R is unchanged).
  [[nodiscard]] Pose onto_wheel_plane(const Pose& pose, const Matrix3& r, const Vector3& centre_g) const noexcept {
    const Vector3 n_g = r * p_.arm1.mount_rotation.col(1);
    const Scalar off = p_.arm1.lateral_offset - n_g.dot(centre_g - pose.translation()) +
                       p_.arm1.mount_rotation.col(1).dot(p_.arm1.mount_position);
    Pose out = pose;
    out.x -= off * n_g[0];
    out.y -= off * n_g[1];
    out.height -= off * n_g[2];
    return out;
  }

  //! Row 5: lateral_offset - n . (R^T (c - t) - mount_position), n = Arm 1's plane normal (y_M), c the
  //! wheel centre in G; d(R^T v)/d angle = -R^T (omega x v).
  //! `r` = pose.rotation(). The value only (a line-search trial needs no more); add_jacobian() adds the
  //! Jacobian from the intermediates kept here (no second FK of Arm 4).
  [[nodiscard]] Residual residual(const Pose& pose, const Matrix3& r, const Vector2& q4, const Vector3& p_des,
                                  const Vector3& u_des, const Vector3& centre_g) const noexcept {
    const typename PanTiltArm<Scalar>::Pose ee = arm4_.fk_pose(q4);
    Residual out;
    out.r_torso = r;
    out.ee_pointing = ee.pointing;
    out.rp = r * ee.position;
    out.u = r * ee.pointing;
    const Vector3& u = out.u;
    const Vector3 p = pose.translation() + out.rp;
    // Tangent basis of the pointing: e1, e2 orthonormal, both orthogonal to u.
    out.e1 = (std::fabs(u[0]) < Scalar(0.9) ? Vector3::UnitX() : Vector3::UnitY()).cross(u).normalized();
    out.e2 = u.cross(out.e1);
    const Vector3 dp = p_des - p;
    out.r.template head<3>() = dp;
    out.r[3] = out.e1.dot(u_des);
    out.r[4] = out.e2.dot(u_des);
    out.n_g = r * p_.arm1.mount_rotation.col(1);
    out.lever = centre_g - pose.translation();
    out.r[5] = p_.arm1.lateral_offset - out.n_g.dot(out.lever) +
               p_.arm1.mount_rotation.col(1).dot(p_.arm1.mount_position);
    out.position_error = dp.norm();
    out.pointing_error = detail::arctan2(u.cross(u_des).norm(), u.dot(u_des));
    out.plane_error = std::fabs(out.r[5]);
    out.cost = dp.squaredNorm() + (u_des - u).squaredNorm() + out.r[5] * out.r[5];
    out.has_jacobian = false;
    return out;
  }

  //! The analytic Jacobian of `out` (from residual() at the same q4; `pitch_axis` = R_z(yaw) y_G of its pose).
  void add_jacobian(Residual& out, const Vector2& q4, const Vector3& pitch_axis) const noexcept {
    const typename PanTiltArm<Scalar>::Jacobian j4 = arm4_.jacobian(q4);
    const Matrix3& r = out.r_torso;
    // omega_roll = R_z R_y x_G = R x_G (R_x keeps x): R's first column.
    const Vector3 omega[3] = {Vector3::UnitZ(), pitch_axis, r.col(0)};
    out.jac.template block<3, 3>(0, 0).setIdentity();
    out.jac.template block<2, 3>(3, 0).setZero();
    out.jac.template block<1, 3>(5, 0) = -out.n_g.transpose();  // d(n . centre_B)/dv: r = target - value
    out.jac.template block<1, 2>(5, 6).setZero();
    for (int k = 0; k < 3; ++k) {
      out.jac(5, 3 + k) = -out.n_g.dot(omega[k].cross(out.lever));
      out.jac.template block<3, 1>(0, 3 + k) = omega[k].cross(out.rp);
      const Vector3 du = omega[k].cross(out.u);
      out.jac(3, 3 + k) = out.e1.dot(du);
      out.jac(4, 3 + k) = out.e2.dot(du);
    }
    for (int j = 0; j < 2; ++j) {
      out.jac.template block<3, 1>(0, 6 + j) = r * j4.template block<3, 1>(0, j);
      const Vector3 du = r * Vector3(j4.template block<3, 1>(3, j)).cross(out.ee_pointing);
      out.jac(3, 6 + j) = out.e1.dot(du);
      out.jac(4, 6 + j) = out.e2.dot(du);
    }
    out.has_jacobian = true;
  }

  //! Linearised feasibility of Arms 1-3 at the current iterate: each constraint c keeps
  //! value_c + row_c dv inside [lo_c, hi_c]. Rows:
  //!  * reach of each arm: g_a = |alpha_a - m_a|^2 - rho_a^2 <= 0, alpha_a = R^T (c_a - t) the contact in
  //!    the torso frame, m_a the arm's mount point, rho_a^2 = (l1 + l2)^2 + d^2 (Arms 2, 3: the foot's
  //!    distance from the mount is sqrt(rho^2 + d^2) with rho the planar two-link distance, hip offset d)
  //!    or (l1 + l2)^2 + lateral_offset^2 (Arm 1 on its plane). d alpha/dt = -R^T, d alpha/d angle_k =
  //!    -R^T (omega_k x (c - t)), so with u = R (alpha - m): dg/dt = -2 u, dg/d angle_k =
  //!    -2 omega_k . ((c - t) x u); theta41/42 do not enter;
  //!  * the joint limits of Arms 2, 3 (three joints) and of Arm 1's placing joints: dq = J_arm^-1 d alpha
  //!    (Arm 1: the least-squares inverse of its 3x2 centre Jacobian; the centre stays on the arm's plane),
  //!    left out for an arm whose Jacobian is near singular (stretched: the reach row covers it).
  struct Constraints {
    static constexpr int kMax = 3 + 3 + 3 + 2;
    Eigen::Matrix<Scalar, kMax, 8> rows;
    Eigen::Matrix<Scalar, kMax, 1> value, lo, hi, margin;
    int count = 0;
  };

  void add_joint_rows(Constraints& c, const Eigen::Matrix<Scalar, 3, 8>& dalpha, const Matrix3& jacobian,
                      const Vector3& q, const std::array<Scalar, 3>& lo, const std::array<Scalar, 3>& hi,
                      bool placing_only) const noexcept {
    Eigen::Matrix<Scalar, 3, 8> dq;
    if (placing_only) {  // Arm 1: columns 0, 1 place the centre, column 2 (steering) does not move it
      const Eigen::Matrix<Scalar, 3, 2> j2 = jacobian.template leftCols<2>();
      const Eigen::Matrix<Scalar, 2, 2> n = j2.transpose() * j2;
      const Scalar det = n(0, 0) * n(1, 1) - n(0, 1) * n(1, 0);
      if (!(det > Scalar(1e-6) * n.squaredNorm())) return;
      Eigen::Matrix<Scalar, 2, 2> inv;
      inv << n(1, 1), -n(0, 1), -n(1, 0), n(0, 0);
      dq.template topRows<2>() = (inv / det) * (j2.transpose() * dalpha);
    } else {
      const Scalar det = jacobian.determinant();
      const Scalar size = jacobian.squaredNorm();
      if (!(std::fabs(det) > Scalar(1e-3) * size * std::sqrt(size))) return;
      dq = jacobian.inverse() * dalpha;
    }
    for (int j = 0; j < (placing_only ? 2 : 3); ++j) {
      const auto k = static_cast<std::size_t>(j);
      c.rows.row(c.count) = dq.row(j);
      c.value[c.count] = q[j];
      c.lo[c.count] = lo[k];
      c.hi[c.count] = hi[k];
      c.margin[c.count] = Scalar(1e-3);  // rad
      ++c.count;
    }
  }

  //! The rows of the arms in `arms` (bit a: Arm a + 1); none (and no trig) for an empty mask.
  //! `pitch_axis` = R_z(yaw) y_G of `pose` (rotation()).
  [[nodiscard]] Constraints constraints(const Pose& pose, const Matrix3& r, const Vector3& pitch_axis,
                                        const Contacts& contacts, const Vector3& centre_g, const Joints& q,
                                        std::uint8_t arms) const noexcept {
    Constraints out;
    if (arms == 0) return out;
    const Vector3 t = pose.translation();
    const Vector3 omega[3] = {Vector3::UnitZ(), pitch_axis, r.col(0)};
    const Vector3 contact[3] = {centre_g, contacts.foot2, contacts.foot3};
    const Vector3 mount[3] = {p_.arm1.mount_position, p_.arm2.mount_position, p_.arm3.mount_position};
    const Scalar h1 = p_.arm1.thigh + p_.arm1.shank, h2 = p_.arm2.thigh + p_.arm2.shank,
                 h3 = p_.arm3.thigh + p_.arm3.shank;
    const Scalar radius2[3] = {h1 * h1 + p_.arm1.lateral_offset * p_.arm1.lateral_offset,
                               h2 * h2 + p_.arm2.hip_offset * p_.arm2.hip_offset,
                               h3 * h3 + p_.arm3.hip_offset * p_.arm3.hip_offset};
    Eigen::Matrix<Scalar, 3, 8> dalpha[3];
    for (int a = 0; a < 3; ++a) {
      if (((arms >> a) & 1) == 0) continue;
      const Vector3 lever = contact[a] - t;
      const Vector3 u = lever - r * mount[a];  // R (alpha - m)
      const int row = out.count++;
      out.value[row] = u.squaredNorm() - radius2[a];
      out.lo[row] = -std::numeric_limits<Scalar>::infinity();
      out.hi[row] = Scalar(0);
      out.margin[row] = Scalar(2e-3) * std::sqrt(radius2[a]);  // d(|w|^2) for |w| 1 mm short of the radius
      out.rows.template block<1, 3>(row, 0) = Scalar(-2) * u.transpose();
      const Vector3 m = lever.cross(u);
      for (int k = 0; k < 3; ++k) out.rows(row, 3 + k) = Scalar(-2) * omega[k].dot(m);
      out.rows(row, 6) = out.rows(row, 7) = Scalar(0);
      dalpha[a].template leftCols<3>() = -r.transpose();
      for (int k = 0; k < 3; ++k) dalpha[a].col(3 + k) = -(r.transpose() * omega[k].cross(lever));
      dalpha[a].template rightCols<2>().setZero();
    }
    if (arms & 2u) {
      add_joint_rows(out, dalpha[1], arm2_.jacobian(q.template segment<3>(3)), q.template segment<3>(3),
                     p_.arm2.angle_min, p_.arm2.angle_max, false);
    }
    if (arms & 4u) {
      add_joint_rows(out, dalpha[2], arm3_.jacobian(q.template segment<3>(6)), q.template segment<3>(6),
                     p_.arm3.angle_min, p_.arm3.angle_max, false);
    }
    if ((arms & 1) != 0) {
      add_joint_rows(out, dalpha[0], arm1_.jacobian(q.template segment<3>(0)).template topRows<3>(),
                     q.template segment<3>(0), p_.arm1.angle_min, p_.arm1.angle_max, true);
    }
    return out;
  }

  //! dv = W J^T (J W J^T + lambda I)^-1 r; then the constraints the step would cross (to within their
  //! margin) are added as rows held at that margin and the step is solved again: at most 3 passes and 3
  //! rows (the first found), each row a bordered extension of the 6x6 factorisation (BorderedLdlt::append()), so
  //! at most one 9x9 L D L^T in all. The constrained step is the weighted minimum-norm step that also
  //! stops each such arm just inside its reach or joint range instead of beyond it, where the line search
  //! could only halve it (the cause of most kClosest answers before).
  [[nodiscard]] Vec8 step(const Residual& res, const std::array<Scalar, 8>& w, const Constraints& c) const noexcept {
    using Ldlt = detail::BorderedLdlt<Scalar, 9>;  // the 6 residual rows and at most 3 constraint rows
    constexpr int kMax = Ldlt::kMax;
    Eigen::Matrix<Scalar, kMax, 8> jc, jcw;  // rows >= f.size(): jc unused, jcw zero (y is 0 there)
    jc.template topRows<6>() = res.jac;
    jcw.template topRows<6>() = res.jac;
    jcw.template bottomRows<kMax - 6>().setZero();
    for (int i = 0; i < 8; ++i) jcw.col(i).template head<6>() *= w[static_cast<std::size_t>(i)];
    Eigen::Matrix<Scalar, 6, 6> a = jcw.template topRows<6>().lazyProduct(res.jac.transpose());
    a.diagonal().array() += s_.damping;
    // SPD for lambda > 0 with every eigenvalue >= lambda: the pivot floor (bordered_ldlt.hpp).
    Ldlt f(s_.damping);
    f.factor(a);
    Vec8 dv = jcw.template topRows<6>().transpose().lazyProduct(f.solve(res.r));
    if (c.count == 0) return dv;
    Eigen::Matrix<Scalar, kMax, 1> rc;
    rc.template head<6>() = res.r;
    Eigen::Matrix<Scalar, kMax, 1> y;
    std::uint32_t used = 0;
    for (int pass = 0; pass < 3 && f.size() < kMax; ++pass) {
      const int before = f.size();
      for (int k = 0; k < c.count && f.size() < kMax; ++k) {
        if (((used >> k) & 1) != 0) continue;
        const Scalar predicted = c.value[k] + c.rows.row(k).dot(dv);
        Scalar target;
        if (predicted > c.hi[k] - c.margin[k]) {
          target = c.hi[k] - c.margin[k];
        } else if (predicted < c.lo[k] + c.margin[k]) {
          target = c.lo[k] + c.margin[k];
        } else {
          continue;
        }
        used |= 1u << k;
        const int n = f.size();
        jc.row(n) = c.rows.row(k);
        for (int i = 0; i < 8; ++i) jcw(n, i) = c.rows(k, i) * w[static_cast<std::size_t>(i)];
        rc[n] = target - c.value[k];
        typename Ldlt::Row row;
        for (int j = 0; j <= n; ++j) row[j] = jcw.row(n).dot(jc.row(j));
        row[n] += s_.damping;
        f.append(row);
      }
      if (f.size() == before) break;
      y = f.solve(rc);
      dv = jcw.transpose().lazyProduct(y);
    }
    return dv;
  }

  Parameters p_;
  Settings s_;
  WheelArm<Scalar> arm1_;
  LegArm<Scalar> arm2_;
  LegArm<Scalar> arm3_;
  PanTiltArm<Scalar> arm4_;
};

using TorsoPosed = TorsoPose<double>;
using TorsoPosef = TorsoPose<float>;
using GroundContactsd = GroundContacts<double>;
using GroundContactsf = GroundContacts<float>;
using EndEffectorTargetd = EndEffectorTarget<double>;
using EndEffectorTargetf = EndEffectorTarget<float>;
using WholeBodyParametersd = WholeBodyParameters<double>;
using WholeBodyParametersf = WholeBodyParameters<float>;
using WholeBodySettingsd = WholeBodySettings<double>;
using WholeBodySettingsf = WholeBodySettings<float>;
using WholeBodyd = WholeBody<double>;
using WholeBodyf = WholeBody<float>;

}  // namespace arms::kinematics
