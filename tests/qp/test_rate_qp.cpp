// SPDX-License-Identifier: MIT
// Tests of arms/qp/rate_qp.hpp against an independent brute-force oracle
// (tests/support/qp_oracle.hpp: every working set of at most N rows, solved
// through its KKT system in long double, in the original variables e_h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>

#include "arms/detail/exact_compare.hpp"
#include "arms/qp/rate_qp.hpp"
#include "support/qp_oracle.hpp"
#include "support/test_config.hpp"

namespace {

namespace qp = arms::qp;
namespace oracle = arms::test::qp_oracle;
using oracle::Real;

template <typename Scalar, std::size_t N>
using Problem = qp::RateQpProblem<Scalar, N>;
template <typename Scalar, std::size_t N>
using Solution = qp::RateQpSolution<Scalar, N>;

template <typename T>
constexpr std::size_t idx(T i) {
  return static_cast<std::size_t>(i);
}

// ---------------------------------------------------------------------------
// Realistic data (control-spec.md): T = 0.5 ms, |v| <= 14.97 rad/s, |a| <= 200 rad/s^2.
constexpr double kPeriod = 0.5e-3;
constexpr double kVelocityLimit = 14.97;
constexpr double kAccelerationLimit = 200.0;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}
int pick(std::mt19937_64& rng, int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }
double signed_log_uniform(std::mt19937_64& rng, double lo, double hi) {
  const double magnitude = log_uniform(rng, lo, hi);
  return pick(rng, 2) == 0 ? magnitude : -magnitude;
}

//! Random asymmetric limits around the nominal ones (sometimes symmetric, sometimes very lopsided).
template <std::size_t N>
void random_limits(std::mt19937_64& rng, Problem<double, N>& q) {
  double v_lo = kVelocityLimit, v_hi = kVelocityLimit, a_lo = kAccelerationLimit, a_hi = kAccelerationLimit;
  switch (pick(rng, 4)) {
    case 0:  // nominal, symmetric
      break;
    case 1:  // mildly asymmetric
      v_lo *= uniform(rng, 0.5, 1.5), v_hi *= uniform(rng, 0.5, 1.5);
      a_lo *= uniform(rng, 0.5, 1.5), a_hi *= uniform(rng, 0.5, 1.5);
      break;
    case 2:  // one side of each limit 10x to 100x tighter
      (pick(rng, 2) == 0 ? v_lo : v_hi) *= uniform(rng, 0.01, 0.1);
      (pick(rng, 2) == 0 ? a_lo : a_hi) *= uniform(rng, 0.01, 0.1);
      break;
    default:  // anything from 1/20 to 3 times nominal
      v_lo *= log_uniform(rng, 0.05, 3.0), v_hi *= log_uniform(rng, 0.05, 3.0);
      a_lo *= log_uniform(rng, 0.05, 3.0), a_hi *= log_uniform(rng, 0.05, 3.0);
      break;
  }
  q.step_min = -kPeriod * v_lo;
  q.step_max = kPeriod * v_hi;
  q.curvature_min = -kPeriod * kPeriod * a_lo;
  q.curvature_max = kPeriod * kPeriod * a_hi;
}

template <std::size_t N>
void random_weights(std::mt19937_64& rng, Problem<double, N>& q) {
  for (double& w : q.weight) w = log_uniform(rng, 0.01, 100.0);
  if (pick(rng, 2) == 0) q.weight[0] = 1.0;  // the spec's w_0
}

//! A random instance: realistic limits, ref1 - ref2 anywhere in [step_min, step_max], commands around
//! the reference with steps from 1e-9 rad to 5 rad (or a feasible command nudged just outside one row).
template <std::size_t N>
Problem<double, N> random_problem(std::mt19937_64& rng) {
  constexpr int kN = static_cast<int>(N);
  Problem<double, N> q;
  random_limits(rng, q);
  random_weights(rng, q);
  q.ref2 = uniform(rng, -6.0, 6.0);
  q.ref1 = q.ref2 + uniform(rng, q.step_min, q.step_max);
  const double p = q.ref1 - q.ref2;
  switch (pick(rng, 5)) {
    case 0: {  // constant-velocity command, up to 1.5x too fast, plus noise
      const double v = uniform(rng, 1.5 * q.step_min, 1.5 * q.step_max);
      for (int h = 0; h < kN; ++h) q.command[idx(h)] = q.ref1 + (h + 1) * v + signed_log_uniform(rng, 1e-12, 1e-4);
      break;
    }
    case 1: {  // step away from the extrapolated reference
      const double step = signed_log_uniform(rng, 1e-9, 5.0);
      for (int h = 0; h < kN; ++h) q.command[idx(h)] = q.ref1 + (h + 1) * p + step;
      break;
    }
    case 2: {  // step at a random sample
      const int at = pick(rng, kN);
      const double step = signed_log_uniform(rng, 1e-9, 5.0);
      for (int h = 0; h < kN; ++h) q.command[idx(h)] = q.ref1 + (h + 1) * p + (h >= at ? step : 0.0);
      break;
    }
    case 3: {  // independent offsets
      for (int h = 0; h < kN; ++h) q.command[idx(h)] = q.ref1 + signed_log_uniform(rng, 1e-9, 5.0);
      break;
    }
    default: {  // a feasible command, one sample nudged by 1e-12 .. 1e-5 rad (just inside or outside)
      double previous = p, angle = q.ref1;
      for (int h = 0; h < kN; ++h) {
        const double lo = std::max(q.step_min, previous + q.curvature_min);
        const double hi = std::min(q.step_max, previous + q.curvature_max);
        const double u = uniform(rng, lo, hi);
        angle += u;
        q.command[idx(h)] = angle;
        previous = u;
      }
      q.command[idx(pick(rng, kN))] += signed_log_uniform(rng, 1e-12, 1e-5);
      break;
    }
  }
  return q;
}

// ---------------------------------------------------------------------------
// Degenerate instances on a dyadic grid: every bound, reference and command is an integer multiple of
// 2^-20 rad, so sums like ref1 + step_max or u + curvature_min are exact and ties are exact ties.
constexpr double kGrid = 0x1p-20;

double grid(std::mt19937_64& rng, long lo, long hi) {
  return kGrid * static_cast<double>(std::uniform_int_distribution<long>(lo, hi)(rng));
}

template <std::size_t N>
Problem<double, N> degenerate_problem(std::mt19937_64& rng) {
  constexpr int kN = static_cast<int>(N);
  Problem<double, N> q;
  // Limits ~ 7.5e-3 rad and ~ 5e-5 rad as in the spec: symmetric, asymmetric or very asymmetric.
  q.step_max = grid(rng, 3000, 9000);
  switch (pick(rng, 3)) {
    case 0:
      q.step_min = -q.step_max;
      break;
    case 1:
      q.step_min = -grid(rng, 3000, 9000);
      break;
    default:
      q.step_min = -grid(rng, 30, 300);
      break;
  }
  if (pick(rng, 4) == 0) {  // mirror: the tight side on top
    const double top = -q.step_min;
    q.step_min = -q.step_max;
    q.step_max = top;
  }
  q.curvature_max = grid(rng, 16, 128);
  switch (pick(rng, 3)) {
    case 0:
      q.curvature_min = -q.curvature_max;
      break;
    case 1:
      q.curvature_min = -grid(rng, 16, 128);
      break;
    default:
      q.curvature_min = -grid(rng, 1, 8);
      break;
  }
  if (pick(rng, 4) == 0) {
    const double top = -q.curvature_min;
    q.curvature_min = -q.curvature_max;
    q.curvature_max = top;
  }

  switch (pick(rng, 3)) {
    case 0:
      for (double& w : q.weight) w = 1.0;
      break;
    case 1:
      for (double& w : q.weight) w = std::ldexp(1.0, pick(rng, 13) - 6);  // 2^-6 .. 2^6
      break;
    default:
      for (double& w : q.weight) w = log_uniform(rng, 0.01, 100.0);
      break;
  }

  // ref1 - ref2: on a velocity bound, one or more curvature steps inside it, zero, or anywhere on the grid.
  const long k = 1 + pick(rng, 3);
  double p = 0.0;
  switch (pick(rng, 7)) {
    case 0:
      p = q.step_max;
      break;
    case 1:
      p = q.step_min;
      break;
    case 2:
      p = std::max(q.step_min, q.step_max - static_cast<double>(k) * q.curvature_max);
      break;
    case 3:
      p = std::min(q.step_max, q.step_min - static_cast<double>(k) * q.curvature_min);
      break;
    case 4:
      p = 0.0;
      break;
    default:
      p = grid(rng, std::lround(q.step_min / kGrid), std::lround(q.step_max / kGrid));
      break;
  }
  q.ref2 = grid(rng, -(1L << 22), 1L << 22);
  q.ref1 = q.ref2 + p;

  // Command differences built from the bounds: exactly on them, integer multiples of them, huge steps.
  double previous = p, angle = q.ref1;
  for (int h = 0; h < kN; ++h) {
    double d = 0.0;
    const double m = static_cast<double>(1 + pick(rng, 3));
    switch (pick(rng, 12)) {
      case 0:
        d = q.step_max;
        break;
      case 1:
        d = q.step_min;
        break;
      case 2:
        d = previous + q.curvature_max;
        break;
      case 3:
        d = previous + q.curvature_min;
        break;
      case 4:
        d = previous + m * q.curvature_max;
        break;
      case 5:
        d = previous + m * q.curvature_min;
        break;
      case 6:
        d = (1.0 + m) * q.step_max;
        break;
      case 7:
        d = (1.0 + m) * q.step_min;
        break;
      case 8:
        d = pick(rng, 2) == 0 ? 10.0 : -10.0;
        break;  // huge step
      case 9:
        d = previous;
        break;  // keep the command velocity
      case 10:
        d = 0.0;
        break;  // command equal to the previous one
      default:
        d = grid(rng, std::lround(2 * q.step_min / kGrid), std::lround(2 * q.step_max / kGrid));
        break;
    }
    angle += d;
    q.command[idx(h)] = angle;
    previous = d;
  }
  if (pick(rng, 8) == 0) q.command.fill(q.ref1);  // commands equal to the reference
  return q;
}

// ---------------------------------------------------------------------------
// Diagnostics

template <typename Scalar, std::size_t N>
std::string describe(const Problem<Scalar, N>& q) {
  constexpr int kN = static_cast<int>(N);
  std::ostringstream os;
  os << std::hexfloat << "RateQpProblem<" << (sizeof(Scalar) == sizeof(float) ? "float" : "double") << ", " << N
     << ">{{";
  for (int h = 0; h < kN; ++h) os << (h ? ", " : "") << q.command[idx(h)];
  os << "}, " << q.ref1 << ", " << q.ref2 << ", {";
  for (int h = 0; h < kN; ++h) os << (h ? ", " : "") << q.weight[idx(h)];
  os << "}, " << q.step_min << ", " << q.step_max << ", " << q.curvature_min << ", " << q.curvature_max << "}";
  return os.str();
}

template <typename Scalar, std::size_t N>
std::string describe(const Solution<Scalar, N>& s, const oracle::Result<N>& o) {
  std::ostringstream os;
  os.precision(std::numeric_limits<Real>::max_digits10);
  os << "\n  solver phi =";
  for (const Scalar v : s.phi) os << ' ' << static_cast<Real>(v);
  os << "  status " << static_cast<int>(s.status) << "  active " << std::bitset<4 * N>(s.active_rows);
  os << "\n  oracle phi =";
  for (const Real v : o.phi) os << ' ' << v;
  os << "  working set " << std::bitset<4 * N>(o.working_set) << "  multipliers";
  for (const Real l : o.multiplier) os << ' ' << static_cast<double>(l);
  os << "  kkt points " << o.kkt_points;
  return os.str();
}

//! Largest observed errors, printed at the end of each randomized test.
struct Tally {
  long instances = 0;
  long unmodified = 0;
  long modified = 0;
  Real max_error = 0;      // max |phi_solver - phi_oracle| / scale
  Real max_violation = 0;  // max row violation / scale
  Real max_spread = 0;     // max oracle KKT spread / scale
  int max_active = 0;

  void print(const char* name) const {
    std::cout << "[  stats   ] " << name << ": " << instances << " instances (" << unmodified << " unmodified, "
              << modified << " modified), max |phi - oracle| / scale = " << static_cast<double>(max_error)
              << ", max row violation / scale = " << static_cast<double>(max_violation)
              << ", max oracle spread / scale = " << static_cast<double>(max_spread)
              << ", max active rows = " << max_active << '\n';
  }
};

// ---------------------------------------------------------------------------
// Checks

//! Tolerance on row satisfaction, relative to the angle scale: 4 eps. The solver forms
//! phi_h = phi_{h-1} + u_h with u_h exactly inside its bounds; each addition rounds by at most
//! eps * |phi| / 2 (|phi| <= scale up to the few small steps), so a velocity row is off by <= 1/2 ulp
//! and an acceleration row by <= 1 ulp of the angles: 4 eps * scale leaves a factor >= 2 of margin.
template <typename Scalar>
constexpr Real kRowTolerance = 4 * static_cast<Real>(std::numeric_limits<Scalar>::epsilon());

//! Every row holds to rounding.
template <typename Scalar, std::size_t N>
::testing::AssertionResult satisfies_rows(const Problem<Scalar, N>& q, const Solution<Scalar, N>& s,
                                          Tally* tally = nullptr) {
  constexpr int kN = static_cast<int>(N);
  const Real scale = oracle::angle_scale(q);
  const auto slack = oracle::row_slacks(q, s.phi);
  for (int i = 0; i < 4 * kN; ++i) {
    if (!std::isfinite(slack[idx(i)])) return ::testing::AssertionFailure() << "non-finite phi";
    const Real violation = std::max(Real(0), -slack[idx(i)]) / scale;
    if (tally) tally->max_violation = std::max(tally->max_violation, violation);
    if (violation > kRowTolerance<Scalar>) {
      return ::testing::AssertionFailure()
             << "row " << i << " violated by " << static_cast<double>(violation) << " * scale";
    }
  }
  return ::testing::AssertionSuccess();
}

struct Tolerance {
  Real phi;            // |phi_solver - phi_oracle| <= phi * scale
  bool nondegenerate;  // at most N rows may be active
};

//! Random data is nondegenerate (at most N active rows) unless the curvature limits are symmetric: then
//! (u - a) + a == u exactly in floating point, so decelerating from a velocity bound and accelerating
//! back lands on it again with the velocity and the acceleration row tied.
template <typename Scalar, std::size_t N>
bool generic(const Problem<Scalar, N>& q) {
  return q.curvature_min != -q.curvature_max;
}

//! Compares one solve with the oracle: the oracle's own consistency, the optimum, the status, the rows and
//! the active-row mask.
template <typename Scalar, std::size_t N>
::testing::AssertionResult agrees_with_oracle(const Problem<Scalar, N>& q, const Tolerance& tolerance, Tally& tally) {
  constexpr int kN = static_cast<int>(N);
  const Solution<Scalar, N> s = qp::solve(q);
  const oracle::Result<N> o = oracle::solve(q);
  const Real scale = oracle::angle_scale(q);
  ++tally.instances;

  // 1. The oracle: a KKT point exists (the instances are feasible), all KKT points coincide, and the
  //    best primally feasible candidate (multipliers ignored) is that same point.
  if (!o.found) return ::testing::AssertionFailure() << "oracle found no KKT point" << describe(s, o);
  tally.max_spread = std::max(tally.max_spread, o.kkt_spread / scale);
  if (o.kkt_spread > 1e-13L * scale) {
    return ::testing::AssertionFailure() << "oracle KKT points disagree by " << static_cast<double>(o.kkt_spread)
                                         << describe(s, o);
  }
  for (int h = 0; h < kN; ++h) {
    if (std::fabs(o.primal_best_phi[idx(h)] - o.phi[idx(h)]) > 1e-13L * scale) {
      return ::testing::AssertionFailure()
             << "oracle: lowest-objective feasible candidate is not the KKT point" << describe(s, o);
    }
  }

  // 2. The optimum.
  for (int h = 0; h < kN; ++h) {
    const Real error = std::fabs(static_cast<Real>(s.phi[idx(h)]) - o.phi[idx(h)]) / scale;
    tally.max_error = std::max(tally.max_error, error);
    if (!(error <= tolerance.phi)) {
      return ::testing::AssertionFailure()
             << "phi[" << h << "] off by " << static_cast<double>(error) << " * scale" << describe(s, o);
    }
  }

  // 3. The status: kUnmodified with phi == c bit for bit when e = 0 is feasible by a margin that no
  //    rounding of the solver's differences can erase, kModified when it is clearly infeasible.
  Real zero_slack = std::numeric_limits<Real>::infinity();
  {
    std::array<Real, N> c{};
    for (int h = 0; h < kN; ++h) c[idx(h)] = static_cast<Real>(q.command[idx(h)]);
    for (const Real v : oracle::row_slacks(q, c)) zero_slack = std::min(zero_slack, v);
  }
  const Real margin = 16 * static_cast<Real>(std::numeric_limits<Scalar>::epsilon()) * scale;
  if (zero_slack >= margin) {
    if (s.status != qp::RateQpStatus::kUnmodified)
      return ::testing::AssertionFailure() << "e = 0 feasible but status not kUnmodified" << describe(s, o);
    for (int h = 0; h < kN; ++h) {
      if (!(s.phi[idx(h)] == q.command[idx(h)]))
        return ::testing::AssertionFailure() << "pass-through is not bit-exact" << describe(s, o);
    }
  } else if (zero_slack <= -margin) {
    if (s.status != qp::RateQpStatus::kModified)
      return ::testing::AssertionFailure() << "e = 0 infeasible but status not kModified" << describe(s, o);
  } else if (s.status == qp::RateQpStatus::kInfeasible) {
    return ::testing::AssertionFailure() << "feasible instance reported kInfeasible" << describe(s, o);
  }
  (s.status == qp::RateQpStatus::kUnmodified ? tally.unmodified : tally.modified) += 1;

  // 4. Every row holds to rounding.
  if (auto rows = satisfies_rows(q, s, &tally); !rows) return rows << describe(s, o);

  // 5. The active-row mask: every reported row holds with equality to rounding, and every row with a clearly
  //    positive oracle multiplier is reported (such a row binds at the optimum whatever the rounding).
  //    "Clearly": above 1e-9 of the largest multiplier (the oracle's own rounding is far below) and above
  //    the change that rounding the data by eps * scale can make to a multiplier (a multiplier is a
  //    gradient of f, |grad f| <= 8 w_max |e|, so 64 w_max eps scale), below which a row is only
  //    marginally binding and a solver working in Scalar may legitimately land just off it.
  const auto slack = oracle::row_slacks(q, s.phi);
  const Real multiplier_max = *std::max_element(o.multiplier.begin(), o.multiplier.end());
  const Real weight_max = static_cast<Real>(*std::max_element(q.weight.begin(), q.weight.end()));
  const Real multiplier_floor = std::max(
      1e-9L * multiplier_max, 64 * weight_max * static_cast<Real>(std::numeric_limits<Scalar>::epsilon()) * scale);
  for (int i = 0; i < 4 * kN; ++i) {
    const bool reported = ((s.active_rows >> i) & 1u) != 0;
    if (reported && std::fabs(slack[idx(i)]) > kRowTolerance<Scalar> * scale) {
      return ::testing::AssertionFailure() << "row " << i << " reported active but has slack "
                                           << static_cast<double>(slack[idx(i)]) << describe(s, o);
    }
    if (!reported && o.multiplier[idx(i)] > multiplier_floor) {
      return ::testing::AssertionFailure()
             << "row " << i << " binds (multiplier " << static_cast<double>(o.multiplier[idx(i)])
             << ") but is not reported" << describe(s, o);
    }
  }
  const int active = static_cast<int>(std::bitset<32>(s.active_rows).count());
  tally.max_active = std::max(tally.max_active, active);
  if (tolerance.nondegenerate && active > kN) {
    return ::testing::AssertionFailure() << active << " rows active in a nondegenerate instance" << describe(s, o);
  }
  return ::testing::AssertionSuccess();
}

//! Agreement with the oracle in double: 1e-12 of the angle scale. The solver's own rounding is a few ulp of
//! the angles (the printed statistics show <= ~1e-15); the bound leaves room for ill-conditioned weights
//! (ratio 1e4) yet is 4 orders of magnitude below the smallest bound (curvature ~ 5e-5 rad * 1e-2).
constexpr Real kDoubleTolerance = 1e-12L;

template <std::size_t N>
void run_random(long count, std::uint64_t seed, const char* name) {
  std::mt19937_64 rng(seed);
  Tally tally;
  for (long n = 0; n < count; ++n) {
    const Problem<double, N> q = random_problem<N>(rng);
    ASSERT_TRUE(agrees_with_oracle(q, {kDoubleTolerance, generic(q)}, tally))
        << "instance " << n << ": " << describe(q);
  }
  tally.print(name);
  // The mix must exercise both the pass-through and the optimisation.
  EXPECT_GT(tally.unmodified, count / 20);
  EXPECT_GT(tally.modified, count / 2);
}

// ---------------------------------------------------------------------------
// The oracle itself

// N = 1 has a closed form: phi_0 = clamp(c_0, ref1 + max(step_min, p + curvature_min),
// ref1 + min(step_max, p + curvature_max)).
TEST(RateQpOracle, MatchesClosedFormForOneStep) {
  std::mt19937_64 rng(arms::test::kSeed + 1);
  for (long n = 0; n < arms::test::scaled(2000); ++n) {
    const Problem<double, 1> q = random_problem<1>(rng);
    const oracle::Result<1> o = oracle::solve(q);
    ASSERT_TRUE(o.found) << describe(q);
    const Real ref1 = q.ref1, p = static_cast<Real>(q.ref1) - static_cast<Real>(q.ref2);
    const Real lo = ref1 + std::max(static_cast<Real>(q.step_min), p + static_cast<Real>(q.curvature_min));
    const Real hi = ref1 + std::min(static_cast<Real>(q.step_max), p + static_cast<Real>(q.curvature_max));
    const Real expected = std::clamp(static_cast<Real>(q.command[0]), lo, hi);
    ASSERT_NEAR(static_cast<double>(o.phi[0]), static_cast<double>(expected),
                1e-15 * static_cast<double>(oracle::angle_scale(q)))
        << describe(q);
  }
}

// ---------------------------------------------------------------------------
// 2. Random instances against the oracle

TEST(RateQp, MatchesOracleOnRandomInstancesN3) {
  run_random<3>(arms::test::scaled(20000), arms::test::kSeed + 3, "N=3");
}
TEST(RateQp, MatchesOracleOnRandomInstancesN1) {
  run_random<1>(arms::test::scaled(2000), arms::test::kSeed + 4, "N=1");
}
TEST(RateQp, MatchesOracleOnRandomInstancesN2) {
  run_random<2>(arms::test::scaled(5000), arms::test::kSeed + 5, "N=2");
}
TEST(RateQp, MatchesOracleOnRandomInstancesN4) {
  run_random<4>(arms::test::scaled(2000), arms::test::kSeed + 6, "N=4");
}
TEST(RateQp, MatchesOracleOnRandomInstancesN5) { run_random<5>(arms::test::scaled(200), arms::test::kSeed + 7, "N=5"); }

// ---------------------------------------------------------------------------
// 3. Degenerate instances

template <std::size_t N>
void run_degenerate(long count, std::uint64_t seed, const char* name) {
  std::mt19937_64 rng(seed);
  Tally tally;
  for (long n = 0; n < count; ++n) {
    const Problem<double, N> q = degenerate_problem<N>(rng);
    ASSERT_TRUE(agrees_with_oracle(q, {kDoubleTolerance, false}, tally)) << "instance " << n << ": " << describe(q);
  }
  tally.print(name);
  EXPECT_GT(tally.max_active, static_cast<int>(N))
      << "the degenerate generator should produce more than N active rows somewhere";
}

TEST(RateQp, MatchesOracleOnDegenerateInstancesN3) {
  run_degenerate<3>(arms::test::scaled(10000), arms::test::kSeed + 8, "degenerate N=3");
}
TEST(RateQp, MatchesOracleOnDegenerateInstancesN2) {
  run_degenerate<2>(arms::test::scaled(3000), arms::test::kSeed + 9, "degenerate N=2");
}
TEST(RateQp, MatchesOracleOnDegenerateInstancesN4) {
  run_degenerate<4>(arms::test::scaled(1000), arms::test::kSeed + 10, "degenerate N=4");
}

// Hand-made ties, each named. Limits on the 2^-20 grid so every tie is exact.
constexpr double kTieStep = 7680 * kGrid;     // 7.32e-3 rad, ~14.6 rad/s at T = 0.5 ms
constexpr double kTieCurvature = 52 * kGrid;  // 4.96e-5 rad, ~198 rad/s^2

TEST(RateQp, HandMadeTies) {
  const double vmax = kTieStep;
  const double amax = kTieCurvature;
  const auto make = [&](double p, std::array<double, 3> offsets, double vmin = -kTieStep,
                        double amin = -kTieCurvature) {
    Problem<double, 3> q;
    q.ref2 = 1.25;
    q.ref1 = q.ref2 + p;
    for (int h = 0; h < 3; ++h) q.command[idx(h)] = q.ref1 + offsets[idx(h)];
    q.weight = {1.0, 1.0, 1.0};
    q.step_min = vmin, q.step_max = vmax, q.curvature_min = amin, q.curvature_max = amax;
    return q;
  };
  struct Case {
    const char* what;
    Problem<double, 3> q;
  };
  const Case cases[] = {
      {"at full speed, command 10 rad ahead", make(vmax, {10.0, 10.0, 10.0})},
      {"at full speed, command 10 rad behind", make(vmax, {-10.0, -10.0, -10.0})},
      {"at full reverse speed, command 10 rad ahead", make(-vmax, {10.0, 10.0, 10.0})},
      {"at rest, command 10 rad ahead", make(0.0, {10.0, 10.0, 10.0})},
      {"commands equal to the reference while moving at full speed", make(vmax, {0.0, 0.0, 0.0})},
      {"commands equal to the reference at rest", make(0.0, {0.0, 0.0, 0.0})},
      {"exactly one curvature step below full speed, command ahead (velocity and acceleration rows tie)",
       make(vmax - amax, {10.0, 10.0, 10.0})},
      {"two curvature steps below full speed, command ahead", make(vmax - 2 * amax, {10.0, 10.0, 10.0})},
      {"command on the velocity bound each step", make(vmax, {vmax, 2 * vmax, 3 * vmax})},
      {"command on the velocity bound then one step beyond", make(vmax, {vmax, 2 * vmax, 4 * vmax})},
      {"command on the acceleration bound each step", make(0.0, {amax, 3 * amax, 6 * amax})},
      {"command on the acceleration bound then over it", make(0.0, {amax, 3 * amax, 7 * amax})},
      {"very asymmetric limits, command behind", make(0.0, {-1.0, -1.0, -1.0}, -vmax / 64, -amax / 16)},
      {"very asymmetric limits at the tiny reverse bound",
       make(-vmax / 64, {-1.0, -1.0, -1.0}, -vmax / 64, -amax / 16)},
      {"very asymmetric limits, command ahead", make(0.0, {1.0, 1.0, 1.0}, -vmax / 64, -amax / 16)},
  };
  for (const Case& c : cases) {
    Tally tally;
    EXPECT_TRUE(agrees_with_oracle(c.q, {kDoubleTolerance, false}, tally)) << c.what << ": " << describe(c.q);
  }
}

// The optimum at a kink of the cost-to-go: sample 1 wants to fall far below step_min, so u_1 = step_min and
// u_0 = step_min - curvature_min exactly (the left end of the region where the acceleration row of sample 1
// binds too). Both lower rows of sample 1 bind with positive multipliers (oracle: 1.98 and 0.0099), so
// both must be reported. With these decimals fl(fl(step_min - curvature_min) + curvature_min) is one ulp
// below step_min, so a mask decided by exact comparisons of the rounded bounds misses one of the rows.
TEST(RateQp, ReportsBothRowsAtAKinkDespiteRounding) {
  Problem<double, 2> q;
  q.step_min = -0.005, q.step_max = 0.0075, q.curvature_min = -4.9e-5, q.curvature_max = 5e-5;
  q.ref2 = 0.0;
  q.ref1 = q.step_min;                 // moving at full reverse speed
  q.command = {q.ref1, q.ref1 - 1.0};  // hold, then a 1 rad step down
  q.weight = {1.0, 1.0};
  Tally tally;
  EXPECT_TRUE(agrees_with_oracle(q, {kDoubleTolerance, true}, tally)) << describe(q);
  EXPECT_EQ(qp::solve(q).active_rows,
            qp::row_bit(1, qp::RowKind::kVelocityLower) | qp::row_bit(1, qp::RowKind::kAccelerationLower))
      << describe(q);
}

// ---------------------------------------------------------------------------
// 4. Pass-through and the status

//! Commands whose own differences lie inside every row, by a relative margin `inset` of each interval.
template <std::size_t N>
Problem<double, N> feasible_problem(std::mt19937_64& rng, double inset) {
  constexpr int kN = static_cast<int>(N);
  Problem<double, N> q;
  random_limits(rng, q);
  random_weights(rng, q);
  q.ref2 = uniform(rng, -6.0, 6.0);
  const double p0 = uniform(rng, q.step_min, q.step_max);
  q.ref1 = q.ref2 + p0;
  double previous = q.ref1 - q.ref2, angle = q.ref1;
  for (int h = 0; h < kN; ++h) {
    const double lo = std::max(q.step_min, previous + q.curvature_min);
    const double hi = std::min(q.step_max, previous + q.curvature_max);
    const double u = uniform(rng, lo + inset * (hi - lo), hi - inset * (hi - lo));
    angle += u;
    q.command[idx(h)] = angle;
    previous = q.command[idx(h)] - (h == 0 ? q.ref1 : q.command[idx(h - 1)]);  // the difference as rounded
  }
  return q;
}

TEST(RateQp, PassesFeasibleCommandsThroughBitExact) {
  std::mt19937_64 rng(arms::test::kSeed + 11);
  for (long n = 0; n < arms::test::scaled(5000); ++n) {
    const Problem<double, 3> q = feasible_problem<3>(rng, 1e-3);
    const Solution<double, 3> s = qp::solve(q);
    ASSERT_EQ(s.status, qp::RateQpStatus::kUnmodified) << describe(q);
    for (int h = 0; h < 3; ++h) ASSERT_EQ(s.phi[idx(h)], q.command[idx(h)]) << describe(q);
    ASSERT_EQ(s.active_rows, 0u) << describe(q);
  }
}

// e = 0 exactly on the bounds (grid data): the rows are inclusive, so it still passes through bit for bit.
TEST(RateQp, PassesCommandsOnTheBoundsThroughBitExact) {
  std::mt19937_64 rng(arms::test::kSeed + 12);
  for (long n = 0; n < arms::test::scaled(5000); ++n) {
    Problem<double, 3> q;
    q.step_max = grid(rng, 3000, 9000), q.step_min = -grid(rng, 30, 9000);
    q.curvature_max = grid(rng, 1, 128), q.curvature_min = -grid(rng, 1, 128);
    random_weights(rng, q);
    q.ref2 = grid(rng, -(1L << 22), 1L << 22);
    double previous = pick(rng, 2) == 0 ? q.step_max : q.step_min;
    q.ref1 = q.ref2 + previous;
    double angle = q.ref1;
    for (int h = 0; h < 3; ++h) {
      const double lo = std::max(q.step_min, previous + q.curvature_min);
      const double hi = std::min(q.step_max, previous + q.curvature_max);
      const double u = pick(rng, 2) == 0 ? lo : hi;
      angle += u;
      q.command[idx(h)] = angle;
      previous = u;
    }
    const Solution<double, 3> s = qp::solve(q);
    ASSERT_EQ(s.status, qp::RateQpStatus::kUnmodified) << describe(q);
    for (int h = 0; h < 3; ++h) ASSERT_EQ(s.phi[idx(h)], q.command[idx(h)]) << describe(q);
  }
}

// One command difference pushed 1e-9 .. 1 rad beyond a velocity bound: e = 0 is infeasible, so the status is
// kModified, the answer moves, and it is the optimum.
TEST(RateQp, ReportsModifiedWhenACommandLeavesTheRows) {
  std::mt19937_64 rng(arms::test::kSeed + 13);
  Tally tally;
  const long count = arms::test::scaled(5000);
  for (long n = 0; n < count; ++n) {
    Problem<double, 3> q = feasible_problem<3>(rng, 0.0);
    const int h = pick(rng, 3);
    const double before = h == 0 ? q.ref1 : q.command[idx(h - 1)];
    const double push = log_uniform(rng, 1e-9, 1.0);
    q.command[idx(h)] = before + (pick(rng, 2) == 0 ? q.step_max + push : q.step_min - push);
    const Solution<double, 3> s = qp::solve(q);
    ASSERT_EQ(s.status, qp::RateQpStatus::kModified) << describe(q);
    bool moved = false;
    for (int j = 0; j < 3; ++j) moved = moved || s.phi[idx(j)] != q.command[idx(j)];
    ASSERT_TRUE(moved) << describe(q);
    ASSERT_TRUE(agrees_with_oracle(q, {kDoubleTolerance, generic(q)}, tally)) << describe(q);
  }
  tally.print("modified N=3");
  EXPECT_EQ(tally.modified, count);
}

// ---------------------------------------------------------------------------
// 5. Float: the same rows to float rounding, and the optimum close to the double oracle's on the same
//    (float) data.

//! Agreement of the float solver with the exact optimum of the float data: 16 eps_float * scale
//! (1.9e-6 * scale; about 4% of a nominal curvature step at scale 1). The solver's rounding is that of
//! the differences d = c - ref1 (eps_float * scale / 2 each) carried through the piece offsets w * d and
//! the final sums; observed at most ~1.3 eps_float * scale, so 16 leaves an order of magnitude for
//! unlucky weights. Rows: 4 eps_float * scale (kRowTolerance<float>), the same argument as for double.
constexpr Real kFloatTolerance = 16 * static_cast<Real>(std::numeric_limits<float>::epsilon());

TEST(RateQp, FloatMatchesOracleAndSatisfiesRows) {
  std::mt19937_64 rng(arms::test::kSeed + 14);
  Tally tally;
  for (long n = 0; n < arms::test::scaled(5000); ++n) {
    const Problem<double, 3> d = n % 2 == 0 ? random_problem<3>(rng) : degenerate_problem<3>(rng);
    Problem<float, 3> q;
    for (int h = 0; h < 3; ++h) {
      q.command[idx(h)] = static_cast<float>(d.command[idx(h)]);
      q.weight[idx(h)] = static_cast<float>(d.weight[idx(h)]);
    }
    q.ref1 = static_cast<float>(d.ref1), q.ref2 = static_cast<float>(d.ref2);
    q.step_min = static_cast<float>(d.step_min), q.step_max = static_cast<float>(d.step_max);
    q.curvature_min = static_cast<float>(d.curvature_min), q.curvature_max = static_cast<float>(d.curvature_max);
    ASSERT_TRUE(agrees_with_oracle(q, {kFloatTolerance, false}, tally)) << "instance " << n << ": " << describe(q);
  }
  tally.print("float N=3");
}

// Every row holds to rounding on random and degenerate data for every supported horizon, including the
// long ones the oracle is too slow for.
template <std::size_t N>
void check_rows_hold(long count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (long n = 0; n < count; ++n) {
    const Problem<double, N> q = n % 2 == 0 ? random_problem<N>(rng) : degenerate_problem<N>(rng);
    const Solution<double, N> s = qp::solve(q);
    ASSERT_NE(s.status, qp::RateQpStatus::kInfeasible) << describe(q);
    ASSERT_TRUE(satisfies_rows(q, s)) << describe(q);
  }
}

TEST(RateQp, SatisfiesRowsForEveryHorizon) {
  check_rows_hold<1>(arms::test::scaled(2000), arms::test::kSeed + 15);
  check_rows_hold<2>(arms::test::scaled(2000), arms::test::kSeed + 16);
  check_rows_hold<3>(arms::test::scaled(2000), arms::test::kSeed + 17);
  check_rows_hold<4>(arms::test::scaled(2000), arms::test::kSeed + 18);
  check_rows_hold<5>(arms::test::scaled(2000), arms::test::kSeed + 19);
  check_rows_hold<6>(arms::test::scaled(2000), arms::test::kSeed + 20);
  check_rows_hold<7>(arms::test::scaled(2000), arms::test::kSeed + 21);
}

// ---------------------------------------------------------------------------
// 6. Infeasible state

TEST(RateQp, ReportsInfeasibleStateWithFiniteAnswer) {
  std::mt19937_64 rng(arms::test::kSeed + 22);
  for (long n = 0; n < arms::test::scaled(2000); ++n) {
    Problem<double, 3> q = random_problem<3>(rng);
    // ref1 - ref2 beyond step_max by more than |curvature_min| (or below step_min by more than curvature_max):
    // no phi_0 satisfies both the velocity and the acceleration row of sample 0.
    const double beyond = 1.0 + log_uniform(rng, 1e-6, 1e3);
    const double p = pick(rng, 2) == 0 ? q.step_max - beyond * q.curvature_min : q.step_min - beyond * q.curvature_max;
    q.ref1 = q.ref2 + p;
    const Solution<double, 3> s = qp::solve(q);
    ASSERT_EQ(s.status, qp::RateQpStatus::kInfeasible) << describe(q);
    for (int h = 0; h < 3; ++h) ASSERT_TRUE(std::isfinite(s.phi[idx(h)])) << describe(q);
    // It decelerates within the acceleration rows (those are always satisfiable).
    const auto slack = oracle::row_slacks(q, s.phi);
    for (int h = 0; h < 3; ++h) {
      ASSERT_GE(slack[idx(4 * h + 2)], -kRowTolerance<double> * oracle::angle_scale(q)) << describe(q);
      ASSERT_GE(slack[idx(4 * h + 3)], -kRowTolerance<double> * oracle::angle_scale(q)) << describe(q);
    }
  }
}

// Just outside [step_min, step_max] but within one curvature step the state is still feasible: the solver
// must return the optimum, not kInfeasible.
TEST(RateQp, SolvesSlightlyInvalidButFeasibleState) {
  std::mt19937_64 rng(arms::test::kSeed + 23);
  Tally tally;
  for (long n = 0; n < arms::test::scaled(3000); ++n) {
    Problem<double, 3> q = random_problem<3>(rng);
    const double within = uniform(rng, 0.0, 0.999);
    const double p = pick(rng, 2) == 0 ? q.step_max - within * q.curvature_min : q.step_min - within * q.curvature_max;
    q.ref1 = q.ref2 + p;
    ASSERT_TRUE(agrees_with_oracle(q, {kDoubleTolerance, generic(q)}, tally))
        << "instance " << n << ": " << describe(q);
  }
  tally.print("slightly invalid state N=3");
}


// The N = 3 backward pass (detail::backward3, and detail::Backward3 with the reciprocals that
// detail::Rate3Constants forms once per configuration) against the general one (detail::backward), bit for
// bit, in double and float, on random and degenerate instances (the degenerate ones make the ties and the
// clamped minimisers where the two could part). The oracle tests above check the answer; this one checks
// that the fast pass is the general pass, and that each reciprocal the hard path multiplies by is the
// quotient 1 / slope of the slope the general pass forms (a reciprocal one ulp off leaves the answer within
// the oracle's tolerance, so only this comparison would see it).
template <typename Scalar>
void check_backward3_is_general(long count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (long n = 0; n < count; ++n) {
    const Problem<double, 3> d = n % 2 == 0 ? random_problem<3>(rng) : degenerate_problem<3>(rng);
    std::array<Scalar, 3> diff{}, weight{};
    for (int h = 0; h < 3; ++h) {
      const double before = h == 0 ? d.ref1 : d.command[idx(h - 1)];
      diff[idx(h)] = static_cast<Scalar>(d.command[idx(h)] - before);
      weight[idx(h)] = static_cast<Scalar>(d.weight[idx(h)]);
    }
    const auto vl = static_cast<Scalar>(d.step_min), vh = static_cast<Scalar>(d.step_max);
    const auto al = static_cast<Scalar>(d.curvature_min), ah = static_cast<Scalar>(d.curvature_max);
    std::array<Scalar, 3> fast{}, general{};
    qp::detail::backward3(diff, weight, vl, vh, al, ah, fast);
    qp::detail::backward(diff, weight, vl, vh, al, ah, general);
    qp::RateQpProblem<Scalar, 3> q{};
    q.weight = weight;
    q.step_min = vl;
    q.step_max = vh;
    q.curvature_min = al;
    q.curvature_max = ah;
    const qp::detail::Rate3Constants<Scalar> k(q);
    const qp::detail::Backward3<Scalar> tail(diff[1], diff[2], k.w1, k.w2, k.side_slope, k.flat_slope, k.side_inverse,
                                             k.flat_inverse, k.vl, k.vh, k.al, k.ah);
    const std::array<Scalar, 3> formed_once = {tail.m0(k.w0, k.w0 * diff[0]), tail.m1, tail.m2};
    const auto same = [](Scalar a, Scalar b) { return arms::detail::exactly_equal(a, b) && std::signbit(a) == std::signbit(b); };
    for (int h = 0; h < 3; ++h) {
      ASSERT_TRUE(same(fast[idx(h)], general[idx(h)]))
          << "instance " << n << ", m_" << h << ": " << fast[idx(h)] << " vs " << general[idx(h)] << "\n" << describe(d);
      ASSERT_TRUE(same(formed_once[idx(h)], general[idx(h)]))
          << "instance " << n << ", m_" << h << " from Rate3Constants: " << formed_once[idx(h)] << " vs "
          << general[idx(h)] << "\n" << describe(d);
    }
    // The slopes as the general pass forms them: G_1''s side and flat pieces (shift_and_add adds w_1 to
    // G_2''s slope w_2, or to 0) and G_0''s lines where u_1 is free, held with u_2 free, and both held
    // (argmin_shifted adds w_0 to G_1''s flat and side slopes).
    const Scalar side = weight[2] + weight[1];
    const Scalar flat = Scalar(0) + weight[1];
    const Scalar reciprocals[5] = {Scalar(1) / side, Scalar(1) / flat, Scalar(1) / weight[0],
                                   Scalar(1) / (flat + weight[0]), Scalar(1) / (side + weight[0])};
    const Scalar formed[5] = {k.side_inverse, k.flat_inverse, k.w0_inverse, k.held1_inverse, k.held2_inverse};
    for (int r = 0; r < 5; ++r) {
      ASSERT_TRUE(same(formed[r], reciprocals[r])) << "instance " << n << ", reciprocal " << r << ": " << formed[r]
                                                   << " vs " << reciprocals[r] << "\n" << describe(d);
    }
  }
}

TEST(RateQp, BackwardPassForThreeIsTheGeneralPassBitForBit) {
  check_backward3_is_general<double>(arms::test::scaled(20000), arms::test::kSeed + 41);
  check_backward3_is_general<float>(arms::test::scaled(20000), arms::test::kSeed + 42);
}

// The N = 3 hard path (detail::solve3_from: u_0 from the signs of G_0' at the bounds of I(p), or inside from
// its regimes; the forward pass with it) against the dynamic programme read backwards (detail::solve_dp: m_0
// from the scan of G_0', then the forward pass), through every entry that reaches it (solve(),
// solve_modified3 with the differences handed over, solve_first with the constants formed once), in double
// and float. Three sets: random and degenerate instances, and instances made so that m_0 lies within a few
// ulps of a bound of I(p), where the two decide "at the bound" or "inside" from different roundings. The
// entries must agree with each other bit for bit. The two computations reach the same optimum by different
// roundings: they must agree to 16 ulps of the angle scale with the same status, and an instance where they
// part must agree with the brute-force oracle (agrees_with_oracle; in float: every row holds).
template <typename Scalar>
Problem<Scalar, 3> cast_problem(const Problem<double, 3>& d) {
  Problem<Scalar, 3> q;
  for (int h = 0; h < 3; ++h) {
    q.command[idx(h)] = static_cast<Scalar>(d.command[idx(h)]);
    q.weight[idx(h)] = static_cast<Scalar>(d.weight[idx(h)]);
  }
  q.ref1 = static_cast<Scalar>(d.ref1);
  q.ref2 = static_cast<Scalar>(d.ref2);
  q.step_min = static_cast<Scalar>(d.step_min);
  q.step_max = static_cast<Scalar>(d.step_max);
  q.curvature_min = static_cast<Scalar>(d.curvature_min);
  q.curvature_max = static_cast<Scalar>(d.curvature_max);
  return q;
}

//! `q` with ref2 moved so that a bound of I(p) (hi0 = p + curvature_max, or lo0 = p + curvature_min) lies
//! within a few ulps of the programme's m_0, the minimiser of G_0 over the velocity bounds.
template <typename Scalar>
Problem<Scalar, 3> near_tie(Problem<Scalar, 3> q, std::mt19937_64& rng) {
  std::array<Scalar, 3> m{};
  qp::detail::backward3(qp::detail::differences(q), q.weight, q.step_min, q.step_max, q.curvature_min,
                        q.curvature_max, m);
  const Scalar bound = pick(rng, 2) == 0 ? q.curvature_max : q.curvature_min;
  q.ref2 = q.ref1 - (m[0] - bound);  // p = m_0 - bound to rounding
  for (int k = pick(rng, 9) - 4; k != 0; k += (k > 0 ? -1 : 1)) {
    q.ref2 = std::nextafter(q.ref2, k > 0 ? std::numeric_limits<Scalar>::infinity() : -std::numeric_limits<Scalar>::infinity());
  }
  return q;
}

template <typename Scalar>
bool same_bits(const Solution<Scalar, 3>& a, const Solution<Scalar, 3>& b) {
  for (int h = 0; h < 3; ++h) {
    if (!arms::detail::exactly_equal(a.phi[idx(h)], b.phi[idx(h)]) ||
        std::signbit(a.phi[idx(h)]) != std::signbit(b.phi[idx(h)])) {
      return false;
    }
  }
  return a.active_rows == b.active_rows && a.status == b.status;
}

template <typename Scalar>
void check_hard_path_is_the_programme(long count, std::uint64_t seed, std::uint64_t set, long& parted, Real& max_gap) {
  std::mt19937_64 rng(seed);
  long modified = 0;
  Tally tally;
  for (long n = 0; n < count; ++n) {
    const Problem<double, 3> d = (set == 0) ? random_problem<3>(rng) : degenerate_problem<3>(rng);
    Problem<Scalar, 3> q = cast_problem<Scalar>(d);
    if (set == 2) q = near_tie(q, rng);
    const Solution<Scalar, 3> s = qp::solve(q);
    if (s.status == qp::RateQpStatus::kUnmodified) continue;
    ++modified;
    // The entries: one computation.
    const std::array<Scalar, 3> diff = qp::detail::differences(q);
    const Solution<Scalar, 3> handed = qp::detail::solve_modified3(q, diff[0], diff[1], diff[2], q.ref1 - q.ref2);
    const qp::detail::RateQpFirst<Scalar> first = qp::detail::solve_first(q, qp::detail::Rate3Constants<Scalar>(q));
    ASSERT_TRUE(same_bits(s, handed)) << "instance " << n << "\n" << describe(q);
    ASSERT_TRUE(arms::detail::exactly_equal(first.phi0, s.phi[0]) && first.active_rows == s.active_rows &&
                first.status == s.status)
        << "instance " << n << "\n" << describe(q);
    // The programme.
    const Solution<Scalar, 3> dp = qp::detail::solve_dp(q);
    if (same_bits(s, dp)) continue;
    ++parted;
    const Real ulp = static_cast<Real>(std::numeric_limits<Scalar>::epsilon()) * oracle::angle_scale(q);
    for (int h = 0; h < 3; ++h) {
      const Real gap = std::fabs(static_cast<Real>(s.phi[idx(h)]) - static_cast<Real>(dp.phi[idx(h)]));
      max_gap = std::max(max_gap, gap / ulp);
      ASSERT_LE(gap, 16 * ulp) << "instance " << n << ", phi_" << h << ": " << s.phi[idx(h)] << " vs the programme's "
                               << dp.phi[idx(h)] << "\n" << describe(q);
    }
    ASSERT_EQ(s.status, dp.status) << "instance " << n << "\n" << describe(q);
    if constexpr (std::is_same_v<Scalar, double>) {
      ASSERT_TRUE(agrees_with_oracle(q, {kDoubleTolerance, false}, tally)) << "instance " << n << ": " << describe(q);
    } else {
      ASSERT_TRUE(satisfies_rows(q, s)) << "instance " << n << ": " << describe(q);
    }
  }
  EXPECT_GT(modified, count / 4);  // the comparison ran on the hard path, not only on the fast one
}

TEST(RateQp, HardPathForThreeIsTheDynamicProgramme) {
  const char* names[] = {"random", "degenerate", "m_0 at a bound of I(p)"};
  for (std::uint64_t set = 0; set < 3; ++set) {
    long parted_double = 0;
    long parted_float = 0;
    Real gap_double = 0;
    Real gap_float = 0;
    const long count = arms::test::scaled(20000);
    check_hard_path_is_the_programme<double>(count, arms::test::kSeed + 43 + 10 * set, set, parted_double, gap_double);
    check_hard_path_is_the_programme<float>(count, arms::test::kSeed + 44 + 10 * set, set, parted_float, gap_float);
    std::cout << "[  stats   ] " << names[set] << ": not the programme's bits in " << parted_double << " (double, at most "
              << static_cast<double>(gap_double) << " ulps of the scale) and " << parted_float << " (float, "
              << static_cast<double>(gap_float) << " ulps) of " << count << " instances\n";
  }
}

// The forward pass's packed row tests (detail::RowTester) against the portable
// four tests (detail::row_bits_portable), bit for bit: u and a on, within a
// few ulps of, and away from each bound, at every scale the rows meet, signed
// zeros, infinities and NaN.
template <typename Scalar>
void check_row_tester_is_portable(long instances, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Scalar kInf = std::numeric_limits<Scalar>::infinity();
  const Scalar kNaN = std::numeric_limits<Scalar>::quiet_NaN();
  const auto near = [&](Scalar x) {
    Scalar y = x;
    for (int k = pick(rng, 9) - 4; k != 0; k += (k > 0 ? -1 : 1)) y = std::nextafter(y, k > 0 ? kInf : -kInf);
    return y;
  };
  const auto value = [&](Scalar lo_bound, Scalar hi_bound, Scalar scale) {
    switch (pick(rng, 8)) {
      case 0: return near(lo_bound);
      case 1: return near(hi_bound);
      case 2: return static_cast<Scalar>(lo_bound + static_cast<Scalar>(uniform(rng, -1.0, 1.0)) * scale * Scalar(2));
      case 3: return static_cast<Scalar>(hi_bound + static_cast<Scalar>(uniform(rng, -1.0, 1.0)) * scale * Scalar(2));
      case 4: return static_cast<Scalar>(uniform(rng, 2.0 * static_cast<double>(lo_bound), 2.0 * static_cast<double>(hi_bound)));
      case 5: return pick(rng, 2) == 0 ? Scalar(0) : -Scalar(0);
      case 6: return pick(rng, 3) == 0 ? kNaN : (pick(rng, 2) == 0 ? kInf : -kInf);
      default: return static_cast<Scalar>(signed_log_uniform(rng, 1e-30, 1e3));
    }
  };
  for (long n = 0; n < instances; ++n) {
    const auto vl = static_cast<Scalar>(-log_uniform(rng, 1e-8, 1e2));
    const auto vh = static_cast<Scalar>(log_uniform(rng, 1e-8, 1e2));
    const auto al = static_cast<Scalar>(-log_uniform(rng, 1e-12, 1e2));
    const auto ah = static_cast<Scalar>(log_uniform(rng, 1e-12, 1e2));
    const Scalar eps4 = Scalar(4) * std::numeric_limits<Scalar>::epsilon();
    const Scalar v_scale = pick(rng, 10) == 0 ? value(vl, vh, vh) : eps4 * std::max(-vl, vh);
    const qp::detail::RowTester<Scalar> tester(vl, vh, al, ah, v_scale);
    for (int k = 0; k < 8; ++k) {
      const Scalar u = value(vl, vh, v_scale);
      const Scalar a = value(al, ah, eps4 * std::max(-al, ah));
      const Scalar a_scale = pick(rng, 10) == 0 ? value(al, ah, ah) : eps4 * std::max(std::max(std::fabs(u), -al), ah);
      const std::uint32_t packed = tester.bits(u, a, a_scale);
      const std::uint32_t portable = qp::detail::row_bits_portable(u, a, vl, vh, al, ah, v_scale, a_scale);
      // The four tests written out once more: the rounded difference, its
      // magnitude by a sign test (not std::fabs), an ordered comparison.
      std::uint32_t expected = 0;
      const Scalar xs[4] = {u - vl, u - vh, a - al, a - ah};
      const Scalar scales[4] = {v_scale, v_scale, a_scale, a_scale};
      for (unsigned r = 0; r < 4; ++r) {
        const Scalar x = xs[r];
        const bool holds = !std::isnan(x) && !std::isnan(scales[r]) && (x < Scalar(0) ? -x : x) <= scales[r];
        expected |= static_cast<std::uint32_t>(holds) << r;
      }
      ASSERT_EQ(portable, expected) << "instance " << n << ": u " << u << " a " << a;
      ASSERT_EQ(packed, portable) << "instance " << n << ": u " << u << " a " << a << " vl " << vl << " vh " << vh
                                  << " al " << al << " ah " << ah << " scales " << v_scale << " " << a_scale;
    }
  }
}

TEST(RateQp, PackedRowTestsAreThePortableOnesBitForBit) {
  check_row_tester_is_portable<double>(arms::test::scaled(20000), arms::test::kSeed + 43);
  check_row_tester_is_portable<float>(arms::test::scaled(20000), arms::test::kSeed + 44);
}

}  // namespace
