// SPDX-License-Identifier: MIT
//! @file
//! A brute-force reference solver for the step-1 rate QP of
//! arms/qp/rate_qp.hpp, written in the ORIGINAL variables e_h = phi_h - c_h
//! so that it shares nothing with the solver's difference-variable dynamic
//! programme except the problem statement:
//!
//!     minimize   f(e) = w_0 e_0^2 + sum_{h>=1} w_h (e_h - e_{h-1})^2
//!     subject to step_min      <= phi_h - phi_{h-1}               <= step_max
//!                curvature_min <= phi_h - 2 phi_{h-1} + phi_{h-2} <= curvature_max
//!
//! with phi_h = c_h + e_h, phi_{-1} = ref1, phi_{-2} = ref2, h = 0..N-1.
//!
//! ## Method
//! Every one of the 4N one-sided rows (row 4h + kind, kind as in
//! arms::qp::RowKind) is written as  n_i . e >= r_i  (a lower row keeps its
//! difference operator a_i, an upper row negates it). f(e) = e^T Q e with
//! Q = D^T W D (D the first-difference matrix with e_{-1} = 0) is strictly
//! convex, so the optimum e* is unique and is characterised by KKT: there is
//! a set S of active rows and lambda >= 0 with
//!
//!     H e* = N_S^T lambda,  N_S e* = r_S,  N e* >= r   (H = 2 Q = grad^2 f).
//!
//! By Caratheodory's theorem S can be taken linearly independent, hence
//! |S| <= N and S never holds both sides of one row (they are parallel); the
//! velocity and acceleration rows of h = 0 are parallel too and are never
//! both in an independent S. So enumerating every such working set (each
//! of the 2N row pairs contributes nothing, its lower or its upper side; at
//! most N pairs chosen; linearly dependent sets skipped), solving its
//! equality-constrained QP and keeping the candidates that are primally and
//! dually feasible finds e* — in degenerate cases several working sets give
//! the same point. The equality QP is solved through its KKT system
//!
//!     [ H    -N_S^T ] [e]        [ 0  ]
//!     [ N_S   0     ] [lambda] = [ r_S ]
//!
//! by block elimination (range-space method): e = H^{-1} N_S^T lambda with
//! (N_S H^{-1} N_S^T) lambda = r_S, the small Schur complement solved by
//! FullPivLU. Everything is done in long double on the exactly promoted
//! data.
//!
//! Cross-checks reported with the answer: the spread among all KKT points
//! found (0 in exact arithmetic, since a KKT point of a strictly convex QP is
//! the optimum), and the lowest objective over ALL primally feasible
//! candidates regardless of their multipliers (the optimum is one of them,
//! so this must reproduce it).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "arms/qp/rate_qp.hpp"

namespace arms::test::qp_oracle {

using Real = long double;

template <int N>
using Vector = Eigen::Matrix<Real, N, 1>;

template <std::size_t N>
using Angles = std::array<Real, N>;

template <std::size_t N>
using RowArray = std::array<Real, 4 * N>;

//! max(1, |c_h|, |ref1|, |ref2|): the magnitude that the rounding of angles scales with.
template <typename Scalar, std::size_t N>
[[nodiscard]] Real angle_scale(const qp::RateQpProblem<Scalar, N>& problem) {
  Real scale =
      std::max({Real(1), std::fabs(static_cast<Real>(problem.ref1)), std::fabs(static_cast<Real>(problem.ref2))});
  for (const Scalar c : problem.command) scale = std::max(scale, std::fabs(static_cast<Real>(c)));
  return scale;
}

//! Slack of every row at the angles phi (>= 0 where the row holds): value - lower bound for kinds 0 and 2,
//! upper bound - value for kinds 1 and 3. Evaluated in long double directly on phi.
template <typename Scalar, std::size_t N, typename T>
[[nodiscard]] RowArray<N> row_slacks(const qp::RateQpProblem<Scalar, N>& problem, const std::array<T, N>& phi) {
  const auto angle = [&](int j) -> Real {
    if (j == -2) return static_cast<Real>(problem.ref2);
    if (j == -1) return static_cast<Real>(problem.ref1);
    return static_cast<Real>(phi[static_cast<std::size_t>(j)]);
  };
  RowArray<N> slack{};
  for (int h = 0; h < static_cast<int>(N); ++h) {
    const Real velocity = angle(h) - angle(h - 1);
    const Real acceleration = angle(h) - Real(2) * angle(h - 1) + angle(h - 2);
    const auto i = static_cast<std::size_t>(4 * h);
    slack[i + 0] = velocity - static_cast<Real>(problem.step_min);
    slack[i + 1] = static_cast<Real>(problem.step_max) - velocity;
    slack[i + 2] = acceleration - static_cast<Real>(problem.curvature_min);
    slack[i + 3] = static_cast<Real>(problem.curvature_max) - acceleration;
  }
  return slack;
}

//! The difference operator of row pair j = 2h + (0: velocity, 1: acceleration), acting on e.
template <int N>
[[nodiscard]] Eigen::Matrix<Real, 1, N> pair_operator(int j) {
  Eigen::Matrix<Real, 1, N> a = Eigen::Matrix<Real, 1, N>::Zero();
  const int h = j / 2;
  const bool acceleration = (j % 2) == 1;
  a(h) = 1;
  if (h >= 1) a(h - 1) = acceleration ? Real(-2) : Real(-1);
  if (acceleration && h >= 2) a(h - 2) = 1;
  return a;
}

//! Whether the row pairs in the bit set `pairs` (bit j = pair j) have linearly
//! independent operators. Depends on N only, so it is tabulated once.
template <int N>
[[nodiscard]] bool independent_pairs(std::uint32_t pairs) {
  static const auto table = [] {
    std::array<bool, (std::size_t{1} << (2 * N))> independent{};
    for (std::uint32_t set = 0; set < independent.size(); ++set) {
      Eigen::Matrix<Real, Eigen::Dynamic, N, 0, 2 * N, N> a(0, N);
      for (int j = 0; j < 2 * N; ++j) {
        if ((set >> j) & 1u) {
          a.conservativeResize(a.rows() + 1, N);
          a.row(a.rows() - 1) = pair_operator<N>(j);
        }
      }
      // Integer entries of magnitude <= 2: the rank decision is exact in practice.
      independent[set] = a.rows() == 0 || (a.rows() <= N && a.fullPivLu().rank() == a.rows());
    }
    return independent;
  }();
  return table[pairs];
}

//! Tolerances of the enumeration (relative; see solve()).
struct Options {
  Real primal = 1e-14L;  //!< a candidate is primally feasible if every slack >= -primal * angle_scale
  Real dual = 1e-12L;    //!< and dually feasible if every multiplier >= -dual * max|multiplier|
};

template <std::size_t N>
struct Result {
  bool found = false;             //!< some candidate is primally and dually feasible
  Angles<N> phi{};                //!< the optimum phi* = c + e*
  Angles<N> e{};                  //!< e*
  Real objective = 0;             //!< f(e*)
  RowArray<N> multiplier{};       //!< KKT multiplier of every row at e* (0 off the chosen working set)
  std::uint32_t working_set = 0;  //!< rows of the chosen working set (bit 4h + kind)
  int kkt_points = 0;             //!< how many working sets gave a primal-dual feasible point
  Real kkt_spread = 0;            //!< max |phi - phi*| over those points (0 in exact arithmetic)
  int candidates = 0;             //!< independent working sets solved
  bool primal_found = false;      //!< some candidate is primally feasible
  Angles<N> primal_best_phi{};    //!< lowest-objective primally feasible candidate, multipliers ignored
  Real primal_best_objective = 0;
};

//! The brute-force optimum of `problem` (see the file comment).
template <typename Scalar, std::size_t Size>
[[nodiscard]] Result<Size> solve(const qp::RateQpProblem<Scalar, Size>& problem, const Options& options = {}) {
  constexpr int kN = static_cast<int>(Size);  // Eigen sizes and loop bounds are int
  constexpr int kRows = 4 * kN;
  const Real scale = angle_scale(problem);

  // Rows as  normal.row(i) * e >= rhs(i): the slack at e is the slack at e = 0 plus the operator applied to e.
  Angles<Size> command{};
  for (std::size_t h = 0; h < Size; ++h) command[h] = static_cast<Real>(problem.command[h]);
  const RowArray<Size> slack_at_zero = row_slacks(problem, command);
  Eigen::Matrix<Real, kRows, kN> normal;
  Eigen::Matrix<Real, kRows, 1> rhs;
  for (int j = 0; j < 2 * kN; ++j) {
    const Eigen::Matrix<Real, 1, kN> a = pair_operator<kN>(j);
    normal.row(2 * j) = a;       // lower side: slack_0 + a e >= 0
    normal.row(2 * j + 1) = -a;  // upper side: slack_0 - a e >= 0
    rhs(2 * j) = -slack_at_zero[static_cast<std::size_t>(2 * j)];
    rhs(2 * j + 1) = -slack_at_zero[static_cast<std::size_t>(2 * j + 1)];
  }

  // f(e) = e^T Q e, Q = D^T W D; H = 2 Q is its Hessian (and f's gradient is H e).
  Eigen::Matrix<Real, kN, kN> difference = Eigen::Matrix<Real, kN, kN>::Identity();
  for (int h = 1; h < kN; ++h) difference(h, h - 1) = -1;
  Vector<kN> weight;
  for (int h = 0; h < kN; ++h) weight(h) = static_cast<Real>(problem.weight[static_cast<std::size_t>(h)]);
  const Eigen::Matrix<Real, kN, kN> q = difference.transpose() * weight.asDiagonal() * difference;
  const Eigen::Matrix<Real, kN, kN> h_inverse = (Real(2) * q).fullPivLu().inverse();

  Result<Size> result;
  Angles<Size> kkt_low{};
  Angles<Size> kkt_high{};
  int code_count = 1;
  for (int j = 0; j < 2 * kN; ++j) code_count *= 3;
  for (int code = 0; code < code_count; ++code) {
    // Decode: digit j (base 3) of code = choice for row pair j: 0 none, 1 lower side, 2 upper side.
    std::array<int, Size> rows{};
    int k = 0;
    std::uint32_t pairs = 0;
    bool too_many = false;
    for (int j = 0, rest = code; j < 2 * kN; ++j, rest /= 3) {
      const int choice = rest % 3;
      if (choice == 0) continue;
      if (k == kN) {
        too_many = true;
        break;
      }
      rows[static_cast<std::size_t>(k++)] = 2 * j + choice - 1;
      pairs |= std::uint32_t{1} << j;
    }
    if (too_many || !independent_pairs<kN>(pairs)) continue;
    ++result.candidates;

    // Solve the KKT system of "minimize f subject to the rows of S as equalities".
    Vector<kN> e = Vector<kN>::Zero();
    Eigen::Matrix<Real, Eigen::Dynamic, 1, 0, kN, 1> lambda(k);
    if (k > 0) {
      Eigen::Matrix<Real, Eigen::Dynamic, kN, 0, kN, kN> ns(k, kN);
      Eigen::Matrix<Real, Eigen::Dynamic, 1, 0, kN, 1> rs(k);
      for (int i = 0; i < k; ++i) {
        ns.row(i) = normal.row(rows[static_cast<std::size_t>(i)]);
        rs(i) = rhs(rows[static_cast<std::size_t>(i)]);
      }
      const Eigen::Matrix<Real, kN, Eigen::Dynamic, 0, kN, kN> h_inverse_nt = h_inverse * ns.transpose();
      const Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic, 0, kN, kN> schur = ns * h_inverse_nt;
      lambda = schur.fullPivLu().solve(rs);
      e = h_inverse_nt * lambda;
    }

    const Eigen::Matrix<Real, kRows, 1> slack = normal * e - rhs;
    if (slack.minCoeff() < -options.primal * scale) continue;
    const Real objective = e.dot(q * e);
    Angles<Size> phi{};
    for (int h = 0; h < kN; ++h) phi[static_cast<std::size_t>(h)] = command[static_cast<std::size_t>(h)] + e(h);

    if (!result.primal_found || objective < result.primal_best_objective) {
      result.primal_found = true;
      result.primal_best_objective = objective;
      result.primal_best_phi = phi;
    }

    const Real lambda_max = k > 0 ? lambda.cwiseAbs().maxCoeff() : Real(0);
    if (k > 0 && lambda.minCoeff() < -options.dual * lambda_max) continue;

    // Every KKT point is the optimum; the spread between them measures the rounding of the enumeration.
    for (int h = 0; h < kN; ++h) {
      const auto i = static_cast<std::size_t>(h);
      kkt_low[i] = result.kkt_points == 0 ? phi[i] : std::min(kkt_low[i], phi[i]);
      kkt_high[i] = result.kkt_points == 0 ? phi[i] : std::max(kkt_high[i], phi[i]);
      result.kkt_spread = std::max(result.kkt_spread, kkt_high[i] - kkt_low[i]);
    }
    ++result.kkt_points;
    if (!result.found || objective < result.objective) {
      result.found = true;
      result.phi = phi;
      for (int h = 0; h < kN; ++h) result.e[static_cast<std::size_t>(h)] = e(h);
      result.objective = objective;
      result.multiplier = RowArray<Size>{};
      result.working_set = 0;
      for (int i = 0; i < k; ++i) {
        result.multiplier[static_cast<std::size_t>(rows[static_cast<std::size_t>(i)])] = lambda(i);
        result.working_set |= std::uint32_t{1} << rows[static_cast<std::size_t>(i)];
      }
    }
  }
  return result;
}

}  // namespace arms::test::qp_oracle
