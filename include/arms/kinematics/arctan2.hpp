// SPDX-License-Identifier: MIT
//! @file
//! A fast atan2 for the closed-form IKs, accurate to about two ulp (worst
//! seen 2.2 ulp against a long double reference, float and double; the
//! tests assert < 3 ulp). glibc's atan2 costs about 17-20 ns a call on the
//! target machine and an IK evaluating all its branches needs five of them;
//! this one is one division and one short polynomial (about 6 ns double,
//! 4 ns float). A bit-mask (jump-free) octant selection was measured too: no
//! faster inside the IKs (the moves between integer and vector registers
//! cost what the mispredicted jumps do), so the plain form is kept.
//!
//! Method (the textbook reduction; the coefficients are this project's own
//! fit, see below): with a = |x|, b = |y|, lo = min(a, b), hi = max(a, b),
//! t = lo / hi is in [0, 1]. For t > tan(pi/8) the identity
//! atan(t) = pi/4 + atan((t - 1)/(t + 1)) maps it onto [-tan(pi/8), 0], and
//! (t - 1)/(t + 1) = (lo - hi)/(lo + hi), so one division serves both cases.
//! On |u| <= tan(pi/8) (u^2 <= 3 - 2 sqrt 2): atan(u) = u + u s P(s), s = u^2,
//! with P the degree-10 (double) or degree-4 (float) polynomial interpolating
//! (atan(sqrt s)/sqrt s - 1)/s at Chebyshev nodes of [0, 3 - 2 sqrt 2]
//! (computed with mpmath at 50 digits): its relative error, 5e-18 (double)
//! and 2.5e-9 (float), is far below half an ulp. Then atan2 follows from
//! the octant: hi = b swaps to pi/2 - angle, x < 0 (or -0) to pi - angle,
//! the sign from y; pi/4, pi/2 and pi are added as a rounded value plus the
//! rounding remainder so that the sum loses no more than the final rounding.
//! Zeros, infinities, NaN and magnitudes outside [2^-960, 2^960] (float:
//! [2^-100, 2^100]; where lo + hi could overflow or the division lose
//! subnormal bits) go to std::atan2, so the signed-zero conventions are
//! std::atan2's.
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <type_traits>

namespace arms::kinematics::detail {

//! atan2(y, x) in [-pi, pi], rad, for float and double (other types: std::atan2).
//! @note Agrees with std::atan2 to about two ulp (tests/kinematics/test_arctan2.cpp).
template <typename Scalar>
[[nodiscard]] inline Scalar arctan2(Scalar y, Scalar x) noexcept {
  if constexpr (!std::is_same_v<Scalar, float> && !std::is_same_v<Scalar, double>) {
    return std::atan2(y, x);
  } else {
    const Scalar ax = std::fabs(x), ay = std::fabs(y);
    const bool swap = ay > ax;
    const Scalar hi = swap ? ay : ax;
    const Scalar lo = swap ? ax : ay;
    constexpr Scalar kTiny = std::is_same_v<Scalar, float> ? Scalar(0x1p-100f) : Scalar(0x1p-960);
    constexpr Scalar kHuge = std::is_same_v<Scalar, float> ? Scalar(0x1p100f) : Scalar(0x1p960);
    if (!(hi > kTiny && hi < kHuge)) return std::atan2(y, x);  // zeros, inf, NaN, extreme magnitudes
    constexpr Scalar kTanPi8 = Scalar(0.41421356237309503);
    const bool mid = lo > kTanPi8 * hi;
    const Scalar u = (mid ? lo - hi : lo) / (mid ? lo + hi : hi);
    const Scalar s = u * u;
    Scalar p;
    if constexpr (std::is_same_v<Scalar, float>) {
      p = -0.0645192787f;
      p = p * s + 0.107437313f;
      p = p * s - 0.142639562f;
      p = p * s + 0.199995399f;
      p = p * s - 0.333333313f;
    } else {
      // Estrin's scheme in s^2, s^4: a shorter dependency chain than Horner's for 11 terms.
      const Scalar s2 = s * s, s4 = s2 * s2;
      const Scalar c01 = -0.3333333333333333 + 0.1999999999999552 * s;
      const Scalar c23 = -0.14285714284666542 + 0.11111111015256361 * s;
      const Scalar c45 = -0.09090904578123903 + 0.07692183190826087 * s;
      const Scalar c67 = -0.06664511447381948 + 0.0585814891280221 * s;
      const Scalar c89 = -0.0508544973794026 + 0.03923165829558719 * s;
      const Scalar c10 = -0.01917688711906226;
      const Scalar c03 = c01 + c23 * s2;
      const Scalar c47 = c45 + c67 * s2;
      const Scalar c8a = c89 + c10 * s2;
      p = c03 + (c47 + c8a * s4) * s4;
    }
    // pi/4, pi/2, pi as rounded value + remainder.
    constexpr Scalar kPio4Hi = std::is_same_v<Scalar, float> ? Scalar(0.785398185f) : Scalar(0.7853981633974483);
    constexpr Scalar kPio4Lo = std::is_same_v<Scalar, float> ? Scalar(-2.18556941e-08f) : Scalar(3.061616997868383e-17);
    constexpr Scalar kPio2Hi = std::is_same_v<Scalar, float> ? Scalar(1.57079637f) : Scalar(1.5707963267948966);
    constexpr Scalar kPio2Lo = std::is_same_v<Scalar, float> ? Scalar(-4.37113883e-08f) : Scalar(6.123233995736766e-17);
    constexpr Scalar kPiHi = std::is_same_v<Scalar, float> ? Scalar(3.14159274f) : Scalar(3.141592653589793);
    constexpr Scalar kPiLo = std::is_same_v<Scalar, float> ? Scalar(-8.74227766e-08f) : Scalar(1.2246467991473532e-16);
    const Scalar poly = u + u * s * p;  // atan(u)
    Scalar angle = mid ? kPio4Hi + (poly + kPio4Lo) : poly;     // atan(lo / hi), in [0, pi/4]
    if (swap) angle = (kPio2Hi - angle) + kPio2Lo;              // atan(b / a), in [0, pi/2]
    if (std::signbit(x)) angle = (kPiHi - angle) + kPiLo;       // the left half plane, in [pi/2, pi]
    return std::copysign(angle, y);
  }
}

}  // namespace arms::kinematics::detail
