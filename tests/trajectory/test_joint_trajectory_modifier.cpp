// SPDX-License-Identifier: MIT
// Guarantees of the composed per-joint trajectory modifier (control-spec.md):
// (I1)-(I3) on random and adversarial streams, bit-identical pass-through,
// the non-finite command policy, states outside the limits, bad configuration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "support/limits_check.hpp"
#include "support/streams.hpp"
#include "support/test_config.hpp"

namespace {

using arms::JointLimits;
using arms::JointTrajectoryModifier;
using arms::TrajectorySample;
using arms::TrajectorySettings;
using arms::TrajectoryStatus;
using arms::test::RandomJoint;
using arms::test::StreamKind;
using arms::test::Violations;
using arms::test::satisfies_limits;

// Tolerances, in ulps of the angle scale S = max(1, |angle limits|).
// double: the accepted branch is exact to a few roundings; the braking
// branch rounds once per step, well inside the margin T v the lookahead keeps
// (trajectory/angle_limit_filter.hpp). float: additionally the velocity and
// acceleration rows are formed as T*v and T^2*a in float, whose rounding is
// relative to T*v, not to S; 64 ulps of S covers both.
constexpr double kDoubleTolUlps = 16;
constexpr double kFloatTolUlps = 64;

template <typename Scalar>
void run_random_streams(long count, std::uint64_t seed, double tol_ulps, bool inject_non_finite) {
  std::mt19937_64 rng(seed);
  Violations worst;
  long samples = 0;
  long braking = 0;
  long modified = 0;
  long skipped = 0;
  std::vector<Scalar> ref;
  for (long n = 0; n < count; ++n) {
    const RandomJoint j = arms::test::random_joint(rng);
    const auto kind = static_cast<StreamKind>(n % static_cast<long>(StreamKind::kCount));
    const auto length = static_cast<std::size_t>(arms::test::uniform(rng, 200, 2000));
    const std::vector<double> cmd = arms::test::random_stream(rng, j, kind, length, inject_non_finite);
    const JointLimits<Scalar> lim = j.limits.cast<Scalar>();
    const TrajectorySettings<Scalar> settings{static_cast<Scalar>(j.settings.period), static_cast<Scalar>(j.settings.w1),
                                              static_cast<Scalar>(j.settings.w2)};
    const auto start = static_cast<Scalar>(arms::test::uniform(rng, j.limits.angle_min, j.limits.angle_max));
    JointTrajectoryModifier<Scalar> m(lim, settings, start);
    if (m.config_error() == arms::ConfigError::kBelowResolution && sizeof(Scalar) < sizeof(double)) {
      ++skipped;  // float cannot resolve T^2 a next to the angle: validate() refuses, as it should
      continue;
    }
    ASSERT_EQ(m.config_error(), arms::ConfigError::kNone) << arms::to_string(m.config_error());
    ref.clear();
    for (const double c : cmd) {
      const TrajectorySample<Scalar> s = m.step(static_cast<Scalar>(c));
      ref.push_back(s.theta_ref);
      braking += s.braking;
      modified += s.modified;
      ASSERT_NE(s.status, TrajectoryStatus::kInfeasibleState) << "stream " << n;
      ASSERT_NE(s.status, TrajectoryStatus::kOutsideAngleLimits) << "stream " << n;
    }
    samples += static_cast<long>(cmd.size());
    ASSERT_TRUE(satisfies_limits(lim, settings.period, start, ref, tol_ulps, &worst))
        << "stream " << n << " kind " << static_cast<int>(kind) << " T=" << j.settings.period;
  }
  // The streams must actually exercise both branches, or the test proves nothing.
  EXPECT_LT(skipped, count / 2);
  EXPECT_GT(braking, samples / 100);
  EXPECT_GT(modified, samples / 10);
  std::printf("[ streams ] %ld streams (%ld refused by validate()), %ld samples (%.1f%% modified, %.1f%% braking); worst excess in ulps of S: "
              "angle %.2f, velocity %.2f, acceleration %.2f (tolerance %.0f)\n",
              count, skipped, samples, 100.0 * static_cast<double>(modified) / static_cast<double>(samples),
              100.0 * static_cast<double>(braking) / static_cast<double>(samples), worst.angle, worst.velocity,
              worst.acceleration, tol_ulps);
}

// (I1)-(I3) for 10^5 random and adversarial streams (raise with --arms-scale=N).
TEST(JointTrajectoryModifier, LimitsHoldOnRandomAndAdversarialStreams) {
  run_random_streams<double>(arms::test::scaled(100000), arms::test::kSeed + 1, kDoubleTolUlps, false);
}

TEST(JointTrajectoryModifier, LimitsHoldWithNonFiniteCommands) {
  run_random_streams<double>(arms::test::scaled(10000), arms::test::kSeed + 2, kDoubleTolUlps, true);
}

TEST(JointTrajectoryModifier, LimitsHoldInFloat) {
  run_random_streams<float>(arms::test::scaled(20000), arms::test::kSeed + 3, kFloatTolUlps, true);
}

// Hand-made adversarial cases on the ARMS joint theta32.
TEST(JointTrajectoryModifier, AdversarialCasesOnTheta32) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  const TrajectorySettings<double> settings{};
  const std::vector<std::vector<double>> streams = [&] {
    std::vector<std::vector<double>> s;
    s.emplace_back(4000, 100.0);                                   // a step far beyond the upper limit
    s.emplace_back(4000, -1e6);                                    // a huge step below
    std::vector<double> alt(4000);
    for (std::size_t k = 0; k < alt.size(); ++k) alt[k] = (k % 2) ? 3.0 : -3.0;  // alternation at the sample rate
    s.push_back(alt);
    std::vector<double> ramp(4000);                                // ramp at 10x the velocity limit, into the limit
    for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 149.7 * 0.0005 * static_cast<double>(k);
    s.push_back(ramp);
    std::vector<double> late(4000);                                // exactly at the limit, then beyond
    for (std::size_t k = 0; k < late.size(); ++k) late[k] = k < 1000 ? lim.angle_max : lim.angle_max + 1e-9;
    s.push_back(late);
    return s;
  }();
  for (const double start : {0.0, lim.angle_max, lim.angle_min, lim.angle_max - 1e-12}) {
    for (const auto& cmd : streams) {
      JointTrajectoryModifier<double> m(lim, settings, start);
      std::vector<double> ref;
      for (const double c : cmd) ref.push_back(m.step(c).theta_ref);
      EXPECT_TRUE(satisfies_limits(lim, settings.period, start, ref, kDoubleTolUlps, nullptr));
    }
  }
}

// A command inside the limits passes through bit-identical, two samples late.
template <typename Scalar>
void check_pass_through(std::uint64_t seed, long count) {
  std::mt19937_64 rng(seed);
  long rejected = 0;
  for (long n = 0; n < count; ++n) {
    RandomJoint j = arms::test::random_joint(rng);
    j.limits.angle_min = -3;
    j.limits.angle_max = 3;
    const double vmax = std::min(-j.limits.velocity_min, j.limits.velocity_max);
    const double amax = std::min(-j.limits.acceleration_min, j.limits.acceleration_max);
    // c(t) = c0 + sum A_i (1 - cos(w_i t)): starts at rest; |c'| <= sum A_i w_i, |c''| <= sum A_i w_i^2.
    // Keep both at half the limits, and the excursion plus the lookahead's
    // predicted stop inside the angle range, so the lookahead never objects. The
    // prediction first accelerates one sample at a_up (ignoring vmax), then
    // brakes at a_dn: a stop distance up to (v + T a_up)^2 / (2 |a_dn|) + 3 T (v + T a_up).
    const double w1 = arms::test::log_uniform(rng, 0.5, 20);
    const double w2 = arms::test::log_uniform(rng, 0.5, 20);
    double a1 = arms::test::uniform(rng, 0, 1);
    double a2 = arms::test::uniform(rng, 0, 1);
    const double vel = a1 * w1 + a2 * w2;
    const double acc = a1 * w1 * w1 + a2 * w2 * w2;
    const double shrink = std::min({0.5 * vmax / vel, 0.5 * amax / acc, 0.5 / (a1 + a2)});
    a1 *= shrink;
    a2 *= shrink;
    const double v_peak = a1 * w1 + a2 * w2;
    const double c0 = arms::test::uniform(rng, -1, 1) * std::max(0.0, 1.5 - 2 * (a1 + a2));
    const double t = j.settings.period;
    const double a_up = std::max(-j.limits.acceleration_min, j.limits.acceleration_max);
    const double v_pred = v_peak + t * a_up;
    if (2 * (a1 + a2) + v_pred * v_pred / (2 * amax) + 3 * t * v_pred + std::abs(c0) > 2.9) {
      ++rejected;
      continue;
    }
    const JointLimits<Scalar> lim = j.limits.cast<Scalar>();
    const TrajectorySettings<Scalar> settings{static_cast<Scalar>(t), static_cast<Scalar>(j.settings.w1),
                                              static_cast<Scalar>(j.settings.w2)};
    std::vector<Scalar> cmd(1500);
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      const double s = static_cast<double>(k) * t;
      cmd[k] = static_cast<Scalar>(c0 + a1 * (1 - std::cos(w1 * s)) + a2 * (1 - std::cos(w2 * s)));
    }
    JointTrajectoryModifier<Scalar> m(lim, settings, cmd[0]);
    if (m.config_error() == arms::ConfigError::kBelowResolution && sizeof(Scalar) < sizeof(double)) {
      ++rejected;  // float cannot resolve T^2 a: refused by validate()
      continue;
    }
    ASSERT_EQ(m.config_error(), arms::ConfigError::kNone);
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      const TrajectorySample<Scalar> s = m.step(cmd[k]);
      const Scalar expected = k >= 2 ? cmd[k - 2] : cmd[0];
      ASSERT_EQ(s.theta_ref, expected) << "n=" << n << " k=" << k;  // bitwise: EXPECT_EQ on floating values
      ASSERT_FALSE(s.modified);
      ASSERT_FALSE(s.braking);
      ASSERT_EQ(s.status, TrajectoryStatus::kOk);
    }
  }
  EXPECT_LT(rejected, count / 2);  // most instances must really be tested
}

TEST(JointTrajectoryModifier, CommandsInsideTheLimitsPassThroughBitIdenticalTwoSamplesLate) {
  check_pass_through<double>(arms::test::kSeed + 4, arms::test::scaled(2000));
  check_pass_through<float>(arms::test::kSeed + 5, arms::test::scaled(2000));
}

// A non-finite command brakes the three samples whose window holds it, the
// output stays finite, and valid commands resume smoothly.
TEST(JointTrajectoryModifier, NonFiniteCommandBrakesThenResumes) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    JointTrajectoryModifier<double> m(lim, {}, 0.0);
    std::vector<double> ref;
    for (int k = 0; k < 100; ++k) ref.push_back(m.step(1.0).theta_ref);  // moving towards 1 rad
    const double moving = m.velocity();
    ASSERT_GT(moving, 1.0);
    for (int k = 0; k < 3; ++k) {
      const TrajectorySample<double> s = m.step(k == 0 ? bad : 1.0);
      ref.push_back(s.theta_ref);
      EXPECT_EQ(s.status, TrajectoryStatus::kNonFiniteCommand) << k;
      EXPECT_TRUE(std::isfinite(s.theta_ref));
      EXPECT_LT(std::abs(m.velocity()), std::abs(moving));  // braking: the speed falls
    }
    const TrajectorySample<double> resumed = m.step(1.0);
    ref.push_back(resumed.theta_ref);
    EXPECT_EQ(resumed.status, TrajectoryStatus::kOk);
    // The paper's mode overshoots a step and settles slowly (issue 6): 10 s.
    for (int k = 0; k < 20000; ++k) ref.push_back(m.step(1.0).theta_ref);
    EXPECT_EQ(m.reference(), 1.0);  // converged exactly to the command
    EXPECT_TRUE(satisfies_limits(lim, 0.0005, 0.0, ref, kDoubleTolUlps, nullptr));
  }
  // A long run of NaN from full speed: the joint comes to rest inside the limits.
  JointTrajectoryModifier<double> m(lim, {}, -1.0);
  for (int k = 0; k < 200; ++k) (void)m.step(1.5);
  ASSERT_GT(m.velocity(), 5.0);
  for (int k = 0; k < 1000; ++k) (void)m.step(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(m.velocity(), 0.0);
  EXPECT_LE(m.reference(), lim.angle_max);
}

// A joint resting beyond a software limit may only move back towards the range.
TEST(JointTrajectoryModifier, StateOutsideTheLimitsOnlyMovesBack) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  std::mt19937_64 rng(arms::test::kSeed + 6);
  for (long n = 0; n < arms::test::scaled(2000); ++n) {
    const bool above = n % 2 == 0;
    const double beyond = arms::test::log_uniform(rng, 1e-9, 2.0);
    const double start = above ? lim.angle_max + beyond : lim.angle_min - beyond;
    JointTrajectoryModifier<double> m(lim, {}, start);
    EXPECT_EQ(m.reset(start), TrajectoryStatus::kOutsideAngleLimits);
    const auto kind = static_cast<StreamKind>(n % static_cast<long>(StreamKind::kCount));
    arms::test::RandomJoint j{lim, {}};
    const std::vector<double> cmd = arms::test::random_stream(rng, j, kind, 3000, false);
    double distance = above ? start - lim.angle_max : lim.angle_min - start;  // how far outside the range
    bool inside = false;
    double r2 = start;
    double r1 = start;
    for (const double c : cmd) {
      const TrajectorySample<double> s = m.step(c);
      const double out = above ? s.theta_ref - lim.angle_max : lim.angle_min - s.theta_ref;
      if (inside) {
        ASSERT_LE(s.theta_ref, lim.angle_max);  // once inside, (I1) from then on
        ASSERT_GE(s.theta_ref, lim.angle_min);
      } else {
        ASSERT_LE(out, distance) << "moved further out";
        distance = out;
        inside = out <= 0;
        EXPECT_EQ(s.status == TrajectoryStatus::kOutsideAngleLimits, !inside);
      }
      // (I2), (I3) hold throughout.
      ASSERT_LE(s.theta_ref - r1, 0.0005 * lim.velocity_max + 1e-15);
      ASSERT_GE(s.theta_ref - r1, 0.0005 * lim.velocity_min - 1e-15);
      ASSERT_LE((s.theta_ref - r1) - (r1 - r2), 0.0005 * 0.0005 * lim.acceleration_max + 1e-15);
      ASSERT_GE((s.theta_ref - r1) - (r1 - r2), 0.0005 * 0.0005 * lim.acceleration_min - 1e-15);
      r2 = r1;
      r1 = s.theta_ref;
    }
  }
  // A command inside the range brings it all the way back.
  JointTrajectoryModifier<double> m(lim, {}, lim.angle_max + 0.3);
  for (int k = 0; k < 20000; ++k) (void)m.step(0.0);  // 10 s: the paper mode settles slowly
  EXPECT_EQ(m.reference(), 0.0);
  // A command further out leaves it where it is.
  JointTrajectoryModifier<double> stuck(lim, {}, lim.angle_max + 0.3);
  for (int k = 0; k < 4000; ++k) (void)stuck.step(5.0);
  EXPECT_EQ(stuck.reference(), lim.angle_max + 0.3);
}

TEST(JointTrajectoryModifier, InvalidConfigurationIsReportedAndOutputStaysFinite) {
  JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  lim.velocity_max = -1;  // inverted
  JointTrajectoryModifier<double> m(lim, {}, 0.25);
  EXPECT_EQ(m.config_error(), arms::ConfigError::kVelocityMaxNotPositive);
  const TrajectorySample<double> s = m.step(1.0);
  EXPECT_EQ(s.status, TrajectoryStatus::kInvalidConfiguration);
  EXPECT_TRUE(std::isfinite(s.theta_ref));
  EXPECT_EQ(m.reset(0.0), TrajectoryStatus::kInvalidConfiguration);

  JointTrajectoryModifier<double> bad_period(arms::robot::arms_joint("theta32")->limits,
                                             TrajectorySettings<double>{0.0, 1, 1}, 0.0);
  EXPECT_EQ(bad_period.config_error(), arms::ConfigError::kSamplePeriodNotPositive);
  JointTrajectoryModifier<double> unconfigured;
  EXPECT_EQ(unconfigured.step(1.0).status, TrajectoryStatus::kInvalidConfiguration);
  EXPECT_EQ(unconfigured.step(1.0).theta_ref, 0.0);
}

TEST(JointTrajectoryModifier, ResetRefusesNonFiniteAngles) {
  JointTrajectoryModifier<double> m(arms::robot::arms_joint("theta32")->limits, {}, 0.5);
  EXPECT_EQ(m.reset(std::numeric_limits<double>::quiet_NaN()), TrajectoryStatus::kNonFiniteCommand);
  EXPECT_EQ(m.reference(), 0.5);
  EXPECT_EQ(m.reset(-0.25), TrajectoryStatus::kOk);
  EXPECT_EQ(m.reference(), -0.25);
  EXPECT_EQ(m.velocity(), 0.0);
}

// The wheel has no angle limits: step 2 is skipped, (I2)-(I3) still hold.
TEST(JointTrajectoryModifier, WheelSkipsTheAngleFilter) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta_w")->limits;
  JointTrajectoryModifier<double> m(lim, {}, 0.0);
  std::vector<double> ref;
  for (int k = 0; k < 20000; ++k) {
    const TrajectorySample<double> s = m.step(1000.0);  // far away: drives at full speed
    EXPECT_FALSE(s.braking);
    ref.push_back(s.theta_ref);
  }
  EXPECT_NEAR(m.velocity(), lim.velocity_max, 1e-9);
  EXPECT_TRUE(satisfies_limits(lim, 0.0005, 0.0, ref, 64, nullptr));
}

// The diagnostics agree with the references.
TEST(JointTrajectoryModifier, DiagnosticsMatchTheReferences) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta22")->limits;
  JointTrajectoryModifier<double> m(lim, {}, 0.0);
  double r1 = 0;
  double r2 = 0;
  for (int k = 0; k < 5000; ++k) {
    const double c = (k / 700) % 2 ? 5.0 : -5.0;
    const TrajectorySample<double> s = m.step(c);
    EXPECT_NEAR(s.velocity, (s.theta_ref - r1) / 0.0005, 1e-9);
    EXPECT_NEAR(s.acceleration, (s.theta_ref - 2 * r1 + r2) / (0.0005 * 0.0005), 1e-5);
    if (!s.braking) {
      EXPECT_EQ(s.theta_ref, s.phi_ref);
    }
    if (s.active_rows != 0) {
      EXPECT_TRUE(s.modified);
    }
    r2 = r1;
    r1 = s.theta_ref;
  }
}

}  // namespace
