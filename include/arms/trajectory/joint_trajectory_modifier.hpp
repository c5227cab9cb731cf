// SPDX-License-Identifier: MIT
//! @file
//! The per-joint trajectory modifier: step 1 (velocity/acceleration QP) then
//! step 2 (angle-limit lookahead), paper eq. (1)-(3), with per-sample
//! diagnostics and a defined reaction to bad input.
//!
//! Guarantees, from a state at rest inside the limits, for ANY command
//! sequence including NaN, inf and huge finite values, every sample satisfies
//!   (I1) theta_min <= theta_ref[k] <= theta_max
//!   (I2) vmin <= (theta_ref[k] - theta_ref[k-1]) / T <= vmax
//!   (I3) amin <= (theta_ref[k] - 2 theta_ref[k-1] + theta_ref[k-2]) / T^2 <= amax
//! to 16 ulps (float and double) of the scale
//!   S_k = max(1, |finite angle limits|, |theta_ref[k]|, |theta_ref[k-1]|, |theta_ref[k-2]|,
//!             T max(|vmin|, vmax), T^2 max(|amin|, amax))
//! in position units (T v and T^2 a), and every reference is finite. For a
//! joint with two finite limits (and rates of ordinary size: T vmax below
//! the angles) S_k is max(1, |limits|); with one or none it grows with the
//! reference, never beyond the joint's range R (TrajectorySettings::range(),
//! where T^2 |a| still spans 16 ulps).
//! Why: step 1's QP rows h = 0 are (I2)-(I3) against the final references,
//! and it is always feasible because the previous velocity is inside
//! [vmin, vmax] (qp/rate_qp.hpp); step 2 either accepts a candidate whose
//! predicted stop is inside the limits or takes a step at most as far as the
//! largest one whose braking path stops inside, and both keep the state
//! "safe" (trajectory/angle_limit_filter.hpp, trajectory/braking.hpp).
//! Rounding: every new reference is theta_ref[k-1] + u for a step u that
//! satisfies the rows in floating point, or a command itself; the rows'
//! differences were formed from, and the reference is rounded to, angles of
//! magnitude <= S_k, and the rows' bounds T v, T^2 a are rounded relative to
//! themselves (<= S_k), each rounding at most eps S_k; (I2) sums a few such
//! errors, (I3) a few more, the braking step adds under one ulp
//! (braking.hpp): under 8 eps S_k in all, 16 stated (measured: under 1.2). The scale is the honest one: a
//! difference of two angles is only known to an ulp of the angles, so no
//! bound in ulps of the limits alone can hold where the reference itself is
//! larger than every finite limit.
//!
//! Huge commands. A finite command beyond [-R, R] is clamped to that range
//! (kCommandOutOfRange): R >= max(1, |finite limits|) for every valid
//! configuration, so a command beyond a limit still takes the reference to
//! that limit, and every difference the QP and the lookaheads form stays
//! finite (<= 4 R). Commands within [-R, R] are used as given.
//!
//! Two modes, chosen by TrajectorySettings::mode at construction:
//!  * TrajectoryMode::kPaper (default): steps 1 and 2 exactly as above.
//!  * TrajectoryMode::kNoOvershoot (beyond the paper): when the QP
//!    had to modify a sample, a target lookahead (trajectory/target_lookahead.hpp)
//!    bounds its candidate so that the reference can stop at the newest
//!    command instead of overshooting it, before step 2. Steps and ramps
//!    steeper than vmax are then not overshot and a step is reached in the
//!    discrete time-optimal time; (I1)-(I3), the bit-identical pass-through of
//!    commands inside the limits, O(1) cost and no heap hold as in kPaper
//!    (proofs in that header).
//!
//! The moving frame (unlimited joints: both angle limits infinite, the wheel).
//! In float the rates of a driving wheel fall below the angle's rounding after
//! tens of radians (S_k grows with |theta_ref|, the range R caps it), so its
//! angles are re-based: shift(s) subtracts s from every stored angle (the last
//! two references and the command windows of step 1 and of the target
//! lookahead); the caller then gives commands in the new frame and adds s to
//! the references it reads. Limited joints never shift (refused: their limits
//! are absolute).
//!  * Exact. shift() refuses (state unchanged) unless both references are
//!    shifted exactly (checked: detail/exact_shift.hpp, which also proves the
//!    robot's choice s = +-2^q at |theta_ref| >= 2^q exact). The commands are
//!    rounded to nearest: exact in the same conditions (a command within a
//!    factor 2 of the reference), else moved by at most half an ulp, which is
//!    allowed since (I1)-(I3) hold for any command sequence.
//!  * (I1)-(I3) hold across the shift. (I1) is void without angle limits. The
//!    state the proofs above need is the previous step p = theta_ref[k-1] -
//!    theta_ref[k-2] inside [T vmin, T vmax]: after an exact shift both
//!    references are the old ones minus s exactly, so their difference is the
//!    same real number and rounds to the same bits; so are the QP's inputs
//!    d_0 = c_0 - theta_ref[k-1], d_h = c_h - c_{h-1} (from exactly shifted
//!    commands) and every difference the lookahead forms. The next sample's
//!    rows (I2)-(I3) are therefore the un-shifted run's, and the rounding
//!    argument above holds with S_k of the new, smaller angles: the re-based
//!    history continues as a valid history, to 16 ulps of its own scale.
//!  * Bit for bit. Every other operation of steps 1 and 2 for an unlimited joint
//!    is a difference of stored angles or theta_ref[k-1] + u for a step u formed
//!    from differences, except the clamp to [-R, R] and, in kNoOvershoot, the
//!    rounding margins kSafeUlps, kMarginUlps, which scale with |theta_ref| +
//!    |target| (a finer frame gets a smaller margin, by design). So in kPaper,
//!    when every angle of both runs rounds on the same grid (s a multiple of
//!    2 ulps of the angles, both runs inside binades of equal ulp), the samples
//!    after shift(s) equal the un-shifted run's minus s, bit for bit; in
//!    kNoOvershoot they do up to the first sample on which the target lookahead
//!    runs with margins that round differently. A shift into a
//!    finer frame (the robot's) rounds theta_ref[k-1] + u more finely: the
//!    re-based run is then the more accurate one, not a bit copy.
//!    (tests/trajectory/test_joint_trajectory_modifier.cpp, "Shift" tests.)
//!
//! @code
//! arms::JointTrajectoryModifier<double> joint(arms::robot::arms_joint("theta32")->limits,
//!                                             arms::TrajectorySettings<double>{0.0005, 1.0, 1.0},
//!                                             /*initial angle, rad=*/0.0);
//! // or, without overshooting steps: TrajectorySettings<double>{0.0005, 1.0, 1.0, arms::TrajectoryMode::kNoOvershoot}
//! if (joint.config_error() != arms::ConfigError::kNone) { /* report arms::to_string(...) */ }
//! for (;;) {  // every T = 0.5 ms
//!   const auto sample = joint.step(theta_cmd);  // theta_ref lags theta_cmd by two samples
//!   use(sample.theta_ref);
//! }
//! @endcode
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "arms/detail/exact_shift.hpp"
#include "arms/qp/rate_qp.hpp"
#include "arms/trajectory/angle_limit_filter.hpp"
#include "arms/trajectory/braking.hpp"
#include "arms/trajectory/joint_limits.hpp"
#include "arms/trajectory/target_lookahead.hpp"
#include "arms/trajectory/velocity_acceleration_modifier.hpp"

namespace arms {

//! What happened to one sample, worst first when several apply.
enum class TrajectoryStatus : std::uint8_t {
  kOk = 0,                ///< normal operation (the command may still have been modified: see the flags)
  kOutsideAngleLimits,    ///< the reference is outside [angle_min, angle_max] (started there): only motion back is accepted
  kInfeasibleState,       ///< the QP had no feasible point (unreachable from a valid state); decelerating
  kNonFiniteCommand,      ///< a NaN/inf command is in the 3-sample window: braking towards rest
  kInvalidConfiguration,  ///< limits or settings failed validation (or none were given): the reference holds
  kCommandOutOfRange,     ///< a finite command beyond the joint's range [-R, R] (TrajectorySettings::range()) was
                          ///< clamped to it; reported for the sample it arrived in (below every other status)
};

//! A short English description of `status`.
[[nodiscard]] constexpr const char* to_string(TrajectoryStatus status) noexcept {
  switch (status) {
    case TrajectoryStatus::kOk: return "ok";
    case TrajectoryStatus::kOutsideAngleLimits: return "outside angle limits, returning";
    case TrajectoryStatus::kInfeasibleState: return "infeasible state, decelerating";
    case TrajectoryStatus::kNonFiniteCommand: return "non-finite command, braking";
    case TrajectoryStatus::kInvalidConfiguration: return "invalid configuration";
    case TrajectoryStatus::kCommandOutOfRange: return "command beyond the joint's range, clamped";
  }
  return "unknown";
}

//! One sample of the trajectory modifier, with diagnostics for a firmware log.
template <typename Scalar>
struct TrajectorySample {
  Scalar phi_ref = Scalar(0);       ///< step-1 output phi_ref[k] (kNoOvershoot: after the target lookahead), rad
  Scalar theta_ref = Scalar(0);     ///< final reference theta_ref[k], rad
  Scalar velocity = Scalar(0);      ///< (theta_ref[k] - theta_ref[k-1]) / T, rad/s
  Scalar acceleration = Scalar(0);  ///< (theta_ref[k] - 2 theta_ref[k-1] + theta_ref[k-2]) / T^2, rad/s^2
  TrajectoryStatus status = TrajectoryStatus::kOk;
  std::uint32_t active_rows = 0;    ///< QP rows active (bit 4 h + kind, qp::row_bit)
  bool modified = false;            ///< step 1 changed the command (QP active or command rejected)
  bool braking = false;             ///< the reference braked: step 2's second branch ran, or a non-finite command
                                    ///< in the window made step 1 brake
  TargetKind target = TargetKind::kNone;  ///< kNoOvershoot: the target model the lookahead used (kNone: not applied)
  bool target_limited = false;      ///< kNoOvershoot: the target lookahead changed step 1's candidate
};

//! Steps 1 and 2 for one joint. Allocation-free, O(1) per sample, noexcept.
template <typename Scalar = double>
class JointTrajectoryModifier {
 public:
  //! An unconfigured modifier: config_error() is kNotConfigured and every
  //! step reports kInvalidConfiguration.
  JointTrajectoryModifier() noexcept : error_(ConfigError::kNotConfigured) {}

  //! @param limits joint limits (validated here; see config_error())
  //! @param settings T (s), w1, w2, mode (kPaper or kNoOvershoot)
  //! @param angle initial angle at rest, rad; outside the limits is allowed
  //!        (the reference then only moves back towards them); a non-finite
  //!        angle is taken as 0, one beyond the range [-R, R] as +-R
  JointTrajectoryModifier(const JointLimits<Scalar>& limits, const TrajectorySettings<Scalar>& settings = {},
                          Scalar angle = Scalar(0)) noexcept
      : limits_(limits), settings_(settings), error_(settings.validate(limits)) {
    if (error_ != ConfigError::kNone) return;
    range_ = settings.range(limits);
    const Scalar start = std::isfinite(angle) ? std::min(std::max(angle, -range_), range_) : Scalar(0);
    step1_ = VelocityAccelerationModifier<Scalar>(limits, settings, start);
    filter_ = AngleLimitFilter<Scalar>(limits, settings.period);
    has_angle_limits_ = limits.has_angle_limits();
    no_overshoot_ = settings.mode == TrajectoryMode::kNoOvershoot;
    if (no_overshoot_) lookahead_ = TargetLookahead<Scalar>(limits, settings.period, step1_.ref1());
  }

  //! kNone when the limits and settings are valid.
  [[nodiscard]] ConfigError config_error() const noexcept { return error_; }

  //! Puts the joint at rest at `angle` (rad). A non-finite angle is refused
  //! (kNonFiniteCommand, state unchanged), and so is one beyond the range
  //! [-R, R] (kCommandOutOfRange, state unchanged).
  [[nodiscard]] TrajectoryStatus reset(Scalar angle) noexcept {
    if (error_ != ConfigError::kNone) return TrajectoryStatus::kInvalidConfiguration;
    if (!std::isfinite(angle)) return TrajectoryStatus::kNonFiniteCommand;
    if (!(std::fabs(angle) <= range_)) return TrajectoryStatus::kCommandOutOfRange;
    step1_.reset(angle);
    lookahead_.reset(angle);
    return outside(angle) ? TrajectoryStatus::kOutsideAngleLimits : TrajectoryStatus::kOk;
  }

  //! One sample: theta_cmd[k] in, theta_ref[k] out (two samples late).
  [[nodiscard]] TrajectorySample<Scalar> step(Scalar raw_command) noexcept {
    TrajectorySample<Scalar> out;
    if (error_ != ConfigError::kNone) {
      out.phi_ref = out.theta_ref = step1_.ref1();
      out.status = TrajectoryStatus::kInvalidConfiguration;
      return out;
    }
    // Finite commands beyond the range are clamped (NaN and inf pass: step 1 brakes on them).
    const bool clamped = std::isfinite(raw_command) && !(std::fabs(raw_command) <= range_);
    const Scalar command = clamped ? std::min(std::max(raw_command, -range_), range_) : raw_command;
    const VelocityAccelerationResult<Scalar> s1 = step1_.propose(command);
    // Read after step 1 (which leaves them unchanged): not held across its out-of-line hard path.
    const Scalar ref1 = step1_.ref1();
    const Scalar ref2 = step1_.ref2();
    out.phi_ref = s1.phi_ref;
    out.active_rows = s1.active_rows;
    out.modified = s1.command_rejected || s1.qp_status != qp::RateQpStatus::kUnmodified;
    if (no_overshoot_) {
      lookahead_.observe(command);
      if (!s1.command_rejected && s1.qp_status == qp::RateQpStatus::kModified) {
        const TargetLookaheadResult<Scalar> target = lookahead_.limit(s1.phi_ref, ref1, ref2);
        out.phi_ref = target.phi_ref;
        out.target = target.kind;
        out.target_limited = target.limited;
      }
    }
    if (has_angle_limits_) {
      const AngleFilterResult<Scalar> s2 = filter_.filter(out.phi_ref, ref1, ref2);
      out.theta_ref = s2.theta_ref;
      out.braking = s2.braking;
    } else {
      out.theta_ref = out.phi_ref;
    }
    out.braking = out.braking || s1.command_rejected;
    step1_.accept(out.theta_ref);
    const Scalar t = settings_.period;
    out.velocity = (out.theta_ref - ref1) / t;
    out.acceleration = ((out.theta_ref - ref1) - (ref1 - ref2)) / (t * t);
    if (s1.command_rejected) {
      out.status = TrajectoryStatus::kNonFiniteCommand;
    } else if (s1.qp_status == qp::RateQpStatus::kInfeasible) {
      out.status = TrajectoryStatus::kInfeasibleState;
    } else if (outside(out.theta_ref)) {
      out.status = TrajectoryStatus::kOutsideAngleLimits;
    } else if (clamped) {
      out.status = TrajectoryStatus::kCommandOutOfRange;
    }
    return out;
  }

  //! Whether shift(offset) would be taken: a configured joint without angle limits whose two
  //! references are shifted exactly by `offset` (finite) and stay within the range [-R, R].
  [[nodiscard]] bool can_shift(Scalar offset) const noexcept {
    if (error_ != ConfigError::kNone || std::isfinite(limits_.angle_min) || std::isfinite(limits_.angle_max)) {
      return false;
    }
    Scalar r1 = Scalar(0);
    Scalar r2 = Scalar(0);
    return arms::detail::shifted_exactly(step1_.ref1(), offset, r1) &&
           arms::detail::shifted_exactly(step1_.ref2(), offset, r2) && std::fabs(r1) <= range_ &&
           std::fabs(r2) <= range_;
  }

  //! The moving frame (file comment): subtracts `offset` (rad) from every stored angle, so that
  //! the next commands are taken, and the references given, relative to the old frame's
  //! `offset`. Returns false and changes nothing unless can_shift(offset). O(1), noexcept.
  [[nodiscard]] bool shift(Scalar offset) noexcept {
    if (!can_shift(offset)) return false;
    step1_.shift(offset);
    lookahead_.shift(offset);
    return true;
  }

  [[nodiscard]] Scalar reference() const noexcept { return step1_.ref1(); }  ///< theta_ref[k], rad
  [[nodiscard]] Scalar velocity() const noexcept {                           ///< rad/s
    return (step1_.ref1() - step1_.ref2()) / settings_.period;
  }
  [[nodiscard]] const JointLimits<Scalar>& limits() const noexcept { return limits_; }
  [[nodiscard]] const TrajectorySettings<Scalar>& settings() const noexcept { return settings_; }
  //! The joint's range R (TrajectorySettings::range()), rad; 0 when not configured.
  [[nodiscard]] Scalar range() const noexcept { return range_; }
  [[nodiscard]] TrajectoryMode mode() const noexcept {  ///< the mode in effect (unknown values act as kPaper)
    return no_overshoot_ ? TrajectoryMode::kNoOvershoot : TrajectoryMode::kPaper;
  }

 private:
  [[nodiscard]] bool outside(Scalar angle) const noexcept {
    return angle < limits_.angle_min || angle > limits_.angle_max;
  }

  JointLimits<Scalar> limits_{};
  TrajectorySettings<Scalar> settings_{};
  ConfigError error_ = ConfigError::kNone;
  Scalar range_ = Scalar(0);
  VelocityAccelerationModifier<Scalar> step1_{};
  AngleLimitFilter<Scalar> filter_{};
  TargetLookahead<Scalar> lookahead_{};
  bool has_angle_limits_ = true;
  bool no_overshoot_ = false;
};

using JointTrajectoryModifierd = JointTrajectoryModifier<double>;
using JointTrajectoryModifierf = JointTrajectoryModifier<float>;

}  // namespace arms
