// SPDX-License-Identifier: MIT
//! @file
//! Exact floating-point comparison where exactness is the point (a value passed through unchanged,
//! a clamp that did not act, a tie broken by the next key, a field at exactly zero), without
//! -Wfloat-equal: users build the headers with it. Ground floor: includes only the standard library.
#pragma once

#include "arms/config.hpp"

#include <functional>

namespace arms::detail {

//! a == b, exactly (IEEE: +0 == -0, NaN equals nothing). For values compared on purpose bit for bit
//! in meaning, never for results of arithmetic that merely should be close.
template <typename Scalar>
[[nodiscard]] constexpr bool exactly_equal(Scalar a, Scalar b) noexcept {
  return std::equal_to<Scalar>{}(a, b);
}

}  // namespace arms::detail
