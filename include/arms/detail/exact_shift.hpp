// SPDX-License-Identifier: MIT
//! @file
//! Re-basing an angle by an offset, and knowing that it was exact: what the
//! moving frame of an unlimited joint (the wheel) is built on
//! (JointTrajectoryModifier::shift(), Psmc::shift(), RobotServo::shift()).
//!
//! ## When x - s is exact (round to nearest, no overflow; p = the significand bits, 24 or 53)
//! * Sterbenz: s/2 <= x <= 2 s (same signs) gives x - s exactly, for any s.
//! * Exponent argument: s = +-2^q a power of two and |x| > 2 |s|, same signs,
//!   |x| < 2^p |s|: ulp(x) = 2^(e - p + 1) <= 2^q, so s is an integer multiple
//!   of ulp(x), x - s is a multiple of ulp(x) between |s| and |x| in magnitude,
//!   hence representable.
//! Together: for s = +-2^q every x of the sign of s with |s|/2 <= |x| < 2^p |s|
//! is shifted exactly. That is the robot's choice (RobotParameters::wheel_frame):
//! it shifts by s = +-Q when the wheel's reference passes |Q|, so the last two
//! references (within T vmax <= Q/2 of each other) are >= Q/2: exact.
//!
//! ## The check (what shifted_exactly() evaluates)
//! Knuth's TwoSum: y = x - s, then err = (x - (y - b')) + (-s - b') with
//! b' = y - x is the exact rounding error x - s - y for round to nearest
//! without overflow. err == 0 if and only if y == x - s. A NaN or infinite
//! operand gives a NaN or infinite err, never 0: refused.
#pragma once

#include "arms/config.hpp"

#include "arms/detail/exact_compare.hpp"

namespace arms::detail {

//! out = x - offset; true if and only if that difference is exact (and finite).
//! O(1), noexcept; `out` is written either way.
template <typename Scalar>
[[nodiscard]] constexpr bool shifted_exactly(Scalar x, Scalar offset, Scalar& out) noexcept {
  const Scalar b = -offset;
  const Scalar y = x + b;
  const Scalar bv = y - x;
  const Scalar av = y - bv;
  const Scalar err = (x - av) + (b - bv);
  out = y;
  return exactly_equal(err, Scalar(0)) && exactly_equal(y - y, Scalar(0));  // y - y: NaN/inf fail
}

}  // namespace arms::detail
