// SPDX-License-Identifier: MIT
//! @file
//! register_barrier(x): tells the compiler that x may have changed, at no cost (an empty asm
//! statement; no instruction is emitted), so that a load of x is not merged with a load of its
//! neighbour in memory. Ground floor: includes only arms/config.hpp.
//!
//! Why: the step-1 command window shifts by one sample every call (command[0] = command[1],
//! command[1] = command[2], command[2] = new). GCC's SLP vectoriser (on from -O2) turns the two
//! loads into one 16-byte (double) or 8-byte (float) load of command[1..2]; that load spans the
//! two stores of the previous call, which the CPU cannot forward to one load, so it waits for
//! them to reach the cache: a wait on every sample, fast path included (README, Speed, says what
//! keeping the loads apart saves).
//!
//! Only where the measurement was made: GCC or Clang on x86 with SSE2 (the "x" constraint, an SSE
//! register, where the value already is). Elsewhere it does nothing.
#pragma once

#include "arms/config.hpp"

namespace arms::detail {

//! See the file comment. `Scalar` is float or double.
template <typename Scalar>
[[gnu::always_inline]] inline void register_barrier(Scalar& x) noexcept {
#if defined(__GNUC__) && defined(__SSE2__)
  __asm__("" : "+x"(x));
#else
  (void)x;
#endif
}

}  // namespace arms::detail
