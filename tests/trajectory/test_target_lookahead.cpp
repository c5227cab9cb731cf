// SPDX-License-Identifier: MIT
// The no-overshoot trajectory mode (TrajectoryMode::kNoOvershoot, issue 6;
// trajectory/target_lookahead.hpp):
//  * the paper's mode is unchanged (bit for bit against the bare steps 1+2);
//  * (I1)-(I3) on random and adversarial streams, double and float, with NaN/inf;
//  * bit-identical pass-through, two samples late, of commands inside the limits;
//  * the closed forms against a brute-force braking-path oracle;
//  * no overshoot of steps and steep ramps (from rest and from motion), exact
//    landing within 1.1x the continuous time-optimal time plus a few samples;
//  * the feasible-ramp bound, tracking against the paper's mode, no heap.
// Random counts scale with --arms-scale=N (or ARMS_TEST_SCALE).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "arms/trajectory/target_lookahead.hpp"
#include "support/allocation_counter.hpp"
#include "support/limits_check.hpp"
#include "support/streams.hpp"
#include "support/test_config.hpp"

namespace {

using arms::AngleLimitFilter;
using arms::JointLimits;
using arms::JointTrajectoryModifier;
using arms::TargetKind;
using arms::TargetLookahead;
using arms::TrajectoryMode;
using arms::TrajectorySample;
using arms::TrajectorySettings;
using arms::TrajectoryStatus;
using arms::VelocityAccelerationModifier;
using arms::test::log_uniform;
using arms::test::RandomJoint;
using arms::test::settings_of;
using arms::test::StreamKind;
using arms::test::StreamTally;
using arms::test::uniform;

// Tolerances of (I1)-(I3), in ulps of S = max(1, |angle limits|): as in
// test_joint_trajectory_modifier.cpp (the new candidates are formed like the QP's).
constexpr double kDoubleTolUlps = 16;
constexpr double kFloatTolUlps = 64;

// ---------------------------------------------------------------------------
// Oracles
// ---------------------------------------------------------------------------

//! Highest point of the braking path of brake_step (steps u - A, u - 2A, ...
//! while positive) from position x with step u, summed step by step in long
//! double: the independent check of the closed forms.
long double braking_peak(long double x, long double u, long double brake) {
  while (u > 0) {
    u = u > brake ? u - brake : 0;
    x += u;
  }
  return x;
}

//! Continuous-time time-optimal rest-to-rest duration for a move of D > 0 with
//! speed limit v, acceleration a_up and deceleration a_dn (magnitudes).
double time_optimal(double distance, double v, double a_up, double a_dn) {
  const double peak = std::sqrt(2 * distance * a_up * a_dn / (a_up + a_dn));
  if (peak <= v) return peak / a_up + peak / a_dn;
  return v / a_up + v / a_dn + (distance - v * v / (2 * a_up) - v * v / (2 * a_dn)) / v;
}

double time_optimal(const JointLimits<double>& lim, double distance) {
  return distance > 0 ? time_optimal(distance, lim.velocity_max, lim.acceleration_max, -lim.acceleration_min)
                      : time_optimal(-distance, -lim.velocity_min, -lim.acceleration_min, lim.acceleration_max);
}

//! A random joint whose time-optimal moves stay short enough to simulate:
//! asymmetric limits, T 0.1..2 ms, 10..5000 rad/s^2, angle limits far away.
RandomJoint random_fast_joint(std::mt19937_64& rng, bool angle_limits = true) {
  RandomJoint j;
  j.settings.period = log_uniform(rng, 1e-4, 2e-3);
  j.limits.velocity_min = -log_uniform(rng, 0.1, 30);
  j.limits.velocity_max = log_uniform(rng, 0.1, 30);
  j.limits.acceleration_min = -log_uniform(rng, 10, 5000);
  j.limits.acceleration_max = log_uniform(rng, 10, 5000);
  j.limits.angle_min = angle_limits ? -1000 : -std::numeric_limits<double>::infinity();
  j.limits.angle_max = angle_limits ? 1000 : std::numeric_limits<double>::infinity();
  j.settings.w1 = uniform(rng, 0, 1) < 0.5 ? 1.0 : log_uniform(rng, 0.01, 100);
  j.settings.w2 = uniform(rng, 0, 1) < 0.5 ? 1.0 : log_uniform(rng, 0.01, 100);
  return j;
}

// ---------------------------------------------------------------------------
// The paper's mode is untouched
// ---------------------------------------------------------------------------

// kPaper (explicit and default) equals the bare composition of step 1 and
// step 2 bit for bit, and never reports a target.
TEST(TargetLookahead, PaperModeIsBitIdenticalToTheBareSteps) {
  static_assert(TrajectorySettings<double>{}.mode == TrajectoryMode::kPaper, "the paper's mode is the default");
  std::mt19937_64 rng(arms::test::kSeed + 100);
  for (long n = 0; n < arms::test::scaled(3000); ++n) {
    const RandomJoint j = arms::test::random_joint(rng);
    const auto kind = static_cast<StreamKind>(n % static_cast<long>(StreamKind::kCount));
    const std::vector<double> cmd = arms::test::random_stream(rng, j, kind, 1500, n % 3 == 0);
    const double start = uniform(rng, j.limits.angle_min, j.limits.angle_max);
    JointTrajectoryModifier<double> explicit_paper(j.limits, settings_of<double>(j.settings, TrajectoryMode::kPaper),
                                                   start);
    JointTrajectoryModifier<double> default_paper(j.limits, j.settings, start);
    VelocityAccelerationModifier<double> step1(j.limits, j.settings, start);
    const AngleLimitFilter<double> step2(j.limits, j.settings.period);
    ASSERT_EQ(explicit_paper.mode(), TrajectoryMode::kPaper);
    for (const double c : cmd) {
      const double ref1 = step1.ref1();
      const double ref2 = step1.ref2();
      const auto s1 = step1.propose(c);
      const double expected = step2.filter(s1.phi_ref, ref1, ref2).theta_ref;
      step1.accept(expected);
      const TrajectorySample<double> a = explicit_paper.step(c);
      const TrajectorySample<double> b = default_paper.step(c);
      ASSERT_EQ(a.theta_ref, expected) << "n=" << n;  // bitwise
      ASSERT_EQ(b.theta_ref, expected) << "n=" << n;
      ASSERT_EQ(a.phi_ref, s1.phi_ref);
      ASSERT_EQ(a.target, TargetKind::kNone);
      ASSERT_FALSE(a.target_limited);
    }
  }
}

TEST(TargetLookahead, ModeNamesAndSelection) {
  EXPECT_STREQ(arms::to_string(TrajectoryMode::kPaper), "paper");
  EXPECT_STREQ(arms::to_string(TrajectoryMode::kNoOvershoot), "no-overshoot");
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  JointTrajectoryModifier<double> m(lim, {0.0005, 1, 1, TrajectoryMode::kNoOvershoot}, 0.0);
  EXPECT_EQ(m.mode(), TrajectoryMode::kNoOvershoot);
  EXPECT_EQ(m.settings().mode, TrajectoryMode::kNoOvershoot);
  JointTrajectoryModifier<double> unknown(lim, {0.0005, 1, 1, static_cast<TrajectoryMode>(7)}, 0.0);
  EXPECT_EQ(unknown.mode(), TrajectoryMode::kPaper);  // documented: unknown values act as kPaper
}

// ---------------------------------------------------------------------------
// (I1)-(I3) for any command sequence
// ---------------------------------------------------------------------------

template <typename Scalar>
void run_random_streams(long count, std::uint64_t seed, double tol_ulps, bool inject_non_finite) {
  StreamTally tally;
  long limited = 0;
  long stop = 0;
  long track = 0;
  const auto check_sample = [&](const TrajectorySample<Scalar>& s) {
    limited += s.target_limited;
    stop += s.target == TargetKind::kStop;
    track += s.target == TargetKind::kTrack;
    if (s.target_limited) {
      ASSERT_TRUE(s.modified);
    }
    if (!s.braking) {
      ASSERT_EQ(s.theta_ref, s.phi_ref);
    }
  };
  ASSERT_NO_FATAL_FAILURE(arms::test::run_limit_streams<Scalar>(count, seed, tol_ulps, inject_non_finite,
                                                                TrajectoryMode::kNoOvershoot, tally, check_sample));
  const long samples = tally.samples;
  EXPECT_LT(tally.skipped, count / 2);
  // Every branch must be exercised, or the test proves nothing.
  EXPECT_GT(tally.braking, samples / 100);
  EXPECT_GT(limited, samples / 20);
  EXPECT_GT(stop, samples / 20);
  EXPECT_GT(track, samples / 200);
  const auto pct = [&](long x) { return 100.0 * static_cast<double>(x) / static_cast<double>(samples); };
  std::printf(
      "[ streams ] %ld streams (%ld refused), %ld samples: target limited %.1f%% (stop %.1f%%, track %.1f%%), "
      "braking %.1f%%; worst excess in ulps of S: angle %.2f, velocity %.2f, acceleration %.2f (tolerance %.0f)\n",
      count, tally.skipped, samples, pct(limited), pct(stop), pct(track), pct(tally.braking), tally.worst.angle,
      tally.worst.velocity, tally.worst.acceleration, tol_ulps);
}

TEST(TargetLookahead, LimitsHoldOnRandomAndAdversarialStreams) {
  run_random_streams<double>(arms::test::scaled(20000), arms::test::kSeed + 101, kDoubleTolUlps, false);
}

TEST(TargetLookahead, LimitsHoldWithNonFiniteCommands) {
  run_random_streams<double>(arms::test::scaled(5000), arms::test::kSeed + 102, kDoubleTolUlps, true);
}

TEST(TargetLookahead, LimitsHoldInFloat) {
  run_random_streams<float>(arms::test::scaled(10000), arms::test::kSeed + 103, kFloatTolUlps, true);
}

// The hand-made adversarial cases of the paper's mode, on theta32, in the new mode.
TEST(TargetLookahead, AdversarialCasesOnTheta32) {
  arms::test::expect_limits_on_adversarial_streams(arms::robot::arms_joint("theta32")->limits,
                                                   {0.0005, 1, 1, TrajectoryMode::kNoOvershoot}, kDoubleTolUlps);
}

// ---------------------------------------------------------------------------
// Pass-through
// ---------------------------------------------------------------------------

// The pass-through test of test_joint_trajectory_modifier.cpp in the new mode:
// c(t) = c0 + sum A_i (1 - cos(w_i t)) at half the velocity and acceleration
// limits, far enough inside the angle range for eq. (3)'s lookahead, never
// reaches the target lookahead.
template <typename Scalar>
void check_pass_through(std::uint64_t seed, long count) {
  arms::test::check_pass_through<Scalar>(seed, count, TrajectoryMode::kNoOvershoot,
                                         [](const TrajectorySample<Scalar>& s) {
                                           ASSERT_FALSE(s.target_limited);
                                           ASSERT_EQ(s.target, TargetKind::kNone);
                                         });
}

TEST(TargetLookahead, CommandsInsideTheLimitsPassThroughBitIdenticalTwoSamplesLate) {
  check_pass_through<double>(arms::test::kSeed + 104, arms::test::scaled(2000));
  check_pass_through<float>(arms::test::kSeed + 105, arms::test::scaled(2000));
}

// A feasible 1 Hz sine (started at rest) comes out identical in both modes:
// its RMS error is exactly that of the two-sample delay.
TEST(TargetLookahead, FeasibleSineIsTheTwoSampleDelayInBothModes) {
  JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  lim.angle_min = -100;  // far away: eq. (3)'s lookahead would otherwise brake near the top
  lim.angle_max = 100;
  JointTrajectoryModifier<double> paper(lim, {0.0005, 1, 1, TrajectoryMode::kPaper}, 0.0);
  JointTrajectoryModifier<double> fresh(lim, {0.0005, 1, 1, TrajectoryMode::kNoOvershoot}, 0.0);
  double delay = 0;
  double err_paper = 0;
  double err_new = 0;
  std::vector<double> cmd(8000);
  for (std::size_t k = 0; k < cmd.size(); ++k) cmd[k] = 1.0 - std::cos(2 * M_PI * 0.0005 * static_cast<double>(k));
  for (std::size_t k = 0; k < cmd.size(); ++k) {
    const double a = paper.step(cmd[k]).theta_ref;
    const double b = fresh.step(cmd[k]).theta_ref;
    ASSERT_EQ(a, b);
    const double late = k >= 2 ? cmd[k - 2] : cmd[0];
    ASSERT_EQ(b, late);
    delay += (late - cmd[k]) * (late - cmd[k]);
    err_paper += (a - cmd[k]) * (a - cmd[k]);
    err_new += (b - cmd[k]) * (b - cmd[k]);
  }
  EXPECT_EQ(err_paper, delay);
  EXPECT_EQ(err_new, delay);
  std::printf("[ sine    ] feasible 1 Hz, 1 rad: RMS %.6g rad in both modes (= the 2-sample delay)\n",
              std::sqrt(delay / static_cast<double>(cmd.size())));
}

// ---------------------------------------------------------------------------
// The closed forms against brute force
// ---------------------------------------------------------------------------

// Random states and command windows straight into TargetLookahead::limit():
// the answer lies in I(p); with a stop target it is the largest step whose
// braking path (summed step by step) stays at or below the target, unless
// clamped; with a moving target it never exceeds the bound of the stop
// point y + D(s) and is step 1's candidate whenever that respects the bound.
TEST(TargetLookahead, ClosedFormsMatchTheBrakingPathOracle) {
  std::mt19937_64 rng(arms::test::kSeed + 106);
  long maximal = 0;
  long stop = 0;
  long track = 0;
  const long count = arms::test::scaled(200000);
  for (long n = 0; n < count; ++n) {
    const RandomJoint j = random_fast_joint(rng);
    const double t = j.settings.period;
    const double vl = t * j.limits.velocity_min;
    const double vh = t * j.limits.velocity_max;
    const double al = t * t * j.limits.acceleration_min;
    const double ah = t * t * j.limits.acceleration_max;
    TargetLookahead<double> look(j.limits, t, 0.0);
    // Command window: holds, feasible or steep increments, random levels.
    const double y0 = uniform(rng, -2, 2);
    double c[3] = {y0, y0, y0};
    for (int i = 1; i < 3; ++i) {
      const double r = uniform(rng, 0, 1);
      c[i] = r < 0.3 ? c[i - 1] : r < 0.6 ? c[i - 1] + uniform(rng, vl, vh) : c[i - 1] + uniform(rng, -3, 3);
    }
    for (int warm = static_cast<int>(uniform(rng, 0, 40)); warm > 0; --warm) look.observe(c[0]);
    look.observe(c[0]);
    look.observe(c[1]);
    look.observe(c[2]);
    const double y = c[2];
    // State: a valid velocity, at a random distance from the target.
    const double p = uniform(rng, vl, vh);
    const double ref1 = y + (uniform(rng, 0, 1) < 0.5 ? -1 : 1) * log_uniform(rng, 1e-7, 2);
    const double ref2 = ref1 - p;
    const double lo = std::max(vl, (ref1 - ref2) + al);
    const double hi = std::min(vh, (ref1 - ref2) + ah);
    const double u_qp = uniform(rng, lo, hi);
    const auto out = look.limit(ref1 + u_qp, ref1, ref2);
    const double u = out.phi_ref - ref1;
    const double tol = 1e-12 * (1 + std::abs(ref1) + std::abs(y));
    ASSERT_GE(u, lo - tol) << n;
    ASSERT_LE(u, hi + tol) << n;
    ASSERT_EQ(out.limited, out.phi_ref != ref1 + u_qp);
    const bool upward = y >= ref1;
    const long double brake = upward ? -al : ah;
    // Position after the candidate step plus its braking path (both directions).
    const auto reach = [&](double step) -> long double {
      if (upward) return braking_peak(static_cast<long double>(ref1) + step, step, brake);
      return -braking_peak(-static_cast<long double>(ref1) - step, -step, brake);
    };
    ASSERT_NE(out.kind, TargetKind::kNone);
    if (out.kind == TargetKind::kTrack) {
      ++track;
      // Where the command would stop braking at the joint's limits from s.
      const double s = std::min(std::max(look.increment(), vl), vh);
      long double target = y;
      if (upward && s > 0) target = braking_peak(y, s, brake);
      if (!upward && s < 0) target = -braking_peak(-y, -s, brake);
      // Never beyond it unless forced by the acceleration limit...
      const long double loose = 1e-6L * (1 + std::abs(ref1) + std::abs(y));
      if (upward && u > lo + tol) {
        ASSERT_LE(reach(u), target + tol) << n;
      }
      if (!upward && u < hi - tol) {
        ASSERT_GE(reach(u), target - tol) << n;
      }
      // ...and step 1's candidate, bit for bit, whenever that keeps well inside it.
      if (upward ? reach(u_qp) <= target - loose : reach(u_qp) >= target + loose) {
        ASSERT_EQ(out.phi_ref, ref1 + u_qp) << n;
      }
      continue;
    }
    ++stop;
    // Stop target: safe unless forced by the acceleration limit...
    if (upward) {
      if (u > lo + tol) {
        ASSERT_LE(reach(u), y + tol) << n;
      }
    } else {
      if (u < hi - tol) {
        ASSERT_GE(reach(u), y - tol) << n;
      }
    }
    // ...and maximal unless clamped: a slightly longer step passes the target.
    const double bump = 1e-9 * (1 + std::abs(y) + std::abs(ref1));
    if (upward && u < hi - bump && u > lo + tol) {
      ++maximal;
      ASSERT_GT(reach(u + bump), y) << n;
    } else if (!upward && u > lo + bump && u < hi - tol) {
      ++maximal;
      ASSERT_LT(reach(u - bump), y) << n;
    }
  }
  EXPECT_GT(maximal, count / 50);
  EXPECT_GT(track, count / 50);
  std::printf("[ oracle  ] %ld stop targets (%ld at the largest safe step), %ld moving targets checked\n", stop,
              maximal, track);
}

// ---------------------------------------------------------------------------
// No overshoot, exact and fast landing
// ---------------------------------------------------------------------------

struct StepOutcome {
  double overshoot = 0;     // furthest past the final value, rad (>= 0)
  std::size_t landed = 0;   // first sample from which theta_ref == final value for good
  std::size_t settled = 0;  // first sample from which |theta_ref - final| <= 1 % of the move for good
  double rms = 0;           // RMS of theta_ref - theta_cmd, rad
};

template <typename Scalar>
StepOutcome run_to_rest(JointTrajectoryModifier<Scalar>& m, const std::vector<Scalar>& cmd, Scalar start) {
  const Scalar final_value = cmd.back();
  const double direction = final_value >= start ? 1.0 : -1.0;
  const double move = std::abs(static_cast<double>(final_value) - static_cast<double>(start));
  StepOutcome out;
  double sum = 0;
  for (std::size_t k = 0; k < cmd.size(); ++k) {
    const Scalar r = m.step(cmd[k]).theta_ref;
    const double past = direction * (static_cast<double>(r) - static_cast<double>(final_value));
    out.overshoot = std::max(out.overshoot, past);
    if (r != final_value) out.landed = k + 1;
    if (std::abs(past) > 0.01 * move) out.settled = k + 1;
    sum +=
        (static_cast<double>(r) - static_cast<double>(cmd[k])) * (static_cast<double>(r) - static_cast<double>(cmd[k]));
  }
  out.rms = std::sqrt(sum / static_cast<double>(cmd.size()));
  return out;
}

// Steps from rest on random joints, any size, either direction, any weights:
// never past the command, landing on it bit for bit within 1.1x the
// continuous time-optimal time plus four samples.
template <typename Scalar>
void check_steps_from_rest(std::uint64_t seed, long count, double tol_ulps) {
  std::mt19937_64 rng(seed);
  double worst_ratio = 0;
  long tested = 0;
  const bool is_float = sizeof(Scalar) < sizeof(double);
  for (long n = 0; n < count; ++n) {
    // float: no angle limits (validate() would refuse +-1000 rad as below
    // resolution), and T^2 |a| at least 100 ulps of the positions (|x| < 4).
    const RandomJoint j = random_fast_joint(rng, !is_float);
    const double distance = (uniform(rng, 0, 1) < 0.5 ? -1 : 1) * log_uniform(rng, 1e-6, 3);
    const double t_opt = time_optimal(j.limits, distance);
    if (t_opt / j.settings.period > 20000) continue;
    const double t2a =
        j.settings.period * j.settings.period * std::min(-j.limits.acceleration_min, j.limits.acceleration_max);
    if (is_float && t2a < 400 * static_cast<double>(std::numeric_limits<float>::epsilon())) continue;
    const auto start = static_cast<Scalar>(uniform(rng, -1, 1));
    const auto final_value = static_cast<Scalar>(static_cast<double>(start) + distance);
    JointTrajectoryModifier<Scalar> m(j.limits.cast<Scalar>(),
                                      settings_of<Scalar>(j.settings, TrajectoryMode::kNoOvershoot), start);
    ASSERT_EQ(m.config_error(), arms::ConfigError::kNone);
    ++tested;
    const auto length = static_cast<std::size_t>(1.5 * t_opt / j.settings.period) + 50;
    const std::vector<Scalar> cmd(length, final_value);
    const StepOutcome o = run_to_rest(m, cmd, start);
    const double ulp = static_cast<double>(std::numeric_limits<Scalar>::epsilon()) *
                       std::max(1.0, std::abs(static_cast<double>(final_value)));
    ASSERT_LE(o.overshoot, tol_ulps * ulp) << "n=" << n << " D=" << distance;
    const double landed = static_cast<double>(o.landed) * j.settings.period;
    ASSERT_LE(landed, 1.1 * t_opt + 4 * j.settings.period) << "n=" << n << " D=" << distance << " t_opt=" << t_opt;
    ASSERT_EQ(m.reference(), final_value);
    ASSERT_EQ(m.velocity(), Scalar(0));
    worst_ratio = std::max(worst_ratio, (landed - 4 * j.settings.period) / t_opt);
  }
  EXPECT_GT(tested, count / 4);
  std::printf("[ steps   ] %ld steps from rest: no overshoot, worst (landing - 4 T) / t_opt = %.4f\n", tested,
              worst_ratio);
}

TEST(TargetLookahead, StepsFromRestDoNotOvershootAndLandInTimeOptimalTime) {
  check_steps_from_rest<double>(arms::test::kSeed + 107, arms::test::scaled(3000), 0);
  check_steps_from_rest<float>(arms::test::kSeed + 108, arms::test::scaled(1000), 0);
}

// Ramps steeper than the velocity limit, then hold, from rest: never past
// the command at any sample; landing on the final value.
TEST(TargetLookahead, SteepRampsFromRestDoNotOvershoot) {
  std::mt19937_64 rng(arms::test::kSeed + 109);
  long tested = 0;
  for (long n = 0; n < arms::test::scaled(3000); ++n) {
    const RandomJoint j = random_fast_joint(rng);
    const double t = j.settings.period;
    const bool up = uniform(rng, 0, 1) < 0.5;
    const double vlim = up ? j.limits.velocity_max : -j.limits.velocity_min;
    const double slope = (up ? 1 : -1) * vlim * log_uniform(rng, 1.0001, 20);
    const double distance = (up ? 1 : -1) * log_uniform(rng, 1e-3, 3);
    const double t_opt = time_optimal(j.limits, distance);
    if (t_opt / t > 20000) continue;
    ++tested;
    const double start = uniform(rng, -1, 1);
    const double final_value = start + distance;
    const auto length = static_cast<std::size_t>(1.5 * t_opt / t + std::abs(distance / slope) / t) + 100;
    std::vector<double> cmd(length);
    for (std::size_t k = 0; k < length; ++k) {
      const double c = start + slope * t * static_cast<double>(k + 1);  // partial last increment
      cmd[k] = up ? std::min(c, final_value) : std::max(c, final_value);
    }
    JointTrajectoryModifier<double> m(j.limits, settings_of<double>(j.settings, TrajectoryMode::kNoOvershoot), start);
    for (std::size_t k = 0; k < length; ++k) {
      const double r = m.step(cmd[k]).theta_ref;
      ASSERT_LE((up ? 1 : -1) * (r - cmd[k]), 0.0) << "n=" << n << " k=" << k;  // never past the current command
    }
    ASSERT_EQ(m.reference(), final_value) << "n=" << n;
  }
  EXPECT_GT(tested, arms::test::scaled(3000) / 2);
}

// The claim of target_lookahead.hpp in full, from motion: after a random
// stream, a monotone command of steps, steep increments, holds and single
// partial increments (never two consecutive increments inside the velocity
// limit). Whenever the state entering it can still stop before its first
// value (checked with the step-by-step braking path), the reference never
// passes the current command. Random joints include tight, asymmetric limits
// and finite angle limits (step 2 braking is part of the claim).
TEST(TargetLookahead, StepsAndSteepRampsFromMotionNeverPassTheCommand) {
  std::mt19937_64 rng(arms::test::kSeed + 110);
  long tested = 0;
  long unsafe = 0;
  double worst = 0;
  for (long n = 0; n < arms::test::scaled(8000); ++n) {
    const RandomJoint j = arms::test::random_joint(rng);
    const double t = j.settings.period;
    const double vl = t * j.limits.velocity_min;
    const double vh = t * j.limits.velocity_max;
    const auto kind = static_cast<StreamKind>(n % static_cast<long>(StreamKind::kCount));
    const auto prefix_length = static_cast<std::size_t>(uniform(rng, 3, 600));
    const std::vector<double> prefix = arms::test::random_stream(rng, j, kind, prefix_length, false);
    const double start = uniform(rng, j.limits.angle_min, j.limits.angle_max);
    JointTrajectoryModifier<double> m(j.limits, settings_of<double>(j.settings, TrajectoryMode::kNoOvershoot), start);
    double r1 = start;  // theta_ref[k-1], theta_ref[k-2], exactly as output
    double r2 = start;
    const auto feed = [&](double c) {
      r2 = r1;
      r1 = m.step(c).theta_ref;
      return r1;
    };
    for (const double c : prefix) (void)feed(c);
    // The monotone part, starting with two samples at its first value so
    // that the QP's whole window is inside it.
    const bool up = uniform(rng, 0, 1) < 0.5;
    const double sign = up ? 1 : -1;
    const double range = std::max(j.limits.angle_max - j.limits.angle_min, 0.05);
    double level = m.reference() + uniform(rng, -1, 1) * range;
    std::vector<double> cmd = {level, level};
    bool previous_partial = false;
    for (int i = 0, pieces = static_cast<int>(uniform(rng, 1, 8)); i < pieces; ++i) {
      const double r = uniform(rng, 0, 1);
      if (r < 0.35) {  // a step (steep right after a partial increment)
        double size = log_uniform(rng, 1e-4, 2) * range;
        if (previous_partial) size = std::max(size, 1.0001 * (up ? vh : -vl));
        level += sign * size;
        cmd.push_back(level);
        previous_partial = false;
      } else if (r < 0.7) {  // a steep ramp
        const double step = (up ? vh : -vl) * log_uniform(rng, 1.0001, 10);
        for (int k = static_cast<int>(uniform(rng, 1, 400)); k > 0; --k) cmd.push_back(level += sign * step);
        previous_partial = false;
      } else if (!previous_partial) {  // one partial increment inside the velocity limit
        level += sign * uniform(rng, 0, 1) * (up ? vh : -vl);
        cmd.push_back(level);
        previous_partial = true;
        continue;  // must be followed by a hold or a steep increment
      }
      for (int k = static_cast<int>(uniform(rng, 1, 300)); k > 0; --k) cmd.push_back(level);  // a hold
      previous_partial = false;
    }
    for (int k = 0; k < 3000; ++k) cmd.push_back(level);
    // Feed the two lead-in samples, then check the precondition at k0.
    (void)feed(cmd[0]);
    (void)feed(cmd[1]);
    const double p = r1 - r2;
    const long double brake = up ? -t * t * j.limits.acceleration_min : t * t * j.limits.acceleration_max;
    const long double peak = up ? braking_peak(r1, p, brake) : -braking_peak(-r1, -p, brake);
    if (sign * (static_cast<double>(peak) - cmd[2]) > 1e-12 * (1 + std::abs(cmd[2]))) {
      ++unsafe;  // cannot stop before the command any more: not covered by the claim
      continue;
    }
    ++tested;
    const double scale = std::max({1.0, std::abs(j.limits.angle_min), std::abs(j.limits.angle_max), std::abs(level)});
    for (std::size_t k = 2; k < cmd.size(); ++k) {
      const double r = feed(cmd[k]);
      const double past = sign * (r - cmd[k]) / (std::numeric_limits<double>::epsilon() * scale);
      worst = std::max(worst, past);
      ASSERT_LE(past, 64.0) << "n=" << n << " k=" << k << " r=" << r << " cmd=" << cmd[k];
    }
  }
  EXPECT_GT(tested, arms::test::scaled(8000) / 3);
  std::printf(
      "[ motion  ] %ld monotone commands after random motion (%ld skipped: could not stop any more); "
      "worst excursion past the command %.2f ulps of S (tolerance 64)\n",
      tested, unsafe, worst);
}

// Ramps inside the velocity limit cannot be guaranteed (two samples of
// lookahead on the ramp): the overshoot never exceeds the ramp's own braking
// distance D(T v_c), measured here on random ramps from rest.
TEST(TargetLookahead, FeasibleRampsOvershootAtMostTheirOwnBrakingDistance) {
  std::mt19937_64 rng(arms::test::kSeed + 111);
  double worst_ratio = 0;
  double worst_paper_ratio = 0;
  for (long n = 0; n < arms::test::scaled(1500); ++n) {
    RandomJoint j = random_fast_joint(rng);
    const double t = j.settings.period;
    const double vc = uniform(rng, 0.02, 1.0) * j.limits.velocity_max;
    const double distance = log_uniform(rng, 0.01, 3);
    const double own_distance = static_cast<double>(braking_peak(0, vc * t, -t * t * j.limits.acceleration_min));
    const double settle =
        4 * (time_optimal(j.limits, distance) + time_optimal(j.limits, -own_distance - 1e-9) +
             j.limits.velocity_max / j.limits.acceleration_max - j.limits.velocity_max / j.limits.acceleration_min);
    const auto length = static_cast<std::size_t>((distance / vc + settle) / t) + 100;
    if (length > 300000) continue;
    std::vector<double> cmd(length);
    for (std::size_t k = 0; k < length; ++k) cmd[k] = std::min(distance, vc * t * static_cast<double>(k + 1));
    JointTrajectoryModifier<double> m(j.limits, settings_of<double>(j.settings, TrajectoryMode::kNoOvershoot), 0.0);
    JointTrajectoryModifier<double> paper(j.limits, settings_of<double>(j.settings, TrajectoryMode::kPaper), 0.0);
    double overshoot = 0;
    double paper_overshoot = 0;
    for (const double c : cmd) {
      overshoot = std::max(overshoot, m.step(c).theta_ref - distance);
      paper_overshoot = std::max(paper_overshoot, paper.step(c).theta_ref - distance);
    }
    const long double own = braking_peak(0, vc * t, -t * t * j.limits.acceleration_min);
    ASSERT_LE(overshoot, static_cast<double>(own) + 1e-12) << "n=" << n << " vc=" << vc;
    ASSERT_EQ(m.reference(), distance);
    worst_ratio = std::max(worst_ratio, overshoot / static_cast<double>(own));
    worst_paper_ratio = std::max(worst_paper_ratio, paper_overshoot / static_cast<double>(own));
  }
  std::printf("[ ramps   ] feasible ramps: worst overshoot / own braking distance %.3f (paper's mode %.3f)\n",
              worst_ratio, worst_paper_ratio);
}

// ---------------------------------------------------------------------------
// The issue's scenarios: figures of both modes
// ---------------------------------------------------------------------------

TEST(TargetLookahead, IssueStepTable) {
  std::printf("[ issue 6 ] 1 rad step from rest, T = 0.5 ms, vmax = 14.97 rad/s, angle limits far away\n");
  std::printf(
      "[ issue 6 ]   amax   w  | paper: overshoot  settle 1%% | no-overshoot: overshoot  settle 1%%  landed  t_opt\n");
  for (const double amax : {200.0, 2000.0}) {
    for (const double w : {1.0, 10.0, 0.1}) {
      const JointLimits<double> lim{-100, 100, -14.97, 14.97, -amax, amax, 1e9};
      const std::vector<double> cmd(12000, 1.0);
      JointTrajectoryModifier<double> paper(lim, {0.0005, w, w, TrajectoryMode::kPaper}, 0.0);
      JointTrajectoryModifier<double> fresh(lim, {0.0005, w, w, TrajectoryMode::kNoOvershoot}, 0.0);
      const StepOutcome a = run_to_rest(paper, cmd, 0.0);
      const StepOutcome b = run_to_rest(fresh, cmd, 0.0);
      const double t_opt = time_optimal(lim, 1.0);
      std::printf(
          "[ issue 6 ] %6.0f %4.1f |        %7.3f     %6.3f s |             %7.3g     %6.4f s  %6.4f s  %6.4f s\n",
          amax, w, a.overshoot, 0.0005 * static_cast<double>(a.settled), b.overshoot,
          0.0005 * static_cast<double>(b.settled), 0.0005 * static_cast<double>(b.landed), t_opt);
      EXPECT_EQ(b.overshoot, 0.0);
      EXPECT_LE(0.0005 * static_cast<double>(b.landed), 1.1 * t_opt + 4 * 0.0005);
      EXPECT_LT(b.settled, a.settled + 1);
    }
  }
}

//! RMS of theta_ref - theta_cmd over samples [from, end) for one mode.
double tracking_rms(const JointLimits<double>& lim, TrajectoryMode mode, const std::vector<double>& cmd,
                    std::size_t from) {
  JointTrajectoryModifier<double> m(lim, {0.0005, 1, 1, mode}, cmd[0]);
  double sum = 0;
  for (std::size_t k = 0; k < cmd.size(); ++k) {
    const double r = m.step(cmd[k]).theta_ref;
    if (k >= from) sum += (r - cmd[k]) * (r - cmd[k]);
  }
  return std::sqrt(sum / static_cast<double>(cmd.size() - from));
}

// Moving commands beyond the limits, noise, chirps: the new mode's RMS error
// is at most the paper's (+ the stated margins where it is slightly worse).
TEST(TargetLookahead, TracksMovingCommandsAtLeastAsWellAsThePaperMode) {
  const JointLimits<double> lim{-100, 100, -14.97, 14.97, -200, 200, 1e9};
  constexpr double kT = 0.0005;
  constexpr std::size_t kN = 10000;  // 5 s; RMS over the last 4 s
  std::mt19937_64 rng(arms::test::kSeed + 112);
  std::uniform_real_distribution<double> unit(-1, 1);
  struct Case {
    const char* name;
    std::vector<double> cmd;
    double allowed;  // new RMS <= allowed * paper RMS
  };
  const auto sine = [&](double amplitude, double hz, double noise) {
    std::vector<double> c(kN);
    for (std::size_t k = 0; k < kN; ++k)
      c[k] = amplitude * std::sin(2 * M_PI * hz * kT * static_cast<double>(k)) + noise * unit(rng);
    return c;
  };
  const auto chirp = [&](double amplitude, double f0, double f1) {
    std::vector<double> c(kN);
    const double duration = kT * static_cast<double>(kN);
    for (std::size_t k = 0; k < kN; ++k) {
      const double s = kT * static_cast<double>(k);
      c[k] = amplitude * std::sin(2 * M_PI * (f0 * s + 0.5 * (f1 - f0) * s * s / duration));
    }
    return c;
  };
  std::vector<Case> cases;
  cases.push_back({"sine 2.5 rad 1 Hz (v 15.7 rad/s)", sine(2.5, 1, 0), 1.05});
  cases.push_back({"sine 3 rad 1 Hz (v 18.8 rad/s)", sine(3, 1, 0), 1.0});
  cases.push_back({"sine 4 rad 1 Hz (v 25 rad/s)", sine(4, 1, 0), 1.0});
  cases.push_back({"sine 1 rad 2.3 Hz (a 209 rad/s^2)", sine(1, 2.3, 0), 1.0});
  cases.push_back({"sine 1 rad 3 Hz (a 355 rad/s^2)", sine(1, 3, 0), 1.0});
  cases.push_back({"sine 0.3 rad 5 Hz (a 296 rad/s^2)", sine(0.3, 5, 0), 1.0});
  cases.push_back({"chirp 1 rad 0.5-20 Hz", chirp(1, 0.5, 20), 1.0});
  cases.push_back({"chirp 3 rad 0.2-5 Hz", chirp(3, 0.2, 5), 1.0});
  cases.push_back({"noise +-0.01 rad", sine(0, 1, 0.01), 1.05});
  cases.push_back({"noise +-0.1 rad", sine(0, 1, 0.1), 1.05});
  cases.push_back({"noise +-1 rad", sine(0, 1, 1), 1.05});
  cases.push_back({"sine 3 rad 1 Hz + noise +-0.05", sine(3, 1, 0.05), 1.0});
  cases.push_back({"sine 1 rad 1 Hz + noise +-0.001", sine(1, 1, 0.001), 1.05});
  cases.push_back({"sine 1 rad 1 Hz + noise +-0.01", sine(1, 1, 0.01), 1.2});  // slightly worse: stated
  std::vector<double> zoh = sine(1, 1, 0);
  for (std::size_t k = 0; k < kN; ++k) zoh[k] = zoh[k - k % 4];
  cases.push_back({"sine 1 rad 1 Hz, held 4 samples (ZOH)", zoh, 15});  // much worse: stated
  for (const Case& c : cases) {
    const double paper = tracking_rms(lim, TrajectoryMode::kPaper, c.cmd, 2000);
    const double fresh = tracking_rms(lim, TrajectoryMode::kNoOvershoot, c.cmd, 2000);
    std::printf("[ tracking] %-40s RMS paper %9.5f  no-overshoot %9.5f  (x%.2f)\n", c.name, paper, fresh,
                fresh / paper);
    EXPECT_LE(fresh, c.allowed * paper) << c.name;
  }
}

// ---------------------------------------------------------------------------
// Housekeeping
// ---------------------------------------------------------------------------

TEST(TargetLookahead, ResetClearsTheCommandHistory) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  JointTrajectoryModifier<double> m(lim, {0.0005, 1, 1, TrajectoryMode::kNoOvershoot}, 0.0);
  for (int k = 0; k < 300; ++k) (void)m.step(1.5);
  ASSERT_EQ(m.reset(-0.5), TrajectoryStatus::kOk);
  for (int k = 0; k < 100; ++k) {
    const TrajectorySample<double> s = m.step(-0.5);
    ASSERT_EQ(s.theta_ref, -0.5);
    ASSERT_FALSE(s.modified);
  }
  // A step after the reset behaves as from rest: no overshoot, exact landing.
  const std::vector<double> cmd(2000, 0.5);
  const StepOutcome o = run_to_rest(m, cmd, -0.5);
  EXPECT_EQ(o.overshoot, 0.0);
  EXPECT_EQ(m.reference(), 0.5);
}

// A non-finite command brakes as in the paper's mode; the step then lands
// exactly, without overshoot.
TEST(TargetLookahead, NonFiniteCommandBrakesThenResumes) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  JointTrajectoryModifier<double> m(lim, {0.0005, 1, 1, TrajectoryMode::kNoOvershoot}, 0.0);
  for (int k = 0; k < 100; ++k) (void)m.step(1.0);
  const double moving = m.velocity();
  ASSERT_GT(moving, 1.0);
  const TrajectorySample<double> s = m.step(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(s.status, TrajectoryStatus::kNonFiniteCommand);
  EXPECT_EQ(s.target, TargetKind::kNone);
  EXPECT_LT(m.velocity(), moving);
  double overshoot = 0;
  for (int k = 0; k < 2000; ++k) overshoot = std::max(overshoot, m.step(1.0).theta_ref - 1.0);
  EXPECT_EQ(overshoot, 0.0);
  EXPECT_EQ(m.reference(), 1.0);
}

TEST(TargetLookahead, PerSampleCallsDoNotAllocate) {
  const JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  JointTrajectoryModifier<double> d(lim, {0.0005, 1, 1, TrajectoryMode::kNoOvershoot}, 0.0);
  JointTrajectoryModifier<float> f(lim.cast<float>(), {0.0005F, 1, 1, TrajectoryMode::kNoOvershoot}, 0.0F);
  std::mt19937_64 rng(arms::test::kSeed + 113);
  RandomJoint j{lim, {}};
  const std::vector<double> cmd = arms::test::random_stream(rng, j, StreamKind::kMixed, 100000, true);
  double sink = 0;
  const long n = arms::test::count_allocations([&] {
    for (const double c : cmd) {
      sink += d.step(c).theta_ref;
      sink += static_cast<double>(f.step(static_cast<float>(c)).theta_ref);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
