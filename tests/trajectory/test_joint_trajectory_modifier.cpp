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
#include <type_traits>
#include <vector>

#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "support/limits_check.hpp"
#include "support/streams.hpp"
#include "support/test_config.hpp"

namespace {

using arms::JointLimits;
using arms::JointTrajectoryModifier;
using arms::TrajectoryMode;
using arms::TrajectorySample;
using arms::TrajectorySettings;
using arms::TrajectoryStatus;
using arms::test::StreamKind;
using arms::test::StreamTally;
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
  StreamTally tally;
  long modified = 0;
  const auto count_modified = [&](const TrajectorySample<Scalar>& s) { modified += s.modified; };
  ASSERT_NO_FATAL_FAILURE(arms::test::run_limit_streams<Scalar>(count, seed, tol_ulps, inject_non_finite,
                                                                TrajectoryMode::kPaper, tally, count_modified));
  // The streams must actually exercise both branches, or the test proves nothing.
  const auto pct = [&](long x) { return 100.0 * static_cast<double>(x) / static_cast<double>(tally.samples); };
  EXPECT_LT(tally.skipped, count / 2);
  EXPECT_GT(tally.braking, tally.samples / 100);
  EXPECT_GT(modified, tally.samples / 10);
  std::printf("[ streams ] %ld streams (%ld refused by validate()), %ld samples (%.1f%% modified, %.1f%% braking); worst excess in ulps of S: "
              "angle %.2f, velocity %.2f, acceleration %.2f (tolerance %.0f)\n",
              count, tally.skipped, tally.samples, pct(modified), pct(tally.braking), tally.worst.angle,
              tally.worst.velocity, tally.worst.acceleration, tol_ulps);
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

// Regression (found by review): in float, when T^2 |a| is only tens of ulps
// of the angle, rounding each braked angle to nearest shortened every braking
// step by the same fraction of an ulp, and a full-speed stop ended 1.8 mrad
// (10^4 ulps) past the limit. brake_step now never rounds the brake weaker.
TEST(JointTrajectoryModifier, FloatBrakingDoesNotDriftPastTheLimit) {
  const float t = 0.0005f;
  const float th = 1.4397f;
  const JointLimits<float> lim{-th, th, -6.93126f, 6.93126f, -13.7234f, 12.1176f, 1.0f};
  const TrajectorySettings<float> settings{t, 1.0f, 1.0f};
  ASSERT_EQ(settings.validate(lim), arms::ConfigError::kNone);  // T^2 |a| is about 20 ulps of the angle
  for (const float target : {-100.0f, 100.0f}) {
    const float start = target < 0 ? th : -th;
    JointTrajectoryModifier<float> m(lim, settings, start);
    std::vector<float> ref;
    for (int k = 0; k < 20000; ++k) ref.push_back(m.step(target).theta_ref);
    EXPECT_TRUE(satisfies_limits(lim, t, start, ref, kFloatTolUlps, nullptr));
  }
}

// Hand-made adversarial cases on the ARMS joint theta32.
TEST(JointTrajectoryModifier, AdversarialCasesOnTheta32) {
  arms::test::expect_limits_on_adversarial_streams(arms::robot::arms_joint("theta32")->limits,
                                                   TrajectorySettings<double>{}, kDoubleTolUlps);
}

// A command inside the limits passes through bit-identical, two samples late,
// without braking.
template <typename Scalar>
void check_pass_through(std::uint64_t seed, long count) {
  arms::test::check_pass_through<Scalar>(seed, count, TrajectoryMode::kPaper, [](const TrajectorySample<Scalar>& s) {
    ASSERT_FALSE(s.braking);
    ASSERT_EQ(s.status, TrajectoryStatus::kOk);
  });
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

// ---------------------------------------------------------------------------------------------
// Far and huge commands on every kind of limits (two-sided, one-sided, unlimited; extreme T and
// rates): every reference finite, (I1)-(I3) to the tolerance of the per-sample scale S_k, the
// out-of-range status exactly where a finite command lay beyond the joint's range.
namespace {

template <typename Scalar>
void run_wild_streams(long count, std::uint64_t seed, TrajectoryMode mode, double tol_ulps) {
  std::mt19937_64 rng(seed);
  constexpr double kMax = static_cast<double>(std::numeric_limits<Scalar>::max());
  const double max_exponent = std::log10(kMax);
  long skipped = 0;
  long clamped = 0;
  long samples = 0;
  arms::test::Violations worst;
  for (long n = 0; n < count; ++n) {
    const auto kind = static_cast<arms::test::LimitKind>(n % static_cast<long>(arms::test::LimitKind::kCount));
    const arms::test::RandomJoint j = arms::test::random_joint_of_kind(rng, kind, true);
    const JointLimits<Scalar> lim = j.limits.template cast<Scalar>();
    const TrajectorySettings<Scalar> settings = arms::test::settings_of<Scalar>(j.settings, mode);
    if (settings.validate(lim) != arms::ConfigError::kNone) {
      ++skipped;
      continue;
    }
    const Scalar range = settings.range(lim);
    const double span = std::min(10.0, 0.5 * static_cast<double>(range));
    // A start beyond the range would be clamped (a jump): start inside it.
    const auto start = std::clamp(static_cast<Scalar>(arms::test::random_start(rng, j, span)), -range, range);
    const std::vector<double> cmd = arms::test::wild_stream(rng, j, 1500, max_exponent, kMax, n % 3 == 0);
    JointTrajectoryModifier<Scalar> m(lim, settings, start);
    ASSERT_EQ(m.config_error(), arms::ConfigError::kNone);
    std::vector<Scalar> ref;
    for (const double c : cmd) {
      const auto command = static_cast<Scalar>(c);
      const TrajectorySample<Scalar> s = m.step(command);
      ref.push_back(s.theta_ref);
      const bool beyond = std::isfinite(command) && std::fabs(command) > range;
      clamped += beyond;
      ASSERT_NE(s.status, TrajectoryStatus::kInfeasibleState) << "stream " << n;
      ASSERT_NE(s.status, TrajectoryStatus::kOutsideAngleLimits) << "stream " << n;
      if (beyond) {  // a non-finite command still in the window outranks the clamp
        ASSERT_TRUE(s.status == TrajectoryStatus::kCommandOutOfRange || s.status == TrajectoryStatus::kNonFiniteCommand)
            << "stream " << n << " status " << arms::to_string(s.status);
      } else {
        ASSERT_NE(s.status, TrajectoryStatus::kCommandOutOfRange) << "stream " << n;
      }
    }
    samples += static_cast<long>(cmd.size());
    ASSERT_TRUE(arms::test::satisfies_limits(lim, settings.period, start, ref, tol_ulps, &worst))
        << "stream " << n << " " << arms::test::limit_kind_name(kind) << " T=" << j.settings.period;
  }
  std::printf("[ wild    ] %s %s: %ld streams (%ld refused by validate()), %ld samples, %ld clamped; worst in ulps of "
              "S_k: angle %.2f, velocity %.2f, acceleration %.2f (tolerance %.0f)\n",
              sizeof(Scalar) == 4 ? "float" : "double", arms::to_string(mode), count, skipped, samples, clamped,
              worst.angle, worst.velocity, worst.acceleration, tol_ulps);
  EXPECT_LT(skipped, count / 2);
  EXPECT_GT(clamped, samples / 20);
}

}  // namespace

TEST(JointTrajectoryModifier, HugeCommandsOnEveryKindOfLimitsKeepTheStateFiniteAndTheLimits) {
  for (const TrajectoryMode mode : {TrajectoryMode::kPaper, TrajectoryMode::kNoOvershoot}) {
    const auto salt = static_cast<std::uint64_t>(mode);
    run_wild_streams<double>(arms::test::scaled(2000), arms::test::kSeed + 40 + salt, mode, kDoubleTolUlps);
    run_wild_streams<float>(arms::test::scaled(2000), arms::test::kSeed + 42 + salt, mode, kDoubleTolUlps);
  }
}

// The reported cases: unlimited joints (the wheel) turned 1e308 and +-1e308 into NaN for good.
TEST(JointTrajectoryModifier, WheelWithHugeCommandsStaysFinite) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta_w")->limits;
  for (const TrajectoryMode mode : {TrajectoryMode::kPaper, TrajectoryMode::kNoOvershoot}) {
    for (const std::vector<double>& cmd : {std::vector<double>{0, 1e308, 0, 0}, std::vector<double>{0, -1e308, 1e308, -1e308, 0},
                                           std::vector<double>{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()}}) {
      JointTrajectoryModifier<double> m(lim, {0.0005, 1, 1, mode}, 0.0);
      std::vector<double> ref;
      for (int k = 0; k < 4000; ++k) {
        const TrajectorySample<double> s = m.step(cmd[std::min<std::size_t>(static_cast<std::size_t>(k), cmd.size() - 1)]);
        ASSERT_TRUE(std::isfinite(s.theta_ref)) << k;
        ref.push_back(s.theta_ref);
      }
      EXPECT_TRUE(satisfies_limits(lim, 0.0005, 0.0, ref, kDoubleTolUlps, nullptr));
    }
    JointTrajectoryModifier<float> f(lim.cast<float>(), {0.0005f, 1, 1, mode}, 0.0f);
    for (int k = 0; k < 4000; ++k) ASSERT_TRUE(std::isfinite(f.step(k % 2 ? 1e35f : -1e35f).theta_ref));
  }
}

// A command beyond a limit takes the reference to that limit, in both modes and both scalar
// types, and it settles within T^2 min(|amin|, amax) of it (braking.hpp: it lands to the
// rounding margin): far commands (theta32 with 110 in float froze the no-overshoot mode at 0,
// double from about 5.6e10) and near ones (1.95 held rested 0.207 mrad short of 1.919862).
template <typename Scalar>
void expect_settles_at_the_limit(const JointLimits<double>& lim_d, const TrajectorySettings<double>& s, double command,
                                 double start, long samples) {
  const JointLimits<Scalar> lim = lim_d.cast<Scalar>();
  for (const TrajectoryMode mode : {TrajectoryMode::kPaper, TrajectoryMode::kNoOvershoot}) {
    JointTrajectoryModifier<Scalar> m(lim, arms::test::settings_of<Scalar>(s, mode), static_cast<Scalar>(start));
    ASSERT_EQ(m.config_error(), arms::ConfigError::kNone);
    std::vector<Scalar> ref;
    for (long k = 0; k < samples; ++k) ref.push_back(m.step(static_cast<Scalar>(command)).theta_ref);
    const double limit = static_cast<double>(command > start ? lim.angle_max : lim.angle_min);
    const double t2a = s.period * s.period * std::min(-lim_d.acceleration_min, lim_d.acceleration_max);
    EXPECT_LE(std::fabs(static_cast<double>(ref.back()) - limit), t2a)
        << (sizeof(Scalar) == 4 ? "float " : "double ") << arms::to_string(mode) << " command " << command
        << ": rests at " << static_cast<double>(ref.back()) << ", limit " << limit;
    EXPECT_EQ(m.velocity(), Scalar(0));
    EXPECT_TRUE(satisfies_limits(lim, static_cast<Scalar>(s.period), static_cast<Scalar>(start), ref,
                                 sizeof(Scalar) == 4 ? kFloatTolUlps : kDoubleTolUlps, nullptr));
  }
}

TEST(JointTrajectoryModifier, CommandBeyondALimitSettlesAtTheLimit) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  const TrajectorySettings<double> s{};
  for (const double c : {1.95, 2.5, 110.0, 1e6, 5.6e10, 1e20, 1e300, -1.95, -110.0, -1e300}) {
    expect_settles_at_the_limit<double>(lim, s, c, 0.0, 20000);
    if (std::fabs(c) < 1e38) expect_settles_at_the_limit<float>(lim, s, c, 0.0, 20000);
  }
  // Random joints and start points, both directions.
  std::mt19937_64 rng(arms::test::kSeed + 50);
  long tested = 0;
  for (long n = 0; n < arms::test::scaled(300); ++n) {
    const arms::test::RandomJoint j = arms::test::random_joint(rng);
    const double t = j.settings.period;
    const double a = std::min(-j.limits.acceleration_min, j.limits.acceleration_max);
    const double v = std::min(-j.limits.velocity_min, j.limits.velocity_max);
    const double width = j.limits.angle_max - j.limits.angle_min;
    const auto samples = static_cast<long>(3 * (width / (t * v) + v / (t * a)) + 200);
    if (samples > 40000) continue;
    const bool up = arms::test::uniform(rng, 0, 1) < 0.5;
    const double beyond = arms::test::log_uniform(rng, 1e-6, 1e6);
    const double command = up ? j.limits.angle_max + beyond : j.limits.angle_min - beyond;
    const double start = arms::test::uniform(rng, j.limits.angle_min, j.limits.angle_max);
    ASSERT_NO_FATAL_FAILURE(expect_settles_at_the_limit<double>(j.limits, j.settings, command, start, samples));
    ++tested;
  }
  EXPECT_GT(tested, arms::test::scaled(300) / 4);
}

// Unlimited joints: a command beyond the range R is clamped to R and the reference drives there,
// never freezing (float: R = 26 rad for the wheel at T = 0.5 ms). The no-overshoot mode lands
// on R to its rounding margin (about T^2 |a| / 2 at R itself); the paper's mode, whose QP alone
// drives an unlimited joint, swings about R in a lasting limit cycle (also in double and for
// any step of that size on the wheel: a property of eq. (2) with w1 = w2 = 1, not of the
// clamp), so for it only the range is checked.
TEST(JointTrajectoryModifier, UnlimitedJointDrivesToTheRange) {
  const JointLimits<float> lim = arms::robot::arms_joint("theta_w")->limits.cast<float>();
  for (const TrajectoryMode mode : {TrajectoryMode::kPaper, TrajectoryMode::kNoOvershoot}) {
    JointTrajectoryModifier<float> m(lim, {0.0005f, 1, 1, mode}, 0.0f);
    const float range = m.range();
    EXPECT_GT(range, 20.0f);
    EXPECT_LT(range, 30.0f);
    TrajectorySample<float> s;
    for (int k = 0; k < 20000; ++k) s = m.step(1e30f);
    EXPECT_EQ(s.status, TrajectoryStatus::kCommandOutOfRange);
    const float t2a = 0.0005f * 0.0005f * std::fmin(-lim.acceleration_min, lim.acceleration_max);
    if (mode == TrajectoryMode::kNoOvershoot) {
      EXPECT_LE(std::fabs(s.theta_ref - range), 2 * t2a);
    } else {
      EXPECT_LE(std::fabs(s.theta_ref - range), 0.5f * range);
    }
    EXPECT_EQ(m.reset(2 * range), TrajectoryStatus::kCommandOutOfRange);
    EXPECT_EQ(m.reset(-range), TrajectoryStatus::kOk);
  }
}

// One-sided joints: the tolerance of (I1)-(I3) must mean something where a limit is infinite.
// The reported case: [0, +inf), vmax 1000, amax 2000, command 1e9: (I2) exceeded 16 ulps of
// max(1, |limits|) by 128x, though under 1 ulp of |theta_ref|. With S_k it holds.
TEST(JointTrajectoryModifier, OneSidedJointMeetsTheScaledTolerance) {
  const JointLimits<double> lim{0.0, std::numeric_limits<double>::infinity(), -1000, 1000, -2000, 2000, 10};
  for (const TrajectoryMode mode : {TrajectoryMode::kPaper, TrajectoryMode::kNoOvershoot}) {
    JointTrajectoryModifier<double> m(lim, {0.0005, 1, 1, mode}, 0.0);
    std::vector<double> ref;
    for (int k = 0; k < 40000; ++k) ref.push_back(m.step(1e9).theta_ref);
    arms::test::Violations worst;
    EXPECT_TRUE(satisfies_limits(lim, 0.0005, 0.0, ref, kDoubleTolUlps, &worst));
    EXPECT_GT(ref.back(), 19000.0);  // 20 s at 1000 rad/s less the start
    std::printf("[ one-sided ] %s: worst in ulps of S_k: angle %.2f, velocity %.2f, acceleration %.2f\n",
                arms::to_string(mode), worst.angle, worst.velocity, worst.acceleration);
  }
}

// On a non-finite command the reference brakes, and the sample says so.
TEST(JointTrajectoryModifier, NonFiniteCommandSetsTheBrakingFlag) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  for (const TrajectoryMode mode : {TrajectoryMode::kPaper, TrajectoryMode::kNoOvershoot}) {
    JointTrajectoryModifier<double> m(lim, {0.0005, 1, 1, mode}, 0.0);
    for (int k = 0; k < 100; ++k) (void)m.step(1.0);
    const TrajectorySample<double> s = m.step(std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(s.status, TrajectoryStatus::kNonFiniteCommand);
    EXPECT_TRUE(s.braking);
    const JointLimits<double> wheel = arms::robot::arms_joint("theta_w")->limits;
    JointTrajectoryModifier<double> w(wheel, {0.0005, 1, 1, mode}, 0.0);
    (void)w.step(1.0);
    EXPECT_TRUE(w.step(std::numeric_limits<double>::infinity()).braking);
  }
}

TEST(JointTrajectoryModifier, DefaultConstructedReportsNotConfigured) {
  const JointTrajectoryModifier<double> d;
  EXPECT_EQ(d.config_error(), arms::ConfigError::kNotConfigured);
  const JointTrajectoryModifier<float> f;
  EXPECT_EQ(f.config_error(), arms::ConfigError::kNotConfigured);
  EXPECT_STREQ(arms::to_string(TrajectoryStatus::kCommandOutOfRange), "command beyond the joint's range, clamped");
}

TEST(JointTrajectoryModifier, ValidationBoundsWeightsAndMagnitudes) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  EXPECT_EQ((TrajectorySettings<double>{0.0005, 1e7, 1}.validate(lim)), arms::ConfigError::kWeightOutOfRange);
  EXPECT_EQ((TrajectorySettings<double>{0.0005, 1, 1e-7}.validate(lim)), arms::ConfigError::kWeightOutOfRange);
  JointLimits<double> huge = lim;
  huge.angle_max = 1e200;
  EXPECT_EQ(TrajectorySettings<double>{}.validate(huge), arms::ConfigError::kMagnitudeTooLarge);
  JointLimits<float> fast{-1, 1, -1e30f, 1e30f, -1e35f, 1e35f, 1};
  EXPECT_EQ((TrajectorySettings<float>{0.5f, 1, 1}.validate(fast)), arms::ConfigError::kMagnitudeTooLarge);
}

// ---- The moving frame: shift() (joint_trajectory_modifier.hpp, "The moving frame") ----

namespace shift_test {

// A random command near `centre` (within +-width): holds, small steps, noise, ramps and, with
// `non_finite`, an occasional NaN; kept inside the window so that both runs stay in one binade.
template <typename Scalar>
Scalar random_command(std::mt19937_64& rng, Scalar previous, double centre, double width, bool non_finite) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double p = u(rng);
  double c = std::isfinite(previous) ? static_cast<double>(previous) : centre;
  if (non_finite && p < 0.02) return std::numeric_limits<Scalar>::quiet_NaN();
  if (p < 0.3) {
    // hold
  } else if (p < 0.5) {
    c = centre + width * (2 * u(rng) - 1);  // a step anywhere in the window
  } else if (p < 0.8) {
    c += 0.01 * (2 * u(rng) - 1);  // noise, up to 20 T vmax... of a slow joint; here a few mrad
  } else {
    c += 0.02;  // a ramp at 40 rad/s
  }
  c = std::min(std::max(c, centre - width), centre + width);
  return static_cast<Scalar>(c);
}

// The next samples after shift(s) equal the un-shifted run's minus s, bit for bit, in kPaper,
// for random states (random command histories near 1.5 2^e) and random shifts that keep every
// angle on the same rounding grid: s a random multiple of 2 ulps of the binade [2^e, 2^(e+1))
// that keeps the window inside it, or that maps it onto its mirror (-2^(e+1), -2^e]. In
// kNoOvershoot the same, except that the first difference may come on a sample where the target
// lookahead ran (its rounding margins scale with |angle|, by design; the comparison of that
// instance stops there). The oracle is an independent modifier that never shifts, fed the
// un-shifted commands; the re-based run gets the commands minus s (exact).
template <typename Scalar>
void check_shift_is_a_relabelling(TrajectoryMode mode, long instances, std::uint64_t seed) {
  const JointLimits<Scalar> lim = arms::robot::arms_joint("theta_w")->limits.template cast<Scalar>();
  const TrajectorySettings<Scalar> settings{Scalar(0.0005), Scalar(1), Scalar(1), mode};
  std::mt19937_64 rng(seed);
  const int max_e = std::is_same_v<Scalar, float> ? 3 : 20;
  long bitwise_samples = 0;
  long limited_samples = 0;
  long compared_samples = 0;
  long diverged_instances = 0;
  for (long instance = 0; instance < instances; ++instance) {
    const int e = std::uniform_int_distribution<int>(0, max_e)(rng);
    const double binade = std::ldexp(1.0, e);
    const double ulp = std::ldexp(1.0, e - std::numeric_limits<Scalar>::digits + 1);
    const double centre = 1.5 * binade;
    const double width = 0.05 * binade > 0.2 ? 0.2 : 0.05 * binade;
    JointTrajectoryModifier<Scalar> a(lim, settings, static_cast<Scalar>(centre));
    ASSERT_EQ(a.config_error(), arms::ConfigError::kNone);
    Scalar c = static_cast<Scalar>(centre);
    const int warm_up = std::uniform_int_distribution<int>(0, 200)(rng);
    for (int k = 0; k < warm_up; ++k) {
      c = random_command<Scalar>(rng, c, centre, width, true);
      (void)a.step(c);
    }
    // The shift: same binade (|s| <= 0.2 2^e) or the mirror (s near 3 2^e), a multiple of 2 ulps.
    const bool mirror = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
    const double quanta = 0.2 * binade / (2 * ulp);
    double s = 2 * ulp * std::floor(std::uniform_real_distribution<double>(-quanta, quanta)(rng));
    if (mirror) s += 3 * binade;
    const Scalar offset = static_cast<Scalar>(s);
    ASSERT_EQ(static_cast<double>(offset), s);
    JointTrajectoryModifier<Scalar> b = a;
    ASSERT_TRUE(b.shift(offset)) << "e=" << e << " s=" << s;
    // The re-based state: the references minus s and the same step, bit for bit.
    ASSERT_EQ(b.reference(), a.reference() - offset);
    ASSERT_EQ(b.velocity(), a.velocity());
    bool diverged = false;
    for (int k = 0; k < 100; ++k) {
      c = random_command<Scalar>(rng, c, centre, width, true);
      const Scalar cb = c - offset;  // exact: same grid
      ASSERT_TRUE(!std::isfinite(c) || static_cast<double>(cb) == static_cast<double>(c) - s);
      const TrajectorySample<Scalar> sa = a.step(c);
      const TrajectorySample<Scalar> sb = b.step(cb);
      // The precondition of bit-identity: the un-shifted run stays in its binade.
      ASSERT_GE(static_cast<double>(sa.theta_ref), binade);
      ASSERT_LT(static_cast<double>(sa.theta_ref), 2 * binade);
      ++compared_samples;
      if (sa.target_limited || sb.target_limited) ++limited_samples;
      if (diverged) continue;
      const bool same = sb.theta_ref == sa.theta_ref - offset && sb.phi_ref == sa.phi_ref - offset &&
                        sb.velocity == sa.velocity && sb.acceleration == sa.acceleration &&
                        sb.status == sa.status && sb.active_rows == sa.active_rows && sb.modified == sa.modified &&
                        sb.braking == sa.braking && sb.target == sa.target && sb.target_limited == sa.target_limited;
      if (same) {
        ++bitwise_samples;
        continue;
      }
      // Only where the lookahead ran (its margins scale with |angle|): the first difference.
      ASSERT_EQ(mode, TrajectoryMode::kNoOvershoot) << "e=" << e << " s=" << s << " k=" << k;
      ASSERT_TRUE(sa.target != arms::TargetKind::kNone || sb.target != arms::TargetKind::kNone)
          << "e=" << e << " s=" << s << " k=" << k;
      diverged = true;
      ++diverged_instances;
    }
  }
  std::printf("[ shift ] %s %s: %ld instances, %ld samples, %ld bit for bit, %ld with the lookahead bounding a "
              "step; %ld instances differ from there on\n",
              std::is_same_v<Scalar, float> ? "float" : "double", arms::to_string(mode), instances, compared_samples,
              bitwise_samples, limited_samples, diverged_instances);
  if (mode == TrajectoryMode::kPaper) {
    EXPECT_EQ(bitwise_samples, compared_samples);
  } else {
    EXPECT_GT(limited_samples, 0);  // the lookahead was exercised
  }
  EXPECT_GT(bitwise_samples, compared_samples / 4);
}

}  // namespace shift_test

TEST(JointTrajectoryModifier, ShiftIsARelabellingBitForBitPaperDouble) {
  shift_test::check_shift_is_a_relabelling<double>(TrajectoryMode::kPaper, arms::test::scaled(400),
                                                   arms::test::kSeed + 71);
}
TEST(JointTrajectoryModifier, ShiftIsARelabellingBitForBitPaperFloat) {
  shift_test::check_shift_is_a_relabelling<float>(TrajectoryMode::kPaper, arms::test::scaled(400),
                                                  arms::test::kSeed + 72);
}
TEST(JointTrajectoryModifier, ShiftIsARelabellingNoOvershootDouble) {
  shift_test::check_shift_is_a_relabelling<double>(TrajectoryMode::kNoOvershoot, arms::test::scaled(400),
                                                   arms::test::kSeed + 73);
}
TEST(JointTrajectoryModifier, ShiftIsARelabellingNoOvershootFloat) {
  shift_test::check_shift_is_a_relabelling<float>(TrajectoryMode::kNoOvershoot, arms::test::scaled(400),
                                                  arms::test::kSeed + 74);
}

// The robot's shift, s = +-Q at |theta_ref| >= Q (Q = 4 rad, a finer frame): taken, exact, and
// the re-based history goes on satisfying (I2)-(I3) to 16 ulps of its own scale (recomputed
// here from the re-based references, the last two before the shift re-based in double), with
// random commands around the reference, both modes, both types; it stays within a few ulps of
// Q per sample of the un-shifted run (it is the more finely rounded one).
template <typename Scalar>
void check_robot_shift(TrajectoryMode mode, long instances, std::uint64_t seed) {
  const JointLimits<Scalar> lim = arms::robot::arms_joint("theta_w")->limits.template cast<Scalar>();
  const TrajectorySettings<Scalar> settings{Scalar(0.0005), Scalar(1), Scalar(1), mode};
  const double t = 0.0005;
  const double tv = t * 62.83;
  const double t2a = t * t * 200.0;
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0;
  double worst_gap = 0;
  const auto next_command = [&](double c, double sign) {
    return c + sign * (0.01 + 0.02 * u(rng)) + (u(rng) > 0.95 ? 0.3 * u(rng) : 0.0);
  };
  for (long instance = 0; instance < instances; ++instance) {
    const double sign = u(rng) < 0 ? -1.0 : 1.0;
    JointTrajectoryModifier<Scalar> a(lim, settings, static_cast<Scalar>(sign * 3.0));
    // Drive past |Q| with noise on the command: the state there is random.
    double c = sign * 3.0;
    double h1 = sign * 3.0;  // a's last two references, for the re-based history
    double h2 = h1;
    for (int k = 0; k < 100000 && std::fabs(h1) < 4.0; ++k) {
      c = next_command(c, sign);
      h2 = h1;
      h1 = static_cast<double>(a.step(static_cast<Scalar>(c)).theta_ref);
    }
    ASSERT_GE(std::fabs(h1), 4.0);
    const Scalar offset = static_cast<Scalar>(sign * 4.0);
    const double s = static_cast<double>(offset);
    JointTrajectoryModifier<Scalar> b = a;
    ASSERT_TRUE(b.can_shift(offset));
    ASSERT_TRUE(b.shift(offset));
    ASSERT_EQ(static_cast<double>(b.reference()), h1 - s);
    ASSERT_EQ(b.velocity(), a.velocity());
    double b1 = h1 - s;  // exact in double
    double b2 = h2 - s;
    for (int n = 0; n < 400; ++n) {
      c = next_command(c, sign);
      const Scalar ca = static_cast<Scalar>(c);
      const Scalar cb = ca - offset;  // exact (detail/exact_shift.hpp): the same commands, re-based
      ASSERT_EQ(static_cast<double>(cb), static_cast<double>(ca) - s);
      const TrajectorySample<Scalar> sa = a.step(ca);
      const TrajectorySample<Scalar> sb = b.step(cb);
      const double r = static_cast<double>(sb.theta_ref);
      const double scale = std::max({1.0, std::fabs(r), std::fabs(b1), std::fabs(b2), tv, t2a});
      const double step = r - b1;
      const double curv = (r - b1) - (b1 - b2);
      const double out_v = std::max(-tv - step, step - tv) / (eps * scale);
      const double out_a = std::max(-t2a - curv, curv - t2a) / (eps * scale);
      worst = std::max({worst, out_v, out_a});
      ASSERT_LE(out_v, 16.0) << "n=" << n;
      ASSERT_LE(out_a, 16.0) << "n=" << n;
      b2 = b1;
      b1 = r;
      const double gap = std::fabs(r + s - static_cast<double>(sa.theta_ref));
      worst_gap = std::max(worst_gap, gap);
    }
  }
  std::printf("[ shift ] robot shift +-4 rad, %s %s: %ld instances x 400 samples, (I2)-(I3) worst %.2f ulps of S_k "
              "(tolerance 16); the two runs (both valid) end up to %.2g rad apart\n",
              std::is_same_v<Scalar, float> ? "float" : "double", arms::to_string(mode), instances, worst,
              worst_gap);
}

TEST(JointTrajectoryModifier, RobotShiftKeepsTheLimitsOnTheReBasedHistory) {
  for (const TrajectoryMode mode : {TrajectoryMode::kPaper, TrajectoryMode::kNoOvershoot}) {
    check_robot_shift<float>(mode, arms::test::scaled(50), arms::test::kSeed + 75);
    check_robot_shift<double>(mode, arms::test::scaled(50), arms::test::kSeed + 76);
  }
}

// Refused, state unchanged: a joint with an angle limit (even one), a non-finite offset, an
// inexact shift (a reference below half the offset), an unconfigured modifier, a shift beyond R.
TEST(JointTrajectoryModifier, ShiftIsRefusedForLimitedJointsAndInexactOffsets) {
  const JointLimits<float> wheel = arms::robot::arms_joint("theta_w")->limits.cast<float>();
  JointLimits<float> one_sided = wheel;
  one_sided.angle_min = -10.0f;
  const JointLimits<float> limited = arms::robot::arms_joint("theta32")->limits.cast<float>();
  for (const JointLimits<float>& lim : {one_sided, limited}) {
    JointTrajectoryModifier<float> m(lim, {0.0005f, 1, 1}, 0.5f);
    ASSERT_EQ(m.config_error(), arms::ConfigError::kNone);
    EXPECT_FALSE(m.can_shift(0.25f));
    EXPECT_FALSE(m.shift(0.25f));
    EXPECT_EQ(m.reference(), 0.5f);
  }
  JointTrajectoryModifier<float> m(wheel, {0.0005f, 1, 1}, 1.0f + std::numeric_limits<float>::epsilon());
  ASSERT_EQ(m.config_error(), arms::ConfigError::kNone);
  EXPECT_FALSE(m.shift(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(m.shift(std::numeric_limits<float>::infinity()));
  EXPECT_FALSE(m.shift(1024.0f));  // 1 + eps - 1024 is not a float
  EXPECT_FALSE(m.shift(-1000.0f));  // exact, but 1001 is beyond the range R (26 rad)
  EXPECT_EQ(m.reference(), 1.0f + std::numeric_limits<float>::epsilon());
  EXPECT_TRUE(m.shift(1.0f));  // Sterbenz
  EXPECT_EQ(m.reference(), std::numeric_limits<float>::epsilon());
  EXPECT_TRUE(m.shift(0.0f));
  JointTrajectoryModifier<float> unconfigured;
  EXPECT_FALSE(unconfigured.shift(1.0f));
}
