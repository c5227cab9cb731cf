// SPDX-License-Identifier: MIT
//! @file
//! register_barrier(x): tells the compiler that x may have changed, so that a load of x is not
//! merged with a load of its neighbour in memory. On x86-64 it is an empty asm statement on a value
//! already in an SSE register: no instruction. Ground floor: includes only arms/config.hpp.
//!
//! Why: the step-1 command window shifts by one sample every call (command[0] = command[1],
//! command[1] = command[2], command[2] = new). Inlined into the composed step, GCC 12's SLP
//! vectoriser merged the two loads into one 16-byte (double) or 8-byte (float) load of
//! command[1..2] (seen at -O3, the benchmarks' build). That load spans the two stores of the
//! previous call, which the CPU cannot forward to one load, so it waits for them to reach the
//! cache: a wait on every sample, fast path included (README, Speed, says what keeping the loads
//! apart saves).
//!
//! Only where that was measured, GCC on x86-64 with SSE arithmetic (Clang accepts the same asm):
//! the "x" constraint names an SSE register, where the value already is. Elsewhere (other
//! architectures, x87 arithmetic, MSVC) it does nothing.
#pragma once

#include "arms/config.hpp"

#include <type_traits>

namespace arms::detail {

//! See the file comment. `Scalar` is float or double.
template <typename Scalar>
[[gnu::always_inline]] inline void register_barrier(Scalar& x) noexcept {
  static_assert(std::is_same_v<Scalar, float> || std::is_same_v<Scalar, double>, "float or double");
#if defined(__GNUC__) && defined(__x86_64__) && defined(__SSE2_MATH__)
  __asm__("" : "+x"(x));
#else
  (void)x;
#endif
}

}  // namespace arms::detail
