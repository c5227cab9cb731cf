// SPDX-License-Identifier: MIT
// Tests of the bordered L D L^T (arms/kinematics/detail/bordered_ldlt.hpp).
// Oracle: Eigen's dense pivoting solvers (FullPivLU on the assembled matrix, and the
// reconstruction L D L^T compared with the matrix itself) on random SPD systems built as
// the whole-body step builds them: J W J^T + lambda I with J of 6 + k rows (k = 0..3
// bordered rows), W >= 0 diagonal, lambda > 0; plus well-conditioned B B^T + I systems.
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/kinematics/detail/bordered_ldlt.hpp"
#include "arms/detail/exact_compare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "support/test_config.hpp"

namespace {

// Whether the compiler fuses a * b + c here (GCC contracts it by default where the target has a
// fused multiply-add, e.g. aarch64; the library is written to be correct either way): fused,
// (1 + 2^-30)(1 - 2^-30) - 1 is -2^-60; rounded first, the product is 1 and the sum 0.
bool fuses_multiply_add() {
  volatile double va = 1 + 0x1p-30, vb = 1 - 0x1p-30, vc = -1;
  const double a = va, b = vb, c = vc;
  return !arms::detail::exactly_equal(a * b + c, 0.0);
}

using arms::kinematics::detail::BorderedLdlt;

template <typename Scalar, int N>
using Square = Eigen::Matrix<Scalar, N, N>;

template <typename Scalar>
Scalar uniform(std::mt19937_64& rng, double lo, double hi) {
  return static_cast<Scalar>(std::uniform_real_distribution<double>(lo, hi)(rng));
}

// J W J^T + lambda I of a random 9x8 J, log-uniform weights in [1e-4, 1] (some 0) and lambda.
template <typename Scalar>
Square<Scalar, 9> damped_normal(std::mt19937_64& rng, Scalar lambda) {
  Eigen::Matrix<Scalar, 9, 8> j;
  for (int r = 0; r < 9; ++r) {
    for (int c = 0; c < 8; ++c) j(r, c) = uniform<Scalar>(rng, -1.0, 1.0);
  }
  Eigen::Matrix<Scalar, 8, 1> w;
  for (int c = 0; c < 8; ++c) {
    w[c] = std::uniform_int_distribution<int>(0, 7)(rng) == 0 ? Scalar(0)
                                                               : static_cast<Scalar>(std::pow(10.0, uniform<double>(rng, -4.0, 0.0)));
  }
  Square<Scalar, 9> a = j * w.asDiagonal() * j.transpose();
  a.diagonal().array() += lambda;
  return a;
}

template <typename Scalar, int N>
Square<Scalar, N> reconstruct(const BorderedLdlt<Scalar, 9>& f) {
  Square<Scalar, N> l = Square<Scalar, N>::Identity();
  Eigen::Matrix<Scalar, N, 1> d;
  for (int i = 0; i < N; ++i) {
    d[i] = f.d(i);
    for (int j = 0; j < i; ++j) l(i, j) = f.l(i, j);
  }
  return l * d.asDiagonal() * l.transpose();
}

// The factorisation of the leading 6x6 block at once, then k bordered rows, solves like the dense LU
// of the (6 + k) x (6 + k) matrix, and L D L^T reproduces the matrix.
template <typename Scalar>
void bordered_matches_dense(std::uint64_t seed, double tolerance) {
  std::mt19937_64 rng(seed);
  const long n = arms::test::scaled(2000);
  double worst_solve = 0.0, worst_rebuild = 0.0;
  for (long trial = 0; trial < n; ++trial) {
    const bool conditioned = trial % 2 == 0;
    Square<Scalar, 9> a;
    Scalar lambda;
    if (conditioned) {  // B B^T + I: condition number below ~40
      Square<Scalar, 9> b;
      for (int r = 0; r < 9; ++r) {
        for (int c = 0; c < 9; ++c) b(r, c) = uniform<Scalar>(rng, -1.0, 1.0);
      }
      lambda = Scalar(1);
      a = b * b.transpose() / Scalar(3);
      a.diagonal().array() += lambda;
    } else {  // the solver's systems, lambda in [1e-3, 1]
      lambda = static_cast<Scalar>(std::pow(10.0, uniform<double>(rng, -3.0, 0.0)));
      a = damped_normal<Scalar>(rng, lambda);
    }
    const int extra = static_cast<int>(trial % 4);
    BorderedLdlt<Scalar, 9> f(lambda);
    f.factor(Square<Scalar, 6>(a.template topLeftCorner<6, 6>()));
    for (int r = 6; r < 6 + extra; ++r) f.append(a.row(r));
    ASSERT_EQ(f.size(), 6 + extra);
    Eigen::Matrix<Scalar, 9, 1> b;
    for (int r = 0; r < 9; ++r) b[r] = uniform<Scalar>(rng, -1.0, 1.0);
    const int m = 6 + extra;
    // Oracle: dense LU in double of the leading m x m block (independent of the scalar type tested).
    const Eigen::MatrixXd dense = a.template cast<double>().topLeftCorner(m, m);
    const Eigen::VectorXd expected = dense.fullPivLu().solve(b.template cast<double>().head(m));
    const Eigen::Matrix<Scalar, 9, 1> x = f.solve(b);
    const double cond = dense.jacobiSvd().singularValues()(0) / dense.jacobiSvd().singularValues()(m - 1);
    const double scale = cond * expected.norm();
    for (int r = 0; r < m; ++r) {
      const double e = std::fabs(static_cast<double>(x[r]) - expected[r]) / scale;
      worst_solve = std::max(worst_solve, e);
      ASSERT_LE(e, tolerance) << "trial " << trial << " row " << r;
    }
    for (int r = m; r < 9; ++r) ASSERT_TRUE(std::fpclassify(x[r]) == FP_ZERO && !std::signbit(x[r]));  // beyond size(): +0
    if (extra == 0) {  // the fixed-size solve of the leading block gives the same numbers
      const Eigen::Matrix<Scalar, 6, 1> x6 = f.solve(Eigen::Matrix<Scalar, 6, 1>(b.template head<6>()));
      for (int r = 0; r < 6; ++r) {
        if (fuses_multiply_add()) {  // the two instantiations may fuse different operations
          ASSERT_LE(std::fabs(static_cast<double>(x6[r]) - static_cast<double>(x[r])) / scale, tolerance);
        } else {
          ASSERT_EQ(x6[r], x[r]);
        }
      }
    }
    // L D L^T == a (no pivot is floored: these SPD matrices have eigenvalues >= lambda). Bound: Cholesky's
    // |L D L^T - A| <= gamma_(n+1) sqrt(a_ii a_jj), gamma_10 ~ 10 eps.
    const Eigen::MatrixXd rebuilt =
        m == 6 ? Eigen::MatrixXd(reconstruct<Scalar, 6>(f).template cast<double>())
               : (m == 7 ? Eigen::MatrixXd(reconstruct<Scalar, 7>(f).template cast<double>())
                         : (m == 8 ? Eigen::MatrixXd(reconstruct<Scalar, 8>(f).template cast<double>())
                                   : Eigen::MatrixXd(reconstruct<Scalar, 9>(f).template cast<double>())));
    const double rebuild = (rebuilt - dense).cwiseAbs().maxCoeff() / dense.cwiseAbs().maxCoeff();
    worst_rebuild = std::max(worst_rebuild, rebuild);
    ASSERT_LE(rebuild, 100.0 * static_cast<double>(std::numeric_limits<Scalar>::epsilon())) << "trial " << trial;
  }
  std::printf("worst |x - x_LU| / (cond |x|): %.3g, worst |L D L^T - A| / |A|: %.3g\n", worst_solve, worst_rebuild);
}

TEST(BorderedLdlt, MatchesDenseSolverDouble) { bordered_matches_dense<double>(arms::test::kSeed + 301, 1e-13); }
TEST(BorderedLdlt, MatchesDenseSolverFloat) { bordered_matches_dense<float>(arms::test::kSeed + 302, 1e-4); }

// factor<6>() and six append() calls give the same factorisation (to rounding: the sums are ordered alike).
TEST(BorderedLdlt, FactorEqualsAppendedRows) {
  std::mt19937_64 rng(arms::test::kSeed + 303);
  for (long trial = 0; trial < arms::test::scaled(500); ++trial) {
    const double lambda = std::pow(10.0, uniform<double>(rng, -6.0, 0.0));
    const Square<double, 9> a = damped_normal<double>(rng, lambda);
    BorderedLdlt<double, 9> once(lambda), rows(lambda);
    once.factor(Square<double, 6>(a.topLeftCorner<6, 6>()));
    for (int r = 0; r < 6; ++r) rows.append(a.row(r));
    for (int i = 0; i < 6; ++i) {
      ASSERT_NEAR(once.d(i), rows.d(i), 1e-12 * a.cwiseAbs().maxCoeff());
      for (int j = 0; j < i; ++j) ASSERT_NEAR(once.l(i, j), rows.l(i, j), 1e-9 * (1.0 + std::fabs(rows.l(i, j))));
    }
  }
}

// Rank-deficient J (rank 0..8: rows weighted to nothing, as a frozen joint gives) with O(1) entries and the
// solver's damping 1e-9: pivots whose exact value is lambda come out as lambda +- rounding (~ n eps |a|,
// far below lambda / 2 ... or at it); the floor keeps every pivot >= lambda / 2 and the answer finite, and
// the solution still solves the damped system (residual against the matrix, relative to |a| |x|).
TEST(BorderedLdlt, FlooredPivotsKeepTheAnswerFinite) {
  std::mt19937_64 rng(arms::test::kSeed + 304);
  double worst = 0.0;
  for (long trial = 0; trial < arms::test::scaled(2000); ++trial) {
    const int rank = static_cast<int>(trial % 9);
    Eigen::Matrix<double, 9, 8> j = Eigen::Matrix<double, 9, 8>::Zero();
    for (int r = 0; r < 9; ++r) {
      for (int c = 0; c < rank; ++c) j(r, c) = uniform<double>(rng, -1.0, 1.0);
    }
    const double lambda = 1e-9;
    Square<double, 9> a = j * j.transpose();
    a.diagonal().array() += lambda;
    BorderedLdlt<double, 9> f(lambda);
    f.factor(Square<double, 6>(a.topLeftCorner<6, 6>()));
    for (int r = 6; r < 9; ++r) f.append(a.row(r));
    Eigen::Matrix<double, 9, 1> b;
    for (int r = 0; r < 9; ++r) b[r] = uniform<double>(rng, -1.0, 1.0);
    const Eigen::Matrix<double, 9, 1> x = f.solve(b);
    for (int i = 0; i < 9; ++i) {
      ASSERT_GE(f.d(i), 0.5 * lambda);
      ASSERT_TRUE(std::isfinite(x[i]));
    }
    // Backward error: cond(a) reaches 1e10 here, the residual is what the floor keeps small.
    const double residual = (a * x - b).norm() / (a.norm() * x.norm() + b.norm());
    worst = std::max(worst, residual);
    ASSERT_LE(residual, 1e-10) << "rank " << rank;
  }
  std::printf("worst relative residual |A x - b| / (|A| |x| + |b|): %.3g\n", worst);
}

TEST(BorderedLdlt, IsNoexcept) {
  BorderedLdlt<double, 9> f(1.0);
  const Square<double, 6> a = Square<double, 6>::Identity();
  const BorderedLdlt<double, 9>::Row row = BorderedLdlt<double, 9>::Row::Zero();
  const Eigen::Matrix<double, 9, 1> b = Eigen::Matrix<double, 9, 1>::Zero();
  static_assert(noexcept(f.factor(a)), "factor() must be noexcept");
  static_assert(noexcept(f.append(row)), "append() must be noexcept");
  // solve() takes b by value (Eigen's copy is not noexcept): the member's type says it.
  using Solve = Eigen::Matrix<double, 9, 1> (BorderedLdlt<double, 9>::*)(Eigen::Matrix<double, 9, 1>) const noexcept;
  const Solve solve = &BorderedLdlt<double, 9>::solve<9>;
  EXPECT_TRUE((f.*solve)(b).isZero());
  EXPECT_EQ(f.size(), 0);
}

}  // namespace
