// SPDX-License-Identifier: MIT
//! @file
//! Step 2 of the trajectory modification: the angle-limit lookahead filter
//! (paper eq. (3)).
//!
//! ## Why (I1) holds: a proof sketch
//! Work in per-sample units, as the filter does: the step u = phi_ref[k] -
//! theta_ref[k-1] (= T v for the velocity v of eq. (3)), A = T^2 |amin| and
//! B = T^2 amax. Call a state (theta, p), p the last step, *safe* when theta
//! is inside [theta_min, theta_max] and the braking path from it, the steps
//! p - A, p - 2A, ... while positive for p > 0 (mirror with B for p < 0),
//! stops inside the limits. Its stop angle is
//! S(theta, p) = theta + sum_{i>=1} max(0, p - i A).
//!
//! *The prediction in per-sample units.* Eq. (3)'s L and phi_hat, with v = u / T
//! and T > 0, are, exactly,
//!
//!     L = min { l >= 0 : u (u + T^2 a_up + (l-1) T^2 a_dn) <= 0 },
//!     phi_hat = phi + L u + (L-1) T^2 a_up + T^2 a_dn (L-1)(L-2)/2
//!
//! (the condition is the velocity condition times T, the closed form eq. (3)'s
//! with T v = u): predict_stop_step. The filter evaluates this form, which
//! needs no division by T; predict_stop keeps the velocity form of the paper.
//!
//! *Accepted samples are safe.* For u > 0 the prediction is
//! phi_hat = phi + u + sum_{i=1}^{L-1} (u + B - (i-1) A) (the closed form,
//! regrouped). Every term of that sum is > 0 because L is the *first* l with
//! u + B - (l-1) A <= 0. Term i of the braking path from (phi, u), u - i A, is
//! smaller than term i of the prediction (by A + B > 0), and the braking path's
//! positive terms have i < u / A <= L - 1. So
//! S(phi, u) <= phi_hat - u < phi_hat <= theta_max, and phi <= phi_hat. The
//! lower limit holds since phi > theta_ref[k-1]. u < 0 is the mirror image;
//! u = 0 is trivially safe.
//!
//! *The second branch keeps safety.* The paper's braking branch applies
//! a = sat(-nu_{k-1} / T) at the acceleration limits, i.e. exactly the first
//! step of the braking path from the previous (safe) state; the braking path
//! from the new state is the rest of the same path, so it stops at the same
//! angle (trajectory/braking.hpp). Braking alone leaves a joint that rests
//! near a limit short of it for good: eq. (3) adds an accelerating sample to
//! the prediction, so from rest within about 4 T^2 amax of the limit every
//! candidate towards it fails the test. So this branch takes, of the steps
//! between the braking step and the candidate, the one closest to the
//! candidate whose exact braking path still stops inside the limits: the
//! candidate's step clamped to largest_safe_step(limit - theta_ref[k-1])
//! (braking.hpp), and the braking step when that is not further (or when the
//! braking step itself moves away from the candidate: a candidate that turns
//! back is only feasible from a state that the brake stops). It is safe
//! by construction (the excursion is increasing in the step), it lies between
//! two steps that satisfy the QP's rows h = 0 (the braking step and the
//! candidate's), and a joint driven against a limit lands on it to the
//! rounding margin of braking.hpp (within T^2 amax), instead of resting a
//! fixed gap short. When braking is the only safe step it is the paper's
//! branch, bit for bit.
//!
//! From a safe start (at rest inside the limits) every state is safe, hence
//! (I1). (I2) and (I3): accepted samples satisfy the QP's rows h = 0; a
//! braking step moves the velocity towards zero by at most the acceleration
//! limit, so its velocity lies between 0 and the previous one; a clamped
//! candidate lies between the two.
//!
//! *Rounding.* The margin u that the prediction keeps over the braking path
//! is far larger than the rounding of one accepted sample: phi_hat is formed
//! from u itself (one rounding, the difference), the constants T^2 a (one
//! rounding each) and exact small integers, to a few ulps of its terms. The braking path
//! itself is rounded so that it is never weaker than the exact one
//! (brake_step), because a rounding bias there would add up over the L
//! samples of a stop. The tests state the tolerances they check.
//!
//! ## Bounded work per call
//! No loop. predict_stop_step: no division (the reciprocal of T^2 |a_dn| is
//! formed at construction), 1 ceil and at most 3 evaluations of the stop
//! condition (the closed form and its +-1 check). An accepted sample adds
//! 2 comparisons; a braking one adds brake_step (1 division, at most one
//! nextafter) and at most one largest_safe_step (1 square root, 1 floor, 1
//! division, 2 checks of m), braking.hpp. Counted per composed step by
//! benchmarks/bench_instructions.cpp.
//!
//! ## States outside the limits (not covered by the spec)
//! A reference that starts outside [theta_min, theta_max] (a joint resting
//! beyond a software limit) may only move back: the test uses the bounds
//! [min(theta_min, theta_ref[k-1]), max(theta_max, theta_ref[k-1])], so a
//! candidate is accepted only when its predicted stop is no further out than
//! where the reference already is. Inside the limits the bounds are the spec's
//! own. Once inside, (I1) holds from then on.
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <cmath>

#include "arms/detail/exact_compare.hpp"
#include "arms/detail/integer_round.hpp"
#include "arms/trajectory/braking.hpp"
#include "arms/trajectory/joint_limits.hpp"

namespace arms {

//! Result of the lookahead prediction of eq. (3).
template <typename Scalar>
struct StopPrediction {
  Scalar horizon = Scalar(0);     ///< L, samples until the velocity changes sign (0 when v = 0, else >= 2)
  Scalar stop_angle = Scalar(0);  ///< phi_hat_{k+L}, rad
};

//! L and the predicted stop angle phi_hat of eq. (3), in O(1).
//! @param phi   phi_ref[k], rad
//! @param v     (phi_ref[k] - theta_ref[k-1]) / T, rad/s
//! @param period T, s
//! @note L = min { l >= 0 : v (v + T a_up + (l-1) T a_dn) <= 0 } is computed
//!       from its closed form 1 + ceil((v + T a_up) / (-T a_dn)) and then
//!       checked at the result and at one less, so rounding in the division
//!       cannot make it off by one.
template <typename Scalar>
[[nodiscard]] StopPrediction<Scalar> predict_stop(Scalar phi, Scalar v, Scalar period, Scalar acceleration_min,
                                                  Scalar acceleration_max) noexcept {
  StopPrediction<Scalar> out;
  if (arms::detail::exactly_equal(v, Scalar(0))) {
    out.stop_angle = phi;
    return out;
  }
  const Scalar a_up = v > Scalar(0) ? acceleration_max : acceleration_min;
  const Scalar a_dn = v > Scalar(0) ? acceleration_min : acceleration_max;
  const Scalar t = period;
  // v (v + T a_up + (l-1) T a_dn) <= 0, evaluated by sign: the product can
  // underflow to +0 for subnormal v and pass wrongly.
  const auto stops_by = [&](Scalar l) noexcept {
    const Scalar w = v + t * a_up + (l - Scalar(1)) * t * a_dn;
    return v > Scalar(0) ? w <= Scalar(0) : w >= Scalar(0);
  };
  Scalar l = Scalar(1) + std::ceil((v + t * a_up) / (-t * a_dn));
  l = std::max(l, Scalar(2));  // l = 0 and l = 1 never satisfy the condition for v != 0
  if (!stops_by(l)) {
    l += Scalar(1);
  } else if (l > Scalar(2) && stops_by(l - Scalar(1))) {
    l -= Scalar(1);
  }
  const Scalar t2 = t * t;
  out.horizon = l;
  out.stop_angle = phi + l * t * v + (l - Scalar(1)) * t2 * a_up + t2 * a_dn * (l - Scalar(1)) * (l - Scalar(2)) / Scalar(2);
  return out;
}

//! The per-sample constants of the stop prediction for one direction of
//! motion, in position units (the filter forms them once, at construction).
template <typename Scalar>
struct StopRates {
  Scalar up = Scalar(1);       ///< T^2 a_up, rad: the accelerating sample the prediction adds
  Scalar down = Scalar(-1);    ///< T^2 a_dn, rad: the braking per sample (sign opposite to up)
  Scalar inverse = Scalar(1);  ///< 1 / (-down), 1/rad

  //! The rates of an upward motion (a_up = amax, a_dn = amin) or, mirrored, a downward one.
  [[nodiscard]] static StopRates of(Scalar period, Scalar a_up, Scalar a_dn) noexcept {
    const Scalar t2 = period * period;
    return {t2 * a_up, t2 * a_dn, Scalar(1) / (-(t2 * a_dn))};
  }
};

//! predict_stop in per-sample units: the same L and phi_hat for the step
//! u = phi_ref[k] - theta_ref[k-1] (rad) instead of the velocity v = u / T,
//! with `rates` those of u's direction (StopRates::of, a_up and a_dn as for
//! the sign of u). Multiplying eq. (3)'s condition and closed form by T
//! (T > 0) gives, exactly,
//!
//!     L = min { l >= 0 : u (u + T^2 a_up + (l-1) T^2 a_dn) <= 0 },
//!     phi_hat = phi + L u + (L-1) T^2 a_up + T^2 a_dn (L-1)(L-2)/2,
//!
//! so no division by T is needed: L = 1 + ceil((u + T^2 a_up) / (-T^2 a_dn))
//! is formed with the reciprocal, then checked at the result and at one less:
//! the reciprocal and the product add about one ulp of relative error, so the
//! estimate is off by at most one while the ratio is below 2^(digits - 3);
//! the validated magnitudes keep it below 1 / (8 eps) (|u| <= 2 R, braking.hpp).
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline StopPrediction<Scalar> predict_stop_step(Scalar phi, Scalar u, const StopRates<Scalar>& rates) noexcept {
  StopPrediction<Scalar> out;
  if (arms::detail::exactly_equal(u, Scalar(0))) {
    out.stop_angle = phi;
    return out;
  }
  // u (u + T^2 a_up + (l-1) T^2 a_dn) <= 0, evaluated by sign (the product can underflow).
  const Scalar start = u + rates.up;
  const auto stops_by = [&](Scalar l) noexcept {
    const Scalar w = start + (l - Scalar(1)) * rates.down;
    return u > Scalar(0) ? w <= Scalar(0) : w >= Scalar(0);
  };
  Scalar l = Scalar(1) + arms::detail::ceil_value(start * rates.inverse);
  l = std::max(l, Scalar(2));  // l = 0 and l = 1 never satisfy the condition for u != 0
  if (!stops_by(l)) {
    l += Scalar(1);
  } else if (l > Scalar(2) && stops_by(l - Scalar(1))) {
    l -= Scalar(1);
  }
  out.horizon = l;
  out.stop_angle =
      phi + l * u + (l - Scalar(1)) * rates.up + rates.down * ((l - Scalar(1)) * (l - Scalar(2)) / Scalar(2));
  return out;
}

//! What the filter did with one sample.
template <typename Scalar>
struct AngleFilterResult {
  Scalar theta_ref = Scalar(0);       ///< final reference theta_ref[k], rad
  bool braking = false;               ///< the lookahead test failed and the braking branch ran
  StopPrediction<Scalar> prediction;  ///< L and phi_hat of the candidate phi_ref[k]
};

//! The angle-limit lookahead filter of eq. (3). Stateless: the references
//! theta_ref[k-1], theta_ref[k-2] are passed in by the owner (the joint's
//! trajectory modifier).
template <typename Scalar = double>
class AngleLimitFilter {
 public:
  AngleLimitFilter() = default;

  //! @param limits validated joint limits (angle, acceleration are used)
  //! @param period T, s
  AngleLimitFilter(const JointLimits<Scalar>& limits, Scalar period) noexcept
      : angle_min_(limits.angle_min),
        angle_max_(limits.angle_max),
        acceleration_min_(limits.acceleration_min),
        acceleration_max_(limits.acceleration_max),
        period_(period),
        rates_up_(StopRates<Scalar>::of(period, limits.acceleration_max, limits.acceleration_min)),
        rates_down_(StopRates<Scalar>::of(period, limits.acceleration_min, limits.acceleration_max)),
        brake_up_(BrakeRate<Scalar>::of(-(period * period * limits.acceleration_min))),
        brake_down_(BrakeRate<Scalar>::of(period * period * limits.acceleration_max)) {}

  //! Filters the step-1 reference.
  //! @param phi_ref phi_ref[k], rad
  //! @param ref1 theta_ref[k-1], rad
  //! @param ref2 theta_ref[k-2], rad
  //! Always inlined (its one caller is the composed step): as a call it spilled the caller's
  //! state around it.
  [[nodiscard, gnu::always_inline]] AngleFilterResult<Scalar> filter(Scalar phi_ref, Scalar ref1,
                                                                     Scalar ref2) const noexcept {
    AngleFilterResult<Scalar> out;
    const Scalar u = phi_ref - ref1;
    out.prediction = predict_stop_step(phi_ref, u, u > Scalar(0) ? rates_up_ : rates_down_);
    // Outside the limits only motion back is accepted (see the file comment).
    const Scalar lo = std::min(angle_min_, ref1);
    const Scalar hi = std::max(angle_max_, ref1);
    if (out.prediction.stop_angle >= lo && out.prediction.stop_angle <= hi) {
      out.theta_ref = phi_ref;
    } else {
      out.braking = true;
      const Scalar braked = brake_step(ref1, ref2, period_, acceleration_min_, acceleration_max_);
      out.theta_ref = braked;
      using std::fabs;
      // Towards the upper bound, or the mirror image towards the lower one:
      // one largest_safe_step for either direction (one copy of it inlined).
      const bool up = u > Scalar(0);
      if (up ? out.prediction.stop_angle > hi : (u < Scalar(0) && out.prediction.stop_angle < lo)) {
        const Scalar limit = up ? hi : lo;
        const Scalar gap = up ? hi - ref1 : ref1 - lo;
        const Scalar step = std::min(up ? u : -u, largest_safe_step(gap, up ? brake_up_ : brake_down_, fabs(ref1) + fabs(limit)));
        const Scalar safe = up ? ref1 + step : ref1 - step;
        if (up ? (safe > braked && braked >= ref1) : (safe < braked && braked <= ref1)) out.theta_ref = safe;
      }
    }
    return out;
  }

 private:
  Scalar angle_min_ = Scalar(0);
  Scalar angle_max_ = Scalar(0);
  Scalar acceleration_min_ = Scalar(-1);
  Scalar acceleration_max_ = Scalar(1);
  Scalar period_ = Scalar(1);
  // The stop-prediction rates of an upward step (a_up = amax, a_dn = amin) and a downward one.
  StopRates<Scalar> rates_up_{};
  StopRates<Scalar> rates_down_{Scalar(-1), Scalar(1), Scalar(-1)};
  BrakeRate<Scalar> brake_up_{};    // A = T^2 |amin|: braking an upward motion
  BrakeRate<Scalar> brake_down_{};  // B = T^2 amax: braking a downward motion
};

}  // namespace arms
