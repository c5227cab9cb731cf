// SPDX-License-Identifier: MIT
//! @file
//! Braking, the piece steps 1 and 2 and the target lookahead share: one
//! braking step at the acceleration limit, the exact distance a discrete
//! braking path still covers, and the largest step whose braking path stays
//! at or before a given point.
//!
//! ## Notation (per-sample position units)
//! p = theta_ref[k-1] - theta_ref[k-2] is the last step. For an upward motion
//! (p > 0) the brake is A = T^2 |amin| > 0, the largest velocity change per
//! sample towards rest; a downward motion is the mirror image with
//! B = T^2 amax. The *braking path* from a state with step p > 0 takes the
//! steps p - A, p - 2A, ... while positive, then rests. It covers
//!
//!     D(p) = sum_{i>=1} max(0, p - i A) = n p - A n (n+1) / 2,   n = floor(p / A),
//!
//! (D(p) = 0 for p <= 0). A step u from theta_ref[k-1] followed by its braking
//! path reaches theta_ref[k-1] + u + D(u), the *excursion* of u.
//!
//! ## Guarantees, with proofs
//! *The braking step is that path's first step* (brake_step). a =
//! sat_[amin, amax](-p / T^2) is the acceleration that stops the joint in one
//! sample when it can, else the limit: the new step is p - A (p > A) or 0.
//! Hence after a braking step the braking path from the new state is the rest
//! of the old one: the stop point does not move.
//!
//! *The excursion is continuous and increasing in u >= 0.* On u in
//! [m A, (m+1) A] it is (m+1) u - A m (m+1) / 2, slope m + 1 > 0, and the
//! pieces meet at u = (m+1) A. So for a gap G = y - theta_ref[k-1] >= 0 the
//! largest step whose excursion is <= G is unique:
//!
//!     m = max { m >= 0 : A m (m+1) / 2 <= G },   u* = G / (m+1) + A m / 2,
//!
//! and every u in [0, u*] has excursion <= G (largest_safe_step). m comes from
//! a square root and is then checked at m and m + 1, so rounding in the root
//! cannot make it off by one (at the boundary both branches give the same u*).
//!
//! *Braking exactness: a reference that rides the braking path lands on y.*
//! If the joint takes u* and then brakes, it rests at theta_ref[k-1] + G = y
//! in exact arithmetic: there is no gap. In particular a joint at rest at a
//! distance G from a limit moves min(G, A, B, T vmax) (and more when G is
//! larger) towards it: only a distance below the rounding margin below can
//! remain.
//!
//! *Rounding.* A braking path of n steps rounds the position n times, each
//! by at most half an ulp of the positions met, which lie between
//! theta_ref[k-1] and y; an ulp of x is at most 2 eps |x|. The step actually
//! realised after u may be up to half an ulp longer than u, which lengthens
//! each of the n later steps' contribution by as much. largest_safe_step keeps
//! kMarginUlps (m+1) eps (|theta_ref[k-1]| + |y|) in hand (never below 0),
//! which covers those (m+1) half-ulps; brake_step never rounds a braking step
//! longer than the exact one (below). So a reference that takes at most u*
//! and then brakes does not pass y. One such step may stop short by about the
//! margin; a reference that takes the largest safe step again every sample
//! (at most one brake faster than its last step: step 2's second branch and
//! the stop target of the no-overshoot mode do) shrinks the gap until m = 0,
//! where the margin is 4 eps (|theta_ref[k-1]| + |y|) <= 8 eps S. With the
//! resolution floor of TrajectorySettings::validate (A >= kMinResolutionUlps
//! eps S, S >= |theta_ref|, |y|) that is at most A / 2: the reference rests
//! within T^2 |a| / 2 of y (tests/trajectory/test_braking.cpp measures at
//! most 0.27 A at the floor itself, a few ulps in ordinary configurations).
//!
//! *Bounded work.* No loop: brake_step is 1 division, 2 comparisons and at
//! most one nextafter; braking_distance 1 floor; largest_safe_step 1 square
//! root, 1 floor, 1 division and at most 2 checks of m (the root's +-1).
//!
//! *Overflow.* Every quantity here is bounded by the validated magnitudes:
//! with |theta_ref|, |y| <= R (the joint's range, JointLimits::range) the
//! gap is <= 2 R, q = G / A <= 2 R / A <= 1 / (8 eps) and m <= sqrt(2 q):
//! finite, and m (m+1) / 2 is exact in the scalar type.
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "arms/detail/integer_round.hpp"

namespace arms {

//! Margin kept by largest_safe_step, in ulps of |theta_ref[k-1]| + |y| per braking sample.
inline constexpr double kMarginUlps = 4.0;

//! One braking step: theta_ref[k] = 2 theta_ref[k-1] - theta_ref[k-2] + T^2 a,
//! a = sat_[amin, amax](-(theta_ref[k-1] - theta_ref[k-2]) / T^2) (paper eq. (3), second branch).
//! @note When the saturation is inactive the result is mathematically
//!       theta_ref[k-1]; it is returned exactly so that a braked joint is at
//!       rest to the bit, not within an ulp of rest.
//! @note Rounding never weakens the brake. theta_ref[k] is an angle, rounded
//!       to the angle's ulp, while the velocity change T^2 a may be only tens
//!       of those ulps (float, small accelerations): rounding to nearest would
//!       then shorten every braking step by the same fraction of an ulp, and
//!       that bias adds up over the L samples of a stop (1.8 mrad past the
//!       limit in float). So the result is computed as theta_ref[k-1] + s with
//!       s = p + T^2 a formed at the step's own scale, and moved by one ulp
//!       towards theta_ref[k-1] if rounding made the realised step longer
//!       than s. The brake is then at least as strong as a (stronger by under
//!       one ulp of the angle: (I3) to rounding), and the stop is never later
//!       than the exact braking path's.
template <typename Scalar>
[[nodiscard]] Scalar brake_step(Scalar ref1, Scalar ref2, Scalar period, Scalar acceleration_min,
                                Scalar acceleration_max) noexcept {
  const Scalar t2 = period * period;
  const Scalar p = ref1 - ref2;
  const Scalar wanted = -p / t2;
  if (wanted >= acceleration_min && wanted <= acceleration_max) return ref1;
  const Scalar a = std::min(std::max(wanted, acceleration_min), acceleration_max);
  const Scalar step = p + t2 * a;  // same sign as p: saturated means |p| > T^2 |a|
  Scalar theta = ref1 + step;
  const Scalar realised = theta - ref1;
  if (p > Scalar(0) ? realised > step : realised < step) theta = std::nextafter(theta, ref1);
  return theta;
}

//! A braking rate in per-sample units (A or B of the file comment) and its reciprocal.
template <typename Scalar>
struct BrakeRate {
  Scalar step = Scalar(1);     ///< per-sample velocity change, rad (> 0)
  Scalar inverse = Scalar(1);  ///< 1 / step

  [[nodiscard]] static BrakeRate of(Scalar step) noexcept { return {step, Scalar(1) / step}; }
};

//! D(p) = sum_{i>=1} max(0, p - i brake): how far a braking path from step
//! p still moves (0 for p <= 0). n = floor(p / brake) by the reciprocal: at an
//! integer p / brake the rounding may pick n - 1, whose term p - n brake is
//! 0, so D is the same.
template <typename Scalar>
[[nodiscard]] Scalar braking_distance(Scalar p, const BrakeRate<Scalar>& brake) noexcept {
  if (!(p > Scalar(0))) return Scalar(0);
  const Scalar n = arms::detail::floor_value(p * brake.inverse);
  return n * (p - brake.step * (n + Scalar(1)) / Scalar(2));
}

//! u* of the file comment less the rounding margin (never below 0): the
//! largest step d >= 0 whose excursion d + D(d) is at most `gap` (0 when
//! gap <= 0 or is NaN). `scale` = |theta_ref[k-1]| + |y|.
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline Scalar largest_safe_step(Scalar gap, const BrakeRate<Scalar>& brake, Scalar scale) noexcept {
  if (!(gap > Scalar(0))) return Scalar(0);
  const Scalar q = gap * brake.inverse;
  const Scalar unit_margin = static_cast<Scalar>(kMarginUlps) * std::numeric_limits<Scalar>::epsilon() * scale;
  // m = 0 exactly when q < 1 ((m + 1)(m + 2) / 2 = 1 > q): then u* = gap, without the root. The same
  // operations as below give the same bits (gap / 1 + brake.step * 0 / 2 is gap).
  if (q < Scalar(1)) return std::max(gap - unit_margin, Scalar(0));
  Scalar m = arms::detail::floor_value((std::sqrt(Scalar(8) * q + Scalar(1)) - Scalar(1)) / Scalar(2));
  m = std::max(m, Scalar(0));
  if (m * (m + Scalar(1)) / Scalar(2) > q) {
    m -= Scalar(1);
  } else if ((m + Scalar(1)) * (m + Scalar(2)) / Scalar(2) <= q) {
    m += Scalar(1);
  }
  const Scalar d = gap / (m + Scalar(1)) + brake.step * m / Scalar(2);
  const Scalar margin = unit_margin * (m + Scalar(1));
  return std::max(d - margin, Scalar(0));
}

}  // namespace arms
