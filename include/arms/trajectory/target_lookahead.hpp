// SPDX-License-Identifier: MIT
//! @file
//! The target lookahead of the no-overshoot trajectory mode
//! (`TrajectoryMode::kNoOvershoot`): a step between step 1 (the
//! velocity/acceleration QP, paper eq. (1)-(2)) and step 2 (the angle-limit
//! lookahead, eq. (3)) that stops the reference from overshooting a command
//! that comes to rest. Not in the paper.
//!
//! ## What this step does
//! It runs only when the QP had to modify the sample (`RateQpStatus::kModified`).
//! A command inside the limits is left to the QP's e = 0 answer and to step 2,
//! exactly as in the paper's mode, so it still passes bit-identical, two
//! samples late. Otherwise it treats the newest command y = theta_cmd[k] as a
//! *target* and bounds the candidate step u = phi_ref[k] - theta_ref[k-1] so
//! that the reference can still reach the target without passing it. Braking
//! paths are the exact discrete ones of `brake_step` (no extra accelerating
//! sample: that margin of eq. (3) would leave the reference stuck a few
//! T^2 amax short of the target).
//!
//! Notation (per-sample position units): p = theta_ref[k-1] - theta_ref[k-2],
//! the QP's rows h = 0 as the interval I(p) = [lo, hi],
//! lo = max(T vmin, p + T^2 amin), hi = min(T vmax, p + T^2 amax);
//! A = T^2 |amin| (braking an upward motion), B = T^2 amax (a downward one).
//! For an upward target (y >= theta_ref[k-1]) the braking path of a state with
//! step p > 0 takes the steps p - A, p - 2A, ... while positive and covers
//! D(p) = sum_{i>=1} max(0, p - i A) = n p - A n (n+1) / 2, n = floor(p / A);
//! for p <= 0 its highest point is the current position. The state is *safe
//! for y* when theta_ref[k-1] + D(p) <= y. Downward targets are the mirror
//! image with B.
//!
//! The bound. With y' a point the reference must not pass, the largest safe
//! step is u* = max { u : theta_ref[k-1] + u + D(u) <= y' }: the candidate
//! plus its own braking path stays at or below y'. Two target models give y',
//! chosen per sample:
//!  * **stop target** (`TargetKind::kStop`): y' = y, the newest command at
//!    rest. Used when the command holds still (theta_cmd[k] == theta_cmd[k-1]),
//!    and when the previous state is safe for y and the command is not moving
//!    at a feasible speed (not both of the last two increments in (0, T vmax],
//!    nor both in [T vmin, 0)). The candidate is u* itself, clamped into I(p):
//!    the discrete time-optimal approach (full acceleration until the braking
//!    path touches y, then riding it), which replaces the QP's candidate.
//!  * **moving target** (`TargetKind::kTrack`): y' = y + D(s), where the
//!    command would stop if it braked now at the joint's own limits from s,
//!    its smoothed per-sample increment (exponential, kIncrementSmoothing and
//!    kIncrementClamp below, clamped to [T vmin, T vmax]); D(s) = 0 when s
//!    points away. The QP's candidate is clamped to u* (then into I(p)): the
//!    reference catches a moving command up as fast as the QP likes but never
//!    gets ahead of where the command itself could stop, and a reference on
//!    the command (two samples late) is never touched, so the QP's e = 0
//!    answer takes over again when it has caught up.
//!
//! u* in closed form, and why riding the braking path lands on the target
//! (braking exactness): trajectory/braking.hpp, largest_safe_step().
//!
//! Targets beyond an angle limit are taken at that limit (y is clamped into
//! [theta_min, theta_max] before any of the above): the reference cannot pass
//! the limit anyway, and the safety margins, which scale with |y|, then stay
//! bounded by the limits, so a far command never freezes the reference.
//!
//! ## Guarantees, with proofs
//! *(I1)-(I3), for any command sequence.* The result is either step 1's
//! candidate, unchanged, or theta_ref[k-1] + u with u clamped into I(p), i.e. a
//! point that satisfies the QP's rows h = 0: (I2) and (I3) for this sample.
//! Step 2 runs afterwards, unchanged; its proof of (I1)
//! (trajectory/angle_limit_filter.hpp) assumes only that its input satisfies
//! those rows. The velocity stays in [vmin, vmax], so the next QP is feasible.
//!
//! *Pass-through.* Applied only on kModified; kUnmodified samples reach step 2
//! untouched, so a command inside the limits passes exactly as in the paper's
//! mode (bit-identical, two samples late).
//!
//! *Cost.* O(1): one square root, two floors, a few divisions; no loops beyond
//! fixed one-step corrections, no heap, noexcept.
//!
//! *No overshoot of steps and steep ramps (the claim tests check).* Let the
//! commands from sample k0 - 2 on (the whole QP window of sample k0; found by
//! review: from k0 on is not enough) be finite, non-decreasing and never above
//! their final value c_f, with no two consecutive increments
//! Delta_k = theta_cmd[k] - theta_cmd[k-1] (k >= k0 - 1) both in (0, T vmax]:
//! steps, ramps steeper than vmax (with a partial last increment), staircases
//! of such. If the state before k0 is safe for theta_cmd[k0] (true at rest
//! below it: "from rest"; and from any motion that can still stop before it:
//! "from motion"), then theta_ref[k] <= theta_cmd[k] <= c_f for all k >= k0
//! (to rounding). Mirror image for non-increasing commands.
//! Proof, by induction on "the state after sample k is safe for
//! theta_cmd[k]". Safe for theta_cmd[k-1] implies safe for theta_cmd[k] >=
//! theta_cmd[k-1]; in particular theta_ref[k-1] <= y, so the target is upward.
//!  1. QP unmodified: phi = c0 = theta_cmd[k-2], u0 = c0 - theta_ref[k-1], and
//!     the window c0, c1, c2 is a feasible path, so Delta_{k-1}, Delta_k lie in
//!     [0, T vmax] and (class) one of them is 0. If Delta_k = 0 the row
//!     "c2 - 2 c1 + c0 >= T^2 amin" gives Delta_{k-1} <= A and the row before it
//!     Delta_{k-1} >= u0 - A: the braking path from (c0, u0) takes a first step
//!     <= Delta_{k-1} and then none, so it stops by c1 = y. If Delta_{k-1} = 0,
//!     the row "c1 - 2 c0 + r1 >= T^2 amin" gives u0 <= A: it stops at c0 <= y.
//!  2. QP modified: the command is not moving feasibly and the state is safe,
//!     so the target is a stop target. The braking step of the previous state
//!     lies in I(p) and is safe (it continues the same braking path), so the
//!     largest safe step u* is >= lo, and the result min(u*, hi) is safe
//!     (the excursion is increasing in u).
//!  3. Step 2's second branch takes that same braking step, or a step between
//!     it and the candidate (angle_limit_filter.hpp): safe either way, since
//!     the excursion is increasing in the step.
//! Hence theta_ref[k] <= theta_ref[k] + D <= theta_cmd[k] <= c_f.
//! Ramps *inside* the velocity limit are not covered, and cannot be by any
//! filter that passes them bit-identically: on the ramp at speed v_c it learns
//! two samples ahead that the ramp stops, and overshoots by about
//! v_c^2 / (2 |amin|) - 2 T v_c. The moving-target bound keeps every other
//! state within the same distance: measured on random feasible ramps from
//! rest, the overshoot never exceeded D(T v_c) ~ v_c^2 / (2 |amin|), the
//! ramp's own braking distance (0.137 rad at 7.5 rad/s, 200 rad/s^2).
//!
//! *Rounding.* A braking path of n steps rounds the position n times; the
//! safety test allows kSafeUlps (n+1) ulps of |theta_ref[k-1]| + |y| and u*
//! keeps kMarginUlps (n+1) of them in hand, so riding the braking path does
//! not step over the target by rounding and the last samples are the QP's
//! exact e = 0 answer: a step lands on the command bit for bit.
//!
//! Design history, measurements and where this mode does worse than the
//! paper's: docs/no_overshoot.md.
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "arms/detail/exact_compare.hpp"
#include "arms/detail/integer_round.hpp"
#include "arms/trajectory/braking.hpp"
#include "arms/trajectory/joint_limits.hpp"

namespace arms {

//! Which target model the lookahead used for one sample.
enum class TargetKind : std::uint8_t {
  kNone = 0,  ///< not applied (QP unmodified, non-finite command, or paper mode)
  kStop,      ///< stop target: the newest command at rest (holds, steps, steep ramps)
  kTrack,     ///< moving target: where the newest command could stop, moving on at its smoothed increment
};

//! The name of `kind`: "none", "stop" or "track".
[[nodiscard]] constexpr const char* to_string(TargetKind kind) noexcept {
  switch (kind) {
    case TargetKind::kNone: return "none";
    case TargetKind::kStop: return "stop";
    case TargetKind::kTrack: return "track";
  }
  return "unknown";
}

//! What the target lookahead did with one sample.
template <typename Scalar>
struct TargetLookaheadResult {
  Scalar phi_ref = Scalar(0);  ///< the candidate handed to step 2, rad
  TargetKind kind = TargetKind::kNone;
  bool limited = false;  ///< phi_ref differs from step 1's candidate
};

//! Weight of the newest increment in the smoothed command increment s (per
//! sample): 1/16 averages sample-rate noise down about 5x at a lag of 16
//! samples (measurements: docs/no_overshoot.md).
inline constexpr double kIncrementSmoothing = 1.0 / 16.0;

//! Each increment enters the smoothing clamped to kIncrementClamp times
//! [T vmin, T vmax]: a step then shifts s by at most kIncrementSmoothing *
//! kIncrementClamp = 1/2 of T vmax (decaying in 16 samples), while noise of up
//! to +-4 T vmax per sample still averages out unbiased.
inline constexpr double kIncrementClamp = 8.0;

//! Tolerance of the safety test, in ulps of |theta_ref[k-1]| + |y| per braking
//! sample (more than braking.hpp's kMarginUlps).
inline constexpr double kSafeUlps = 8.0;

//! The target lookahead (see the file comment). Holds the command window
//! theta_cmd[k-2..k] and the smoothed command increment; the references are
//! passed in by the owner, as for the angle-limit filter.
template <typename Scalar = double>
class TargetLookahead {
 public:
  TargetLookahead() = default;

  //! @param limits validated joint limits (velocity and acceleration are used)
  //! @param period T, s (validated)
  //! @param angle the initial angle at rest, rad (finite)
  TargetLookahead(const JointLimits<Scalar>& limits, Scalar period, Scalar angle = Scalar(0)) noexcept
      : step_min_(period * limits.velocity_min),
        step_max_(period * limits.velocity_max),
        curvature_min_(period * period * limits.acceleration_min),
        curvature_max_(period * period * limits.acceleration_max),
        angle_min_(limits.angle_min),
        angle_max_(limits.angle_max),
        up_(BrakeRate<Scalar>::of(-curvature_min_)),
        down_(BrakeRate<Scalar>::of(curvature_max_)) {
    reset(angle);
  }

  //! The command window at rest at `angle` (rad, finite), no command motion.
  void reset(Scalar angle) noexcept {
    command_ = {angle, angle, angle};
    increment_ = Scalar(0);
  }

  //! Shifts theta_cmd[k] into the window and updates the smoothed increment.
  //! Call once per sample, before limit(). Non-finite increments are skipped.
  void observe(Scalar command) noexcept {
    command_ = {command_[1], command_[2], command};
    const Scalar delta = command_[2] - command_[1];
    if (std::isfinite(delta)) {
      const Scalar bound = static_cast<Scalar>(kIncrementClamp);
      const Scalar clamped = std::min(std::max(delta, bound * step_min_), bound * step_max_);
      increment_ += static_cast<Scalar>(kIncrementSmoothing) * (clamped - increment_);
    }
  }

  //! Bounds step 1's candidate (call only when the QP reported kModified).
  //! @param phi_ref step 1's phi_ref[k], rad (satisfies the QP's rows h = 0)
  //! @param ref1 theta_ref[k-1], rad
  //! @param ref2 theta_ref[k-2], rad
  [[nodiscard]] TargetLookaheadResult<Scalar> limit(Scalar phi_ref, Scalar ref1, Scalar ref2) const noexcept {
    TargetLookaheadResult<Scalar> out;
    out.phi_ref = phi_ref;
    const Scalar p = ref1 - ref2;
    // I(p), formed exactly as in the QP's forward pass (qp/rate_qp.hpp).
    const Scalar lo = std::max(step_min_, p + curvature_min_);
    const Scalar hi = std::min(step_max_, p + curvature_max_);
    if (!(lo <= hi) || !std::isfinite(command_[2])) return out;  // not reachable after kModified
    // The target, at most at the angle limits (the file comment).
    const Scalar y = std::min(std::max(command_[2], angle_min_), angle_max_);

    const Scalar scale = std::fabs(ref1) + std::fabs(y);
    const bool upward = y >= ref1;
    const Scalar delta = command_[2] - command_[1];
    const Scalar delta_prev = command_[1] - command_[0];
    const bool moving_feasibly =
        feasible_motion(delta) && feasible_motion(delta_prev) && ((delta > Scalar(0)) == (delta_prev > Scalar(0)));
    const bool stop_target =
        arms::detail::exactly_equal(delta, Scalar(0)) ||
        (!moving_feasibly && (upward ? is_safe(ref1, p, y, up_, scale) : is_safe(-ref1, -p, -y, down_, scale)));
    out.kind = stop_target ? TargetKind::kStop : TargetKind::kTrack;

    const Scalar s = stop_target ? Scalar(0) : std::min(std::max(increment_, step_min_), step_max_);
    const Scalar u_qp = phi_ref - ref1;
    Scalar u;
    if (upward) {  // bound from above by where the command could stop
      const Scalar target = y + braking_distance(std::max(s, Scalar(0)), up_);
      const Scalar bound = largest_safe_step(target - ref1, up_, scale);
      u = stop_target ? bound : std::min(u_qp, bound);
    } else {  // mirror image: bound from below
      const Scalar target = y - braking_distance(std::max(-s, Scalar(0)), down_);
      const Scalar bound = -largest_safe_step(ref1 - target, down_, scale);
      u = stop_target ? bound : std::max(u_qp, bound);
    }
    u = std::min(std::max(u, lo), hi);
    if (arms::detail::exactly_equal(u, u_qp)) return out;  // step 1's candidate stands, bit for bit
    out.phi_ref = ref1 + u;
    out.limited = !arms::detail::exactly_equal(out.phi_ref, phi_ref);
    return out;
  }

  //! Re-bases the command window by -offset, rad (each rounded to nearest); the smoothed
  //! increment is a difference and stays. For JointTrajectoryModifier::shift().
  void shift(Scalar offset) noexcept {
    command_ = {command_[0] - offset, command_[1] - offset, command_[2] - offset};
  }

  //! The smoothed command increment s, rad per sample (before clamping to [T vmin, T vmax]).
  [[nodiscard]] Scalar increment() const noexcept { return increment_; }

 private:
  [[nodiscard]] bool feasible_motion(Scalar delta) const noexcept {
    return !arms::detail::exactly_equal(delta, Scalar(0)) && delta >= step_min_ && delta <= step_max_;
  }

  //! Upward form: does the braking path from (ref1, step p) stay at or below
  //! y? `brake` = A > 0 (per-sample velocity change when braking).
  [[nodiscard]] static bool is_safe(Scalar ref1, Scalar p, Scalar y, const BrakeRate<Scalar>& brake, Scalar scale) noexcept {
    if (!(p > Scalar(0))) return ref1 <= y;
    const Scalar n = arms::detail::floor_value(p * brake.inverse);
    const Scalar distance = n * (p - brake.step * (n + Scalar(1)) / Scalar(2));
    const Scalar tol =
        static_cast<Scalar>(kSafeUlps) * std::numeric_limits<Scalar>::epsilon() * scale * (n + Scalar(1));
    return ref1 + distance <= y + tol;
  }

  std::array<Scalar, 3> command_{};    // theta_cmd[k-2], theta_cmd[k-1], theta_cmd[k] after observe()
  Scalar increment_ = Scalar(0);       // smoothed theta_cmd[k] - theta_cmd[k-1], in kIncrementClamp [T vmin, T vmax]
  Scalar step_min_ = Scalar(-1);       // T vmin
  Scalar step_max_ = Scalar(1);        // T vmax
  Scalar curvature_min_ = Scalar(-1);  // T^2 amin
  Scalar curvature_max_ = Scalar(1);   // T^2 amax
  Scalar angle_min_ = -std::numeric_limits<Scalar>::infinity();  // theta_min (targets are clamped into the limits)
  Scalar angle_max_ = std::numeric_limits<Scalar>::infinity();   // theta_max
  BrakeRate<Scalar> up_{};                                        // A = T^2 |amin|: braking an upward motion
  BrakeRate<Scalar> down_{};                                      // B = T^2 amax: braking a downward motion
};

using TargetLookaheadd = TargetLookahead<double>;
using TargetLookaheadf = TargetLookahead<float>;

}  // namespace arms
