// SPDX-License-Identifier: MIT
//! @file
//! The (I1)-(I3) check shared by the trajectory tests: angle, velocity and acceleration limits of a reference
//! sequence, recomputed from the references themselves; and the stream
//! drivers that test_joint_trajectory_modifier.cpp and
//! test_target_lookahead.cpp run in either trajectory mode (random and
//! adversarial streams, bit-identical pass-through).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "arms/trajectory/joint_limits.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "support/streams.hpp"

namespace arms::test {

//! Worst violations seen, in units of the tolerance's ulp scale (eps * S).
struct Violations {
  double angle = 0;         // (I1)
  double velocity = 0;      // (I2), in position units T * v
  double acceleration = 0;  // (I3), in position units T^2 * a
};

//! Checks (I1)-(I3) for one reference sequence. The differences are taken
//! here from the references themselves, not from the modifier's diagnostics.
//! Tolerance: `tol_ulps` * eps * S_k in position units, with the per-sample
//! scale S_k = max(1, |finite angle limits|, |initial|, |theta_ref[k]|,
//! |theta_ref[k-1]|, |theta_ref[k-2]|, T max|v|, T^2 max|a|)
//! (joint_trajectory_modifier.hpp); for a joint with two finite limits,
//! references inside them and ordinary rates that is max(1, |limits|, |initial|).
template <typename Scalar>
::testing::AssertionResult satisfies_limits(const JointLimits<Scalar>& lim, Scalar t, Scalar initial,
                                            const std::vector<Scalar>& ref, double tol_ulps, Violations* worst) {
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const auto finite_abs = [](Scalar x) { return std::isfinite(x) ? std::abs(static_cast<double>(x)) : 0.0; };
  const double td = static_cast<double>(t);
  const double rates = std::max({td * -static_cast<double>(lim.velocity_min), td * static_cast<double>(lim.velocity_max),
                                 td * td * -static_cast<double>(lim.acceleration_min),
                                 td * td * static_cast<double>(lim.acceleration_max)});
  const double base =
      std::max({1.0, finite_abs(lim.angle_min), finite_abs(lim.angle_max), finite_abs(initial), rates});
  double r2 = static_cast<double>(initial);
  double r1 = r2;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const double r = static_cast<double>(ref[k]);
    if (!std::isfinite(r)) return ::testing::AssertionFailure() << "non-finite reference at k=" << k;
    const double ulp = eps * std::max({base, std::abs(r), std::abs(r1), std::abs(r2)});
    const double tol = tol_ulps * ulp;
    const double step = r - r1;
    const double curv = (r - r1) - (r1 - r2);
    const double out_angle = std::max(static_cast<double>(lim.angle_min) - r, r - static_cast<double>(lim.angle_max));
    const double out_vel =
        std::max(td * static_cast<double>(lim.velocity_min) - step, step - td * static_cast<double>(lim.velocity_max));
    const double out_acc = std::max(td * td * static_cast<double>(lim.acceleration_min) - curv,
                                    curv - td * td * static_cast<double>(lim.acceleration_max));
    if (worst) {
      worst->angle = std::max(worst->angle, out_angle / ulp);
      worst->velocity = std::max(worst->velocity, out_vel / ulp);
      worst->acceleration = std::max(worst->acceleration, out_acc / ulp);
    }
    if (out_angle > tol || out_vel > tol || out_acc > tol) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "k=%zu ref=%.17g out_angle=%.3g out_vel=%.3g out_acc=%.3g (tol %.3g)", k, r,
                    out_angle, out_vel, out_acc, tol);
      return ::testing::AssertionFailure() << buf;
    }
    r2 = r1;
    r1 = r;
  }
  return ::testing::AssertionSuccess();
}

//! The settings `s` in Scalar, in `mode`.
template <typename Scalar>
TrajectorySettings<Scalar> settings_of(const TrajectorySettings<double>& s, TrajectoryMode mode) {
  return {static_cast<Scalar>(s.period), static_cast<Scalar>(s.w1), static_cast<Scalar>(s.w2), mode};
}

//! What run_limit_streams saw over all its streams.
struct StreamTally {
  long samples = 0;  //!< commands stepped
  long braking = 0;  //!< samples where step 2 braked
  long skipped = 0;  //!< streams whose joint validate() refused (float cannot resolve T^2 a)
  Violations worst;  //!< worst excess over (I1)-(I3)
};

//! (I1)-(I3) of the composed modifier in `mode` on `count` random joints, each
//! with a random stream of 200..2000 commands of kind n mod kCount (NaN/inf
//! injected if asked) from a random start inside the angle limits. No sample
//! may report an infeasible state or a state outside the angle limits;
//! `check_sample(sample)` adds the caller's own per-sample checks and counts.
//! Returns at the first fatal failure: call it in ASSERT_NO_FATAL_FAILURE.
template <typename Scalar, typename CheckSample>
void run_limit_streams(long count, std::uint64_t seed, double tol_ulps, bool inject_non_finite, TrajectoryMode mode,
                       StreamTally& tally, CheckSample&& check_sample) {
  std::mt19937_64 rng(seed);
  std::vector<Scalar> ref;
  for (long n = 0; n < count; ++n) {
    const RandomJoint j = random_joint(rng);
    const auto kind = static_cast<StreamKind>(n % static_cast<long>(StreamKind::kCount));
    const auto length = static_cast<std::size_t>(uniform(rng, 200, 2000));
    const std::vector<double> cmd = random_stream(rng, j, kind, length, inject_non_finite);
    const JointLimits<Scalar> lim = j.limits.cast<Scalar>();
    const TrajectorySettings<Scalar> settings = settings_of<Scalar>(j.settings, mode);
    const auto start = static_cast<Scalar>(uniform(rng, j.limits.angle_min, j.limits.angle_max));
    JointTrajectoryModifier<Scalar> m(lim, settings, start);
    if (m.config_error() == ConfigError::kBelowResolution && sizeof(Scalar) < sizeof(double)) {
      ++tally.skipped;  // float cannot resolve T^2 a next to the angle: validate() refuses, as it should
      continue;
    }
    ASSERT_EQ(m.config_error(), ConfigError::kNone) << to_string(m.config_error());
    ref.clear();
    for (const double c : cmd) {
      const TrajectorySample<Scalar> s = m.step(static_cast<Scalar>(c));
      ref.push_back(s.theta_ref);
      tally.braking += s.braking;
      ASSERT_NE(s.status, TrajectoryStatus::kInfeasibleState) << "stream " << n;
      ASSERT_NE(s.status, TrajectoryStatus::kOutsideAngleLimits) << "stream " << n;
      check_sample(s);
      if (::testing::Test::HasFatalFailure()) return;
    }
    tally.samples += static_cast<long>(cmd.size());
    ASSERT_TRUE(satisfies_limits(lim, settings.period, start, ref, tol_ulps, &tally.worst))
        << "stream " << n << " kind " << static_cast<int>(kind) << " T=" << j.settings.period;
  }
}

//! (I1)-(I3) of the composed modifier with `settings` on hand-made
//! adversarial streams on the ARMS joint theta32 (limits `lim`): steps far
//! beyond either limit, alternation at the sample rate, a ramp at 10x the
//! velocity limit into the limit, and exactly at the limit then beyond; from
//! 0, from both limits and from just inside the upper one.
inline void expect_limits_on_adversarial_streams(const JointLimits<double>& lim,
                                                 const TrajectorySettings<double>& settings, double tol_ulps) {
  std::vector<std::vector<double>> streams;
  streams.emplace_back(4000, 100.0);  // a step far beyond the upper limit
  streams.emplace_back(4000, -1e6);   // a huge step below
  std::vector<double> alt(4000);
  for (std::size_t k = 0; k < alt.size(); ++k) alt[k] = (k % 2) ? 3.0 : -3.0;  // alternation at the sample rate
  streams.push_back(alt);
  std::vector<double> ramp(4000);  // ramp at 10x the velocity limit, into the limit
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 149.7 * 0.0005 * static_cast<double>(k);
  streams.push_back(ramp);
  std::vector<double> late(4000);  // exactly at the limit, then beyond
  for (std::size_t k = 0; k < late.size(); ++k) late[k] = k < 1000 ? lim.angle_max : lim.angle_max + 1e-9;
  streams.push_back(late);
  for (const double start : {0.0, lim.angle_max, lim.angle_min, lim.angle_max - 1e-12}) {
    for (const auto& cmd : streams) {
      JointTrajectoryModifier<double> m(lim, settings, start);
      std::vector<double> ref;
      for (const double c : cmd) ref.push_back(m.step(c).theta_ref);
      EXPECT_TRUE(satisfies_limits(lim, settings.period, start, ref, tol_ulps, nullptr));
    }
  }
}

//! A command inside the limits passes the composed modifier in `mode`
//! bit-identical, two samples late, and unmodified; `check_sample(sample)`
//! adds the caller's own per-sample checks. `count` random joints with angle
//! limits +-3 rad, each with the command
//! c(t) = c0 + sum A_i (1 - cos(w_i t)): it starts at rest;
//! |c'| <= sum A_i w_i, |c''| <= sum A_i w_i^2. Both are kept at half the
//! limits, and the excursion plus the lookahead's predicted stop inside the
//! angle range, so the lookahead of eq. (3) never objects. The prediction
//! first accelerates one sample at a_up (ignoring vmax), then brakes at a_dn:
//! a stop distance up to (v + T a_up)^2 / (2 |a_dn|) + 3 T (v + T a_up).
//! Most instances must really be tested.
template <typename Scalar, typename CheckSample>
void check_pass_through(std::uint64_t seed, long count, TrajectoryMode mode, CheckSample&& check_sample) {
  std::mt19937_64 rng(seed);
  long rejected = 0;
  for (long n = 0; n < count; ++n) {
    RandomJoint j = random_joint(rng);
    j.limits.angle_min = -3;
    j.limits.angle_max = 3;
    const double vmax = std::min(-j.limits.velocity_min, j.limits.velocity_max);
    const double amax = std::min(-j.limits.acceleration_min, j.limits.acceleration_max);
    const double w1 = log_uniform(rng, 0.5, 20);
    const double w2 = log_uniform(rng, 0.5, 20);
    double a1 = uniform(rng, 0, 1);
    double a2 = uniform(rng, 0, 1);
    const double vel = a1 * w1 + a2 * w2;
    const double acc = a1 * w1 * w1 + a2 * w2 * w2;
    const double shrink = std::min({0.5 * vmax / vel, 0.5 * amax / acc, 0.5 / (a1 + a2)});
    a1 *= shrink;
    a2 *= shrink;
    const double v_peak = a1 * w1 + a2 * w2;
    const double c0 = uniform(rng, -1, 1) * std::max(0.0, 1.5 - 2 * (a1 + a2));
    const double t = j.settings.period;
    const double a_up = std::max(-j.limits.acceleration_min, j.limits.acceleration_max);
    const double v_pred = v_peak + t * a_up;
    if (2 * (a1 + a2) + v_pred * v_pred / (2 * amax) + 3 * t * v_pred + std::abs(c0) > 2.9) {
      ++rejected;
      continue;
    }
    const JointLimits<Scalar> lim = j.limits.cast<Scalar>();
    std::vector<Scalar> cmd(1500);
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      const double s = static_cast<double>(k) * t;
      cmd[k] = static_cast<Scalar>(c0 + a1 * (1 - std::cos(w1 * s)) + a2 * (1 - std::cos(w2 * s)));
    }
    JointTrajectoryModifier<Scalar> m(lim, settings_of<Scalar>(j.settings, mode), cmd[0]);
    if (m.config_error() == ConfigError::kBelowResolution && sizeof(Scalar) < sizeof(double)) {
      ++rejected;  // float cannot resolve T^2 a: refused by validate()
      continue;
    }
    ASSERT_EQ(m.config_error(), ConfigError::kNone);
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      const TrajectorySample<Scalar> s = m.step(cmd[k]);
      const Scalar expected = k >= 2 ? cmd[k - 2] : cmd[0];
      ASSERT_EQ(s.theta_ref, expected) << "n=" << n << " k=" << k;  // bitwise: EXPECT_EQ on floating values
      ASSERT_FALSE(s.modified);
      check_sample(s);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  EXPECT_LT(rejected, count / 2);  // most instances must really be tested
}

}  // namespace arms::test
