// SPDX-License-Identifier: MIT
//! @file
//! std::floor and std::ceil by one round trip through an integer register, for the per-sample
//! code: on plain x86-64 (no SSE4.1 `roundsd`) GCC expands std::floor on double into about 20
//! instructions and calls the library for float; this form is about 8 in both. Ground floor:
//! includes only the standard library.
//!
//! *Exact.* For |x| < 2^(digits-1) (2^52 for double, 2^23 for float) the truncation toward zero
//! t = trunc(x) fits the integer type (int64, int32), and t converts back exactly (an integer
//! below 2^digits is representable); floor(x) is t, or t - 1 when t > x (x negative and not an
//! integer), ceil(x) is t, or t + 1 when t < x, and t -+ 1 is again an exact integer. Every other x
//! (|x| >= 2^(digits-1), which is already an integer, infinities, NaN) goes to std::floor /
//! std::ceil. So the value is std::floor's / std::ceil's for every x; only the sign of a zero result
//! may differ (floor(-0) and ceil(x) for x in (-1, 0] are -0 there, +0 here). The callers round
//! quantities that are >= +0 (a braking count, a stop horizon), where even that cannot happen:
//! their results are std::floor's and std::ceil's bit for bit (tests/trajectory/test_braking.cpp
//! checks both functions against std::floor / std::ceil).
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace arms::detail {

//! 2^(digits-1): below it in magnitude, the integer round trip is exact.
template <typename Scalar>
inline constexpr Scalar kIntegerRoundLimit = Scalar(std::int64_t{1} << (std::numeric_limits<Scalar>::digits - 1));

//! The signed integer type that holds every integer of magnitude below kIntegerRoundLimit<Scalar>.
template <typename Scalar>
using IntegerRoundType = std::conditional_t<(std::numeric_limits<Scalar>::digits <= 31), std::int32_t, std::int64_t>;

//! std::floor(x), up to the sign of a zero result (file comment). No loop, no library call for
//! |x| < 2^(digits-1).
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline Scalar floor_value(Scalar x) noexcept {
  static_assert(std::numeric_limits<Scalar>::digits <= 53, "float or double");
  if (!(std::fabs(x) < kIntegerRoundLimit<Scalar>)) return std::floor(x);
  const auto t = static_cast<Scalar>(static_cast<IntegerRoundType<Scalar>>(x));
  return t > x ? t - Scalar(1) : t;
}

//! std::ceil(x), up to the sign of a zero result (file comment). No loop, no library call for
//! |x| < 2^(digits-1).
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline Scalar ceil_value(Scalar x) noexcept {
  static_assert(std::numeric_limits<Scalar>::digits <= 53, "float or double");
  if (!(std::fabs(x) < kIntegerRoundLimit<Scalar>)) return std::ceil(x);
  const auto t = static_cast<Scalar>(static_cast<IntegerRoundType<Scalar>>(x));
  return t < x ? t + Scalar(1) : t;
}

}  // namespace arms::detail
