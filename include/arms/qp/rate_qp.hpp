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
//! offset), finds each m_h by one scan of its pieces (m_{N-1} is d_{N-1}
//! itself: G_{N-1} has one piece), then runs the forward
//! pass u_h = clamp(m_h, I(u_{h-1})). Cost: O(N^2) flops, no iteration, no
//! branch whose count depends on the data beyond the fixed piece scans; for
//! N = 3 at most 1 + 3 + 5 pieces. The answer is exact (the KKT conditions
//! hold to rounding): the tests compare it with a brute-force enumeration of
//! all active sets in the original e-variables.
//!
//! ## N = 3, the trajectory modifier's horizon: the programme read forwards
//! u_0 is confined to I_0 = I(p) = [lo0, hi0] (the rows of h = 0 given the
//! last step p), and the optimal u_0 minimises the convex G_0 over it. So it
//! is hi0 when G_0'(hi0) <= 0, lo0 when G_0'(lo0) >= 0, and the root of G_0'
//! otherwise; and G_0' at a point is the forward pass from that point
//! (detail::solve3_from). The QP bends a command mostly because an
//! acceleration row binds at once, and then u_0 is at a bound of I_0: one or
//! two evaluations of G_0' (each a forward pass, which is then the answer's)
//! replace building and scanning its up to 5 pieces. Inside I_0 the root is
//! on one of at most three lines that the evaluations identify
//! (detail::inside3). The same optimum as the backward reading, by other
//! roundings: the tests hold the two to 16 ulps of the angle scale (they part
//! by a few ulps, on about 1 instance in 10^3) and both to the brute-force
//! oracle.
//!
//! ## Bounded work per call (N = 3)
//! Fast path (e = 0 feasible): 4 subtractions and at most 12 comparisons.
//! Otherwise: m_2 and m_1 (m_1's root by 1 product, at most 2 piece tests,
//! detail::Backward3), at most 3 evaluations of G_0' (6 clamps and 3 products
//! each) and 1 more product for a root inside I_0, and the 12 row checks
//! (packed, two or four at a time, where SSE2 is there: detail::RowTester).
//! No division, where the constants are formed once (the trajectory
//! modifier's solve_first): each root would divide by a slope, a sum of
//! weights, and the reciprocals of the five slopes met are formed with the
//! constants instead (detail::Rate3Constants); a division's latency was the
//! longest step on the path through the hard path (README, Speed). solve()
//! forms the constants, and so the 5 divisions, on every call (off the data's
//! path). An infeasible start (only from an invalid state) takes the backward
//! reading instead: 3 divisions (the two reciprocals it forms
//! and m_0's), at most 2 + 4 piece tests and a forward pass of 3 clamps. No
//! loop runs more than 3 times; nothing depends on the history. Counted per
//! call on the README's streams by benchmarks/bench_instructions.cpp (its
//! instruction table).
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
#include <type_traits>

#if defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2)
#include <emmintrin.h>
#define ARMS_QP_SSE2_ROWS 1
#endif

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

//! A piecewise-linear, nondecreasing half-derivative G'(u)/2 = slope[i] u +
//! offset[i] on [start[i], start[i+1]) (the last piece to +inf), held as
//! three arrays (structure of arrays). Only [0, count) is meaningful: the
//! arrays are deliberately left uninitialised, since every solve writes each
//! entry before it reads it and zeroing them was a fifth of the hard path.
template <typename Scalar, std::size_t Capacity>
struct PieceList {
  Scalar start[Capacity];
  Scalar slope[Capacity];
  Scalar offset[Capacity];
  int count;
};

//! The minimiser over the real line of the convex piecewise quadratic whose
//! half-derivative is `g`: the first point where g reaches 0 (g is
//! nondecreasing and every slope is > 0, so it exists). At most count - 1
//! comparisons; the root is -offset times the reciprocal of the slope (a
//! slope is a sum of weights, so the N = 3 reading forms its reciprocals once
//! per configuration and multiplies: no division on its per-sample path; this
//! pass forms the same reciprocal, so that the two agree bit for bit, at the
//! cost of one more rounding than a quotient for other N).
template <typename Scalar, std::size_t Capacity>
[[nodiscard]] Scalar argmin(const PieceList<Scalar, Capacity>& g) noexcept {
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  int i = 0;
  Scalar end = kInf;
  for (; i + 1 < g.count; ++i) {
    end = g.start[i + 1];
    if (g.slope[i] * end + g.offset[i] >= Scalar(0)) break;
  }
  if (i + 1 == g.count) end = kInf;
  const Scalar root = -g.offset[i] * (Scalar(1) / g.slope[i]);
  return std::min(std::max(root, g.start[i]), end);
}

//! One step of the backward pass: from G_h' (`g`, minimised over [vl, vh] at
//! mh, `unclamped` its minimiser over the real line) to
//! G_{h-1}'(u) = w (u - d) + V_h'(u) in `next` (wd = w d). V_h' is the left
//! branch of G_h' shifted by -ah, 0 on [mh - ah, mh - al], the right branch
//! shifted by -al. When mh was clamped to a bound, the branch on the far side
//! lies wholly outside [vl, vh] (v > vh - al > vh, or v < vl - ah < vl) and is
//! replaced by the flat bottom, which keeps the extension convex and equal to
//! V_h on [vl, vh]. Each piece is written once, with w already added: the
//! same floating-point operations, in the same order, as shifting first and
//! adding w afterwards. At most count + 2 pieces, count + 2 writes.
template <typename Scalar, std::size_t In, std::size_t Out>
void shift_and_add(const PieceList<Scalar, In>& g, Scalar unclamped, Scalar mh, Scalar vl, Scalar vh, Scalar al, Scalar ah,
                   Scalar w, Scalar wd, PieceList<Scalar, Out>& next) noexcept {
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  int n = 0;
  int i = 0;
  if (!(unclamped < vl)) {
    for (; i < g.count && g.start[i] < mh; ++i, ++n) {
      next.start[n] = g.start[i] - ah;
      next.slope[n] = g.slope[i] + w;
      next.offset[n] = (g.offset[i] + g.slope[i] * ah) - wd;
    }
  }
  next.start[n] = (n == 0) ? -kInf : mh - ah;
  next.slope[n] = Scalar(0) + w;
  next.offset[n] = Scalar(0) - wd;
  ++n;
  if (!(unclamped > vh)) {
    // The piece that contains mh: the last one whose start is <= mh. The
    // left branch stopped at the first start >= mh, so it is i - 1 or i.
    i = (i > 0) ? i - 1 : 0;
    while (i + 1 < g.count && g.start[i + 1] <= mh) ++i;
    for (; i < g.count; ++i, ++n) {
      next.start[n] = (g.start[i] <= mh) ? mh - al : g.start[i] - al;
      next.slope[n] = g.slope[i] + w;
      next.offset[n] = (g.offset[i] + g.slope[i] * al) - wd;
    }
  }
  next.count = n;
}

//! argmin(G_{h-1}') for the G_{h-1}' that shift_and_add(g, ...) would
//! write, without writing it: the same pieces are generated in the same
//! order and scanned as they come (a piece is tested once the next one's
//! start, its end, is known). Same operations, so bit for bit the same
//! result; used for G_0', which is only scanned. At most count + 2 pieces.
template <typename Scalar, std::size_t In>
[[nodiscard]] Scalar argmin_shifted(const PieceList<Scalar, In>& g, Scalar unclamped, Scalar mh, Scalar vl, Scalar vh,
                                    Scalar al, Scalar ah, Scalar w, Scalar wd) noexcept {
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  // The pending piece: generated, its end not yet known.
  Scalar start = Scalar(0);
  Scalar slope = Scalar(1);
  Scalar offset = Scalar(0);
  bool pending = false;
  // Tests the pending piece against `end`; true when the minimiser is in it.
  const auto ends_at = [&](Scalar end) noexcept { return pending && slope * end + offset >= Scalar(0); };
  const auto root_in = [&](Scalar end) noexcept { return std::min(std::max(-offset / slope, start), end); };
  int i = 0;
  if (!(unclamped < vl)) {
    for (; i < g.count && g.start[i] < mh; ++i) {
      const Scalar next_start = g.start[i] - ah;
      if (ends_at(next_start)) return root_in(next_start);
      start = next_start;
      slope = g.slope[i] + w;
      offset = (g.offset[i] + g.slope[i] * ah) - wd;
      pending = true;
    }
  }
  {
    const Scalar next_start = pending ? mh - ah : -kInf;
    if (ends_at(next_start)) return root_in(next_start);
    start = next_start;
    slope = Scalar(0) + w;
    offset = Scalar(0) - wd;
    pending = true;
  }
  if (!(unclamped > vh)) {
    i = (i > 0) ? i - 1 : 0;
    while (i + 1 < g.count && g.start[i + 1] <= mh) ++i;
    for (; i < g.count; ++i) {
      const Scalar next_start = (g.start[i] <= mh) ? mh - al : g.start[i] - al;
      if (ends_at(next_start)) return root_in(next_start);
      start = next_start;
      slope = g.slope[i] + w;
      offset = (g.offset[i] + g.slope[i] * al) - wd;
    }
  }
  return root_in(kInf);
}

//! The backward pass for any N: m[h] = argmin over [vl, vh] of G_h. Two
//! piece lists used in turn (G_h' in one, G_{h-1}' written into the other);
//! G_0' is only scanned. N - 1 steps, step h at most 2(N-h)+1 pieces.
template <typename Scalar, std::size_t N>
void backward(const std::array<Scalar, N>& d, const std::array<Scalar, N>& weight, Scalar vl, Scalar vh, Scalar al,
              Scalar ah, std::array<Scalar, N>& m) noexcept {
  constexpr std::size_t kMaxPieces = 2 * N - 1;
  constexpr int kN = static_cast<int>(N);
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  PieceList<Scalar, kMaxPieces> list[2];
  int current = 0;
  {
    const Scalar w = weight[N - 1];
    list[0].start[0] = -kInf;
    list[0].slope[0] = w;
    list[0].offset[0] = -w * d[N - 1];
    list[0].count = 1;
  }
  // G_{N-1}'/2 = w (u - d_{N-1}) has its root at d_{N-1}, exactly.
  Scalar unclamped = d[N - 1];
  for (int h = kN - 1;; --h) {
    const PieceList<Scalar, kMaxPieces>& g = list[current];
    const Scalar mh = std::min(std::max(unclamped, vl), vh);
    m[static_cast<std::size_t>(h)] = mh;
    if (h == 0) break;
    const Scalar w = weight[static_cast<std::size_t>(h - 1)];
    const Scalar wd = w * d[static_cast<std::size_t>(h - 1)];
    if (h == 1) {
      unclamped = argmin_shifted(g, unclamped, mh, vl, vh, al, ah, w, wd);
    } else {
      shift_and_add(g, unclamped, mh, vl, vh, al, ah, w, wd, list[1 - current]);
      current = 1 - current;
      unclamped = argmin(list[current]);
    }
  }
}

//! The four row bits of one horizon (bit k = RowKind k: velocity lower,
//! velocity upper, acceleration lower, acceleration upper), each the test
//! |x - bound| <= scale with x = u (velocity rows, scale v_scale) or x = a
//! (acceleration rows, scale a_scale); every test is an ordered <=, false on
//! NaN.
template <typename Scalar>
[[nodiscard]] inline std::uint32_t row_bits_portable(Scalar u, Scalar a, Scalar vl, Scalar vh, Scalar al, Scalar ah,
                                                     Scalar v_scale, Scalar a_scale) noexcept {
  const auto close = [](Scalar x, Scalar bound, Scalar scale) noexcept { return std::fabs(x - bound) <= scale; };
  return static_cast<std::uint32_t>(close(u, vl, v_scale)) | (static_cast<std::uint32_t>(close(u, vh, v_scale)) << 1U) |
         (static_cast<std::uint32_t>(close(a, al, a_scale)) << 2U) |
         (static_cast<std::uint32_t>(close(a, ah, a_scale)) << 3U);
}

//! The row tests of the forward pass, for one problem's bounds: bits(u, a,
//! a_scale) is row_bits_portable(u, a, vl, vh, al, ah, v_scale, a_scale).
//! This is the portable form; where SSE2 is there, the specialisations below
//! do the same subtraction, absolute value (clearing the sign bit, which is
//! what std::fabs does) and ordered <= per lane, two or four rows at a time,
//! so they give the same bits (NaN included), and their sign masks collect
//! the bits without a branch or a setcc per row: about half the instructions
//! of the forward pass's 12 row tests.
template <typename Scalar>
struct RowTester {
  Scalar vl{}, vh{}, al{}, ah{}, v_scale{};
  RowTester() noexcept = default;
  RowTester(Scalar vl_, Scalar vh_, Scalar al_, Scalar ah_, Scalar v_scale_) noexcept
      : vl(vl_), vh(vh_), al(al_), ah(ah_), v_scale(v_scale_) {}
  [[nodiscard]] std::uint32_t bits(Scalar u, Scalar a, Scalar a_scale) const noexcept {
    return row_bits_portable(u, a, vl, vh, al, ah, v_scale, a_scale);
  }
};

#if defined(ARMS_QP_SSE2_ROWS)
template <>
struct RowTester<double> {
  __m128d v_bounds{}, a_bounds{}, v_scale{};
  RowTester() noexcept = default;
  RowTester(double vl, double vh, double al, double ah, double scale) noexcept
      : v_bounds(_mm_set_pd(vh, vl)), a_bounds(_mm_set_pd(ah, al)), v_scale(_mm_set1_pd(scale)) {}
  [[nodiscard]] std::uint32_t bits(double u, double a, double a_scale) const noexcept {
    const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
    const __m128d v = _mm_and_pd(_mm_sub_pd(_mm_set1_pd(u), v_bounds), abs_mask);
    const __m128d w = _mm_and_pd(_mm_sub_pd(_mm_set1_pd(a), a_bounds), abs_mask);
    const int velocity = _mm_movemask_pd(_mm_cmple_pd(v, v_scale));
    const int acceleration = _mm_movemask_pd(_mm_cmple_pd(w, _mm_set1_pd(a_scale)));
    return static_cast<std::uint32_t>(velocity | (acceleration << 2));
  }
};

template <>
struct RowTester<float> {
  __m128 bounds{};
  float v_scale{};
  RowTester() noexcept = default;
  RowTester(float vl, float vh, float al, float ah, float scale) noexcept
      : bounds(_mm_set_ps(ah, al, vh, vl)), v_scale(scale) {}
  [[nodiscard]] std::uint32_t bits(float u, float a, float a_scale) const noexcept {
    const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const __m128 x = _mm_and_ps(_mm_sub_ps(_mm_set_ps(a, a, u, u), bounds), abs_mask);
    return static_cast<std::uint32_t>(_mm_movemask_ps(_mm_cmple_ps(x, _mm_set_ps(a_scale, a_scale, v_scale, v_scale))));
  }
};
#endif

//! The tolerance of every row test, 4 ulps: 4 eps times the scale of the
//! quantities involved (step_rows, row_tester_of).
template <typename Scalar>
inline constexpr Scalar kRowUlps = Scalar(4) * std::numeric_limits<Scalar>::epsilon();

//! The rows of one step u after `previous` (its four bits, RowKind order), as
//! every forward pass reports them: a row is active when it holds to 4 ulps
//! of the quantities involved (the velocity rows' scale is the row tester's,
//! the acceleration rows' 4 eps max(|u|, |previous|, a_bound)). At a kink two
//! rows bind in exact arithmetic, but a clamp picks one of two values that
//! differ only by rounding.
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline std::uint32_t step_rows(const RowTester<Scalar>& tester, Scalar u,
                                                                 Scalar previous, Scalar a_bound) noexcept {
  const Scalar a_scale = kRowUlps<Scalar> * std::max(std::max(std::fabs(u), std::fabs(previous)), a_bound);
  return tester.bits(u, u - previous, a_scale);
}

//! The row tester of step_rows for the bounds vl, vh, al, ah: the velocity
//! rows' scale is 4 eps max(|vl|, |vh|).
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline RowTester<Scalar> row_tester_of(Scalar vl, Scalar vh, Scalar al, Scalar ah) noexcept {
  return RowTester<Scalar>(vl, vh, al, ah, kRowUlps<Scalar> * std::max(std::fabs(vl), std::fabs(vh)));
}

//! a_bound of step_rows: max(|al|, |ah|), the acceleration rows' scale floor.
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline Scalar acceleration_bound_of(Scalar al, Scalar ah) noexcept {
  return std::max(std::fabs(al), std::fabs(ah));
}

//! N = 3, specialised: the same pieces, tests and clamps as the general
//! backward pass (argmin, shift_and_add, argmin_shifted), formed by the same
//! floating-point operations in the same order, so the result is the same
//! bit for bit (checked against the general pass by the tests of
//! qp/test_rate_qp.cpp). What differs is only the bookkeeping: G_2' has one
//! piece, so G_1' is one of three layouts ([left, flat, right] less the far
//! branch when m_2 was clamped) and its minimiser is chosen by at most two
//! tests; G_0' is scanned as it is generated, without being stored. Each
//! minimiser is found once its piece is chosen: m_2 from d_2 itself, m_1 by
//! the product with the reciprocal of its piece's slope (formed once, by the
//! division argmin forms: the same bits), m_0 by one division. m_2 and m_1
//! depend on the commands only, not on theta_ref[k-1], so only the scan of
//! G_0' and its one division are on the path from one sample's reference to
//! the next. Always inlined into solve(): as a call it spilled its pieces and
//! the minimisers to memory (about 20 instructions of the hard path).
//! Bounded work: 1 product for m_1, 1 division for m_0, at most 2 + 4 piece
//! tests, no loop.
template <typename Scalar>
class Backward3 {
 public:
  //! m_2, m_1 and the pieces of G_1' from the commands' differences d1, d2
  //! (no theta_ref in them).
  //! side_slope = w2 + w1 and flat_slope = 0 + w1 are G_1''s slopes (the
  //! general pass's expressions; they depend on the weights only), and
  //! side_inverse, flat_inverse their reciprocals 1 / slope.
  [[gnu::always_inline]] Backward3(Scalar d1, Scalar d2, Scalar w1, Scalar w2, Scalar side_slope, Scalar flat_slope,
                                   Scalar side_inverse, Scalar flat_inverse, Scalar vl_, Scalar vh_, Scalar al_,
                                   Scalar ah_) noexcept
      : vl(vl_), vh(vh_), al(al_), ah(ah_) {
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  const Scalar wd1 = w1 * d1;
  // G_2' (one piece, w2 (u - d2)) and its minimiser, d2 (the general pass's).
  const Scalar o2 = -w2 * d2;
  const Scalar u2 = d2;
  m2 = std::min(std::max(u2, vl), vh);
  // G_1' as shift_and_add lays it out: pieces [left, flat, right] with starts
  // [-inf, m2 - ah, m2 - al], less the far branch when m_2 was clamped (then
  // the flat piece starts at -inf when it comes first).
  const bool has_left = !(u2 < vl);
  const bool has_right = !(u2 > vh);
  const Scalar left_offset = (o2 + w2 * ah) - wd1;
  const Scalar flat_offset = Scalar(0) - wd1;
  const Scalar right_offset = (o2 + w2 * al) - wd1;
  const Scalar left_end = m2 - ah;  // the flat piece's start after a left piece
  const Scalar right_start = m2 - al;
  const Scalar flat_start = has_left ? left_end : -kInf;
  // argmin(G_1') over the real line: the first piece whose half-derivative
  // is >= 0 at its end (the last piece has no end and is never tested).
  {
    Scalar inverse = flat_inverse;
    Scalar offset = flat_offset;
    Scalar start = flat_start;
    Scalar end = kInf;
    if (has_left && side_slope * left_end + left_offset >= Scalar(0)) {
      inverse = side_inverse;
      offset = left_offset;
      start = -kInf;
      end = left_end;
    } else if (has_right) {
      if (flat_slope * right_start + flat_offset >= Scalar(0)) {
        end = right_start;
      } else {
        inverse = side_inverse;
        offset = right_offset;
        start = right_start;
      }
    }
    u1 = std::min(std::max(-offset * inverse, start), end);
  }
  m1 = std::min(std::max(u1, vl), vh);
  // G_1' as three pieces P0, P1, P2 with starts -inf, s1, s2. When m_2 was
  // clamped G_1' has two pieces, and P2 is a phantom that starts at +inf: the
  // scan below never generates it on the left (+inf < m1 fails), and on the
  // right the pending piece is tested at +inf - al = +inf, which every piece
  // passes (slopes > 0), so the scan ends exactly where the two-piece scan
  // ends, with root_in(+inf).
  // (formed in m0(), which alone needs them: a caller that needs only m_1 and m_2 does not form them)
  g1_ = {has_left, has_right, side_slope, left_offset, flat_slope, flat_offset, right_offset, left_end, right_start};
  }

  //! m_0 = argmin over [vl, vh] of G_0, G_0'(u) = w0 (u - d0) + V_1'(u), wd0 = w0 d0.
  [[nodiscard, gnu::always_inline]] Scalar m0(Scalar w0, Scalar wd0) const noexcept {
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  const bool has_left = g1_.has_left;
  const bool three = g1_.has_left && g1_.has_right;
  const Scalar side_slope = g1_.side_slope;
  const Scalar right_offset = g1_.right_offset;
  const Scalar p0_slope = has_left ? side_slope : g1_.flat_slope;
  const Scalar p0_offset = has_left ? g1_.left_offset : g1_.flat_offset;
  const Scalar p1_slope = has_left ? g1_.flat_slope : side_slope;
  const Scalar p1_offset = has_left ? g1_.flat_offset : right_offset;
  const Scalar s1 = has_left ? g1_.left_end : g1_.right_start;
  const Scalar s2 = three ? g1_.right_start : kInf;
  // argmin(G_0') as argmin_shifted scans it: the pending piece (generated,
  // its end not yet known) is tested once the next piece's start is known.
  Scalar pending_start = Scalar(0);
  Scalar pending_slope = Scalar(1);
  Scalar pending_offset = Scalar(0);
  bool pending = false;
  Scalar end = kInf;
  const auto ends_at = [&](Scalar next_start) noexcept {
    end = next_start;
    return pending && pending_slope * next_start + pending_offset >= Scalar(0);
  };
  // The left branch of G_1' shifted by -ah, piece (slope, offset) from `start`.
  const auto left_piece = [&](Scalar start, Scalar slope, Scalar offset) noexcept {
    pending_start = start;
    pending_slope = slope + w0;
    pending_offset = (offset + slope * ah) - wd0;
    pending = true;
  };
  const auto right_piece = [&](Scalar start, Scalar slope, Scalar offset) noexcept {
    pending_start = start;
    pending_slope = slope + w0;
    pending_offset = (offset + slope * al) - wd0;
  };
  do {  // one pass; `break` ends the scan at the piece that holds the minimiser
    int left = 0;  // pieces of G_1' generated on the left (those with start < m1)
    if (!(u1 < vl)) {
      // P0 starts at -inf < m1; its shifted start -inf - ah is -inf, and nothing is pending yet.
      left_piece(-kInf, p0_slope, p0_offset);
      left = 1;
      if (s1 < m1) {
        if (ends_at(s1 - ah)) break;
        left_piece(s1 - ah, p1_slope, p1_offset);
        left = 2;
        if (s2 < m1) {
          if (ends_at(s2 - ah)) break;
          left_piece(s2 - ah, side_slope, right_offset);
          left = 3;
        }
      }
    }
    {
      const Scalar next_start = pending ? m1 - ah : -kInf;
      if (ends_at(next_start)) break;
      pending_start = next_start;
      pending_slope = Scalar(0) + w0;
      pending_offset = Scalar(0) - wd0;
      pending = true;
    }
    if (!(u1 > vh)) {
      // The piece that contains m1: the last one whose start is <= m1.
      int i = (left > 0) ? left - 1 : 0;
      if (i == 0 && s1 <= m1) i = 1;
      if (i == 1 && s2 <= m1) i = 2;
      if (i == 0) {
        const Scalar next_start = m1 - al;  // P0 starts at -inf <= m1
        if (ends_at(next_start)) break;
        right_piece(next_start, p0_slope, p0_offset);
      }
      if (i <= 1) {
        const Scalar next_start = (s1 <= m1) ? m1 - al : s1 - al;
        if (ends_at(next_start)) break;
        right_piece(next_start, p1_slope, p1_offset);
      }
      {
        const Scalar next_start = (s2 <= m1) ? m1 - al : s2 - al;
        if (ends_at(next_start)) break;
        right_piece(next_start, side_slope, right_offset);
      }
    }
    end = kInf;
  } while (false);
  const Scalar u0 = std::min(std::max(-pending_offset / pending_slope, pending_start), end);
  return std::min(std::max(u0, vl), vh);
  }

  Scalar m2;  ///< argmin over [vl, vh] of G_2
  Scalar m1;  ///< argmin over [vl, vh] of G_1

 private:
  Scalar u1;  // argmin of G_1 over the real line (m0() scans from it)
  Scalar vl, vh, al, ah;
  // G_1' as pieces P0, P1, P2 (slope, offset) from -inf, s1, s2 (s2 = +inf when it has two).
  struct PiecesOfG1 {
    bool has_left, has_right;
    Scalar side_slope, left_offset, flat_slope, flat_offset, right_offset, left_end, right_start;
  } g1_;
};

//! backward3: m = (m_0, m_1, m_2) of detail::backward for N = 3, bit for bit.
template <typename Scalar>
[[gnu::always_inline]] inline void backward3(const std::array<Scalar, 3>& d, const std::array<Scalar, 3>& weight,
                                             Scalar vl, Scalar vh, Scalar al, Scalar ah,
                                             std::array<Scalar, 3>& m) noexcept {
  const Scalar side_slope = weight[2] + weight[1];
  const Scalar flat_slope = Scalar(0) + weight[1];
  const Backward3<Scalar> tail(d[1], d[2], weight[1], weight[2], side_slope, flat_slope, Scalar(1) / side_slope,
                               Scalar(1) / flat_slope, vl, vh, al, ah);
  m = {tail.m0(weight[0], weight[0] * d[0]), tail.m1, tail.m2};
}

//! The targets in first differences, d_0 = c_0 - ref1, d_h = c_h - c_{h-1}:
//! the unconstrained optimum is u = d.
template <typename Scalar, std::size_t N>
[[nodiscard]] std::array<Scalar, N> differences(const RateQpProblem<Scalar, N>& problem) noexcept {
  std::array<Scalar, N> d{};
  d[0] = problem.command[0] - problem.ref1;
  for (std::size_t h = 1; h < N; ++h) d[h] = problem.command[h] - problem.command[h - 1];
  return d;
}

//! solve() once the fast path has failed: the backward and the forward pass,
//! from the differences d and p = ref1 - ref2 that the fast path formed.
//! Always inlined into the two out-of-line entries below, which differ only in
//! how d and p arrive.
template <typename Scalar, std::size_t N>
[[gnu::always_inline]] inline RateQpSolution<Scalar, N> solve_modified_from(const RateQpProblem<Scalar, N>& problem,
                                                                            const std::array<Scalar, N>& d,
                                                                            Scalar p) noexcept {
  constexpr int kN = static_cast<int>(N);
  const Scalar vl = problem.step_min;
  const Scalar vh = problem.step_max;
  const Scalar al = problem.curvature_min;
  const Scalar ah = problem.curvature_max;
  RateQpSolution<Scalar, N> solution;

  // Backward pass: m[h] = argmin over [vl, vh] of G_h. Two piece lists used
  // in turn (G_h' in one, G_{h-1}' written into the other); G_0' is only
  // scanned.
  std::array<Scalar, N> m{};
  if constexpr (N == 3) {
    backward3(d, problem.weight, vl, vh, al, ah, m);
  } else {
    backward(d, problem.weight, vl, vh, al, ah, m);
  }

  // Forward pass: u_h = clamp(m_h, I(u_{h-1})), its rows as step_rows reports them.
  const Scalar a_bound = acceleration_bound_of(al, ah);
  const RowTester<Scalar> row_tester = row_tester_of(vl, vh, al, ah);
  // The rows are collected in a local mask without branches: which rows
  // hold varies from sample to sample, and a branch per row was mispredicted
  // about once a sample on the worst stream.
  RateQpStatus status = RateQpStatus::kModified;
  std::uint32_t rows = 0;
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
      status = RateQpStatus::kInfeasible;
      u = (previous > vh) ? lo_acc : hi_acc;
    } else {
      u = std::min(std::max(mh, lo), hi);
    }
    rows |= step_rows(row_tester, u, previous, a_bound) << static_cast<unsigned>(4 * h);
    phi_prev = phi_prev + u;
    solution.phi[static_cast<std::size_t>(h)] = phi_prev;
    previous = u;
  }
  solution.active_rows = rows;
  solution.status = status;
  return solution;
}

//! What the N = 3 hard path takes of a problem besides its commands and
//! references: the bounds, the weights and what is formed from them alone, by
//! the expressions the general pass uses (so the same bits), and the
//! reciprocals of the five slopes the hard path's roots divide by, so that it
//! multiplies instead (its 5 divisions are off the data's path). Formed once
//! per configuration by the trajectory modifier, or per call by solve().
template <typename Scalar>
struct Rate3Constants {
  Scalar vl{}, vh{}, al{}, ah{};  ///< step_min, step_max, curvature_min, curvature_max
  Scalar w0{}, w1{}, w2{};        ///< the weights
  Scalar side_slope{};            ///< w2 + w1
  Scalar flat_slope{};            ///< 0 + w1
  Scalar side_inverse{};          ///< 1 / side_slope
  Scalar flat_inverse{};          ///< 1 / flat_slope
  Scalar a_bound{};               ///< acceleration_bound_of(al, ah)
  Scalar slope_held1{};           ///< w0 + w1, G_0''s slope where u_1 is held and u_2 free
  Scalar slope_held2{};           ///< w0 + (w1 + w2), where both are held
  Scalar w0_inverse{};            ///< 1 / w0
  Scalar held1_inverse{};         ///< 1 / slope_held1
  Scalar held2_inverse{};         ///< 1 / slope_held2
  RowTester<Scalar> row_tester{}; ///< row_tester_of the bounds

  Rate3Constants() noexcept = default;
  [[gnu::always_inline]] explicit Rate3Constants(const RateQpProblem<Scalar, 3>& problem) noexcept
      : vl(problem.step_min),
        vh(problem.step_max),
        al(problem.curvature_min),
        ah(problem.curvature_max),
        w0(problem.weight[0]),
        w1(problem.weight[1]),
        w2(problem.weight[2]),
        side_slope(problem.weight[2] + problem.weight[1]),
        flat_slope(Scalar(0) + problem.weight[1]),
        side_inverse(Scalar(1) / side_slope),
        flat_inverse(Scalar(1) / flat_slope),
        a_bound(acceleration_bound_of(problem.curvature_min, problem.curvature_max)),
        slope_held1(problem.weight[0] + problem.weight[1]),
        slope_held2(problem.weight[0] + (problem.weight[1] + problem.weight[2])),
        w0_inverse(Scalar(1) / w0),
        held1_inverse(Scalar(1) / slope_held1),
        held2_inverse(Scalar(1) / slope_held2),
        row_tester(row_tester_of(problem.step_min, problem.step_max, problem.curvature_min, problem.curvature_max)) {}
};

//! G_0'(x)/2 at a point x of I_0 and the optimal u_1, u_2 from it (solve3_from).
template <typename Scalar>
struct Forward3 {
  Scalar slope_sign;  ///< G_0'(x)/2
  Scalar u1, u2;      ///< z1 = clamp(m1, x + al, x + ah), z2 = clamp(m2, z1 + al, z1 + ah)
};

//! One evaluation (solve3_from's comment): 6 clamps and additions, 3 products.
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline Forward3<Scalar> forward3(Scalar x, Scalar m1, Scalar m2, Scalar d0, Scalar d1,
                                                                  Scalar d2, const Rate3Constants<Scalar>& k) noexcept {
  const Scalar z1 = std::min(std::max(m1, x + k.al), x + k.ah);
  const Scalar z2 = std::min(std::max(m2, z1 + k.al), z1 + k.ah);
  const Scalar v2 = (z2 == m2) ? Scalar(0) : k.w2 * (z2 - d2);
  const Scalar v1 = (z1 == m1) ? Scalar(0) : k.w1 * (z1 - d1) + v2;
  return {k.w0 * (x - d0) + v1, z1, z2};
}

//! u_0 inside I_0 = [lo0, hi0]: the root of G_0', which is < 0 at lo0 and > 0
//! at hi0 (`at_lo`, `at_hi`: its values there and the optimal u_1, u_2). G_0'
//! is piecewise linear and nondecreasing, with upward jumps where a minimiser
//! was clamped; its pieces are the *regimes* of the forward pass: which of
//! u_1 = x + ah (A), m1 (free) or x + al (B) holds and, when u_1 is held,
//! which of u_2 = u_1 + ah, m2 or u_1 + al. As x grows the regimes come in the
//! order AA, AF, AB, free, BA, BF, BB (x + ah and x + al pass m1, then u_1 + ah
//! and u_1 + al pass m2), each a line with slope w0 + [u_1 held] (w1 + [u_2
//! held] w2). A held regime spans at most ah - al, the width of the free one,
//! and I_0 spans at most ah - al too; so between the regime at lo0 (which ends
//! at b1) and the one at hi0 (which starts at b2 >= b1) lies at most one more,
//! found at their midpoint. The root is on the first of these lines that
//! reaches 0 within its span, or at a jump between two of them; the root on a
//! line is taken with the reciprocal of its slope (Rate3Constants). Bounded
//! work: at most one more evaluation of G_0' and 1 product; no loop.
template <typename Scalar>
[[gnu::always_inline]] inline Scalar inside3(const Forward3<Scalar>& at_hi, const Forward3<Scalar>& at_lo, Scalar lo0,
                                             Scalar hi0, Scalar m1, Scalar m2, Scalar d0, Scalar d1, Scalar d2,
                                             const Rate3Constants<Scalar>& k) noexcept {
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  const Scalar al = k.al;
  const Scalar ah = k.ah;
  const auto slope = [&](const Forward3<Scalar>& f) noexcept {
    return f.u1 == m1 ? k.w0 : (f.u2 == m2 ? k.slope_held1 : k.slope_held2);
  };
  // 1 / slope(f), chosen apart (one choice of both, as a pair, made GCC lay the whole hard path out
  // otherwise: 2.5 instructions more per sample of the worst stream, which does not come here).
  const auto inverse = [&](const Forward3<Scalar>& f) noexcept {
    return f.u1 == m1 ? k.w0_inverse : (f.u2 == m2 ? k.held1_inverse : k.held2_inverse);
  };
  // Where the regime at lo0 ends.
  Scalar b1;
  if (at_lo.u1 == m1) {
    b1 = m1 - al;
  } else if (at_lo.u1 < m1) {  // A
    b1 = std::min(m1 - ah, at_lo.u2 < m2 ? m2 - (ah + ah) : (at_lo.u2 == m2 ? m2 - (ah + al) : kInf));
  } else {  // B
    b1 = at_lo.u2 < m2 ? m2 - (ah + al) : (at_lo.u2 == m2 ? m2 - (al + al) : kInf);
  }
  const Scalar slope_lo = slope(at_lo);
  if (b1 >= hi0 || at_lo.slope_sign + slope_lo * (b1 - lo0) >= Scalar(0)) {
    // On the line at lo0, before it ends.
    return std::min(std::max(lo0 - at_lo.slope_sign * inverse(at_lo), lo0), std::min(b1, hi0));
  }
  // Where the regime at hi0 starts.
  Scalar b2;
  if (at_hi.u1 == m1) {
    b2 = m1 - ah;
  } else if (at_hi.u1 < m1) {  // A
    b2 = at_hi.u2 < m2 ? -kInf : (at_hi.u2 == m2 ? m2 - (ah + ah) : m2 - (ah + al));
  } else {  // B
    b2 = std::max(m1 - al, at_hi.u2 < m2 ? -kInf : (at_hi.u2 == m2 ? m2 - (ah + al) : m2 - (al + al)));
  }
  b1 = std::max(b1, lo0);
  b2 = std::min(std::max(b2, b1), hi0);
  if (b2 > b1) {
    // One more regime on (b1, b2): its line, from its midpoint.
    const Scalar mid = b1 + (b2 - b1) * Scalar(0.5);
    const Forward3<Scalar> at_mid = forward3(mid, m1, m2, d0, d1, d2, k);
    const Scalar slope_mid = slope(at_mid);
    if (at_mid.slope_sign + slope_mid * (b2 - mid) >= Scalar(0)) {
      return std::min(std::max(mid - at_mid.slope_sign * inverse(at_mid), b1), b2);
    }
  }
  // On the line at hi0, from where it starts (a root before that is the jump at b2).
  return std::min(std::max(hi0 - at_hi.slope_sign * inverse(at_hi), b2), hi0);
}

//! The N = 3 hard path (the fast path has failed), from the first differences
//! d and p = ref1 - ref2. Exact (the KKT conditions to rounding), by the
//! dynamic programme of the file comment read forwards:
//!
//!  * u_0 ranges over I_0 = [lo0, hi0] = I(p), and the optimal u_0 minimises
//!    the convex G_0 over it: it is hi0 when G_0'(hi0) <= 0, lo0 when
//!    G_0'(lo0) >= 0, and m_0 (inside) otherwise;
//!  * G_0' at a point x is the forward pass from x: with z1 = clamp(m1, x + al,
//!    x + ah) the optimal u_1 from x and z2 = clamp(m2, z1 + al, z1 + ah) the
//!    optimal u_2 from z1,
//!
//!        G_0'(x)/2 = w0 (x - d0) + V_1'(x),   V_1'(x) = 0 if z1 = m1, else w1 (z1 - d1) + V_2'(z1),
//!                                             V_2'(y) = 0 if z2 = m2, else w2 (z2 - d2),
//!
//!    because V_h is flat where the minimiser m_h is inside I(x) and follows
//!    the bound that holds it otherwise (the file comment). For x in I_0,
//!    hence in [vl, vh], z1 and z2 lie in [vl, vh] (x + al <= x <= vh, x + ah >=
//!    x >= vl, and m1 is in [vl, vh]), so they are the forward pass's own
//!    clamps, to the bit: at a bound of I_0 the evaluation is the answer.
//!
//! When the QP bends a command because an acceleration row binds at once, u_0
//! is at a bound of I_0: on all but 0.5 % of the modified samples of the
//! benchmark's realistic stream and 0.003 % of its busy one. There one or two
//! evaluations replace building and scanning the up to 5 pieces of G_0', and
//! the forward pass comes with them. Inside (a command whose small, fast
//! noise the QP smooths: 80 % of the modified samples of one that rests at
//! an angle limit with 1e-4 rad of noise) inside3 finds the root from the two
//! evaluations and at most one more.
//! Bounded work, whatever the data: m_2 and m_1 (m_1's root by 1 product, at
//! most 2 piece tests), at most 3 evaluations of G_0' (6 clamps and 3
//! products each) and 1 more product for a root inside I_0, and the 12 row
//! tests; no loop and no division (the reciprocals come with `k`). An
//! infeasible start (only from an invalid state) takes solve_modified_from
//! instead.
template <typename Scalar>
[[gnu::always_inline]] inline RateQpSolution<Scalar, 3> solve3_from(const RateQpProblem<Scalar, 3>& problem,
                                                                     const Rate3Constants<Scalar>& k, Scalar d0,
                                                                     Scalar d1, Scalar d2, Scalar p) noexcept {
  const Scalar vl = k.vl;
  const Scalar vh = k.vh;
  const Scalar al = k.al;
  const Scalar ah = k.ah;
  const Scalar lo0 = std::max(vl, p + al);
  const Scalar hi0 = std::min(vh, p + ah);
  if (!(lo0 <= hi0)) return solve_modified_from(problem, std::array<Scalar, 3>{d0, d1, d2}, p);
  const Backward3<Scalar> tail(d1, d2, k.w1, k.w2, k.side_slope, k.flat_slope, k.side_inverse, k.flat_inverse, vl, vh,
                               al, ah);
  const Scalar m1 = tail.m1;
  const Scalar m2 = tail.m2;
  const Forward3<Scalar> at_hi = forward3(hi0, m1, m2, d0, d1, d2, k);
  Scalar u0 = hi0;
  Forward3<Scalar> at = at_hi;
  if (at_hi.slope_sign > Scalar(0)) {
    const Forward3<Scalar> at_lo = forward3(lo0, m1, m2, d0, d1, d2, k);
    u0 = lo0;
    at = at_lo;
    if (at_lo.slope_sign < Scalar(0)) {
      u0 = inside3(at_hi, at_lo, lo0, hi0, m1, m2, d0, d1, d2, k);
      at.u1 = std::min(std::max(m1, u0 + al), u0 + ah);
      at.u2 = std::min(std::max(m2, at.u1 + al), at.u1 + ah);
    }
  }
  RateQpSolution<Scalar, 3> solution;
  solution.active_rows = step_rows(k.row_tester, u0, p, k.a_bound) | (step_rows(k.row_tester, at.u1, u0, k.a_bound) << 4U) |
                         (step_rows(k.row_tester, at.u2, at.u1, k.a_bound) << 8U);
  solution.phi[0] = problem.ref1 + u0;
  solution.phi[1] = solution.phi[0] + at.u1;
  solution.phi[2] = solution.phi[1] + at.u2;
  solution.status = RateQpStatus::kModified;
  return solution;
}

//! The hard path for any N, out of line: the differences formed again, by the
//! same operations (the same bits). Not inlined into solve(), so that the fast
//! path is compiled on its own and small enough to be inlined into its caller:
//! sharing one body, the compiler loaded the bounds for the packed row tests as
//! pairs and unpacked them on the fast path too (6 instructions of every
//! unmodified sample).
template <typename Scalar, std::size_t N>
[[gnu::noinline]] RateQpSolution<Scalar, N> solve_modified(const RateQpProblem<Scalar, N>& problem) noexcept {
  const std::array<Scalar, N> d = differences(problem);
  if constexpr (N == 3) {
    return solve3_from(problem, Rate3Constants<Scalar>(problem), d[0], d[1], d[2], problem.ref1 - problem.ref2);
  } else {
    return solve_modified_from(problem, d, problem.ref1 - problem.ref2);
  }
}

//! The dynamic programme as the file comment states it, for any N: the backward
//! pass of every minimiser, then the forward pass. The reference that the N = 3
//! hard path (solve3_from) is checked against.
template <typename Scalar, std::size_t N>
[[nodiscard]] RateQpSolution<Scalar, N> solve_dp(const RateQpProblem<Scalar, N>& problem) noexcept {
  return solve_modified_from(problem, differences(problem), problem.ref1 - problem.ref2);
}

//! The hard path for N = 3, out of line like solve_modified, but taking the
//! fast path's differences (the same bits) in registers instead of forming
//! them again from memory: 14 instructions less per modified sample of the
//! composed step, the fast path unchanged. solve() uses it for double only:
//! in float it saved no instruction and timed about 5 % slower on the busy and
//! worst streams (and its fast path a few per cent slower), so float keeps
//! solve_modified.
template <typename Scalar>
[[gnu::noinline]] RateQpSolution<Scalar, 3> solve_modified3(const RateQpProblem<Scalar, 3>& problem, Scalar d0, Scalar d1,
                                                           Scalar d2, Scalar p) noexcept {
  return solve3_from(problem, Rate3Constants<Scalar>(problem), d0, d1, d2, p);
}

//! The fast path's test: e = 0 satisfies every row (u_h = d_h, u_{-1} = p).
//! At most 4N comparisons, in the u-variables the dynamic programme uses.
template <typename Scalar, std::size_t N>
[[nodiscard, gnu::always_inline]] inline bool unmodified_is_feasible(const std::array<Scalar, N>& d, Scalar p, Scalar vl,
                                                                     Scalar vh, Scalar al, Scalar ah) noexcept {
  bool feasible = true;
  Scalar previous = p;
  for (std::size_t h = 0; h < N && feasible; ++h) {
    const Scalar u = d[h];
    const Scalar a = u - previous;
    feasible = (u >= vl) && (u <= vh) && (a >= al) && (a <= ah);
    previous = u;
  }
  return feasible;
}

//! What step 1 reads of a solve: phi_0, the active rows and the status (a
//! RateQpSolution without phi_1, phi_2). On x86-64 System V (Linux, macOS) it
//! comes back in registers, 8 bytes in each of two; its first 8 bytes hold
//! floating-point values only, so that phi0 comes back in an SSE register (an
//! 8-byte group holding a float and an integer comes back in an integer one,
//! and the reference would cross to it and back on its way from one sample to
//! the next). In double phi0 fills them; in float a second, unused float does
//! (RateQpFirst<float>). Elsewhere the layout changes nothing: AAPCS64 returns
//! it in x0, x1 in either type; AAPCS-VFP (Cortex-M7) and Windows x64 in
//! memory. Made by first_of().
template <typename Scalar>
struct RateQpFirst {
  Scalar phi0;
  std::uint32_t active_rows;
  RateQpStatus status;
};

template <>
struct RateQpFirst<float> {
  float phi0;
  float unused;  // never read (above)
  std::uint32_t active_rows;
  RateQpStatus status;
};

//! A RateQpFirst from its three fields (the float one has a fourth, left unset).
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline RateQpFirst<Scalar> first_of(Scalar phi0, std::uint32_t active_rows,
                                                                      RateQpStatus status) noexcept {
  RateQpFirst<Scalar> first;
  first.phi0 = phi0;
  first.active_rows = active_rows;
  first.status = status;
  return first;
}

//! The N = 3 hard path for step 1, out of line: solve3_from with the
//! constants formed once, its answer in registers.
template <typename Scalar>
[[gnu::noinline]] RateQpFirst<Scalar> solve_first_modified3(const RateQpProblem<Scalar, 3>& problem,
                                                            const Rate3Constants<Scalar>& k, Scalar d0, Scalar d1,
                                                            Scalar d2, Scalar p) noexcept {
  const RateQpSolution<Scalar, 3> s = solve3_from(problem, k, d0, d1, d2, p);
  return first_of(s.phi[0], s.active_rows, s.status);
}

}  // namespace detail

//! Solves the step-1 QP exactly. O(N^2), no heap, no iteration.
//! @param problem the instance; its bounds must satisfy step_min < 0 < step_max
//!        and curvature_min < 0 < curvature_max, weights in [1e-6, 1e6]
//!        (TrajectorySettings' kMinWeight, kMaxWeight: the roots multiply by
//!        reciprocals of sums of weights, which a subnormal weight would make
//!        infinite). The trajectory modifier validates them once, not per
//!        sample.
//! @note Paper eq. (1)-(2). Overflow: every difference and product formed is
//!       bounded by the magnitudes TrajectorySettings::validate() admits
//!       (|angles| <= the joint's range, T |v|, T^2 |a| <= kMaxMagnitude,
//!       weights in [kMinWeight, kMaxWeight]); the trajectory modifier clamps
//!       commands into that range.
//! @note Bounded work (the maximum per call, whatever the data): the fast
//!       path, 2N differences and 4N comparisons; else N - 1 backward steps
//!       (step h writes at most 2(N-h)+1 pieces), N - 1 piece scans of at
//!       most 2(N-1-h)+1 pieces with one division each (G_{N-1} has its root
//!       at d_{N-1}), and the forward pass of N clamps. No loop runs more
//!       than 2N - 1 times. N = 3 reads the programme forwards instead (the
//!       file comment): no loop at all.
template <typename Scalar, std::size_t N>
[[nodiscard]] RateQpSolution<Scalar, N> solve(const RateQpProblem<Scalar, N>& problem) noexcept {
  const Scalar vl = problem.step_min;
  const Scalar vh = problem.step_max;
  const Scalar al = problem.curvature_min;
  const Scalar ah = problem.curvature_max;

  // Targets in first differences: the unconstrained optimum is u = d.
  const std::array<Scalar, N> d = detail::differences(problem);
  const Scalar p = problem.ref1 - problem.ref2;

  RateQpSolution<Scalar, N> solution;

  // Fast path: e = 0 feasible -> return the commands bit for bit.
  if (detail::unmodified_is_feasible(d, p, vl, vh, al, ah)) {
    solution.phi = problem.command;
    solution.status = RateQpStatus::kUnmodified;
    return solution;
  }

  if constexpr (N == 3 && std::is_same_v<Scalar, double>) {
    return detail::solve_modified3(problem, d[0], d[1], d[2], p);
  } else {
    return detail::solve_modified(problem);
  }
}

namespace detail {

//! solve() for step 1 (N = 3), with `constants` = Rate3Constants(problem)
//! formed once for the problem's bounds and weights: the same answer,
//! phi_0, rows and status only. The trajectory modifier's per-sample call (an
//! internal entry: its constants and its answer are this header's own types).
template <typename Scalar>
[[nodiscard, gnu::always_inline]] inline RateQpFirst<Scalar> solve_first(const RateQpProblem<Scalar, 3>& problem,
                                                                         const Rate3Constants<Scalar>& constants) noexcept {
  const std::array<Scalar, 3> d = detail::differences(problem);
  const Scalar p = problem.ref1 - problem.ref2;
  if (detail::unmodified_is_feasible(d, p, problem.step_min, problem.step_max, problem.curvature_min,
                                     problem.curvature_max)) {
    return first_of(problem.command[0], 0U, RateQpStatus::kUnmodified);
  }
  return detail::solve_first_modified3(problem, constants, d[0], d[1], d[2], p);
}

}  // namespace detail

}  // namespace arms::qp

// Only this header's packed row tests use it: not left defined for the code that includes it.
#undef ARMS_QP_SSE2_ROWS
