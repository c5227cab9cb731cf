// SPDX-License-Identifier: MIT
//! @file
//! The velocity/acceleration QP of step 1 (paper eq. (2)), solved exactly in
//! closed form by dynamic programming.
//!
//! ## The problem (N = 3)
//! Variables e_h, h = 0..N-1, phi_h = c_h + e_h, phi_{-1} = r1, phi_{-2} = r2:
//!
//!     minimize   w_0 e_0^2 + sum_{h>=1} w_h (e_h - e_{h-1})^2          (the paper: w_0 = 1)
//!     subject to T vmin   <= phi_h - phi_{h-1}               <= T vmax
//!                T^2 amin <= phi_h - 2 phi_{h-1} + phi_{h-2} <= T^2 amax
//!
//! ## Why a closed form exists (the structure the solver exploits)
//! Write the problem in the first differences u_h = phi_h - phi_{h-1}
//! (u_{-1} = p = r1 - r2 is known). Then
//!
//!     e_0 = u_0 - d_0,            d_0 = c_0 - r1,
//!     e_h - e_{h-1} = u_h - d_h,  d_h = c_h - c_{h-1},
//!
//! so the objective is *separable*, sum_h w_h (u_h - d_h)^2, and the 4N rows
//! become box limits on u_h (velocity rows) and on u_h - u_{h-1}
//! (acceleration rows). This is a chain: the cost-to-go
//! V_h(v) = min { sum_{j>=h} w_j (u_j - d_j)^2 : u_h in I(v), ... } with
//! I(v) = [max(Vl, v + Al), min(Vh, v + Ah)] (Vl = T vmin, Vh = T vmax,
//! Al = T^2 amin, Ah = T^2 amax) satisfies, with G_h(u) = w_h (u - d_h)^2 +
//! V_{h+1}(u) convex and m_h = argmin of G_h over [Vl, Vh]:
//!
//!  * the optimal u_h given u_{h-1} is clamp(m_h, I(u_{h-1})), because G_h
//!    is convex and I(u_{h-1}) is an interval inside [Vl, Vh];
//!  * hence V_h(v) = G_h(v + Ah) for v < m_h - Ah, G_h(m_h) on
//!    [m_h - Ah, m_h - Al], and G_h(v + Al) for v > m_h - Al: the left
//!    branch of G_h shifted by -Ah, a flat bottom, the right branch shifted
//!    by -Al. So V_h' is piecewise linear and nondecreasing, and G_h' has at
//!    most 2(N-1-h)+1 pieces.
//!
//! The solver builds G_{N-1}', ..., G_0' backwards (each piece a slope and an
//! offset), finds each m_h by one scan of its pieces, then runs the forward
//! pass u_h = clamp(m_h, I(u_{h-1})). Cost: O(N^2) flops, no iteration, no
//! branch whose count depends on the data beyond the fixed piece scans; for
//! N = 3 at most 1 + 3 + 5 pieces. The answer is exact (the KKT conditions
//! hold to rounding): the tests compare it with a brute-force enumeration of
//! all active sets in the original e-variables.
//!
//! Facts of the per-joint contract that this solver keeps bit-exact:
//!  * if e = 0 is feasible the answer is e = 0 and phi_h == c_h to the last
//!    bit (checked first, in the same u-variables, so the fast path and the
//!    dynamic programme agree on feasibility);
//!  * feasible whenever p lies in [Vl, Vh] (then every I(v) met is nonempty).
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace arms::qp {

//! Which bound of a QP row. Row h (h = 0..N-1) of kind k has index 4 h + k.
enum class RowKind : std::uint8_t {
  kVelocityLower = 0,      ///< T vmin <= phi_h - phi_{h-1}
  kVelocityUpper = 1,      ///< phi_h - phi_{h-1} <= T vmax
  kAccelerationLower = 2,  ///< T^2 amin <= phi_h - 2 phi_{h-1} + phi_{h-2}
  kAccelerationUpper = 3,  ///< phi_h - 2 phi_{h-1} + phi_{h-2} <= T^2 amax
};

//! The bit of row (h, kind) in RateQpSolution::active_rows.
[[nodiscard]] constexpr std::uint32_t row_bit(int h, RowKind kind) noexcept {
  return std::uint32_t{1} << static_cast<unsigned>(4 * h + static_cast<int>(kind));
}

//! Outcome of one solve.
enum class RateQpStatus : std::uint8_t {
  kUnmodified = 0,  ///< e = 0 is feasible: phi == c bit for bit
  kModified,        ///< some row is active; phi is the exact optimum
  kInfeasible,      ///< p = r1 - r2 lies so far outside [T vmin, T vmax] that no phi_0 satisfies row 0;
                    ///< phi then decelerates at the acceleration limit (only reachable from an invalid state)
};

//! The name of `kind`, e.g. "velocity upper".
[[nodiscard]] constexpr const char* to_string(RowKind kind) noexcept {
  switch (kind) {
    case RowKind::kVelocityLower: return "velocity lower";
    case RowKind::kVelocityUpper: return "velocity upper";
    case RowKind::kAccelerationLower: return "acceleration lower";
    case RowKind::kAccelerationUpper: return "acceleration upper";
  }
  return "unknown";
}

//! A short English description of `status`.
[[nodiscard]] constexpr const char* to_string(RateQpStatus status) noexcept {
  switch (status) {
    case RateQpStatus::kUnmodified: return "unmodified";
    case RateQpStatus::kModified: return "modified";
    case RateQpStatus::kInfeasible: return "infeasible";
  }
  return "unknown";
}

//! One instance of the step-1 QP. Units: rad for angles and bounds.
template <typename Scalar, std::size_t N = 3>
struct RateQpProblem {
  static_assert(N >= 1 && N <= 7, "horizon out of the supported range");
  std::array<Scalar, N> command{};  ///< c_h; for N = 3: theta_cmd[k-2], theta_cmd[k-1], theta_cmd[k]
  Scalar ref1{};                    ///< phi_{-1} = theta_ref[k-1] (final reference, after step 2)
  Scalar ref2{};                    ///< phi_{-2} = theta_ref[k-2]
  std::array<Scalar, N> weight{};   ///< weight[0] on e_0^2 (the paper: 1); weight[h] on (e_h - e_{h-1})^2; all > 0
  Scalar step_min{};                ///< T vmin, lower bound on phi_h - phi_{h-1}, rad (< 0)
  Scalar step_max{};                ///< T vmax, rad (> 0)
  Scalar curvature_min{};           ///< T^2 amin, lower bound on phi_h - 2 phi_{h-1} + phi_{h-2}, rad (< 0)
  Scalar curvature_max{};           ///< T^2 amax, rad (> 0)
};

//! The answer of one solve.
template <typename Scalar, std::size_t N = 3>
struct RateQpSolution {
  std::array<Scalar, N> phi{};     ///< optimal phi_h = c_h + e_h, rad
  std::uint32_t active_rows = 0;   ///< bit row_bit(h, kind) set where that row holds with equality (to 4 ulps); always 0 when kUnmodified (e = 0 needs no row, even if a command lies exactly on a bound)
  RateQpStatus status = RateQpStatus::kUnmodified;
};

namespace detail {

//! One piece of a piecewise-linear derivative: G'(u)/2 = slope * u + offset on [start, next start).
template <typename Scalar>
struct Piece {
  Scalar start;
  Scalar slope;
  Scalar offset;
};

//! A convex piecewise quadratic, stored as its (nondecreasing) half-derivative.
template <typename Scalar, std::size_t MaxPieces>
struct PiecewiseDerivative {
  std::array<Piece<Scalar>, MaxPieces> piece{};
  int count = 0;

  void push(Scalar start, Scalar slope, Scalar offset) noexcept { piece[static_cast<std::size_t>(count++)] = {start, slope, offset}; }

  //! The minimiser over the real line: the first point where the derivative
  //! reaches 0 (it is nondecreasing and every slope is > 0, so it exists).
  [[nodiscard]] Scalar argmin() const noexcept {
    constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < count; ++i) {
      const Piece<Scalar>& p = piece[static_cast<std::size_t>(i)];
      const bool last = (i + 1 == count);
      const Scalar end = last ? kInf : piece[static_cast<std::size_t>(i + 1)].start;
      if (last || p.slope * end + p.offset >= Scalar(0)) {
        const Scalar root = -p.offset / p.slope;
        return std::min(std::max(root, p.start), end);
      }
    }
    return Scalar(0);  // unreachable: count >= 1
  }
};

}  // namespace detail

//! Solves the step-1 QP exactly. O(N^2), no heap, no iteration.
//! @param problem the instance; its bounds must satisfy step_min < 0 < step_max
//!        and curvature_min < 0 < curvature_max, weights > 0 (the trajectory
//!        modifier validates them once, not per sample).
//! @note Paper eq. (1)-(2). Overflow: every difference and product formed is
//!       bounded by the magnitudes TrajectorySettings::validate() admits
//!       (|angles| <= the joint's range, T |v|, T^2 |a| <= kMaxMagnitude,
//!       weights in [kMinWeight, kMaxWeight]); the trajectory modifier clamps
//!       commands into that range.
template <typename Scalar, std::size_t N>
[[nodiscard]] RateQpSolution<Scalar, N> solve(const RateQpProblem<Scalar, N>& problem) noexcept {
  constexpr std::size_t kMaxPieces = 2 * N - 1;
  constexpr int kN = static_cast<int>(N);
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  const Scalar vl = problem.step_min;
  const Scalar vh = problem.step_max;
  const Scalar al = problem.curvature_min;
  const Scalar ah = problem.curvature_max;

  // Targets in first differences: the unconstrained optimum is u = d.
  std::array<Scalar, N> d{};
  d[0] = problem.command[0] - problem.ref1;
  for (int h = 1; h < kN; ++h) {
    d[static_cast<std::size_t>(h)] = problem.command[static_cast<std::size_t>(h)] - problem.command[static_cast<std::size_t>(h - 1)];
  }
  const Scalar p = problem.ref1 - problem.ref2;

  RateQpSolution<Scalar, N> solution;

  // Fast path: e = 0 feasible -> return the commands bit for bit.
  {
    bool feasible = true;
    Scalar previous = p;
    for (int h = 0; h < kN && feasible; ++h) {
      const Scalar u = d[static_cast<std::size_t>(h)];
      const Scalar a = u - previous;
      feasible = (u >= vl) && (u <= vh) && (a >= al) && (a <= ah);
      previous = u;
    }
    if (feasible) {
      solution.phi = problem.command;
      solution.status = RateQpStatus::kUnmodified;
      return solution;
    }
  }

  // Backward pass: m[h] = argmin over [vl, vh] of G_h.
  std::array<Scalar, N> m{};
  detail::PiecewiseDerivative<Scalar, kMaxPieces> g;
  {
    const Scalar w = problem.weight[N - 1];
    g.push(-kInf, w, -w * d[N - 1]);
  }
  for (int h = kN - 1;; --h) {
    const Scalar unclamped = g.argmin();
    const Scalar mh = std::min(std::max(unclamped, vl), vh);
    m[static_cast<std::size_t>(h)] = mh;
    if (h == 0) break;

    // V_h'(v): left branch of G_h' shifted by -ah, 0 on [mh - ah, mh - al],
    // right branch shifted by -al. When mh was clamped to a bound, the branch
    // on the far side lies wholly outside [vl, vh] (v > vh - al > vh, or
    // v < vl - ah < vl) and is replaced by the flat bottom, which keeps the
    // extension convex and equal to V_h on [vl, vh].
    detail::PiecewiseDerivative<Scalar, kMaxPieces> next;
    const bool clamped_low = unclamped < vl;
    const bool clamped_high = unclamped > vh;
    if (!clamped_low) {
      for (int i = 0; i < g.count; ++i) {
        const detail::Piece<Scalar>& q = g.piece[static_cast<std::size_t>(i)];
        if (!(q.start < mh)) break;
        next.push(q.start - ah, q.slope, q.offset + q.slope * ah);
      }
    }
    next.push(next.count == 0 ? -kInf : mh - ah, Scalar(0), Scalar(0));
    if (!clamped_high) {
      int i = 0;  // the piece that contains mh
      while (i + 1 < g.count && g.piece[static_cast<std::size_t>(i + 1)].start <= mh) ++i;
      for (; i < g.count; ++i) {
        const detail::Piece<Scalar>& q = g.piece[static_cast<std::size_t>(i)];
        const Scalar start = (q.start <= mh) ? mh - al : q.start - al;
        next.push(start, q.slope, q.offset + q.slope * al);
      }
    }
    // G_{h-1}' = w_{h-1} (u - d_{h-1}) + V_h'.
    const Scalar w = problem.weight[static_cast<std::size_t>(h - 1)];
    const Scalar wd = w * d[static_cast<std::size_t>(h - 1)];
    for (int i = 0; i < next.count; ++i) {
      detail::Piece<Scalar>& q = next.piece[static_cast<std::size_t>(i)];
      q.slope += w;
      q.offset -= wd;
    }
    g = next;
  }

  // Forward pass: u_h = clamp(m_h, I(u_{h-1})). A row is reported active when
  // it holds with equality to rounding (4 ulps of the quantities involved):
  // at a kink two rows bind in exact arithmetic, but max(vl, u + al) picks one
  // of two values that differ only by rounding.
  constexpr Scalar kUlps = Scalar(4) * std::numeric_limits<Scalar>::epsilon();
  const auto close = [](Scalar x, Scalar bound, Scalar scale) noexcept { return std::fabs(x - bound) <= scale; };
  solution.status = RateQpStatus::kModified;
  Scalar previous = p;
  Scalar phi_prev = problem.ref1;
  for (int h = 0; h < kN; ++h) {
    const Scalar lo_acc = previous + al;
    const Scalar hi_acc = previous + ah;
    const Scalar lo = std::max(vl, lo_acc);
    const Scalar hi = std::min(vh, hi_acc);
    const Scalar mh = m[static_cast<std::size_t>(h)];
    Scalar u;
    if (!(lo <= hi)) {
      // Only from an invalid state (|p| far beyond the velocity limit):
      // decelerate as hard as the acceleration rows allow.
      solution.status = RateQpStatus::kInfeasible;
      u = (previous > vh) ? lo_acc : hi_acc;
    } else {
      u = std::min(std::max(mh, lo), hi);
    }
    const Scalar a = u - previous;
    const Scalar v_scale = kUlps * std::max(std::fabs(vl), std::fabs(vh));
    const Scalar a_scale = kUlps * std::max({std::fabs(u), std::fabs(previous), std::fabs(al), std::fabs(ah)});
    if (close(u, vl, v_scale)) solution.active_rows |= row_bit(h, RowKind::kVelocityLower);
    if (close(u, vh, v_scale)) solution.active_rows |= row_bit(h, RowKind::kVelocityUpper);
    if (close(a, al, a_scale)) solution.active_rows |= row_bit(h, RowKind::kAccelerationLower);
    if (close(a, ah, a_scale)) solution.active_rows |= row_bit(h, RowKind::kAccelerationUpper);
    phi_prev = phi_prev + u;
    solution.phi[static_cast<std::size_t>(h)] = phi_prev;
    previous = u;
  }
  return solution;
}

}  // namespace arms::qp
