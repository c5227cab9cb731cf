// SPDX-License-Identifier: MIT
//! @file
//! A fixed-size L D L^T factorisation of a symmetric positive definite matrix, grown one bordered
//! row at a time: the whole-body solver's step (kinematics/whole_body.hpp) factorises its damped
//! 6x6 normal matrix J W J^T + lambda I and extends it by the rows of the constraints a step would
//! cross, without refactoring the bordered system.
//!
//! ## The factorisation
//! a = L D L^T with L unit lower triangular and D diagonal. Row n needs only the rows before it:
//! @code
//!   l_nj d_j = a_nj - sum_{k<j} (l_nk d_k) l_jk      (j < n)
//!   d_n      = a_nn - sum_{j<n} (l_nj d_j) l_nj
//! @endcode
//! so a bordered matrix [a b; b^T c] extends the factorisation of a by one row (append()).
//! No pivoting, no sqrt, one division per row, no heap (at most Max rows). Without pivoting this
//! is exact arithmetic's Cholesky in another form: every pivot d_n of an SPD matrix is positive
//! (it is the Schur complement of the leading block). Rounding can drive a pivot of a nearly
//! singular row to 0 or below; a pivot <= floor / 2 is replaced by `floor` (the caller's lower bound
//! of the matrix's eigenvalues in exact arithmetic, e.g. the damping lambda of a + lambda I), so
//! |1 / d_n| <= 2 / floor and the solve stays finite while the pivots' rounding (about n eps max|a|)
//! stays well below the floor: the whole-body step's |a| of order 1 to 10 and lambda = 1e-9 leave
//! five orders of magnitude (tests: rank-deficient systems of that kind).
//!
//! Eigen's pivoting LDLT of a fixed 6x6 runs its blocked dynamic-size kernels: slower at this size.
#pragma once

#include "arms/config.hpp"

#include <Eigen/Core>

namespace arms::kinematics::detail {

//! L D L^T of an SPD matrix of at most `Max` rows, grown one row at a time (file comment).
template <typename Scalar, int Max>
class BorderedLdlt {
 public:
  static constexpr int kMax = Max;
  using Row = Eigen::Matrix<Scalar, 1, Max>;

  //! @param pivot_floor a pivot <= pivot_floor / 2 is set to pivot_floor (> 0; file comment)
  explicit BorderedLdlt(Scalar pivot_floor) noexcept : floor_(pivot_floor) {}

  //! Number of rows factorised.
  [[nodiscard]] int size() const noexcept { return n_; }

  //! Factorises the first N rows at once from `a` (its lower triangle is read), replacing any
  //! earlier rows. Column by column: w_k = l_jk d_k, d_j = a_jj - sum_k w_k l_jk,
  //! l_ij = (a_ij - sum_k l_ik w_k) / d_j (k < j): the same L D L^T as N append() calls (to rounding),
  //! with a fixed trip count the compiler unrolls.
  template <int N>
  void factor(const Eigen::Matrix<Scalar, N, N>& a) noexcept {
    static_assert(N >= 1 && N <= Max, "at most Max rows");
    Eigen::Matrix<Scalar, N, 1> w;
    for (int j = 0; j < N; ++j) {
      Scalar dj = a(j, j);
      for (int k = 0; k < j; ++k) {
        w[k] = l_(j, k) * d_[k];
        dj -= w[k] * l_(j, k);
      }
      set_pivot(j, dj);
      for (int i = j + 1; i < N; ++i) {
        Scalar v = a(i, j);
        for (int k = 0; k < j; ++k) v -= l_(i, k) * w[k];
        l_(i, j) = v * inv_d_[j];
      }
    }
    n_ = N;
  }

  //! Appends row n = size() of the matrix: a(n, j) for j <= n (entries beyond n are not read).
  //! Precondition: size() < Max.
  void append(const Row& a) noexcept {
    const int n = n_;
    Eigen::Matrix<Scalar, Max, 1> w;  // w_j = l_nj d_j
    Scalar dn = a[n];
    for (int j = 0; j < n; ++j) {
      Scalar v = a[j];
      for (int k = 0; k < j; ++k) v -= w[k] * l_(j, k);
      w[j] = v;
      const Scalar lnj = v * inv_d_[j];
      l_(n, j) = lnj;
      dn -= v * lnj;
    }
    set_pivot(n, dn);
    n_ = n + 1;
  }

  //! x = a^-1 b for the rows factorised. `Rows` < Max: b holds exactly the first Rows rows
  //! (precondition: size() >= Rows; a fixed trip count). `Rows` == Max: the first size() rows are
  //! solved, entries of b beyond them are ignored and returned as 0.
  template <int Rows>
  [[nodiscard]] Eigen::Matrix<Scalar, Rows, 1> solve(Eigen::Matrix<Scalar, Rows, 1> b) const noexcept {
    static_assert(Rows >= 1 && Rows <= Max, "at most Max rows");
    const int n = Rows < Max ? Rows : n_;
    for (int i = n; i < Rows; ++i) b[i] = Scalar(0);
    for (int i = 0; i < n; ++i) {  // L z = b
      for (int k = 0; k < i; ++k) b[i] -= l_(i, k) * b[k];
    }
    for (int i = 0; i < n; ++i) b[i] *= inv_d_[i];  // D y = z
    for (int i = n - 1; i >= 0; --i) {              // L^T x = y
      for (int k = i + 1; k < n; ++k) b[i] -= l_(k, i) * b[k];
    }
    return b;
  }

  //! L's entry (i, j), j < i < size() (the unit diagonal and the upper triangle are not stored).
  [[nodiscard]] Scalar l(int i, int j) const noexcept { return l_(i, j); }
  //! D's entry i < size() (after the floor).
  [[nodiscard]] Scalar d(int i) const noexcept { return d_[i]; }

 private:
  void set_pivot(int j, Scalar dj) noexcept {
    d_[j] = dj > Scalar(0.5) * floor_ ? dj : floor_;
    inv_d_[j] = Scalar(1) / d_[j];
  }

  Eigen::Matrix<Scalar, Max, Max> l_;  // strict lower triangle: L
  Eigen::Matrix<Scalar, Max, 1> d_;
  Eigen::Matrix<Scalar, Max, 1> inv_d_;
  Scalar floor_;
  int n_ = 0;
};

}  // namespace arms::kinematics::detail
