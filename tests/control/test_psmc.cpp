// SPDX-License-Identifier: MIT
// Guarantees of the discrete PSMC (control-spec.md "PSMC (paper eq. (4)),
// discrete form"), each against an oracle written here from the law itself:
//  * |tau| <= F and finite for random and adversarial inputs (NaN, inf, 1e300 / 1e30);
//  * with F = +inf and the proxy on the reference: a discrete PID with
//    inertia feed-forward M r'', written from its continuous law, sample by sample;
//  * every sample satisfies both relations of eq. (4) in backward differences
//    (the PID relation between tau, p, theta and tau in sgn_F(sigma)), from
//    the outputs alone;
//  * after a blocked-joint saturation the proxy returns along
//    J beta'' + H beta' + beta = 0 (an independent recursion, and the closed
//    form (c0 + c1 k) z^k of the critically damped case);
//  * bumpless reset, the non-finite input policy, validate(), tune_psmc(),
//    and the saturated PID's wind-up on the same scenario.
// Long double (x87, 64-bit mantissa) is used for the oracles so that their own
// rounding is negligible next to the controller's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "arms/control.hpp"
#include "support/test_config.hpp"

namespace {

using arms::Psmc;
using arms::PsmcConfigError;
using arms::PsmcGains;
using arms::PsmcSample;
using arms::PsmcStatus;

using LD = long double;
constexpr double kPi = 3.14159265358979323846;
template <typename T>
constexpr LD ld(T x) noexcept {
  return static_cast<LD>(x);
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}
bool chance(std::mt19937_64& rng, double p) { return uniform(rng, 0, 1) < p; }

template <typename Scalar>
constexpr double eps() noexcept {
  return static_cast<double>(std::numeric_limits<Scalar>::epsilon());
}

//! Random gains and period: independent M, B, K, L (each sometimes zero), any
//! J, H >= 0 (over-, critically and under-damped surfaces, and zero), Tc from
//! 30 us to 5 ms. F = +inf.
struct RandomConfig {
  PsmcGains<double> gains;
  double period = 0;
};

RandomConfig random_config(std::mt19937_64& rng) {
  RandomConfig c;
  c.period = chance(rng, 0.3) ? 0.00025 : log_uniform(rng, 3e-5, 5e-3);
  const double w = log_uniform(rng, 1, 500);
  const double m = log_uniform(rng, 1e-4, 1);
  auto maybe_zero = [&](double x) { return chance(rng, 0.1) ? 0.0 : x; };
  PsmcGains<double>& g = c.gains;
  g.M = maybe_zero(m);
  g.B = maybe_zero(3 * m * w * log_uniform(rng, 0.1, 10));
  g.K = maybe_zero(3 * m * w * w * log_uniform(rng, 0.1, 10));
  g.L = maybe_zero(m * w * w * w * log_uniform(rng, 0.1, 10));
  if (g.M == 0 && g.B == 0 && g.K == 0 && g.L == 0) g.K = m * w * w;
  g.H = chance(rng, 0.1) ? 0.0 : log_uniform(rng, 1e-4, 1);
  g.J = chance(rng, 0.1) ? 0.0 : g.H * g.H / 4 * log_uniform(rng, 0.01, 100);
  if (g.H == 0 && chance(rng, 0.5)) g.J = log_uniform(rng, 1e-8, 1e-2);
  g.F = std::numeric_limits<double>::infinity();
  return c;
}

//! Random reference and measurement streams of several kinds, around a random
//! offset (up to 1e3 rad, so rounding is relative to small differences of
//! large angles in some streams).
struct Streams {
  std::vector<double> theta, ref;
};

Streams random_streams(std::mt19937_64& rng, std::size_t length, double period) {
  Streams s;
  s.theta.resize(length);
  s.ref.resize(length);
  const double offset = chance(rng, 0.5) ? uniform(rng, -3, 3) : (chance(rng, 0.5) ? 1 : -1) * log_uniform(rng, 1, 1e3);
  const double amp = log_uniform(rng, 1e-4, 2);
  const double freq = log_uniform(rng, 0.1, 50);
  const int kind = static_cast<int>(uniform(rng, 0, 4));
  double r = offset;
  double th = offset + uniform(rng, -amp, amp);
  for (std::size_t k = 0; k < length; ++k) {
    const double t = static_cast<double>(k) * period;
    switch (kind) {
      case 0: r = offset + amp * std::sin(2 * kPi * freq * t); break;  // smooth
      case 1: r += amp * 0.05 * uniform(rng, -1, 1); break;            // random walk
      case 2:
        if (chance(rng, 0.01)) r = offset + uniform(rng, -amp, amp);
        break;                                               // jumps
      default: r = offset + uniform(rng, -amp, amp); break;  // noise
    }
    th = chance(rng, 0.5) ? r + amp * 0.1 * uniform(rng, -1, 1) : th + amp * 0.02 * uniform(rng, -1, 1);
    s.ref[k] = r;
    s.theta[k] = th;
  }
  return s;
}

// ---------------------------------------------------------------------------
// validate(), to_string(), tune_psmc()
// ---------------------------------------------------------------------------

TEST(PsmcValidate, AcceptsTunedGainsZeroSwitchingGainsAndInfiniteTorqueLimit) {
  PsmcGains<double> g = arms::tune_psmc(0.025, 50.0, 0.0, 6.36);
  EXPECT_EQ(g.validate(0.00025), PsmcConfigError::kNone);
  g.F = std::numeric_limits<double>::infinity();
  EXPECT_EQ(g.validate(0.00025), PsmcConfigError::kNone);
  g.J = g.H = 0;  // a plain saturated-PID-like surface sigma = -beta is valid
  EXPECT_EQ(g.validate(0.00025), PsmcConfigError::kNone);
  g = PsmcGains<double>{0, 0, 1, 0, 0, 0, 1};  // P only
  EXPECT_EQ(g.validate(0.001), PsmcConfigError::kNone);
  EXPECT_EQ(arms::tune_psmc(0.025f, 50.0f, 0.0f, 6.36f).validate(0.00025f), PsmcConfigError::kNone);
}

template <typename Scalar>
void check_rejections() {
  using E = PsmcConfigError;
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar tc = Scalar(0.00025);
  const PsmcGains<Scalar> good = arms::tune_psmc(Scalar(0.025), Scalar(50), Scalar(0), Scalar(6.36));
  ASSERT_EQ(good.validate(tc), E::kNone);
  Scalar PsmcGains<Scalar>::*const fields[] = {&PsmcGains<Scalar>::M, &PsmcGains<Scalar>::B, &PsmcGains<Scalar>::K,
                                               &PsmcGains<Scalar>::L, &PsmcGains<Scalar>::J, &PsmcGains<Scalar>::H,
                                               &PsmcGains<Scalar>::F};
  int index = 0;
  for (Scalar PsmcGains<Scalar>::*f : fields) {
    const bool is_f = index++ == 6;
    PsmcGains<Scalar> g = good;
    g.*f = nan;
    EXPECT_EQ(g.validate(tc), E::kNotANumber) << "field " << index;
    g.*f = inf;
    EXPECT_EQ(g.validate(tc), is_f ? E::kNone : E::kInfiniteGain) << "field " << index;
    g.*f = -inf;
    EXPECT_EQ(g.validate(tc), is_f ? E::kTorqueLimitNotPositive : E::kInfiniteGain) << "field " << index;
    g.*f = Scalar(-1e-3);
    EXPECT_EQ(g.validate(tc), is_f ? E::kTorqueLimitNotPositive : E::kNegativeGain) << "field " << index;
    g.*f = Scalar(0);
    if (is_f) {
      EXPECT_EQ(g.validate(tc), E::kTorqueLimitNotPositive);
    } else {
      EXPECT_EQ(g.validate(tc), E::kNone) << "one zero gain alone is valid, field " << index;
    }
  }
  EXPECT_EQ(good.validate(nan), E::kNotANumber);
  EXPECT_EQ(good.validate(Scalar(0)), E::kSamplePeriodNotPositive);
  EXPECT_EQ(good.validate(Scalar(-1e-3)), E::kSamplePeriodNotPositive);
  EXPECT_EQ(good.validate(-inf), E::kSamplePeriodNotPositive);
  EXPECT_EQ(good.validate(inf), E::kSamplePeriodInfinite);
  PsmcGains<Scalar> g = good;
  g.M = g.B = g.K = g.L = Scalar(0);
  EXPECT_EQ(g.validate(tc), E::kPidCoefficientNotPositive);
  // G underflows to 0: M/Tc^2 and the others are below the smallest subnormal.
  g = PsmcGains<Scalar>{std::numeric_limits<Scalar>::denorm_min(), 0, 0, 0, 0, 0, 1};
  EXPECT_EQ(g.validate(Scalar(1e10)), E::kPidCoefficientNotPositive);
  // G overflows: M/Tc^2 with a tiny Tc.
  const Scalar tiny = std::numeric_limits<Scalar>::min() * Scalar(1e6);
  g = good;
  EXPECT_EQ(g.validate(tiny), E::kPidCoefficientInfinite);
  // Q overflows while G does not: J/Tc^2 huge, M = B = 0.
  g = PsmcGains<Scalar>{0, 0, 1, 0, std::numeric_limits<Scalar>::max() / Scalar(16), 0, 1};
  EXPECT_EQ(g.validate(Scalar(0.01)), E::kSwitchingCoefficientInvalid);
  // Priority: NaN before infinite before negative.
  g = good;
  g.M = nan;
  g.B = inf;
  g.K = Scalar(-1);
  EXPECT_EQ(g.validate(tc), E::kNotANumber);
  g.M = Scalar(1);
  EXPECT_EQ(g.validate(tc), E::kInfiniteGain);
}

TEST(PsmcValidate, RejectsEachBadCaseWithItsError) {
  check_rejections<double>();
  check_rejections<float>();
}

TEST(PsmcValidate, ToStringNamesEveryValue) {
  std::vector<std::string> seen;
  for (int e = 0; e <= static_cast<int>(PsmcConfigError::kSwitchingCoefficientInvalid); ++e) {
    const std::string s = arms::to_string(static_cast<PsmcConfigError>(e));
    EXPECT_NE(s, "unknown error");
    EXPECT_EQ(std::count(seen.begin(), seen.end(), s), 0) << s;
    seen.push_back(s);
  }
  seen.clear();
  for (int e = 0; e <= static_cast<int>(PsmcStatus::kInvalidConfiguration); ++e) {
    const std::string s = arms::to_string(static_cast<PsmcStatus>(e));
    EXPECT_NE(s, "unknown");
    EXPECT_EQ(std::count(seen.begin(), seen.end(), s), 0) << s;
    seen.push_back(s);
  }
}

TEST(PsmcValidate, InvalidControllerOutputsZeroTorque) {
  const PsmcGains<double> bad{0.01, -1, 1, 1, 0, 0, 5};
  Psmc<double> c(bad, 0.00025, 0.5);
  EXPECT_EQ(c.config_error(), PsmcConfigError::kNegativeGain);
  Psmc<double> unconfigured;
  EXPECT_EQ(unconfigured.config_error(), PsmcConfigError::kNotConfigured);  // a real "not configured"
  for (Psmc<double>* p : {&c, &unconfigured}) {
    for (const double x : {0.0, 1.0, std::nan(""), 1e300}) {
      const PsmcSample<double> s = p->step(x, 2.0);
      EXPECT_EQ(s.status, PsmcStatus::kInvalidConfiguration);
      EXPECT_EQ(s.tau, 0.0);
      EXPECT_FALSE(s.saturated);
    }
  }
  EXPECT_EQ(c.reset(0.0), PsmcStatus::kInvalidConfiguration);
  // Re-configuring with valid gains makes it work.
  EXPECT_EQ(c.configure(arms::tune_psmc(0.01, 50.0, 0.0, 5.0), 0.00025, 0.5), PsmcConfigError::kNone);
  EXPECT_EQ(c.step(0.5, 0.5).status, PsmcStatus::kOk);
}

TEST(PsmcTune, FollowsTheSpecRule) {
  std::mt19937_64 rng(arms::test::kSeed + 1);
  const long n = arms::test::scaled(10000);
  double worst = 0;  // relative error, in units of eps
  auto rel = [](LD got, LD want) {
    return static_cast<double>(std::fabs(got - want) / std::fabs(want)) / eps<double>();
  };
  for (long i = 0; i < n; ++i) {
    const double m = log_uniform(rng, 1e-5, 10);
    const double w = log_uniform(rng, 0.1, 2000);
    const double h_in =
        chance(rng, 0.3) ? (chance(rng, 0.5) ? 0.0 : -log_uniform(rng, 1e-3, 1)) : log_uniform(rng, 1e-3, 1);
    const double f = log_uniform(rng, 0.1, 100);
    const PsmcGains<double> g = arms::tune_psmc(m, w, h_in, f);
    const LD h = h_in > 0 ? ld(h_in) : 3 / ld(w);
    EXPECT_EQ(g.M, m);
    EXPECT_EQ(g.F, f);
    worst = std::max({worst, rel(ld(g.B), 3 * ld(m) * ld(w)), rel(ld(g.K), 3 * ld(m) * ld(w) * ld(w)),
                      rel(ld(g.L), ld(m) * ld(w) * ld(w) * ld(w)), rel(ld(g.H), h), rel(ld(g.J), h * h / 4)});
    // Critically damped surface: H^2 = 4 J.
    EXPECT_LE(rel(ld(g.H) * ld(g.H), 4 * ld(g.J)), 4.0);
    EXPECT_EQ(g.validate(0.00025), PsmcConfigError::kNone);
  }
  std::printf("tune_psmc: worst relative error %.2f eps over %ld cases\n", worst, n);
  EXPECT_LE(worst, 4.0);
  // A NaN recovery time is passed through to validate().
  EXPECT_EQ(arms::tune_psmc(0.01, 50.0, std::nan(""), 5.0).validate(0.00025), PsmcConfigError::kNotANumber);
  // constexpr, and the ARMS example: w = 50 rad/s -> H = 60 ms, J = 0.9 ms^2.
  constexpr PsmcGains<double> arms_like = arms::tune_psmc(0.025, 50.0, -1.0, 6.36);
  static_assert(arms_like.B == 3 * 0.025 * 50.0, "B = 3 M w");
  EXPECT_NEAR(arms_like.H, 0.06, 1e-17);
  EXPECT_NEAR(arms_like.J, 0.0009, 1e-18);
}

// ---------------------------------------------------------------------------
// Reset
// ---------------------------------------------------------------------------

template <typename Scalar>
void check_bumpless_reset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const long n = arms::test::scaled(2000);
  for (long i = 0; i < n; ++i) {
    RandomConfig cfg = random_config(rng);
    cfg.gains.F = chance(rng, 0.5) ? std::numeric_limits<double>::infinity() : log_uniform(rng, 1e-3, 100);
    const auto angle = static_cast<Scalar>(uniform(rng, -1e3, 1e3));
    Psmc<Scalar> c(cfg.gains.cast<Scalar>(), static_cast<Scalar>(cfg.period), angle);
    ASSERT_EQ(c.config_error(), PsmcConfigError::kNone);
    // Fresh from the constructor: at rest on the reference, the torque is exactly 0 and stays 0.
    for (int k = 0; k < 50; ++k) {
      const PsmcSample<Scalar> s = c.step(angle, angle);
      ASSERT_EQ(s.tau, Scalar(0)) << "case " << i << " k " << k;
      ASSERT_EQ(s.proxy, angle);
      ASSERT_EQ(s.status, PsmcStatus::kOk);
    }
    // Mid-run, after arbitrary motion and saturation: reset() is bumpless again.
    const Streams st = random_streams(rng, 200, cfg.period);
    for (std::size_t k = 0; k < st.ref.size(); ++k) {
      (void)c.step(static_cast<Scalar>(st.theta[k]), static_cast<Scalar>(st.ref[k]));
    }
    const auto here = static_cast<Scalar>(uniform(rng, -3, 3));
    ASSERT_EQ(c.reset(here), PsmcStatus::kOk);
    EXPECT_EQ(c.torque(), Scalar(0));
    const PsmcSample<Scalar> s = c.step(here, here);
    ASSERT_EQ(s.tau, Scalar(0)) << "case " << i;
    ASSERT_EQ(s.status, PsmcStatus::kOk);
  }
}

TEST(PsmcReset, FirstTorqueOnTheReferenceIsZeroDouble) { check_bumpless_reset<double>(arms::test::kSeed + 2); }
TEST(PsmcReset, FirstTorqueOnTheReferenceIsZeroFloat) { check_bumpless_reset<float>(arms::test::kSeed + 3); }

// reset(theta0, r0) with the joint at rest at theta0 off the reference r0:
// from the law with p[-1] = p[-2] = theta0, beta[-1] = beta[-2] = b0 = theta0 - r0
// and theta = theta0 held: sigma = 0 gives Q beta0' = (2J/Tc^2 + H/Tc) b0 - J/Tc^2 b0,
// and the PID relation gives tau = (M/Tc^2 + B/Tc + K + L Tc)(p - theta0) = G (beta0' - b0) = -(G/Q) b0.
TEST(PsmcReset, OffTheReferenceStartsOnTheSlidingSurface) {
  std::mt19937_64 rng(arms::test::kSeed + 4);
  const long n = arms::test::scaled(20000);
  double worst = 0;
  for (long i = 0; i < n; ++i) {
    const RandomConfig cfg = random_config(rng);
    const PsmcGains<double>& g = cfg.gains;
    const double tc = cfg.period;
    const double theta0 = uniform(rng, -3, 3);
    const double r0 = theta0 + uniform(rng, -1, 1);
    Psmc<double> c(g, tc);
    ASSERT_EQ(c.reset(theta0, r0), PsmcStatus::kOk);
    const PsmcSample<double> s = c.step(theta0, r0);
    const LD tcl = ld(tc);
    const LD gg = ld(g.M) / (tcl * tcl) + ld(g.B) / tcl + ld(g.K) + ld(g.L) * tcl;
    const LD q = ld(g.J) / (tcl * tcl) + ld(g.H) / tcl + 1;
    const LD b0 = ld(theta0) - ld(r0);
    const LD beta = ((2 * ld(g.J) / (tcl * tcl) + ld(g.H) / tcl) * b0 - ld(g.J) / (tcl * tcl) * b0) / q;
    const LD want = -gg / q * b0;
    const LD want_p = ld(r0) + beta;
    // Rounding: p is rounded to ulp(|p|), and tau carries G times that.
    const double scale = static_cast<double>(gg * (std::fabs(ld(r0)) + std::fabs(ld(theta0)) + std::fabs(b0)));
    const double err = static_cast<double>(std::fabs(ld(s.tau) - want)) / (eps<double>() * scale);
    worst = std::max(worst, err);
    ASSERT_LE(err, 16.0) << "case " << i << " tau " << s.tau << " want " << static_cast<double>(want);
    ASSERT_LE(static_cast<double>(std::fabs(ld(s.proxy) - want_p)),
              8 * eps<double>() * (std::fabs(r0) + std::fabs(theta0)));
    ASSERT_FALSE(s.saturated);
  }
  std::printf("reset off the reference: worst |tau - oracle| = %.2f eps * G * |angles| over %ld cases\n", worst, n);
}

TEST(PsmcReset, RefusesNonFiniteArguments) {
  const PsmcGains<double> g = arms::tune_psmc(0.01, 50.0, 0.0, 5.0);
  Psmc<double> c(g, 0.00025, 0.25);
  Psmc<double> twin(g, 0.00025, 0.25);
  (void)c.step(0.3, 0.5);
  (void)twin.step(0.3, 0.5);
  EXPECT_EQ(c.reset(std::nan("")), PsmcStatus::kNonFiniteMeasurement);
  EXPECT_EQ(c.reset(std::numeric_limits<double>::infinity()), PsmcStatus::kNonFiniteMeasurement);
  EXPECT_EQ(c.reset(0.1, std::nan("")), PsmcStatus::kNonFiniteReference);
  EXPECT_EQ(c.reset(1.7e308, -1.7e308), PsmcStatus::kNumericalOverflow);
  for (int k = 0; k < 100; ++k) {  // the refused resets changed nothing
    const PsmcSample<double> a = c.step(0.3 + 1e-3 * k, 0.5);
    const PsmcSample<double> b = twin.step(0.3 + 1e-3 * k, 0.5);
    ASSERT_EQ(a.tau, b.tau);
    ASSERT_EQ(a.proxy, b.proxy);
  }
}

// ---------------------------------------------------------------------------
// F = +inf, proxy on the reference: PSMC == discrete PID with inertia feed-forward
// ---------------------------------------------------------------------------

//! The discrete PID of the spec, written from its continuous law
//! tau = M r'' - B alpha'' - K alpha' - L alpha, alpha' = theta - r, with
//! backward differences at Tc and alpha the running sum of Tc (theta - r).
//! Starts at rest at r0 (r[-1] = r[-2] = theta[-1] = r0, alpha = 0). Long double.
class ReferencePid {
 public:
  ReferencePid(const PsmcGains<double>& g, double period, double r0)
      : m_(ld(g.M)), b_(ld(g.B)), k_(ld(g.K)), l_(ld(g.L)), tc_(ld(period)), r1_(ld(r0)), r2_(ld(r0)) {}

  LD step(LD theta, LD r) {
    const LD r_dd = ((r - r1_) - (r1_ - r2_)) / (tc_ * tc_);  // r''
    const LD alpha_d = theta - r;                             // alpha'
    const LD alpha_dd = (alpha_d - alpha_d1_) / tc_;          // alpha''
    alpha_ += tc_ * alpha_d;                                  // alpha
    r2_ = r1_;
    r1_ = r;
    alpha_d1_ = alpha_d;
    return m_ * r_dd - b_ * alpha_dd - k_ * alpha_d - l_ * alpha_;
  }
  [[nodiscard]] LD alpha() const { return alpha_; }

 private:
  LD m_, b_, k_, l_, tc_;
  LD r1_, r2_;
  LD alpha_d1_ = 0;
  LD alpha_ = 0;
};

template <typename Scalar>
void check_pid_equivalence(std::uint64_t seed, double tol_eps) {
  std::mt19937_64 rng(seed);
  const long sequences = arms::test::scaled(100);
  double worst = 0;
  long samples = 0;
  for (long n = 0; n < sequences; ++n) {
    const RandomConfig cfg = random_config(rng);
    const PsmcGains<Scalar> gs = cfg.gains.cast<Scalar>();
    const auto tcs = static_cast<Scalar>(cfg.period);
    // The oracle uses exactly the Scalar values the controller sees.
    const PsmcGains<double> gd = gs.template cast<double>();
    const auto tc = static_cast<double>(tcs);
    const Streams st = random_streams(rng, 1000, tc);
    const auto r0 = static_cast<Scalar>(st.ref[0]);
    Psmc<Scalar> c(gs, tcs, r0);  // proxy on the reference: reset at r0 with theta[-1] = r0
    ASSERT_EQ(c.config_error(), PsmcConfigError::kNone);
    ReferencePid pid(gd, tc, static_cast<double>(r0));
    const LD gg = ld(gd.M) / (ld(tc) * ld(tc)) + ld(gd.B) / ld(tc) + ld(gd.K) + ld(gd.L) * ld(tc);
    LD r1 = ld(r0), r2 = ld(r0), th1 = ld(r0), max_alpha = 0;
    for (std::size_t k = 0; k < st.ref.size(); ++k) {
      const auto theta = static_cast<Scalar>(st.theta[k]);
      const auto r = static_cast<Scalar>(st.ref[k]);
      const PsmcSample<Scalar> s = c.step(theta, r);
      const LD want = pid.step(ld(theta), ld(r));
      ASSERT_EQ(s.status, PsmcStatus::kOk);
      ASSERT_FALSE(s.saturated);
      ASSERT_EQ(s.proxy, r) << "beta must stay exactly 0: seq " << n << " k " << k;
      max_alpha = std::max(max_alpha, std::fabs(pid.alpha()));
      // Rounding scale: G times the differences the law is made of, the
      // torque itself, and the integral's accumulated rounding (k+1) ulps of alpha.
      const LD th = ld(theta), rl = ld(r);
      const LD scale = gg * (std::fabs(rl - r1) + std::fabs(r1 - r2) + std::fabs(th - rl) + std::fabs(th - r1) +
                             std::fabs(th1 - r1)) +
                       std::fabs(want) + ld(gd.L) * ld(k + 1) * max_alpha;
      const double err = scale > 0 ? static_cast<double>(std::fabs(ld(s.tau) - want) / scale) / eps<Scalar>() : 0.0;
      worst = std::max(worst, err);
      ASSERT_LE(err, tol_eps) << "seq " << n << " k " << k << " tau " << s.tau << " pid " << static_cast<double>(want)
                              << " Tc " << tc << " M " << gd.M << " B " << gd.B << " K " << gd.K << " L " << gd.L
                              << " J " << gd.J << " H " << gd.H;
      r2 = r1;
      r1 = rl;
      th1 = th;
      ++samples;
    }
  }
  std::printf("PSMC(F=inf) vs PID, %s: worst error %.3f eps * scale over %ld samples\n",
              sizeof(Scalar) == sizeof(double) ? "double" : "float", worst, samples);
}

// Tolerance: 16 eps of the rounding scale (measured worst: see the printout).
TEST(PsmcPidEquivalence, UnsaturatedPsmcIsThePidDouble) { check_pid_equivalence<double>(arms::test::kSeed + 5, 16.0); }
TEST(PsmcPidEquivalence, UnsaturatedPsmcIsThePidFloat) { check_pid_equivalence<float>(arms::test::kSeed + 6, 16.0); }

// ---------------------------------------------------------------------------
// Every sample satisfies eq. (4) in backward differences, from the outputs alone
// ---------------------------------------------------------------------------

struct Eq4Stats {
  double pid = 0;    // worst PID-relation residual / (eps * scale)
  double sigma = 0;  // worst |sigma| when unsaturated (or wrong-sign sigma when saturated) / (eps * scale)
  double diag = 0;   // worst |out.sigma - sigma_test| / (eps * scale)
  long samples = 0;
  long saturated = 0;
  long diverged = 0;  // sequences ended by an overflow of a diverging (unstable-gain) proxy
};

template <typename Scalar>
void check_eq4(std::uint64_t seed, double tol_eps, Eq4Stats* stats) {
  std::mt19937_64 rng(seed);
  const long sequences = arms::test::scaled(100);
  for (long n = 0; n < sequences; ++n) {
    RandomConfig cfg = random_config(rng);
    cfg.gains.F = log_uniform(rng, 1e-3, 1e3);
    const PsmcGains<Scalar> gs = cfg.gains.cast<Scalar>();
    const auto tcs = static_cast<Scalar>(cfg.period);
    const PsmcGains<double> g = gs.template cast<double>();
    const LD tc = ld(tcs);
    const Streams st = random_streams(rng, 1000, static_cast<double>(tcs));
    const auto theta0 = static_cast<Scalar>(st.theta[0] + uniform(rng, -0.1, 0.1));
    Psmc<Scalar> c(gs, tcs, theta0);
    ASSERT_EQ(c.config_error(), PsmcConfigError::kNone);
    const LD gg = ld(g.M) / (tc * tc) + ld(g.B) / tc + ld(g.K) + ld(g.L) * tc;
    const LD q = ld(g.J) / (tc * tc) + ld(g.H) / tc + 1;
    // History from reset(theta0): p[-1] = p[-2] = theta0, theta[-1] = theta0, alpha = 0, beta[-1] = beta[-2] = 0.
    LD p1 = ld(theta0), p2 = p1, th1 = p1, alpha = 0, max_alpha = 0, b1 = 0, b2 = 0;
    for (std::size_t k = 0; k < st.ref.size(); ++k) {
      const auto theta = static_cast<Scalar>(st.theta[k]);
      const auto r = static_cast<Scalar>(st.ref[k]);
      const PsmcSample<Scalar> s = c.step(theta, r);
      if (s.status == PsmcStatus::kNumericalOverflow) {
        // Random gains need not make M s^3 + B s^2 + K s + L stable (e.g. B = K = 0):
        // then the saturated proxy diverges (open loop here) until the arithmetic
        // overflows. That must be the only reason, and the sequence ends there.
        const LD big = ld(std::numeric_limits<Scalar>::max()) * LD(1e-9);
        ASSERT_TRUE(std::fabs(p1) > big || std::fabs(alpha) / tc > big)
            << "overflow with a moderate state, seq " << n << " k " << k << " p1 " << static_cast<double>(p1);
        ++stats->diverged;
        break;
      }
      ASSERT_EQ(s.status, PsmcStatus::kOk) << "seq " << n << " k " << k;
      const LD p = ld(s.proxy), th = ld(theta), tau = ld(s.tau), f = ld(g.F);
      ASSERT_LE(std::fabs(tau), f);
      // (a) tau = M p'' - B alpha'' - K alpha' - L alpha, alpha' = theta - p.
      alpha += tc * (th - p);
      max_alpha = std::max(max_alpha, std::fabs(alpha));
      const LD pid = ld(g.M) * ((p - p1) - (p1 - p2)) / (tc * tc) - ld(g.B) * ((th - p) - (th1 - p1)) / tc -
                     ld(g.K) * (th - p) - ld(g.L) * alpha;
      const LD pid_scale = gg * (std::fabs(p) + std::fabs(p - p1) + std::fabs(p1 - p2) + std::fabs(th - p) +
                                 std::fabs(th1 - p1) + std::fabs(th - p1)) +
                           std::fabs(tau) + ld(g.L) * ld(k + 1) * max_alpha;
      const double pid_err = static_cast<double>(std::fabs(tau - pid) / pid_scale) / eps<Scalar>();
      // (b) tau in sgn_F(sigma), sigma = -J beta'' - H beta' - beta, beta = p - r.
      const LD beta = p - ld(r);
      const LD sigma = -ld(g.J) * ((beta - b1) - (b1 - b2)) / (tc * tc) - ld(g.H) * (beta - b1) / tc - beta;
      const LD sigma_scale = q * (std::fabs(p) + std::fabs(ld(r)) + std::fabs(b1) + std::fabs(b2));
      LD violation = 0;
      if (tau == f) {
        violation = std::max(LD(0), -sigma);
      } else if (tau == -f) {
        violation = std::max(LD(0), sigma);
      } else {
        violation = std::fabs(sigma);
      }
      const double sigma_err = static_cast<double>(violation / sigma_scale) / eps<Scalar>();
      const double diag_err = static_cast<double>(std::fabs(ld(s.sigma) - sigma) / sigma_scale) / eps<Scalar>();
      stats->pid = std::max(stats->pid, pid_err);
      stats->sigma = std::max(stats->sigma, sigma_err);
      stats->diag = std::max(stats->diag, diag_err);
      ++stats->samples;
      if (s.saturated) {
        ++stats->saturated;
        ASSERT_EQ(std::fabs(tau), f) << "saturated flag without |tau| = F";
      }
      ASSERT_LE(pid_err, tol_eps) << "PID relation, seq " << n << " k " << k;
      ASSERT_LE(sigma_err, tol_eps) << "sgn_F relation, seq " << n << " k " << k << " tau " << s.tau << " sigma "
                                    << static_cast<double>(sigma);
      ASSERT_LE(diag_err, tol_eps) << "reported sigma, seq " << n << " k " << k;
      p2 = p1;
      p1 = p;
      th1 = th;
      b2 = b1;
      b1 = beta;
    }
  }
}

//! check_eq4 in Scalar, reported; the streams must exercise both regimes.
template <typename Scalar>
void expect_eq4(std::uint64_t seed) {
  Eq4Stats st;
  check_eq4<Scalar>(seed, 16.0, &st);
  std::printf(
      "eq. (4), %s: worst PID residual %.3f, sgn_F residual %.3f, reported sigma %.3f (eps * scale); "
      "%ld of %ld samples saturated; %ld sequences diverged (unstable gains)\n",
      sizeof(Scalar) == sizeof(double) ? "double" : "float", st.pid, st.sigma, st.diag, st.saturated, st.samples,
      st.diverged);
  EXPECT_GT(st.saturated, st.samples / 20) << "the streams must exercise saturation";
  EXPECT_LT(st.saturated, st.samples - st.samples / 20) << "and the unsaturated regime";
}

TEST(PsmcEq4, EverySampleSatisfiesBothRelationsDouble) { expect_eq4<double>(arms::test::kSeed + 7); }
TEST(PsmcEq4, EverySampleSatisfiesBothRelationsFloat) { expect_eq4<float>(arms::test::kSeed + 8); }

// ---------------------------------------------------------------------------
// |tau| <= F and finite for any input; the status names what happened
// ---------------------------------------------------------------------------

template <typename Scalar>
Scalar adversarial_value(std::mt19937_64& rng, Scalar huge) {
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  switch (static_cast<int>(uniform(rng, 0, 12))) {
    case 0: return std::numeric_limits<Scalar>::quiet_NaN();
    case 1: return inf;
    case 2: return -inf;
    case 3: return huge;
    case 4: return -huge;
    case 5: return std::numeric_limits<Scalar>::max();
    case 6: return std::numeric_limits<Scalar>::lowest();
    case 7: return std::numeric_limits<Scalar>::denorm_min();
    case 8: return huge * static_cast<Scalar>(uniform(rng, -1, 1));
    case 9: return static_cast<Scalar>(log_uniform(rng, 1e3, 1e20) * (chance(rng, 0.5) ? 1 : -1));
    default: return static_cast<Scalar>(uniform(rng, -3, 3));
  }
}

template <typename Scalar>
void check_bounded(std::uint64_t seed, Scalar huge) {
  std::mt19937_64 rng(seed);
  const long sequences = arms::test::scaled(100);
  long counts[5] = {0, 0, 0, 0, 0};
  long samples = 0;
  for (long n = 0; n < sequences; ++n) {
    RandomConfig cfg = random_config(rng);
    cfg.gains.F = chance(rng, 0.2) ? std::numeric_limits<double>::infinity() : log_uniform(rng, 1e-3, 1e3);
    const PsmcGains<Scalar> g = cfg.gains.cast<Scalar>();
    Psmc<Scalar> c(g, static_cast<Scalar>(cfg.period), static_cast<Scalar>(uniform(rng, -3, 3)));
    ASSERT_EQ(c.config_error(), PsmcConfigError::kNone);
    const double p_bad = uniform(rng, 0, 1);
    const int pattern = static_cast<int>(uniform(rng, 0, 3));
    Scalar prev_tau(0);
    for (int k = 0; k < 1000; ++k) {
      Scalar theta = static_cast<Scalar>(uniform(rng, -3, 3));
      Scalar r = static_cast<Scalar>(uniform(rng, -3, 3));
      if (pattern == 0) {  // alternating extremes, the worst for the differences
        theta = (k % 2 ? huge : -huge) * (chance(rng, 0.5) ? Scalar(1) : Scalar(-1));
        r = chance(rng, p_bad) ? adversarial_value(rng, huge) : -theta;
      } else {
        if (chance(rng, p_bad)) theta = adversarial_value(rng, huge);
        if (chance(rng, p_bad)) r = adversarial_value(rng, huge);
      }
      const PsmcSample<Scalar> s = c.step(theta, r);
      ++samples;
      ++counts[static_cast<int>(s.status)];
      ASSERT_TRUE(std::isfinite(s.tau)) << "seq " << n << " k " << k;
      ASSERT_LE(std::fabs(s.tau), g.F) << "seq " << n << " k " << k;
      ASSERT_TRUE(std::isfinite(s.proxy));
      ASSERT_TRUE(std::isfinite(s.sigma));
      ASSERT_TRUE(std::isfinite(c.integral()));
      if (!std::isfinite(theta)) {
        ASSERT_EQ(s.status, PsmcStatus::kNonFiniteMeasurement);
      } else if (!std::isfinite(r)) {
        ASSERT_TRUE(s.status == PsmcStatus::kNonFiniteReference || s.status == PsmcStatus::kNumericalOverflow)
            << arms::to_string(s.status);
      } else {
        ASSERT_TRUE(s.status == PsmcStatus::kOk || s.status == PsmcStatus::kNumericalOverflow)
            << arms::to_string(s.status);
      }
      if (s.status == PsmcStatus::kNonFiniteMeasurement || s.status == PsmcStatus::kNumericalOverflow) {
        ASSERT_EQ(s.tau, prev_tau) << "a held sample repeats the previous torque";
      }
      prev_tau = s.tau;
    }
    // reset() always brings it back.
    ASSERT_EQ(c.reset(Scalar(0.5)), PsmcStatus::kOk);
    const PsmcSample<Scalar> s = c.step(Scalar(0.5), Scalar(0.5));
    ASSERT_EQ(s.tau, Scalar(0));
    ASSERT_EQ(s.status, PsmcStatus::kOk);
  }
  std::printf("bounded, %s: %ld samples: ok %ld, non-finite ref %ld, non-finite measurement %ld, overflow %ld\n",
              sizeof(Scalar) == sizeof(double) ? "double" : "float", samples, counts[0], counts[1], counts[2],
              counts[3]);
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 0);
  EXPECT_GT(counts[2], 0);
  EXPECT_GT(counts[3], 0) << "the huge inputs must reach the overflow policy";
}

TEST(PsmcBounded, TorqueFiniteAndWithinFForAnyInputDouble) { check_bounded<double>(arms::test::kSeed + 9, 1e300); }
TEST(PsmcBounded, TorqueFiniteAndWithinFForAnyInputFloat) { check_bounded<float>(arms::test::kSeed + 10, 1e30f); }

// ---------------------------------------------------------------------------
// Non-finite input policy
// ---------------------------------------------------------------------------

//! The setting of the twin tests below: a random 1000-sample stream and two
//! identical controllers (a random configuration, F 1e-2..1e3 Nm) starting
//! at its first angle.
struct Twins {
  Streams st;
  Psmc<double> a;
  Psmc<double> b;
};

Twins random_twins(std::mt19937_64& rng) {
  RandomConfig cfg = random_config(rng);
  cfg.gains.F = log_uniform(rng, 1e-2, 1e3);
  Streams st = random_streams(rng, 1000, cfg.period);
  const double start = st.theta[0];
  return {std::move(st), Psmc<double>(cfg.gains, cfg.period, start), Psmc<double>(cfg.gains, cfg.period, start)};
}

// A non-finite reference is replaced by the last finite one: a twin fed that
// reference by hand produces the same torques bit for bit.
TEST(PsmcNonFinite, ReferenceIsHeld) {
  std::mt19937_64 rng(arms::test::kSeed + 11);
  const long sequences = arms::test::scaled(100);
  for (long n = 0; n < sequences; ++n) {
    auto [st, a, b] = random_twins(rng);
    double last = st.theta[0];
    for (std::size_t k = 0; k < st.ref.size(); ++k) {
      const bool bad = chance(rng, 0.2);
      const double r = bad ? (chance(rng, 0.5) ? std::nan("") : -std::numeric_limits<double>::infinity()) : st.ref[k];
      if (!bad) last = r;
      const PsmcSample<double> sa = a.step(st.theta[k], r);
      const PsmcSample<double> sb = b.step(st.theta[k], last);
      ASSERT_EQ(sa.status, bad ? PsmcStatus::kNonFiniteReference : PsmcStatus::kOk);
      ASSERT_EQ(sb.status, PsmcStatus::kOk);
      ASSERT_EQ(sa.tau, sb.tau) << "seq " << n << " k " << k;
      ASSERT_EQ(sa.proxy, sb.proxy);
      ASSERT_EQ(a.reference(), last);
    }
  }
}

// A gap of non-finite measurements during which the joint does not move is
// invisible: afterwards the controller equals a twin that skipped the gap,
// and during it the previous output is repeated.
TEST(PsmcNonFinite, MeasurementGapIsInvisibleWhenTheJointStaysStill) {
  std::mt19937_64 rng(arms::test::kSeed + 12);
  const long sequences = arms::test::scaled(100);
  for (long n = 0; n < sequences; ++n) {
    auto [st, a, b] = random_twins(rng);
    PsmcSample<double> prev;
    std::size_t k = 0;
    double theta = st.theta[0];
    while (k < st.ref.size()) {
      if (k > 0 && chance(rng, 0.05)) {  // a gap of 1..20 samples; theta stays where it was
        const int gap = 1 + static_cast<int>(uniform(rng, 0, 20));
        for (int j = 0; j < gap; ++j) {
          const double bad = chance(rng, 0.5) ? std::nan("") : std::numeric_limits<double>::infinity();
          const PsmcSample<double> s = a.step(bad, uniform(rng, -3, 3));
          ASSERT_EQ(s.status, PsmcStatus::kNonFiniteMeasurement);
          ASSERT_EQ(s.tau, prev.tau);
          ASSERT_EQ(s.proxy, prev.proxy);
          ASSERT_EQ(s.saturated, prev.saturated);
        }
        const PsmcSample<double> sa = a.step(theta, st.ref[k]);
        const PsmcSample<double> sb = b.step(theta, st.ref[k]);
        ASSERT_EQ(sa.tau, sb.tau) << "first sample after the gap, seq " << n << " k " << k;
        ASSERT_EQ(sa.status, PsmcStatus::kOk);
        prev = sa;
        ++k;
        continue;
      }
      theta = st.theta[k];
      const PsmcSample<double> sa = a.step(theta, st.ref[k]);
      const PsmcSample<double> sb = b.step(theta, st.ref[k]);
      ASSERT_EQ(sa.tau, sb.tau) << "seq " << n << " k " << k;
      ASSERT_EQ(sa.proxy, sb.proxy);
      prev = sa;
      ++k;
    }
  }
}

// If the joint moved by d during the gap, the derivative memory is re-anchored:
// unsaturated (F = inf) the proxy does not depend on theta, and the PID
// relation then differs from a twin that saw the jump without a gap only by
// the missing derivative kick: tau_gap - tau_twin = (B/Tc) d.
TEST(PsmcNonFinite, NoDerivativeKickAfterAGap) {
  std::mt19937_64 rng(arms::test::kSeed + 13);
  const long n = arms::test::scaled(2000);
  for (long i = 0; i < n; ++i) {
    const RandomConfig cfg = random_config(rng);
    const Streams st = random_streams(rng, 100, cfg.period);
    Psmc<double> a(cfg.gains, cfg.period, st.ref[0]);
    Psmc<double> b(cfg.gains, cfg.period, st.ref[0]);
    for (std::size_t k = 0; k + 1 < st.ref.size(); ++k) {
      (void)a.step(st.theta[k], st.ref[k]);
      (void)b.step(st.theta[k], st.ref[k]);
    }
    ASSERT_EQ(a.step(std::nan(""), st.ref.back()).status, PsmcStatus::kNonFiniteMeasurement);
    const double d = uniform(rng, -0.1, 0.1);
    const double theta = st.theta[st.theta.size() - 2] + d;
    const PsmcSample<double> sa = a.step(theta, st.ref.back());
    const PsmcSample<double> sb = b.step(theta, st.ref.back());
    ASSERT_EQ(sa.proxy, sb.proxy);
    const double kick = cfg.gains.B / cfg.period * d;
    const double tc = cfg.period;
    const double gg = cfg.gains.M / (tc * tc) + cfg.gains.B / tc + cfg.gains.K + cfg.gains.L * tc;
    const double scale = gg * (std::fabs(theta) + std::fabs(sa.proxy) + 1) + std::fabs(sa.tau) + std::fabs(sb.tau);
    ASSERT_NEAR(sa.tau - sb.tau, kick, 64 * eps<double>() * scale) << "case " << i;
  }
}

// ---------------------------------------------------------------------------
// Recovery after saturation, on a mock plant (rigid inertia blocked by contact)
// ---------------------------------------------------------------------------

//! A rigid joint M theta'' = tau, exact for a torque held over each sample,
//! blocked at `block` (no motion beyond it) while `blocked` is true.
struct RigidJoint {
  double inertia, period, theta = 0, omega = 0;
  void apply(double tau, bool blocked, double block) {
    const double next = theta + period * omega + period * period * tau / (2 * inertia);
    omega += period * tau / inertia;
    theta = next;
    if (blocked && theta > block) {
      theta = block;
      omega = 0;
    }
  }
};

struct Recovery {
  std::vector<double> beta, theta;
  std::vector<bool> saturated;
  std::size_t release = 0;
};

//! Reset at 0, reference r held; the joint is blocked at `block` < r until
//! `release`, then free for `after` samples.
Recovery run_blocked(const PsmcGains<double>& g, double tc, double r, double block, std::size_t release,
                     std::size_t after) {
  Psmc<double> c(g, tc, 0.0);
  RigidJoint joint{g.M, tc};
  Recovery out;
  out.release = release;
  for (std::size_t k = 0; k < release + after; ++k) {
    const PsmcSample<double> s = c.step(joint.theta, r);
    out.beta.push_back(s.proxy - r);
    out.theta.push_back(joint.theta);
    out.saturated.push_back(s.saturated);
    joint.apply(s.tau, k < release, block);
  }
  return out;
}

TEST(PsmcRecovery, ProxyReturnsAlongTheSlidingSurface) {
  std::mt19937_64 rng(arms::test::kSeed + 14);
  const long cases = arms::test::scaled(40);
  double worst_rec = 0, worst_cf = 0;
  long checked = 0;
  for (long i = 0; i < cases; ++i) {
    const double tc = chance(rng, 0.5) ? 0.00025 : log_uniform(rng, 1e-4, 1e-3);
    const double w = log_uniform(rng, 20, 100);
    const double m = log_uniform(rng, 1e-3, 0.1);
    const bool critical = i % 2 == 0;
    const double h = log_uniform(rng, 3, 8) / w;
    const double r = uniform(rng, 0.4, 1.5);
    const double block = uniform(rng, 0.0, 0.3);
    // F below the proportional push K (r - block) alone: the block saturates.
    PsmcGains<double> g = arms::tune_psmc(m, w, h, 3 * m * w * w * (r - block) * uniform(rng, 0.1, 0.8));
    if (!critical) g.J = h * h / 4 * log_uniform(rng, 0.05, 4);          // over- and under-damped surfaces
    const auto release = static_cast<std::size_t>((0.3 + 10 * h) / tc);  // long enough for the proxy to reach the block
    const auto after = static_cast<std::size_t>(30 * h / tc);
    const Recovery rec = run_blocked(g, tc, r, block, release, after);
    // The block must have saturated the torque, and the end must be unsaturated.
    ASSERT_TRUE(rec.saturated[release - 1])
        << "case " << i << " M " << g.M << " B " << g.B << " K " << g.K << " L " << g.L << " J " << g.J << " H " << g.H
        << " F " << g.F << " Tc " << tc << " r " << r << " block " << block << " theta " << rec.theta[release - 1]
        << " beta " << rec.beta[release - 1];
    std::size_t last_sat = release - 1;
    for (std::size_t k = release; k < rec.beta.size(); ++k) {
      if (rec.saturated[k]) last_sat = k;
    }
    const std::size_t k0 = last_sat + 1;  // first sample of the unsaturated stretch
    ASSERT_GE(rec.beta.size() - k0, static_cast<std::size_t>(4 * h / tc)) << "case " << i << ": stretch too short";
    // (1) The surface J b'' + H b' + b = 0, solved for b_k, from the controller's b[k0-2], b[k0-1].
    const LD jt = ld(g.J) / (ld(tc) * ld(tc)), ht = ld(g.H) / ld(tc);
    LD b2 = ld(rec.beta[k0 - 2]), b1 = ld(rec.beta[k0 - 1]);
    LD max_beta = std::max(std::fabs(b1), std::fabs(b2));
    std::vector<LD> oracle;
    for (std::size_t k = k0; k < rec.beta.size(); ++k) {
      const LD b = (jt * (2 * b1 - b2) + ht * b1) / (jt + ht + 1);
      oracle.push_back(b);
      b2 = b1;
      b1 = b;
    }
    // (2) Critically damped: b_j = (c0 + c1 j) z^j, z = H/(H + 2 Tc), a double root
    //     of (J + H Tc + Tc^2) z^2 - (2 J + H Tc) z + J at J = H^2/4.
    const LD z = ld(g.H) / (ld(g.H) + 2 * ld(tc));
    const LD c0 = ld(rec.beta[k0 - 2]);           // j = 0 at k0 - 2
    const LD c1 = ld(rec.beta[k0 - 1]) / z - c0;  // j = 1
    // Rounding: each sample rounds p = r + beta_s to ulp(|r| + |beta|); the
    // stable recursion sums those errors with a gain of at most about
    // sum_j (j + 1) z^j = 1/(1 - z)^2 = (1 + H/(2 Tc))^2 (critically damped); the
    // rounding of the controller's coefficients perturbs the trajectory by a
    // similar amount (k^2 z^k eps peaks near 0.54 of that unit). Measured worst
    // 0.55 units over 6000 cases; tolerance 2 units.
    const LD gain = (1 + ld(g.H) / (2 * ld(tc))) * (1 + ld(g.H) / (2 * ld(tc)));
    const LD unit = ld(eps<double>()) * (std::fabs(ld(r)) + max_beta) * gain;
    int sign_changes = 0;
    LD last_sign = 0;
    for (std::size_t k = k0; k < rec.beta.size(); ++k) {
      const auto j = static_cast<LD>(k - (k0 - 2));
      const LD got = ld(rec.beta[k]);
      const double e_rec = static_cast<double>(std::fabs(got - oracle[k - k0]) / unit);
      worst_rec = std::max(worst_rec, e_rec);
      ASSERT_LE(e_rec, 2.0) << "recursion, case " << i << " k " << k;
      if (critical) {
        const LD cf = (c0 + c1 * j) * std::pow(z, j);
        const double e_cf = static_cast<double>(std::fabs(got - cf) / unit);
        worst_cf = std::max(worst_cf, e_cf);
        ASSERT_LE(e_cf, 2.0) << "closed form, case " << i << " k " << k;
        // (c0 + c1 j) z^j changes sign at most once: no oscillation about the reference.
        if (std::fabs(got) > 4 * unit) {
          const LD sign = got > 0 ? 1 : -1;
          if (last_sign != 0 && sign != last_sign) ++sign_changes;
          last_sign = sign;
        }
      }
    }
    EXPECT_LE(sign_changes, 1) << "case " << i;
    // beta -> 0.
    EXPECT_LE(std::fabs(rec.beta.back()), 1e-3 * static_cast<double>(max_beta) + 1e-12) << "case " << i;
    ++checked;
  }
  std::printf(
      "recovery: %ld blocked-joint cases; worst |beta - recursion| = %.3g, |beta - closed form| = %.3g "
      "in units of eps (|r| + |beta|) (1 + H/(2 Tc))^2\n",
      checked, worst_rec, worst_cf);
}

// The spec's comparison: a joint blocked by contact while the reference is
// beyond the block, then released. Same gains (tune_psmc, w = 50 rad/s,
// H = 3/w), the ARMS theta32 torque limit at 60 % (6.36 Nm) and an assumed
// 0.025 kg m^2. The saturated PID's integral winds up during the block and it
// overshoots by far; the PSMC returns without overshoot.
TEST(PsmcScenario, SaturatedPidWindsUpAndPsmcDoesNot) {
  const double m = 0.025, f = 6.36, w = 50, tc = 0.00025, r = 1.0, block = 0.3;
  const PsmcGains<double> g = arms::tune_psmc(m, w, 0.0, f);
  const auto release = static_cast<std::size_t>(1.0 / tc);
  const auto after = static_cast<std::size_t>(3.0 / tc);
  const Recovery psmc = run_blocked(g, tc, r, block, release, after);
  // The same scenario with the saturated PID (reference already at rest at r).
  RigidJoint joint{m, tc};
  double r1 = r, r2 = r, da1 = 0, alpha = 0, pid_over = -1, psmc_over = -1;
  for (std::size_t k = 0; k < release + after; ++k) {
    const double da = joint.theta - r;
    alpha += tc * da;
    const double tau = m * ((r - r1) - (r1 - r2)) / (tc * tc) - g.B * (da - da1) / tc - g.K * da - g.L * alpha;
    r2 = r1;
    r1 = r;
    da1 = da;
    joint.apply(std::clamp(tau, -f, f), k < release, block);
    if (k >= release) pid_over = std::max(pid_over, joint.theta - r);
  }
  for (std::size_t k = release; k < psmc.theta.size(); ++k) psmc_over = std::max(psmc_over, psmc.theta[k] - r);
  std::printf("blocked joint released: overshoot PSMC %.3g rad, saturated PID %.3g rad\n", psmc_over, pid_over);
  EXPECT_TRUE(psmc.saturated[release - 1]);
  EXPECT_LT(psmc_over, 1e-6);
  EXPECT_GT(pid_over, 0.5);
  EXPECT_NEAR(psmc.theta.back(), r, 1e-6);
}

}  // namespace

// ---- The moving frame: Psmc::shift() (psmc.hpp, "The moving frame") ----

// Random states (a random closed history: noisy measurements and references near 1.5 2^e, some
// saturating, some NaN), random shifts that keep every angle on the same rounding grid (a
// multiple of 2 ulps of the binade [2^e, 2^(e+1)), same binade or its mirror): the next samples
// equal the un-shifted controller's, the torque and sigma bit for bit and the proxy minus s bit
// for bit. The oracle is an independent controller that never shifts, fed the un-shifted inputs.
// A shift into a finer frame (s = 2^e from [2^e, 2^(e+1))): the first torque is still the
// un-shifted one bit for bit (the law reads differences only) and |tau| <= F throughout.
template <typename Scalar>
void check_psmc_shift(long instances, std::uint64_t seed) {
  const PsmcGains<Scalar> gains = arms::tune_psmc(Scalar(0.02), Scalar(60), Scalar(0), Scalar(20));
  const Scalar tc = Scalar(0.00025);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int max_e = std::is_same_v<Scalar, float> ? 4 : 20;
  long bitwise = 0;
  long saturated = 0;
  for (long instance = 0; instance < instances; ++instance) {
    const int e = std::uniform_int_distribution<int>(0, max_e)(rng);
    const double binade = std::ldexp(1.0, e);
    const double ulp = std::ldexp(1.0, e - std::numeric_limits<Scalar>::digits + 1);
    const double centre = 1.5 * binade;
    const double width = std::min(0.05 * binade, 0.2);
    const auto near = [&](double spread) { return static_cast<Scalar>(centre + spread * width * u(rng)); };
    // Mostly tracking (within 0.01 mrad of the reference), sometimes far off (saturating), rarely NaN.
    const auto measurement = [&](double reference) {
      const double p = u(rng);
      if (p > 0.99) return std::numeric_limits<Scalar>::quiet_NaN();
      if (p > 0.98) return near(1.0);
      return static_cast<Scalar>(reference + 1e-5 * u(rng));
    };
    Psmc<Scalar> a(gains, tc, near(1.0));
    const int warm_up = std::uniform_int_distribution<int>(0, 300)(rng);
    double r = centre;
    for (int k = 0; k < warm_up; ++k) {
      r = std::min(std::max(r + 2e-5 * u(rng) + (u(rng) > 0.995 ? 0.5 * width * u(rng) : 0.0), centre - width),
                   centre + width);
      (void)a.step(measurement(r), static_cast<Scalar>(r));
    }
    const bool mirror = u(rng) > 0;
    const double quanta = 0.2 * binade / (2 * ulp);
    double s = 2 * ulp * std::floor(quanta * u(rng));
    if (mirror) s += 3 * binade;
    const Scalar offset = static_cast<Scalar>(s);
    ASSERT_EQ(static_cast<double>(offset), s);
    Psmc<Scalar> b = a;
    ASSERT_TRUE(b.shift(offset));
    ASSERT_EQ(b.proxy(), a.proxy() - offset);
    ASSERT_EQ(b.torque(), a.torque());
    for (int k = 0; k < 100; ++k) {
      r = std::min(std::max(r + 2e-5 * u(rng) + (u(rng) > 0.995 ? 0.5 * width * u(rng) : 0.0), centre - width),
                   centre + width);
      const Scalar ref = static_cast<Scalar>(r);
      const Scalar theta = measurement(r);
      const PsmcSample<Scalar> sa = a.step(theta, ref);
      const PsmcSample<Scalar> sb = b.step(theta - offset, ref - offset);  // exact: the same grid
      ASSERT_EQ(sb.tau, sa.tau) << "e=" << e << " s=" << s << " k=" << k;
      ASSERT_EQ(sb.proxy, sa.proxy - offset);
      ASSERT_EQ(sb.sigma, sa.sigma);
      ASSERT_EQ(sb.status, sa.status);
      ASSERT_EQ(sb.saturated, sa.saturated);
      ASSERT_LE(std::fabs(sb.tau), gains.F);
      saturated += sa.saturated;
      ++bitwise;
    }
    // Into a finer frame: s = 2^e maps [2^e, 2^(e+1)) to [0, 2^e).
    Psmc<Scalar> c = a;
    const Scalar fine = static_cast<Scalar>(binade);
    ASSERT_TRUE(c.shift(fine));
    Scalar theta = measurement(r);
    if (!std::isfinite(theta)) theta = static_cast<Scalar>(r);
    const Scalar ref = static_cast<Scalar>(r);
    const PsmcSample<Scalar> sa = a.step(theta, ref);
    const PsmcSample<Scalar> sc = c.step(theta - fine, ref - fine);
    ASSERT_EQ(sc.tau, sa.tau);
    ASSERT_EQ(sc.saturated, sa.saturated);
  }
  std::printf("[ shift ] PSMC %s: %ld instances, %ld samples bit for bit (%ld saturated)\n",
              std::is_same_v<Scalar, float> ? "float" : "double", instances, bitwise, saturated);
  EXPECT_GT(saturated, bitwise / 20);
  EXPECT_LT(saturated, bitwise / 2);
}

TEST(Psmc, ShiftIsARelabellingBitForBit) {
  check_psmc_shift<double>(arms::test::scaled(300), arms::test::kSeed + 81);
  check_psmc_shift<float>(arms::test::scaled(300), arms::test::kSeed + 82);
}

TEST(Psmc, ShiftIsRefusedWhenInexactAndChangesNothing) {
  Psmc<float> p(arms::tune_psmc(0.02f, 60.0f, 0.0f, 20.0f), 0.00025f, 1.0f + std::numeric_limits<float>::epsilon());
  EXPECT_FALSE(p.shift(1024.0f));
  EXPECT_FALSE(p.shift(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(p.proxy(), 1.0f + std::numeric_limits<float>::epsilon());
  EXPECT_TRUE(p.can_shift(1.0f));
  EXPECT_TRUE(p.shift(1.0f));
  EXPECT_EQ(p.proxy(), std::numeric_limits<float>::epsilon());
  EXPECT_EQ(p.reference(), std::numeric_limits<float>::epsilon());
}
