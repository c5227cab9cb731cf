// SPDX-License-Identifier: MIT
//! @file
//! Joint ranges [lo, hi] in the IKs: inside-the-limits tests, clamping, and the two branch choices
//! every arm makes (the feasible branch nearest the current angles; else the clamped branch of
//! least cost).
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "arms/detail/exact_compare.hpp"

namespace arms::kinematics::detail {

template <typename Scalar>
[[nodiscard]] constexpr Scalar clamp(Scalar x, Scalar lo, Scalar hi) noexcept {
  return x < lo ? lo : (x > hi ? hi : x);
}

//! True when every angle of `q` is in [lo, hi] (component-wise).
template <typename Scalar, int N, std::size_t M>
[[nodiscard]] inline bool inside(const Eigen::Matrix<Scalar, N, 1>& q, const std::array<Scalar, M>& lo,
                                 const std::array<Scalar, M>& hi) noexcept {
  static_assert(static_cast<std::size_t>(N) == M, "one limit per joint");
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(q[i] >= lo[k] && q[i] <= hi[k])) return false;
  }
  return true;
}

//! `q` clamped into [lo, hi] component-wise.
template <typename Scalar, int N, std::size_t M>
[[nodiscard]] inline Eigen::Matrix<Scalar, N, 1> clamp_into(const Eigen::Matrix<Scalar, N, 1>& q,
                                                             const std::array<Scalar, M>& lo,
                                                             const std::array<Scalar, M>& hi) noexcept {
  static_assert(static_cast<std::size_t>(N) == M, "one limit per joint");
  Eigen::Matrix<Scalar, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out[i] = clamp(q[i], lo[k], hi[k]);
  }
  return out;
}

//! The branch an IK returns when some branch is inside the limits: the
//! preferred one if it is, else the one nearest `current` (squared joint
//! distance); -1 when none is. Sets bit b of `feasible` for every branch b
//! inside the limits.
template <typename Vector, typename Limits>
[[nodiscard]] inline int choose_branch(const Vector* candidate, int count, const Limits& lo, const Limits& hi,
                                       const Vector& current, std::uint8_t preferred,
                                       std::uint8_t& feasible) noexcept {
  int best = -1;
  auto best_cost = std::numeric_limits<typename Vector::Scalar>::infinity();
  for (int b = 0; b < count; ++b) {
    if (!inside(candidate[b], lo, hi)) continue;
    feasible = static_cast<std::uint8_t>(feasible | (1u << b));
    const auto cost = (candidate[b] - current).squaredNorm();
    if (b == preferred) {
      best = b;
      best_cost = -1;  // nothing beats the preferred branch; keep marking the others' bits
    } else if (cost < best_cost) {
      best = b;
      best_cost = cost;
    }
  }
  return best;
}

//! The joint-limit fallback the arms share when no branch is inside the limits: every candidate clamped
//! into [lo, hi], the one with the smallest cost(q) (a pair compared lexicographically: e.g. position
//! error, then heading error; the first key tied exactly, the second decides) kept in `q`, the first
//! such on a tie. A NaN cost never wins. Returns its index (-1 if every cost is NaN or infinite) and its cost.
template <typename Vector, typename Limits, typename Cost>
[[nodiscard]] inline int nearest_clamped(const Vector* candidate, int count, const Limits& lo, const Limits& hi,
                                         Cost cost, Vector& q,
                                         std::pair<typename Vector::Scalar, typename Vector::Scalar>& best) noexcept {
  using Scalar = typename Vector::Scalar;
  int index = -1;
  best = {std::numeric_limits<Scalar>::infinity(), std::numeric_limits<Scalar>::infinity()};
  for (int b = 0; b < count; ++b) {
    const Vector clamped = clamp_into(candidate[b], lo, hi);
    const std::pair<Scalar, Scalar> c = cost(clamped);
    if (c.first < best.first || (arms::detail::exactly_equal(c.first, best.first) && c.second < best.second)) {
      index = b;
      best = c;
      q = clamped;
    }
  }
  return index;
}

}  // namespace arms::kinematics::detail
