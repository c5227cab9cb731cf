// SPDX-License-Identifier: MIT
// Tests of step 2, the angle-limit lookahead (paper eq. (3), control-spec.md "Step 2"):
// predict_stop against a brute-force L and a simulation of the paper's matrix
// form, the safety lemma behind (I1) against the true braking path, brake_step
// and AngleLimitFilter::filter. Every oracle below runs in long double and is
// written from the paper / spec, not from the implementation.
#include "arms/trajectory/angle_limit_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>

#include "support/test_config.hpp"

namespace {

using LD = long double;

template <typename S>
LD ld(S x) {
  return static_cast<LD>(x);
}

template <typename S>
constexpr LD eps() {
  return static_cast<LD>(std::numeric_limits<S>::epsilon());
}

//! Small helper around the seeded generator.
class Rng {
 public:
  explicit Rng(std::uint64_t salt) : gen_(arms::test::kSeed + salt) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen_); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  bool coin(double p = 0.5) { return uniform(0.0, 1.0) < p; }
  long integer(long a, long b) { return std::uniform_int_distribution<long>(a, b)(gen_); }

 private:
  std::mt19937_64 gen_;
};

//! Moves x by |k| ulps, away from zero for k > 0 and towards zero for k < 0.
template <typename S>
S nudge_magnitude(S x, long k) {
  const S away = x > S(0) ? std::numeric_limits<S>::infinity() : -std::numeric_limits<S>::infinity();
  for (long i = 0; i < (k < 0 ? -k : k); ++i) x = std::nextafter(x, k > 0 ? away : -away);
  return x;
}

//! The paper's a_up (bar theta'') and a_dn (underline theta'') for the sign of v.
struct Accelerations {
  LD up;
  LD dn;
};
template <typename S>
Accelerations paper_accelerations(S v, S amin, S amax) {
  if (v > S(0)) return {ld(amax), ld(amin)};
  if (v < S(0)) return {ld(amin), ld(amax)};
  return {0.0L, 0.0L};
}

//! w_l = v + T a_up + (l-1) T a_dn in long double: the predicted velocity after l samples.
template <typename S>
LD predicted_velocity(S v, S t, S amin, S amax, long l) {
  const Accelerations a = paper_accelerations(v, amin, amax);
  return ld(v) + ld(t) * a.up + static_cast<LD>(l - 1) * ld(t) * a.dn;
}

//! Brute-force L = min { l >= 0 : v (v + T a_up + (l-1) T a_dn) <= 0 } by a plain loop
//! (the sign test v * w <= 0 written as a comparison of signs, so nothing underflows).
template <typename S>
long oracle_horizon(S v, S t, S amin, S amax) {
  if (v == S(0)) return 0;
  for (long l = 0; l <= 100'000'000L; ++l) {
    const LD w = predicted_velocity(v, t, amin, amax, l);
    if (v > S(0) ? w <= 0.0L : w >= 0.0L) return l;
  }
  return -1;  // never reached with the parameter ranges below
}

//! How far a Scalar evaluation of w_l can be from the exact one: 8 ulps of its largest term.
template <typename S>
LD rounding_window(S v, S t, S amin, S amax, long l) {
  const Accelerations a = paper_accelerations(v, amin, amax);
  return 8.0L * eps<S>() *
         (std::fabs(ld(v)) + ld(t) * std::fabs(a.up) + std::fabs(static_cast<LD>(l - 1)) * ld(t) * std::fabs(a.dn));
}

//! The paper's matrix form: Phi_{k+1} = A Phi_k + B a, A = [1 T; 0 1], B = [0; T], C = [1 0];
//! one step with a_up, then L - 1 steps with a_dn, from Phi_k = [phi; v].
template <typename S>
LD simulate_matrix_form(S phi, S v, S t, S amin, S amax, long horizon) {
  using Mat = Eigen::Matrix<LD, 2, 2>;
  using Vec = Eigen::Matrix<LD, 2, 1>;
  const LD tt = ld(t);
  Mat a_mat;
  a_mat << 1.0L, tt, 0.0L, 1.0L;
  const Vec b_vec(0.0L, tt);
  const Eigen::Matrix<LD, 1, 2> c_row(1.0L, 0.0L);
  Vec state(ld(phi), ld(v));
  if (horizon == 0) return c_row * state;  // phi_hat_k = phi_k
  const Accelerations acc = paper_accelerations(v, amin, amax);
  state = a_mat * state + b_vec * acc.up;
  for (long j = 1; j < horizon; ++j) state = a_mat * state + b_vec * acc.dn;
  return c_row * state;
}

//! Magnitude scale of the closed form phi + L T v + (L-1) T^2 a_up + T^2 a_dn (L-1)(L-2)/2.
template <typename S>
LD closed_form_scale(S phi, S v, S t, S amin, S amax, long horizon) {
  const Accelerations a = paper_accelerations(v, amin, amax);
  const LD l = static_cast<LD>(horizon);
  const LD tt = ld(t);
  return std::fabs(ld(phi)) + l * tt * std::fabs(ld(v)) + l * tt * tt * std::fabs(a.up) +
         l * l * tt * tt * std::fabs(a.dn) / 2.0L;
}

//! The true braking path from (theta, nu): nu_{j+1} = nu_j + T sat(-nu_j / T, amin, amax),
//! theta_{j+1} = theta_j + T nu_{j+1}, until rest. Returns the extreme angles visited.
struct PathExtremes {
  LD lowest;
  LD highest;
  long steps;
};
template <typename S>
PathExtremes braking_path(S theta0, S nu0, S t, S amin, S amax) {
  LD theta = ld(theta0);
  LD nu = ld(nu0);
  const LD tt = ld(t);
  PathExtremes out{theta, theta, 0};
  while (nu != 0.0L) {
    const LD wanted = -nu / tt;
    if (wanted >= ld(amin) && wanted <= ld(amax)) {
      nu = 0.0L;  // unsaturated: the velocity reaches zero exactly in this sample
    } else {
      nu += tt * std::clamp(wanted, ld(amin), ld(amax));
    }
    theta += tt * nu;
    out.lowest = std::min(out.lowest, theta);
    out.highest = std::max(out.highest, theta);
    ++out.steps;
  }
  return out;
}

//! Random T, asymmetric acceleration limits.
template <typename S>
struct Rates {
  S t;
  S amin;
  S amax;
};
template <typename S>
Rates<S> random_rates(Rng& rng, double a_lo, double a_hi) {
  return {static_cast<S>(rng.log_uniform(1e-4, 1e-2)), static_cast<S>(-rng.log_uniform(a_lo, a_hi)),
          static_cast<S>(rng.log_uniform(a_lo, a_hi))};
}

//! The stopping condition evaluated in Scalar, in the spec's order v + T a_up + (l-1) T a_dn
//! (the sign of v * w written as a comparison of signs).
template <typename S>
bool scalar_condition(S v, S t, S amin, S amax, long l) {
  const S a_up = v > S(0) ? amax : amin;
  const S a_dn = v > S(0) ? amin : amax;
  const S w = v + t * a_up + static_cast<S>(l - 1) * t * a_dn;
  return v > S(0) ? w <= S(0) : w >= S(0);
}

//! Checks L of predict_stop against the oracle. Off by one is tolerated only when the
//! exact w at the smaller of the two candidates is within the Scalar rounding window
//! (the sign of w itself is then not decidable in Scalar), and then the result must still
//! be the spec's "robust to rounding" answer: the condition, evaluated in Scalar, holds at
//! L and fails at L - 1. Such cases are counted.
struct HorizonStats {
  long instances = 0;
  long ambiguous = 0;
  long ambiguous_not_tiny = 0;  // ... of those with |v| >= 64 eps T (|amin| + amax), where w is not ~ v itself
  long max_horizon = 0;
  double worst_phi_err_ulps = 0.0;  // |phi_hat - simulation| in ulps of closed_form_scale
};

template <typename S>
void check_one(S phi, S v, Rates<S> r, HorizonStats& stats) {
  const arms::StopPrediction<S> p = arms::predict_stop(phi, v, r.t, r.amin, r.amax);
  const long oracle = oracle_horizon(v, r.t, r.amin, r.amax);
  ASSERT_GE(oracle, 0);
  const S got_s = p.horizon;
  ASSERT_EQ(got_s, std::floor(got_s)) << "L is not an integer";
  const long got = static_cast<long>(got_s);
  ++stats.instances;
  stats.max_horizon = std::max(stats.max_horizon, got);
  if (v == S(0)) {
    ASSERT_EQ(got, 0);
    ASSERT_EQ(p.stop_angle, phi);
    return;
  }
  ASSERT_GE(got, 2) << "v = " << v;
  if (got != oracle) {
    const long lo = std::min(got, oracle);
    const LD w = predicted_velocity(v, r.t, r.amin, r.amax, lo);
    ASSERT_TRUE((got - oracle == 1 || oracle - got == 1) &&
                std::fabs(w) <= rounding_window(v, r.t, r.amin, r.amax, lo))
        << "L = " << got << ", brute force " << oracle << ", v = " << v << ", T = " << r.t << ", amin = " << r.amin
        << ", amax = " << r.amax << ", w_" << lo << " = " << static_cast<double>(w);
    ASSERT_TRUE(scalar_condition(v, r.t, r.amin, r.amax, got)) << "L = " << got << ", v = " << v;
    ASSERT_FALSE(scalar_condition(v, r.t, r.amin, r.amax, got - 1)) << "L = " << got << ", v = " << v;
    ++stats.ambiguous;
    if (std::fabs(ld(v)) >= 64.0L * eps<S>() * ld(r.t) * (ld(r.amax) - ld(r.amin))) ++stats.ambiguous_not_tiny;
  }
  // phi_hat against the paper's matrix form, run for the same L.
  const LD sim = simulate_matrix_form(phi, v, r.t, r.amin, r.amax, got);
  const LD scale = closed_form_scale(phi, v, r.t, r.amin, r.amax, got);
  const LD err = std::fabs(ld(p.stop_angle) - sim);
  // Tolerance: 8 ulps of the magnitude of the closed form's terms (which grows like L^2 T^2 |a_dn|).
  ASSERT_LE(err, 8.0L * eps<S>() * scale)
      << "phi_hat = " << p.stop_angle << ", simulation " << static_cast<double>(sim) << ", L = " << got;
  stats.worst_phi_err_ulps = std::max(stats.worst_phi_err_ulps, static_cast<double>(err / (eps<S>() * scale)));
}

template <typename S>
void run_random_horizons(std::uint64_t salt, long count) {
  Rng rng(salt);
  HorizonStats stats;
  for (long i = 0; i < count; ++i) {
    Rates<S> r = random_rates<S>(rng, 0.1, 1e4);
    if (rng.coin(0.1)) r = {S(0.0005), S(-200), S(200)};  // the ARMS setting
    const S vmax = static_cast<S>(rng.log_uniform(0.1, 100.0));
    // Tiny to vmax, but keep the brute force loop short: |v| / (T |a_dn|) <= 2e4.
    const S a_dn_mag = std::min(-r.amin, r.amax);
    const double vcap = std::min(static_cast<double>(vmax), 2e4 * static_cast<double>(r.t * a_dn_mag));
    S v = static_cast<S>(rng.log_uniform(1e-12, 1.0) * vcap);
    if (rng.coin()) v = -v;
    if (rng.coin(0.02)) v = S(0);
    const S phi = static_cast<S>(rng.uniform(-3.0, 3.0));
    check_one(phi, v, r, stats);
    if (::testing::Test::HasFatalFailure()) return;
  }
  std::printf("[ stats    ] random v (%s): %ld instances, max L %ld, %ld off by one inside the rounding window "
              "(%ld with |v| not below the rounding of T a), worst phi_hat error %.2f ulps of the term scale\n",
              std::is_same_v<S, float> ? "float" : "double", stats.instances, stats.max_horizon, stats.ambiguous,
              stats.ambiguous_not_tiny, stats.worst_phi_err_ulps);
  // A random v that is not lost in the rounding of v + T a_up almost never sits on the boundary.
  EXPECT_LE(stats.ambiguous_not_tiny, stats.instances / 1000);
}

TEST(PredictStop, HorizonAndStopAngleMatchOracleForRandomVelocityDouble) {
  run_random_horizons<double>(101, arms::test::scaled(100000));
}

TEST(PredictStop, HorizonAndStopAngleMatchOracleForRandomVelocityFloat) {
  run_random_horizons<float>(102, arms::test::scaled(50000));
}

// (v + T a_up) / (-T a_dn) an exact integer n, or n plus/minus a few units of the last place,
// built from dyadic T and integer accelerations so that every sum and product in the
// condition is exact in Scalar: the exact answer is known by construction
// (n + 1 when |v| is not above the integer point, n + 2 when it is) and must be hit exactly.
template <typename S>
void run_exact_integer_horizons(std::uint64_t salt, long count, long n_range, long a_range) {
  Rng rng(salt);
  HorizonStats stats;
  const long digits = std::numeric_limits<S>::digits;
  for (long i = 0; i < count; ++i) {
    const int e = static_cast<int>(rng.integer(7, 14));
    const S t = std::ldexp(S(1), -e);
    const long ia_min = rng.integer(1, a_range);
    const long ia_max = rng.integer(1, a_range);
    const bool positive = rng.coin();
    const long a_up = positive ? ia_max : -ia_min;
    const long a_dn = positive ? -ia_min : ia_max;
    const long a_dn_abs = a_dn < 0 ? -a_dn : a_dn;
    const long a_up_abs = a_up < 0 ? -a_up : a_up;
    const long n_min = a_up_abs / a_dn_abs + 1;  // v has the sign of its own direction
    const long n = rng.integer(n_min, n_min + n_range);
    const long m = n * a_dn_abs - a_up_abs;  // |v| = T m at the integer point
    ASSERT_GT(m, 0);
    // Unit u = T 2^-s, s as large as keeps every partial sum of w below 2^(digits-1) u.
    const long bound = (n + 2) * a_dn_abs + a_up_abs + m + 4;
    long bits = 0;
    while ((1L << bits) <= bound) ++bits;
    const long s = digits - 1 - bits;
    ASSERT_GE(s, 2);
    const long k = rng.integer(-3, 3);
    const long long magnitude = (static_cast<long long>(m) << s) + k;  // |v| / u, exact in S
    const S u = std::ldexp(t, -static_cast<int>(s));
    S v = static_cast<S>(magnitude) * u;
    if (!positive) v = -v;
    const Rates<S> r{t, S(-ia_min), S(ia_max)};
    const long expected = k > 0 ? n + 2 : n + 1;
    ASSERT_EQ(oracle_horizon(v, t, r.amin, r.amax), expected) << "construction broken";
    const arms::StopPrediction<S> p = arms::predict_stop(S(0.25), v, t, r.amin, r.amax);
    ASSERT_EQ(p.horizon, static_cast<S>(expected))
        << "n = " << n << ", k = " << k << ", T = 2^-" << e << ", amin = " << r.amin << ", amax = " << r.amax
        << ", v = " << v;
    check_one(S(0.25), v, r, stats);
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_EQ(stats.ambiguous, 0);
}

TEST(PredictStop, HorizonExactAtConstructedIntegerPointsDouble) {
  run_exact_integer_horizons<double>(103, arms::test::scaled(20000), 3000, 2000);
}

TEST(PredictStop, HorizonExactAtConstructedIntegerPointsFloat) {
  run_exact_integer_horizons<float>(104, arms::test::scaled(20000), 300, 300);
}

// The same attack with arbitrary (non-dyadic) T and limits: v computed as n (-T a_dn) - T a_up,
// then moved by up to 4 ulps. Here the exact answer is only decidable outside the rounding window.
template <typename S>
void run_near_integer_horizons(std::uint64_t salt, long count) {
  Rng rng(salt);
  HorizonStats stats;
  for (long i = 0; i < count; ++i) {
    const Rates<S> r = random_rates<S>(rng, 1.0, 1e4);
    const bool positive = rng.coin();
    const S a_up = positive ? r.amax : r.amin;
    const S a_dn = positive ? r.amin : r.amax;
    const double ratio = static_cast<double>(std::fabs(a_up) / std::fabs(a_dn));
    if (ratio > 100.0) continue;
    const long n_min = static_cast<long>(std::ceil(ratio)) + 1;
    const long n = rng.integer(n_min, n_min + 5000);
    S v = -(r.t * a_up) - static_cast<S>(n) * (r.t * a_dn);
    ASSERT_TRUE(positive ? v > S(0) : v < S(0));
    v = nudge_magnitude(v, rng.integer(-4, 4));
    check_one(S(-0.5), v, r, stats);
    if (::testing::Test::HasFatalFailure()) return;
  }
  std::printf("[ stats    ] near-integer v (%s): %ld instances, %ld off by one inside the rounding window, "
              "worst phi_hat error %.2f ulps\n",
              std::is_same_v<S, float> ? "float" : "double", stats.instances, stats.ambiguous,
              stats.worst_phi_err_ulps);
}

TEST(PredictStop, HorizonNearIntegerPointsDouble) { run_near_integer_horizons<double>(105, arms::test::scaled(20000)); }

TEST(PredictStop, HorizonNearIntegerPointsFloat) { run_near_integer_horizons<float>(106, arms::test::scaled(20000)); }

TEST(PredictStop, ZeroVelocityGivesZeroHorizonAndPhi) {
  for (const double v : {0.0, -0.0}) {
    const arms::StopPrediction<double> p = arms::predict_stop(0.3, v, 0.0005, -200.0, 200.0);
    EXPECT_EQ(p.horizon, 0.0);
    EXPECT_EQ(p.stop_angle, 0.3);
  }
  const arms::StopPrediction<float> pf = arms::predict_stop(-0.7f, 0.0f, 0.001f, -3.0f, 50.0f);
  EXPECT_EQ(pf.horizon, 0.0f);
  EXPECT_EQ(pf.stop_angle, -0.7f);
}

// A worked example by hand: T = 0.1, amax = 2, amin = -1, v = 1: w_l = 1 + 0.2 - 0.1 (l - 1),
// zero at l = 13 -> L = 13; phi_hat = 0 + 13*0.1*1 + 12*0.01*2 - 0.01*12*11/2 = 1.3 + 0.24 - 0.66 = 0.88.
TEST(PredictStop, HandWorkedExample) {
  const arms::StopPrediction<double> p = arms::predict_stop(0.0, 1.0, 0.1, -1.0, 2.0);
  EXPECT_EQ(p.horizon, 13.0);
  EXPECT_NEAR(p.stop_angle, 0.88, 1e-12);
  // Mirror: v = -1, a_up = amin = -2, a_dn = amax = 1.
  const arms::StopPrediction<double> q = arms::predict_stop(0.0, -1.0, 0.1, -2.0, 1.0);
  EXPECT_EQ(q.horizon, 13.0);
  EXPECT_NEAR(q.stop_angle, -0.88, 1e-12);
}

// Velocities so small that v * w underflows in Scalar: the definition of L does not
// change (w_l does not depend on how small v is), so neither may the result.
TEST(PredictStop, HorizonForSubnormalVelocity) {
  HorizonStats stats;
  const Rates<double> r{0.0005, -60.0, 200.0};  // (v + T amax) / (T |amin|) = 3.33.. -> L = 5 for tiny v > 0
  for (const double v : {std::numeric_limits<double>::denorm_min(), 1e-320, 1e-310, 1e-300, -1e-320,
                         -std::numeric_limits<double>::denorm_min()}) {
    SCOPED_TRACE(v);
    check_one(0.0, v, r, stats);
  }
  const Rates<float> rf{0.0005f, -60.0f, 200.0f};
  for (const float v : {std::numeric_limits<float>::denorm_min(), 1e-40f, 1e-30f, -1e-42f}) {
    SCOPED_TRACE(v);
    check_one(0.0f, v, rf, stats);
  }
}

// The key safety lemma: an accepted candidate (phi inside the limits and phi_hat inside)
// can always brake inside the limits along the true braking path. Half of the states are
// placed so that phi_hat lands within a few ulps of the limit (the adversarial case).
template <typename S>
void run_safety_lemma(std::uint64_t salt, long count, LD tol_ulps) {
  Rng rng(salt);
  long accepted = 0;
  long near_boundary = 0;
  LD worst = -std::numeric_limits<LD>::infinity();  // max excursion beyond a limit, in ulps of the angle scale
  LD tightest = std::numeric_limits<LD>::infinity();  // min of (phi_hat - T v - stop) / tol_phi
  for (long i = 0; i < count; ++i) {
    const Rates<S> r = random_rates<S>(rng, 1.0, 1e4);
    const S theta_min = static_cast<S>(rng.uniform(-3.0, 0.5));
    const S theta_max = static_cast<S>(ld(theta_min) + rng.log_uniform(1e-3, 6.0));
    const S a_dn_mag = std::min(-r.amin, r.amax);
    S v = static_cast<S>(rng.log_uniform(1e-6, 3e3) * static_cast<double>(r.t * a_dn_mag));
    if (rng.coin()) v = -v;
    S phi;
    const bool adversarial = rng.coin();
    if (adversarial) {
      // Place phi so that the exact prediction lands on the limit the motion heads for.
      const long l = oracle_horizon(v, r.t, r.amin, r.amax);
      const LD travel = simulate_matrix_form(S(0), v, r.t, r.amin, r.amax, l);
      phi = static_cast<S>((v > S(0) ? ld(theta_max) : ld(theta_min)) - travel);
      phi = nudge_magnitude(phi, rng.integer(-3, 3));
    } else {
      phi = static_cast<S>(rng.uniform(static_cast<double>(theta_min), static_cast<double>(theta_max)));
    }
    if (!(phi >= theta_min && phi <= theta_max)) continue;
    const arms::StopPrediction<S> p = arms::predict_stop(phi, v, r.t, r.amin, r.amax);
    if (!(p.stop_angle >= theta_min && p.stop_angle <= theta_max)) continue;
    ++accepted;
    if (adversarial) ++near_boundary;
    const PathExtremes path = braking_path(phi, v, r.t, r.amin, r.amax);
    const LD scale = std::max({std::fabs(ld(theta_min)), std::fabs(ld(theta_max)), 1e-3L});
    const LD excursion = std::max(path.highest - ld(theta_max), ld(theta_min) - path.lowest);
    worst = std::max(worst, excursion / (eps<S>() * scale));
    // Tolerance: tol_ulps ulps of the larger of |theta_min|, |theta_max|.
    ASSERT_LE(excursion, tol_ulps * eps<S>() * scale)
        << "phi = " << phi << ", v = " << v << ", T = " << r.t << ", amin = " << r.amin << ", amax = " << r.amax
        << ", limits [" << theta_min << ", " << theta_max << "], phi_hat = " << p.stop_angle << ", path ["
        << static_cast<double>(path.lowest) << ", " << static_cast<double>(path.highest) << "]";
    // The margin of the proof in the header: the path stops at least one sample at the current
    // velocity short of phi_hat (S <= phi_hat - T v for v > 0, mirror for v < 0), up to the
    // closed form's rounding (8 ulps of its term scale).
    const LD far_end = v > S(0) ? path.highest : path.lowest;
    const LD short_of = (ld(p.stop_angle) - ld(r.t) * ld(v) - far_end) * (v > S(0) ? 1.0L : -1.0L);
    const LD tol_phi = 8.0L * eps<S>() * closed_form_scale(phi, v, r.t, r.amin, r.amax, static_cast<long>(p.horizon));
    ASSERT_GE(short_of, -tol_phi) << "phi = " << phi << ", v = " << v << ", phi_hat = " << p.stop_angle;
    tightest = std::min(tightest, short_of / tol_phi);
  }
  std::printf("[ stats    ] safety lemma (%s): %ld accepted of %ld (%ld placed at the limit), worst excursion "
              "%.3g ulps of the angle scale (negative = margin), tightest (phi_hat - T v - stop) %.3g tol\n",
              std::is_same_v<S, float> ? "float" : "double", accepted, count, near_boundary,
              static_cast<double>(worst), static_cast<double>(tightest));
  EXPECT_GE(accepted, count / 4);
  EXPECT_GE(near_boundary, count / 8);
}

TEST(PredictStop, AcceptedCandidateBrakesInsideLimitsDouble) {
  run_safety_lemma<double>(107, arms::test::scaled(100000), 4.0L);
}

TEST(PredictStop, AcceptedCandidateBrakesInsideLimitsFloat) {
  run_safety_lemma<float>(108, arms::test::scaled(30000), 4.0L);
}

// ---------------------------------------------------------------------------------------------
// predict_stop_step: eq. (3) in per-sample units (the form the filter runs), against the same
// kind of oracles, written in per-sample units: L by brute force, phi_hat by summing the
// predicted steps, and the braking path step by step (all long double, exact T^2 a).

//! The predicted steps s_0 = u, s_j = u + T^2 a_up + (j-1) T^2 a_dn (the matrix form times T).
template <typename S>
LD predicted_step(S u, S t, S amin, S amax, long j) {
  const Accelerations a = paper_accelerations(u, amin, amax);
  const LD t2 = ld(t) * ld(t);
  return j == 0 ? ld(u) : ld(u) + t2 * a.up + static_cast<LD>(j - 1) * t2 * a.dn;
}

//! Brute-force L = min { l >= 0 : u s_l <= 0 } (signs compared, nothing underflows).
template <typename S>
long oracle_horizon_step(S u, S t, S amin, S amax) {
  if (u == S(0)) return 0;
  for (long l = 1; l <= 100'000'000L; ++l) {
    const LD w = predicted_step(u, t, amin, amax, l);
    if (u > S(0) ? w <= 0.0L : w >= 0.0L) return l;
  }
  return -1;
}

//! phi_hat for horizon L: phi + s_0 + ... + s_{L-1}.
template <typename S>
LD oracle_stop_step(S phi, S u, S t, S amin, S amax, long horizon) {
  LD x = ld(phi);
  for (long j = 0; j < horizon; ++j) x += predicted_step(u, t, amin, amax, j);
  return x;
}

template <typename S>
arms::StopRates<S> rates_for(S u, const Rates<S>& r) {
  return u > S(0) ? arms::StopRates<S>::of(r.t, r.amax, r.amin) : arms::StopRates<S>::of(r.t, r.amin, r.amax);
}

//! L and phi_hat of predict_stop_step against the oracles (off by one only where the exact s_L
//! is within the rounding window of its terms), and against predict_stop run on v = u / T.
template <typename S>
void run_random_step_horizons(std::uint64_t salt, long count) {
  Rng rng(salt);
  long ambiguous = 0;
  long differs_from_v_form = 0;
  double worst_ulps = 0.0;
  for (long i = 0; i < count; ++i) {
    Rates<S> r = random_rates<S>(rng, 0.1, 1e4);
    if (rng.coin(0.1)) r = {S(0.0005), S(-200), S(200)};  // the ARMS setting
    const S a_dn_mag = std::min(-r.amin, r.amax);
    const double ucap = 2e4 * static_cast<double>(r.t * r.t * a_dn_mag);
    S u = static_cast<S>(rng.log_uniform(1e-12, 1.0) * ucap);
    if (rng.coin()) u = -u;
    if (rng.coin(0.02)) u = S(0);
    const S phi = static_cast<S>(rng.uniform(-3.0, 3.0));
    const arms::StopPrediction<S> p = arms::predict_stop_step(phi, u, rates_for(u, r));
    const long oracle = oracle_horizon_step(u, r.t, r.amin, r.amax);
    ASSERT_GE(oracle, 0);
    ASSERT_EQ(p.horizon, std::floor(p.horizon));
    const long got = static_cast<long>(p.horizon);
    SCOPED_TRACE(::testing::Message() << "u = " << u << ", T = " << r.t << ", amin = " << r.amin << ", amax = "
                                      << r.amax << ", L = " << got << ", brute force " << oracle);
    if (u == S(0)) {
      ASSERT_EQ(got, 0);
      ASSERT_EQ(p.stop_angle, phi);
      continue;
    }
    ASSERT_GE(got, 2);
    const Accelerations a = paper_accelerations(u, r.amin, r.amax);
    const LD t2 = ld(r.t) * ld(r.t);
    if (got != oracle) {
      const long lo = std::min(got, oracle);
      const LD window =
          8.0L * eps<S>() * (std::fabs(ld(u)) + t2 * std::fabs(a.up) + static_cast<LD>(lo) * t2 * std::fabs(a.dn));
      ASSERT_EQ(std::labs(got - oracle), 1);
      ASSERT_LE(std::fabs(predicted_step(u, r.t, r.amin, r.amax, lo)), window);
      ++ambiguous;
    }
    const LD l = static_cast<LD>(got);
    const LD scale =
        std::fabs(ld(phi)) + l * std::fabs(ld(u)) + l * t2 * std::fabs(a.up) + l * l * t2 * std::fabs(a.dn) / 2.0L;
    const LD err = std::fabs(ld(p.stop_angle) - oracle_stop_step(phi, u, r.t, r.amin, r.amax, got));
    ASSERT_LE(err, 8.0L * eps<S>() * scale) << "phi_hat = " << p.stop_angle;
    worst_ulps = std::max(worst_ulps, static_cast<double>(err / (eps<S>() * scale)));
    // The velocity form of eq. (3) on v = u / T: the same L unless one of them is in the window.
    const arms::StopPrediction<S> q = arms::predict_stop(phi, u / r.t, r.t, r.amin, r.amax);
    if (q.horizon != p.horizon) ++differs_from_v_form;
  }
  std::printf("[ stats    ] per-sample form (%s): %ld instances, %ld off by one inside the rounding window, %ld with "
              "another L than the velocity form, worst phi_hat error %.2f ulps of the term scale\n",
              std::is_same_v<S, float> ? "float" : "double", count, ambiguous, differs_from_v_form, worst_ulps);
  EXPECT_LE(differs_from_v_form, count / 20);
}

TEST(PredictStopStep, HorizonAndStopAngleMatchOracleDouble) {
  run_random_step_horizons<double>(111, arms::test::scaled(100000));
}

TEST(PredictStopStep, HorizonAndStopAngleMatchOracleFloat) {
  run_random_step_horizons<float>(112, arms::test::scaled(50000));
}

// The safety lemma of the file comment in per-sample units: an accepted candidate (phi and
// phi_hat inside the limits) brakes inside the limits along the exact braking path, and that
// path stops at least one step u short of phi_hat (to the closed form's rounding). Half of the
// candidates are placed so that the exact phi_hat lands within a few ulps of the limit.
template <typename S>
void run_step_safety_lemma(std::uint64_t salt, long count, LD tol_ulps) {
  Rng rng(salt);
  long accepted = 0;
  long near_boundary = 0;
  for (long i = 0; i < count; ++i) {
    const Rates<S> r = random_rates<S>(rng, 1.0, 1e4);
    const S theta_min = static_cast<S>(rng.uniform(-3.0, 0.5));
    const S theta_max = static_cast<S>(ld(theta_min) + rng.log_uniform(1e-3, 6.0));
    const S a_dn_mag = std::min(-r.amin, r.amax);
    S u = static_cast<S>(rng.log_uniform(1e-6, 3e3) * static_cast<double>(r.t * r.t * a_dn_mag));
    if (rng.coin()) u = -u;
    const bool adversarial = rng.coin();
    S phi;
    if (adversarial) {
      const LD travel = oracle_stop_step(S(0), u, r.t, r.amin, r.amax, oracle_horizon_step(u, r.t, r.amin, r.amax));
      phi = nudge_magnitude(static_cast<S>((u > S(0) ? ld(theta_max) : ld(theta_min)) - travel), rng.integer(-3, 3));
    } else {
      phi = static_cast<S>(rng.uniform(static_cast<double>(theta_min), static_cast<double>(theta_max)));
    }
    if (!(phi >= theta_min && phi <= theta_max)) continue;
    const arms::StopPrediction<S> p = arms::predict_stop_step(phi, u, rates_for(u, r));
    if (!(p.stop_angle >= theta_min && p.stop_angle <= theta_max)) continue;
    ++accepted;
    if (adversarial) ++near_boundary;
    // The exact braking path from phi with last step u: steps |u| - A, |u| - 2A, ... while positive.
    const LD brake = ld(r.t) * ld(r.t) * (u > S(0) ? -ld(r.amin) : ld(r.amax));
    const LD sign = u > S(0) ? 1.0L : -1.0L;
    LD far_end = ld(phi);
    for (LD s = std::fabs(ld(u)) - brake; s > 0; s -= brake) far_end += sign * s;
    const LD scale = std::max({std::fabs(ld(theta_min)), std::fabs(ld(theta_max)), 1e-3L});
    const LD excursion = std::max(far_end - ld(theta_max), ld(theta_min) - far_end);
    ASSERT_LE(excursion, tol_ulps * eps<S>() * scale)
        << "phi = " << phi << ", u = " << u << ", T = " << r.t << ", amin = " << r.amin << ", amax = " << r.amax
        << ", limits [" << theta_min << ", " << theta_max << "], phi_hat = " << p.stop_angle;
    const Accelerations a = paper_accelerations(u, r.amin, r.amax);
    const LD l = static_cast<LD>(p.horizon);
    const LD t2 = ld(r.t) * ld(r.t);
    const LD tol_phi = 8.0L * eps<S>() * (std::fabs(ld(phi)) + l * std::fabs(ld(u)) + l * t2 * std::fabs(a.up) +
                                          l * l * t2 * std::fabs(a.dn) / 2.0L);
    ASSERT_GE(sign * (ld(p.stop_angle) - ld(u) - far_end), -tol_phi) << "phi = " << phi << ", u = " << u;
  }
  std::printf("[ stats    ] per-sample safety lemma (%s): %ld accepted of %ld (%ld placed at the limit)\n",
              std::is_same_v<S, float> ? "float" : "double", accepted, count, near_boundary);
  EXPECT_GE(accepted, count / 4);
  EXPECT_GE(near_boundary, count / 8);
}

TEST(PredictStopStep, AcceptedCandidateBrakesInsideLimitsDouble) {
  run_step_safety_lemma<double>(113, arms::test::scaled(100000), 4.0L);
}

TEST(PredictStopStep, AcceptedCandidateBrakesInsideLimitsFloat) {
  run_step_safety_lemma<float>(114, arms::test::scaled(30000), 4.0L);
}

// ---------------------------------------------------------------------------------------------
// brake_step

template <typename S>
std::uint64_t bits_of(S x) {
  if constexpr (std::is_same_v<S, double>) {
    std::uint64_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    return b;
  } else {
    std::uint32_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    return b;
  }
}

TEST(BrakeStep, StaysWithinLimitsAndBrakesTowardsRest) {
  Rng rng(201);
  const long count = arms::test::scaled(200000);
  long exact_rest = 0;
  long saturated = 0;
  for (long i = 0; i < count; ++i) {
    const Rates<double> r = random_rates<double>(rng, 1.0, 1e4);
    const double ref2 = rng.uniform(-3.0, 3.0);
    const double a_scale = rng.coin() ? -r.amin : r.amax;
    double nu1 = r.t * a_scale * std::pow(10.0, rng.uniform(-4.0, 4.0));
    if (rng.coin()) nu1 = -nu1;
    if (rng.coin(0.05)) nu1 = 0.0;
    const double ref1 = ref2 + r.t * nu1;
    const double theta = arms::brake_step(ref1, ref2, r.t, r.amin, r.amax);

    const LD t = ld(r.t);
    const LD nu_prev = (ld(ref1) - ld(ref2)) / t;  // the actual previous velocity after rounding
    const LD wanted = -nu_prev / t;
    const LD nu = (ld(theta) - ld(ref1)) / t;
    const LD acc = (ld(theta) - 2.0L * ld(ref1) + ld(ref2)) / (t * t);
    // Rounding of 2 ref1 - ref2 + T^2 a: a few ulps of the angles involved.
    const LD tol_theta = 8.0L * eps<double>() * std::max({std::fabs(ld(ref1)), std::fabs(ld(ref2)), 1e-6L});
    const LD tol_v = tol_theta / t;
    const LD tol_a = tol_theta / (t * t);
    SCOPED_TRACE(::testing::Message() << "ref1 = " << ref1 << ", ref2 = " << ref2 << ", T = " << r.t
                                      << ", amin = " << r.amin << ", amax = " << r.amax);
    ASSERT_GE(acc, ld(r.amin) - tol_a);
    ASSERT_LE(acc, ld(r.amax) + tol_a);
    // Towards zero, never through it.
    ASSERT_GE(nu, std::min(0.0L, nu_prev) - tol_v);
    ASSERT_LE(nu, std::max(0.0L, nu_prev) + tol_v);
    const LD margin = 1e-9L * std::max(-ld(r.amin), ld(r.amax));
    if (wanted >= ld(r.amin) + margin && wanted <= ld(r.amax) - margin) {
      // Unsaturated: the joint is at rest in this sample, exactly.
      ASSERT_EQ(bits_of(theta), bits_of(ref1));
      ++exact_rest;
    } else if (wanted < ld(r.amin) - margin || wanted > ld(r.amax) + margin) {
      // Saturated: the acceleration is the bound itself and the velocity keeps its sign.
      ++saturated;
      const LD bound = wanted < ld(r.amin) ? ld(r.amin) : ld(r.amax);
      ASSERT_NEAR(static_cast<double>(acc), static_cast<double>(bound), static_cast<double>(tol_a));
      ASSERT_GT(nu * nu_prev, 0.0L);
    }
  }
  std::printf("[ stats    ] brake_step: %ld at rest exactly, %ld saturated, of %ld\n", exact_rest, saturated, count);
  EXPECT_GE(exact_rest, count / 5);
  EXPECT_GE(saturated, count / 5);
}

TEST(BrakeStep, AtRestStaysExactlyAtRest) {
  EXPECT_EQ(arms::brake_step(0.3, 0.3, 0.0005, -200.0, 200.0), 0.3);
  EXPECT_EQ(arms::brake_step(-1.25f, -1.25f, 0.001f, -5.0f, 7.0f), -1.25f);
  // Exactly at the acceleration bound (dyadic numbers, no rounding): still returned exactly.
  // nu_prev = (1 - 0.5) / 0.5 = 1, wanted = -1 / 0.5 = -2 = amin.
  EXPECT_EQ(arms::brake_step(1.0, 0.5, 0.5, -2.0, 3.0), 1.0);
  // Just beyond it: braked at amin = -1.5: theta = 2 - 0.5 + 0.25 * (-1.5) = 1.125.
  EXPECT_EQ(arms::brake_step(1.0, 0.5, 0.5, -1.5, 3.0), 1.125);
}

// ---------------------------------------------------------------------------------------------
// AngleLimitFilter::filter

//! Independent braked reference: 2 ref1 - ref2 + T^2 sat(-(ref1 - ref2) / T^2), in long double.
LD oracle_brake(double ref1, double ref2, const Rates<double>& r) {
  const LD t2 = ld(r.t) * ld(r.t);
  const LD wanted = -(ld(ref1) - ld(ref2)) / t2;
  return 2.0L * ld(ref1) - ld(ref2) + t2 * std::clamp(wanted, ld(r.amin), ld(r.amax));
}

//! Where the exact braking path from ref1 with first step u stops: the
//! position after u, then the steps u - brake, u - 2 brake, ... while they keep
//! u's sign (long double, step by step).
LD path_stop(LD ref1, LD u, LD brake) {
  LD x = ref1;
  const LD sign = u > 0 ? 1.0L : -1.0L;
  for (LD s = std::fabs(u); s > 0; s -= brake) x += sign * s;
  return x;
}

//! The largest |step| in [0, |u_c|] (u_c's sign) whose exact braking path stops at
//! or before `bound`, by bisection on path_stop: independent of largest_safe_step().
LD oracle_largest_safe(LD ref1, LD u_c, LD brake, LD bound) {
  const LD sign = u_c > 0 ? 1.0L : -1.0L;
  const auto ok = [&](LD m) { return sign * (path_stop(ref1, sign * m, brake) - bound) <= 0; };
  if (ok(std::fabs(u_c))) return std::fabs(u_c);
  LD lo = 0;
  LD hi = std::fabs(u_c);
  for (int i = 0; i < 80; ++i) {
    const LD mid = 0.5L * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

//! The braking branch's result (`theta`) for candidate phi: the braking step, or a step
//! between it and the candidate's whose exact braking path stops inside [lo, hi] (to `tol`),
//! no shorter than the oracle's largest such step less the rounding margin (every
//! `oracle_every`-th call).
::testing::AssertionResult branch_result_ok(double theta, double phi, double ref1, double ref2, double lo, double hi,
                                            const Rates<double>& r, bool with_oracle) {
  const LD brake = oracle_brake(ref1, ref2, r);
  const LD scale = std::max({std::fabs(ld(ref1)), std::fabs(ld(ref2)), std::fabs(ld(lo)), std::fabs(ld(hi)), 1e-6L});
  const LD ulp = eps<double>() * scale;
  if (std::fabs(ld(theta) - brake) <= 8.0L * ulp) return ::testing::AssertionSuccess();
  const LD u_c = ld(phi) - ld(ref1);
  const LD u = ld(theta) - ld(ref1);
  const LD t2 = ld(r.t) * ld(r.t);
  const LD a_brake = u_c > 0 ? -t2 * ld(r.amin) : t2 * ld(r.amax);
  const LD bound = u_c > 0 ? ld(hi) : ld(lo);
  if (!(u * u_c > 0) || std::fabs(u) > std::fabs(u_c) || (u - (brake - ld(ref1))) * u_c < -8.0L * ulp) {
    return ::testing::AssertionFailure() << "not between the brake " << static_cast<double>(brake)
                                         << " and the candidate";
  }
  const LD stop = path_stop(ld(ref1), u, a_brake);
  const LD n = std::floor(std::fabs(u) / a_brake) + 2.0L;
  if ((stop - bound) * (u_c > 0 ? 1 : -1) > 8.0L * n * ulp) {
    return ::testing::AssertionFailure() << "its braking path stops at " << static_cast<double>(stop);
  }
  if (with_oracle) {
    const LD best = oracle_largest_safe(ld(ref1), u_c, a_brake, bound);
    if (std::fabs(u) < best - 16.0L * n * ulp) {
      return ::testing::AssertionFailure() << "step " << static_cast<double>(u) << " shorter than the largest safe "
                                           << static_cast<double>(best);
    }
  }
  return ::testing::AssertionSuccess();
}

//! Exact predicted stop of the candidate phi (oracle L and matrix-form simulation).
LD oracle_stop(double phi, double ref1, const Rates<double>& r) {
  const double v = (phi - ref1) / r.t;  // the filter's own v, the input of eq. (3)
  return simulate_matrix_form(phi, v, r.t, r.amin, r.amax, oracle_horizon(v, r.t, r.amin, r.amax));
}

arms::JointLimits<double> make_limits(double angle_min, double angle_max, const Rates<double>& r) {
  return {angle_min, angle_max, -1e3, 1e3, r.amin, r.amax, 10.0};
}

TEST(AngleLimitFilter, PassesThroughInsideAndBrakesOutside) {
  Rng rng(301);
  const long count = arms::test::scaled(100000);
  long passed = 0;
  long braked = 0;
  for (long i = 0; i < count; ++i) {
    const Rates<double> r = random_rates<double>(rng, 1.0, 1e4);
    const double theta_min = rng.uniform(-3.0, 0.5);
    const double theta_max = theta_min + rng.log_uniform(1e-3, 6.0);
    const arms::AngleLimitFilter<double> filter(make_limits(theta_min, theta_max, r), r.t);
    const double ref1 = rng.uniform(theta_min, theta_max);
    const double a_dn_mag = std::min(-r.amin, r.amax);
    double nu1 = rng.log_uniform(1e-6, 3e3) * r.t * a_dn_mag;
    if (rng.coin()) nu1 = -nu1;
    if (rng.coin(0.05)) nu1 = 0.0;
    const double ref2 = ref1 - r.t * nu1;
    // Candidate: the previous velocity changed by at most one sample of the acceleration limits.
    double v = nu1;
    v += r.t * rng.uniform(static_cast<double>(r.amin), static_cast<double>(r.amax));
    if (rng.coin(0.05)) v = 0.0;
    const double phi = ref1 + r.t * v;
    const LD stop = oracle_stop(phi, ref1, r);
    const LD margin = 1e-9L * std::max(std::fabs(ld(theta_min)), std::fabs(ld(theta_max)));
    const arms::AngleFilterResult<double> out = filter.filter(phi, ref1, ref2);
    SCOPED_TRACE(::testing::Message() << "phi = " << phi << ", ref1 = " << ref1 << ", ref2 = " << ref2
                                      << ", limits [" << theta_min << ", " << theta_max << "], stop "
                                      << static_cast<double>(stop));
    if (stop >= ld(theta_min) + margin && stop <= ld(theta_max) - margin) {
      ASSERT_FALSE(out.braking);
      ASSERT_EQ(bits_of(out.theta_ref), bits_of(phi));
      ++passed;
    } else if (stop < ld(theta_min) - margin || stop > ld(theta_max) + margin) {
      ASSERT_TRUE(out.braking);
      ASSERT_TRUE(branch_result_ok(out.theta_ref, phi, ref1, ref2, theta_min, theta_max, r, i % 20 == 0));
      ++braked;
    }
  }
  std::printf("[ stats    ] filter inside the limits: %ld passed, %ld braked, of %ld\n", passed, braked, count);
  EXPECT_GE(passed, count / 5);
  EXPECT_GE(braked, count / 5);
}

TEST(AngleLimitFilter, RestInsideLimitsIsUntouched) {
  const Rates<double> r{0.0005, -200.0, 200.0};
  const arms::AngleLimitFilter<double> filter(make_limits(-1.0, 1.0, r), r.t);
  for (const double x : {-1.0, -0.3, 0.0, 0.999, 1.0}) {
    const arms::AngleFilterResult<double> out = filter.filter(x, x, x);
    EXPECT_FALSE(out.braking) << x;
    EXPECT_EQ(out.theta_ref, x);
    EXPECT_EQ(out.prediction.horizon, 0.0);
  }
}

// A reference resting or moving beyond a limit (the file comment's "states outside the limits"):
// moving further out is braked, moving back with a stop not beyond the other limit is accepted.
TEST(AngleLimitFilter, OutsideLimitsOnlyMotionBackIsAccepted) {
  Rng rng(302);
  const long count = arms::test::scaled(50000);
  long out_braked = 0;
  long back_accepted = 0;
  long back_braked = 0;
  for (long i = 0; i < count; ++i) {
    const Rates<double> r = random_rates<double>(rng, 1.0, 1e4);
    const double theta_min = rng.uniform(-3.0, 0.5);
    const double theta_max = theta_min + rng.log_uniform(1e-3, 6.0);
    const arms::AngleLimitFilter<double> filter(make_limits(theta_min, theta_max, r), r.t);
    const bool above = rng.coin();  // ref1 above theta_max, or (mirror) below theta_min
    const double beyond = rng.log_uniform(1e-9, 1.0);
    const double ref1 = above ? theta_max + beyond : theta_min - beyond;
    const double a_dn_mag = std::min(-r.amin, r.amax);
    const double nu1 = (rng.coin() ? 1.0 : -1.0) * rng.log_uniform(1e-6, 3e3) * r.t * a_dn_mag;
    const double ref2 = rng.coin(0.1) ? ref1 : ref1 - r.t * nu1;
    const double speed = rng.log_uniform(1e-6, 3e3) * r.t * a_dn_mag;
    const bool outward = rng.coin();
    const double outward_sign = above ? 1.0 : -1.0;
    const double phi = ref1 + r.t * (outward ? outward_sign : -outward_sign) * speed;
    if (phi == ref1) continue;
    const arms::AngleFilterResult<double> out = filter.filter(phi, ref1, ref2);
    SCOPED_TRACE(::testing::Message() << "phi = " << phi << ", ref1 = " << ref1 << ", ref2 = " << ref2
                                      << ", limits [" << theta_min << ", " << theta_max << "]");
    if (outward) {
      ASSERT_TRUE(out.braking);
      const LD tol = 8.0L * eps<double>() * std::max({std::fabs(ld(ref1)), std::fabs(ld(ref2)), 1e-6L});
      ASSERT_LE(std::fabs(ld(out.theta_ref) - oracle_brake(ref1, ref2, r)), tol);
      ++out_braked;
      continue;
    }
    // Moving back: accepted iff the stop does not pass the opposite limit (nor turn back out).
    const LD stop = oracle_stop(phi, ref1, r);
    const LD margin = 1e-9L * std::max(std::fabs(ld(theta_min)), std::fabs(ld(theta_max)));
    const bool stop_ok = above ? (stop >= ld(theta_min) + margin && stop <= ld(ref1) - margin)
                               : (stop <= ld(theta_max) - margin && stop >= ld(ref1) + margin);
    const bool stop_bad = above ? stop < ld(theta_min) - margin : stop > ld(theta_max) + margin;
    if (stop_ok) {
      ASSERT_FALSE(out.braking);
      ASSERT_EQ(bits_of(out.theta_ref), bits_of(phi));
      ++back_accepted;
    } else if (stop_bad) {
      ASSERT_TRUE(out.braking);
      ++back_braked;
    }
  }
  std::printf("[ stats    ] filter outside the limits: %ld outward braked, %ld back accepted, %ld back braked\n",
              out_braked, back_accepted, back_braked);
  EXPECT_GE(out_braked, count / 4);
  EXPECT_GE(back_accepted, count / 8);
  EXPECT_GE(back_braked, count / 100);
}

TEST(AngleLimitFilter, OutsideLimitsHandPickedCases) {
  const Rates<double> r{0.001, -100.0, 100.0};
  const arms::AngleLimitFilter<double> filter(make_limits(-1.0, 1.0, r), r.t);
  // At rest at 1.2 (above theta_max = 1): a candidate further out is braked back to rest at 1.2.
  {
    const arms::AngleFilterResult<double> out = filter.filter(1.2001, 1.2, 1.2);
    EXPECT_TRUE(out.braking);
    EXPECT_EQ(out.theta_ref, 1.2);
  }
  // Moving back slowly (v = -0.1 rad/s, stop about 1.2 - 0.0001 - 0.00005 - ...): accepted.
  {
    const arms::AngleFilterResult<double> out = filter.filter(1.2 - 0.0001, 1.2, 1.2);
    EXPECT_FALSE(out.braking);
    EXPECT_EQ(out.theta_ref, 1.2 - 0.0001);
  }
  // Moving back so fast (v = -30 rad/s: stop about v^2 / (2 |a|) = 4.5 rad further) that it would pass
  // theta_min = -1: braked.
  {
    const arms::AngleFilterResult<double> out = filter.filter(1.2 - 0.03, 1.2, 1.2);
    EXPECT_TRUE(out.braking);
  }
  // Mirror below theta_min.
  {
    const arms::AngleFilterResult<double> out = filter.filter(-1.2 - 0.0001, -1.2, -1.2);
    EXPECT_TRUE(out.braking);
    EXPECT_EQ(out.theta_ref, -1.2);
    const arms::AngleFilterResult<double> back = filter.filter(-1.2 + 0.0001, -1.2, -1.2);
    EXPECT_FALSE(back.braking);
  }
}

// A short stream check of the filter alone: from rest inside, candidates that satisfy the
// velocity/acceleration rows relative to the filtered references (what step 1 hands over),
// pushed towards the limits, keep (I1)-(I3). Tolerances: (I1) 16 ulps of the angle scale,
// (I2) that over T, (I3) that over T^2.
TEST(AngleLimitFilter, StreamsFromRestKeepInvariants) {
  Rng rng(303);
  const long streams = arms::test::scaled(300);
  long brakes = 0;
  for (long s = 0; s < streams; ++s) {
    const Rates<double> r = random_rates<double>(rng, 10.0, 1e3);
    const double theta_min = rng.uniform(-3.0, 0.0);
    const double theta_max = theta_min + rng.log_uniform(1e-2, 6.0);
    const double vmax = rng.log_uniform(0.1, 50.0);
    const double vmin = -rng.log_uniform(0.1, 50.0);
    const arms::JointLimits<double> limits{theta_min, theta_max, vmin, vmax, r.amin, r.amax, 10.0};
    const arms::AngleLimitFilter<double> filter(limits, r.t);
    double ref2 = rng.uniform(theta_min, theta_max);
    double ref1 = ref2;
    const LD scale = std::max(std::fabs(ld(theta_min)), std::fabs(ld(theta_max)));
    const LD tol = 16.0L * eps<double>() * scale;
    const LD t = ld(r.t);
    double push = rng.coin() ? r.amax : r.amin;
    for (int k = 0; k < 3000; ++k) {
      if (rng.coin(0.01)) push = rng.coin() ? r.amax : r.amin;
      const double nu_prev = (ref1 - ref2) / r.t;
      const double a = rng.coin(0.8) ? push : rng.uniform(r.amin, r.amax);
      const double nu = std::clamp(nu_prev + r.t * a, std::max(vmin, nu_prev + r.t * r.amin),
                                   std::min(vmax, nu_prev + r.t * r.amax));
      const double phi = ref1 + r.t * nu;
      const arms::AngleFilterResult<double> out = filter.filter(phi, ref1, ref2);
      if (out.braking) ++brakes;
      const LD th = ld(out.theta_ref);
      ASSERT_GE(th, ld(theta_min) - tol) << "stream " << s << " sample " << k;
      ASSERT_LE(th, ld(theta_max) + tol) << "stream " << s << " sample " << k;
      const LD vel = (th - ld(ref1)) / t;
      ASSERT_GE(vel, ld(vmin) - 2.0L * tol / t);
      ASSERT_LE(vel, ld(vmax) + 2.0L * tol / t);
      const LD acc = (th - 2.0L * ld(ref1) + ld(ref2)) / (t * t);
      ASSERT_GE(acc, ld(r.amin) - 4.0L * tol / (t * t));
      ASSERT_LE(acc, ld(r.amax) + 4.0L * tol / (t * t));
      ref2 = ref1;
      ref1 = out.theta_ref;
    }
  }
  EXPECT_GT(brakes, streams);
}

}  // namespace
