// SPDX-License-Identifier: MIT
//! @file
//! Step 2 of the trajectory modification: the angle-limit lookahead filter
//! (paper eq. (3)).
//!
//! ## Why (I1) holds: a proof sketch
//! Write nu_k = (theta_ref[k] - theta_ref[k-1]) / T and call a state
//! (theta, nu) *safe* when theta is inside [theta_min, theta_max] and the
//! braking path from it, nu_{j+1} = max(0, nu_j - T |amin|) for nu > 0 (mirror
//! for nu < 0), stops inside the limits. Its stop angle is
//! S(theta, nu) = theta + T sum_{i>=1} max(0, nu - i T |amin|).
//!
//! *Accepted samples are safe.* For v = (phi - theta_ref[k-1]) / T > 0 the
//! prediction is phi_hat = phi + T [ v + sum_{i=1}^{L-1} (v + T amax - (i-1) T |amin|) ]
//! (the spec's closed form, regrouped). Every term of that sum is > 0 because
//! L is the *first* l with v + T amax - (l-1) T |amin| <= 0. Term i of the
//! braking path, v - i T |amin|, is smaller than term i of the prediction (by
//! T (amax + |amin|) > 0), and the braking path's positive terms have
//! i < v / (T |amin|) <= L - 1. So S(phi, v) <= phi_hat - T v < phi_hat <= theta_max,
//! and phi <= phi_hat. The lower limit holds since phi > theta_ref[k-1].
//! v < 0 is the mirror image; v = 0 is trivially safe.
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
//! *Rounding.* The margin T v that the prediction keeps over the braking path
//! is far larger than the rounding of one accepted sample. The braking path
//! itself is rounded so that it is never weaker than the exact one
//! (brake_step), because a rounding bias there would add up over the L
//! samples of a stop. The tests state the tolerances they check.
//!
//! ## Bounded work per call
//! No loop. predict_stop: 2 divisions, 1 ceil and at most 3 evaluations of the
//! stop condition (the closed form and its +-1 check). An accepted sample adds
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
        brake_up_(BrakeRate<Scalar>::of(-(period * period * limits.acceleration_min))),
        brake_down_(BrakeRate<Scalar>::of(period * period * limits.acceleration_max)) {}

  //! Filters the step-1 reference.
  //! @param phi_ref phi_ref[k], rad
  //! @param ref1 theta_ref[k-1], rad
  //! @param ref2 theta_ref[k-2], rad
  [[nodiscard]] AngleFilterResult<Scalar> filter(Scalar phi_ref, Scalar ref1, Scalar ref2) const noexcept {
    AngleFilterResult<Scalar> out;
    const Scalar v = (phi_ref - ref1) / period_;
    out.prediction = predict_stop(phi_ref, v, period_, acceleration_min_, acceleration_max_);
    // Outside the limits only motion back is accepted (see the file comment).
    const Scalar lo = std::min(angle_min_, ref1);
    const Scalar hi = std::max(angle_max_, ref1);
    if (out.prediction.stop_angle >= lo && out.prediction.stop_angle <= hi) {
      out.theta_ref = phi_ref;
    } else {
      out.braking = true;
      const Scalar braked = brake_step(ref1, ref2, period_, acceleration_min_, acceleration_max_);
      out.theta_ref = braked;
      const Scalar u = phi_ref - ref1;
      using std::fabs;
      if (u > Scalar(0) && out.prediction.stop_angle > hi) {  // towards the upper bound
        const Scalar safe = ref1 + std::min(u, largest_safe_step(hi - ref1, brake_up_, fabs(ref1) + fabs(hi)));
        if (safe > braked && braked >= ref1) out.theta_ref = safe;
      } else if (u < Scalar(0) && out.prediction.stop_angle < lo) {  // mirror image
        const Scalar safe = ref1 - std::min(-u, largest_safe_step(ref1 - lo, brake_down_, fabs(ref1) + fabs(lo)));
        if (safe < braked && braked <= ref1) out.theta_ref = safe;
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
  BrakeRate<Scalar> brake_up_{};    // A = T^2 |amin|: braking an upward motion
  BrakeRate<Scalar> brake_down_{};  // B = T^2 amax: braking a downward motion
};

}  // namespace arms
