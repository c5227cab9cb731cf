// SPDX-License-Identifier: MIT
// robot/robot_controller.hpp: the two rates on one thread. The decomposition against
// the per-joint pipeline (JointController, an independent composition of the same steps), the
// guarantees of every motor along random closed-loop runs (recomputed from the outputs), start
// handling, float, and no heap.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "arms/control/joint_controller.hpp"
#include "arms/io/board_conversion.hpp"
#include "arms/robot/robot_controller.hpp"
#include "arms/sim/joint_plant.hpp"
#include "support/allocation_counter.hpp"
#include "support/limits_check.hpp"
#include "support/robot_fixtures.hpp"
#include "support/test_config.hpp"

namespace {

using arms::robot::kJointCount;
namespace fault = arms::robot::fault;
using Angles = arms::test::RobotAngles;
using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;
using arms::test::command_for;
using arms::test::Plants;
using arms::test::random_angles;
using arms::test::standing_angles;

// Default-constructed: a real "not configured", zero torque, kNotConfigured on every motor.
TEST(RobotController, DefaultConstructedIsNotConfigured) {
  arms::robot::RobotController<double> robot;
  EXPECT_EQ(robot.config().error, arms::robot::RobotConfigError::kNotConfigured);
  EXPECT_EQ(robot.servo().config().error, arms::robot::RobotConfigError::kNotConfigured);
  const auto& frame = robot.update(command_for(standing_angles()));
  arms::robot::ServoOutput<double> out;
  robot.control(standing_angles(), out);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(frame.faults[j], fault::kNotConfigured);
    EXPECT_EQ(out.tau[j], 0.0);
    EXPECT_EQ(out.faults[j], fault::kNotConfigured);
  }
  EXPECT_STREQ(to_string(arms::robot::RobotConfigError::kNotConfigured), "not configured (default-constructed)");
}

TEST(RobotController, InvalidParametersGiveZeroTorqueAndAStatus) {
  auto p = arms::robot::arms_robot<double>();
  p.joints[0].limits.velocity_max = -1;
  arms::robot::RobotController<double> robot(p, standing_angles());
  EXPECT_FALSE(robot.config().ok());
  (void)robot.update(command_for(standing_angles()));
  arms::robot::ServoOutput<double> out;
  robot.control(standing_angles(), out);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(out.tau[j], 0.0);
    EXPECT_EQ(out.faults[j], fault::kNotConfigured);
  }
}

// The decomposition is the per-joint pipeline: every motor's torque equals that of a
// JointController (the independent one-joint composition of the same steps) fed the joint command
// the IK produced, with the same measurements, bit for bit, along closed-loop runs. The IK's
// answers reach the targets (FK of random joint angles) to 1e-9 m.
// The targets come from angles anywhere in the limits, on any branch: the branch guard is off
// (branch_step_max = inf, every IK answer taken; the guard's own tests are in test_robot_trajectory.cpp).
TEST(RobotController, EqualsTwelveJointControllersOnExactTargets) {
  std::mt19937_64 rng(arms::test::kSeed);
  auto p = arms::robot::arms_robot<double>();
  p.branch_step_max = std::numeric_limits<double>::infinity();
  const long runs = arms::test::scaled(4);
  for (long run = 0; run < runs; ++run) {
    const Angles start = random_angles(rng, 0.3);
    arms::robot::RobotController<double> robot(p, start);
    ASSERT_TRUE(robot.config().ok());
    std::array<arms::JointController<double>, kJointCount> joints;
    for (std::size_t j = 0; j < kJointCount; ++j) joints[j] = arms::JointController<double>(p.joint_config(j), start[j]);
    Plants plants(start);
    Angles target = random_angles(rng, 0.3);
    arms::robot::ServoOutput<double> out;
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
      if (k % 500 == 0) target = random_angles(rng, 0.3);
      Angles q = target;  // a moving command: a slow sine around the target
      for (std::size_t j = 0; j < kJointCount; ++j) q[j] += 0.1 * std::sin(0.002 * k + static_cast<double>(j));
      const auto cmd = command_for(q);
      (void)robot.update(cmd);
      const Angles& jc = robot.trajectory().joint_command();
      const auto reached = command_for(jc);
      worst = std::max({worst, (reached.arm1.position - cmd.arm1.position).norm(), (reached.arm2 - cmd.arm2).norm(),
                        (reached.arm3 - cmd.arm3).norm(), (reached.arm4 - cmd.arm4).norm()});
      ASSERT_EQ(jc[11], q[11]);
      for (std::size_t j = 0; j < kJointCount; ++j) (void)joints[j].update_reference(jc[j]);
      for (int i = 0; i < 2; ++i) {
        const Angles m = plants.angles();
        robot.control(m, out);
        for (std::size_t j = 0; j < kJointCount; ++j) ASSERT_EQ(out.tau[j], joints[j].control(m[j]).tau) << k;
        plants.step(out.tau);
      }
    }
    EXPECT_LT(worst, 1e-9) << "run " << run;
  }
}

// Guarantees along random closed-loop runs with random (also unreachable and invalid) targets:
// every motor's reference satisfies (I1)-(I3) (recomputed from the references), every torque is
// finite and within min(F, torque_max), and a NaN target holds the arm's joint commands.
TEST(RobotController, ReferencesInLimitsAndTorquesBoundedOnRandomTargets) {
  std::mt19937_64 rng(arms::test::kSeed + 1);
  const auto p = arms::robot::arms_robot<double>();
  const long runs = arms::test::scaled(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (long run = 0; run < runs; ++run) {
    const Angles start = random_angles(rng, 0.2);
    arms::robot::RobotController<double> robot(p, start);
    Plants plants(start);
    std::array<std::vector<double>, kJointCount> refs;
    arms::robot::RobotCommand<double> cmd = command_for(start);
    arms::robot::ServoOutput<double> out;
    for (int k = 0; k < 3000; ++k) {
      if (k % 150 == 0) {
        const int kind = static_cast<int>(rng() % 4);
        cmd = command_for(random_angles(rng, 0.0));
        if (kind == 1) cmd.arm2 += Vector3(u(rng), u(rng), u(rng));  // mostly unreachable
        if (kind == 2) cmd.arm4 *= 3.0;                                // off Arm 4's sphere
        if (kind == 3) cmd.arm1.position[0] = std::numeric_limits<double>::quiet_NaN();
        if (rng() % 3 == 0) {  // more bad input on top: inf, NaN heading and wheel, absurd finite values
          const int bad = static_cast<int>(rng() % 5);
          if (bad == 0) cmd.arm3[2] = std::numeric_limits<double>::infinity();
          if (bad == 1) cmd.arm1.heading = std::numeric_limits<double>::quiet_NaN();
          if (bad == 2) cmd.wheel_angle = std::numeric_limits<double>::quiet_NaN();
          if (bad == 3) cmd.wheel_angle = std::numeric_limits<double>::max();
          if (bad == 4) cmd.arm4 = Vector3(1e300, -1e300, 1e300);
        }
      }
      const Angles before = robot.trajectory().joint_command();
      const auto& frame = robot.update(cmd);
      if (!std::isfinite(cmd.arm1.position[0])) {
        for (std::size_t j = 0; j < 3; ++j) {
          ASSERT_EQ(robot.trajectory().joint_command()[j], before[j]);
          ASSERT_TRUE(frame.faults[j] & fault::kTargetInvalid);
        }
      }
      for (std::size_t j = 0; j < kJointCount; ++j) refs[j].push_back(frame.current[j]);
      for (int i = 0; i < 2; ++i) {
        robot.control(plants.angles(), out);
        for (std::size_t j = 0; j < kJointCount; ++j) {
          ASSERT_TRUE(std::isfinite(out.tau[j]));
          ASSERT_LE(std::fabs(out.tau[j]), std::fmin(p.joints[j].gains.F, p.joints[j].limits.torque_max));
        }
        plants.step(out.tau);
      }
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_TRUE(arms::test::satisfies_limits(p.joints[j].limits, p.period, start[j], refs[j], 16.0, nullptr))
          << "motor " << j << " run " << run;
    }
  }
}

TEST(RobotController, ReachesExactTargets) {
  // Closed loop with the mock joints: held exact targets are reached (oracle: the angles whose FK
  // made the targets, or an equivalent branch with the same FK).
  std::mt19937_64 rng(arms::test::kSeed + 2);
  const auto p = arms::robot::arms_robot<double>();
  for (long run = 0; run < arms::test::scaled(3); ++run) {
    const Angles start = random_angles(rng, 0.3);
    const Angles goal = random_angles(rng, 0.3);
    arms::robot::RobotController<double> robot(p, start);
    Plants plants(start);
    arms::robot::ServoOutput<double> out;
    const auto cmd = command_for(goal);
    for (int k = 0; k < 4000; ++k) {  // 2 s
      (void)robot.update(cmd);
      for (int i = 0; i < 2; ++i) {
        robot.control(plants.angles(), out);
        plants.step(out.tau);
      }
    }
    const Angles reached = plants.angles();
    const auto back = command_for(reached);
    EXPECT_LT((back.arm1.position - cmd.arm1.position).norm(), 2e-3) << run;
    EXPECT_LT((back.arm2 - cmd.arm2).norm(), 2e-3) << run;
    EXPECT_LT((back.arm3 - cmd.arm3).norm(), 2e-3) << run;
    EXPECT_LT((back.arm4 - cmd.arm4).norm(), 2e-3) << run;
    EXPECT_NEAR(reached[11], goal[11], 2e-3) << run;
  }
}

// A non-finite start angle is refused with the motor named; the controller then outputs zero torque.
TEST(RobotController, NonFiniteStartAngleIsRefused) {
  const auto p = arms::robot::arms_robot<double>();
  Angles start = standing_angles();
  start[8] = std::numeric_limits<double>::quiet_NaN();
  arms::robot::RobotController<double> robot(p, start);
  EXPECT_EQ(robot.config().error, arms::robot::RobotConfigError::kStartNotFinite);
  EXPECT_EQ(robot.config().index, 8u);
  arms::robot::ServoOutput<double> out;
  robot.control(standing_angles(), out);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(out.tau[j], 0.0);
}

// A joint that starts outside its limits: not rejected as out of range, it comes back inside
// within the rate limits (kOutsideAngleLimits while outside); a reading further out is rejected.
TEST(RobotController, JointStartingOutsideItsLimitsComesBack) {
  const auto p = arms::robot::arms_robot<double>();
  Angles start = standing_angles();
  const std::size_t j = 1;  // theta12, max 95 deg
  start[j] = p.joints[j].limits.angle_max + 0.3;
  arms::robot::RobotController<double> robot(p, start);
  Plants plants(start);
  arms::robot::ServoOutput<double> out;
  const auto cmd = command_for(standing_angles());
  bool was_outside = false;
  for (int k = 0; k < 2000; ++k) {
    const auto& frame = robot.update(cmd);
    was_outside = was_outside || (frame.faults[j] & fault::kOutsideAngleLimits);
    for (int i = 0; i < 2; ++i) {
      robot.control(plants.angles(), out);
      ASSERT_EQ(out.faults[j] & (fault::kEncoderOutOfRange | fault::kTorqueZero), 0) << k;
      plants.step(out.tau);
    }
  }
  EXPECT_TRUE(was_outside);
  // Back at the target (Arm 1's IK may take the other elbow branch: compare the wheel centre).
  EXPECT_LT((command_for(plants.angles()).arm1.position - cmd.arm1.position).norm(), 1e-3);
  EXPECT_LE(plants.joints[j].angle(), p.joints[j].limits.angle_max + 1e-3);
  Angles m = plants.angles();
  m[j] = p.joints[j].limits.angle_max + 0.2;  // the window has closed behind it
  robot.control(m, out);
  EXPECT_TRUE(out.faults[j] & fault::kEncoderOutOfRange);
}

TEST(RobotController, FloatInstantiationTracks) {
  const auto p = arms::robot::arms_robot<float>();
  ASSERT_TRUE(arms::robot::validate(p).ok());
  const Angles sd = standing_angles();
  std::array<float, kJointCount> start{};
  for (std::size_t j = 0; j < kJointCount; ++j) start[j] = static_cast<float>(sd[j]);
  arms::robot::RobotController<float> robot(p, start);
  ASSERT_TRUE(robot.config().ok());
  Angles goal = sd;
  goal[10] += 0.2;
  const auto cmd = command_for(goal).cast<float>();
  arms::robot::ServoOutput<float> out;
  std::array<arms::sim::JointPlant<float>, kJointCount> plants;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    arms::sim::JointPlantParams<float> pp;
    pp.inertia = static_cast<float>(arms::robot::kArmsJoints[j].inertia);
    plants[j] = arms::sim::JointPlant<float>(pp, start[j]);
  }
  int zeroed = 0;
  for (int k = 0; k < 2000; ++k) {
    (void)robot.update(cmd);
    for (int i = 0; i < 2; ++i) {
      std::array<float, kJointCount> m{};
      for (std::size_t j = 0; j < kJointCount; ++j) m[j] = plants[j].angle();
      if (k >= 500 && k < 520) m[6] = std::numeric_limits<float>::quiet_NaN();  // 40 bad samples of theta31
      robot.control(m, out);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        ASSERT_TRUE(std::isfinite(out.tau[j]));
        ASSERT_LE(std::fabs(out.tau[j]), p.joints[j].limits.torque_max);
        plants[j].step(out.tau[j]);
      }
      if (out.faults[6] & fault::kTorqueZero) {
        ++zeroed;
        ASSERT_EQ(out.tau[6], 0.0f);
      }
    }
  }
  // 40 bad samples: 4 held, 36 zeroed, then 7 more zeroed while 8 good readings are counted.
  EXPECT_EQ(zeroed, 40 - p.encoder.hold_samples + p.encoder.recovery_samples - 1);
  EXPECT_NEAR(plants[10].angle(), goal[10], 2e-3);
  EXPECT_NEAR(plants[6].angle(), static_cast<float>(sd[6]), 5e-3);  // re-engaged and back
}

TEST(RobotController, NoHeapPerSample) {
  const auto p = arms::robot::arms_robot<double>();
  arms::robot::RobotController<double> robot(p, standing_angles());
  Plants plants(standing_angles());
  arms::robot::ServoOutput<double> out;
  auto cmd = command_for(standing_angles());
  const long allocations = arms::test::count_allocations([&] {
    for (int k = 0; k < 200; ++k) {
      cmd.arm2[0] += 1e-4;
      if (k == 100) cmd.arm4[1] = std::numeric_limits<double>::quiet_NaN();
      (void)robot.update(cmd);
      for (int i = 0; i < 2; ++i) {
        Angles m = plants.angles();
        if (k > 150) m[3] = std::numeric_limits<double>::infinity();
        robot.control(m, out);
        plants.step(out.tau);
      }
    }
  });
  EXPECT_EQ(allocations, 0);
}

}  // namespace

// ---- The float wheel that drives forever (RobotParameters::wheel_frame, robot_controller.hpp) ----

namespace wheel_drive {

// The wheel's speed command, rad/s: a slow sine with reversals (-25 .. 45 rad/s) and a faster
// ripple, faded in over the first second from rest (at most about 30 rad/s^2: feasible, so the
// QP passes it), and with `steps` speed steps of +10 rad/s during every other 13 s (a kink in
// the angle command: the QP and the no-overshoot lookahead bend it). Its integral, in double, is
// the wheel angle command.
double speed(double t, bool steps) {
  constexpr double kPi = 3.141592653589793;
  const double fade = t < 1.0 ? 0.5 * (1.0 - std::cos(kPi * t)) : 1.0;
  const double step = (steps && static_cast<long>(t / 13.0) % 2 == 1) ? 10.0 : 0.0;
  return fade * (10.0 + 35.0 * std::sin(2 * kPi * t / 20.0) + 5.0 * std::sin(2 * kPi * t / 1.7)) + step;
}

struct Result {
  double travel = 0;           // rad, sum of |reference increments|
  double max_ref_gap = 0;      // rad, max |theta_ref total - theta_cmd total, 2 samples earlier|
  double worst_ulps = 0;       // (I2)-(I3) on the re-based reference, ulps of S_k
  double max_abs_ref = 0;      // rad, the largest |re-based reference|
  std::int64_t shifts = 0;     // net shifts
  long shift_events = 0;
  std::vector<double> wheel;   // the plant's wheel angle every 1000 periods (total, rad)
  double final_wheel = 0;
};

// One closed-loop run: RobotController<Scalar> (wheel_frame q; 0 = absolute angles), the 12
// mock joints in double (the physical world), the wheel measured through a 24-bit encoder
// counter (2^20 counts per turn), unwrapped and converted with the frame's offset.
template <typename Scalar>
void drive(long periods, Scalar q, bool steps, Result& out) {
  auto p = arms::robot::arms_robot<Scalar>();
  p.wheel_frame = q;
  ASSERT_TRUE(arms::robot::validate(p).ok());
  const Angles sd = standing_angles();
  std::array<Scalar, kJointCount> start{};
  for (std::size_t j = 0; j < kJointCount; ++j) start[j] = static_cast<Scalar>(sd[j]);
  arms::robot::RobotController<Scalar> robot(p, start);
  ASSERT_TRUE(robot.config().ok());
  Plants plants(sd);
  arms::io::MotorChannel<Scalar> encoder;
  encoder.gear_ratio = Scalar(1);
  encoder.counter_bits = 24;
  const long double counts_per_rad = static_cast<long double>(encoder.counts_per_rev) /
                                     (2.0L * 3.14159265358979323846264338327950288L);
  arms::io::EncoderUnwrapper unwrapper(encoder.counter_bits);
  unwrapper.reset(arms::io::count_to_raw(encoder, 0), 0);
  auto cmd = command_for(sd).cast<Scalar>();
  const double t = 0.0005;
  const double w = static_cast<double>(sd[11]);
  const auto& lim = p.joints[arms::robot::kWheelIndex].limits;
  const double tv = t * static_cast<double>(lim.velocity_max);
  const double t2a = t * t * static_cast<double>(lim.acceleration_max);
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  double total_cmd = w;
  double cmd1 = w;  // the command 1 and 2 samples ago (the reference lags by 2)
  double cmd2 = w;
  double r1 = w;    // the last two re-based references, in double (re-based exactly on a shift)
  double r2 = w;
  double prev_total_ref = w;
  arms::robot::ServoOutput<Scalar> servo;
  for (long k = 0; k < periods; ++k) {
    const double time = static_cast<double>(k) * t;
    total_cmd += t * speed(time, steps);
    cmd.wheel_angle = static_cast<Scalar>(total_cmd - robot.wheel_offset());
    const arms::robot::ReferenceFrame<Scalar>& frame = robot.update(cmd);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ASSERT_EQ(frame.faults[j] & fault::kFaultBits, 0u) << "k=" << k << " motor " << j;
    }
    const double shift = static_cast<double>(robot.wheel_shift());
    if (shift != 0.0) {
      r1 -= shift;
      r2 -= shift;
      ++out.shift_events;
    }
    const double r = static_cast<double>(frame.current[arms::robot::kWheelIndex]);
    const double scale = std::max({1.0, std::fabs(r), std::fabs(r1), std::fabs(r2), tv, t2a});
    const double step = r - r1;
    const double curv = (r - r1) - (r1 - r2);
    const double excess = std::max({-tv - step, step - tv, -t2a - curv, curv - t2a}) / (eps * scale);
    out.worst_ulps = std::max(out.worst_ulps, excess);
    ASSERT_LE(excess, 16.0) << "k=" << k;
    out.max_abs_ref = std::max(out.max_abs_ref, std::fabs(r));
    r2 = r1;
    r1 = r;
    const double total_ref = r + robot.wheel_offset();
    out.travel += std::fabs(total_ref - prev_total_ref);
    prev_total_ref = total_ref;
    out.max_ref_gap = std::max(out.max_ref_gap, std::fabs(total_ref - cmd2));
    cmd2 = cmd1;
    cmd1 = total_cmd;
    for (int i = 0; i < 2; ++i) {
      const Angles physical = plants.angles();
      std::array<Scalar, kJointCount> m{};
      for (std::size_t j = 0; j < kJointCount; ++j) m[j] = static_cast<Scalar>(physical[j]);
      const std::int64_t count =
          static_cast<std::int64_t>(std::llround(static_cast<long double>(physical[11]) * counts_per_rad));
      const arms::io::EncoderReading reading = unwrapper.update(arms::io::count_to_raw(encoder, count));
      ASSERT_EQ(reading.count, count);
      m[11] = arms::io::count_to_angle(encoder, reading.count, robot.wheel_offset());
      robot.control(m, servo);
      ASSERT_EQ(servo.any & fault::kFaultBits, 0u) << "k=" << k;
      Angles tau{};
      for (std::size_t j = 0; j < kJointCount; ++j) {
        ASSERT_LE(std::fabs(servo.tau[j]), p.joints[j].limits.torque_max);
        tau[j] = static_cast<double>(servo.tau[j]);
      }
      plants.step(tau);
    }
    if (k % 1000 == 0) out.wheel.push_back(plants.joints[11].angle());
  }
  out.shifts = robot.wheel_shift_count();
  out.final_wheel = plants.joints[11].angle();
}

}  // namespace wheel_drive

// A float robot drives its wheel closed loop on the mock joints for 30 s of 2 kHz periods by
// default (60000 samples, about 800 rad of travel: an absolute float wheel stalls at 26 rad),
// the full hour with --arms-scale=120 (7.2 million samples). With the wheel frame (Q = 4 rad):
// no fault bit on any motor, no stall (the reference follows the command), (I2)-(I3) on the
// wheel's re-based reference to 16 ulps of S_k, and the wheel angle against a double run of the
// same commands (absolute angles, no frame) stated. Two command streams: feasible (the accuracy
// statement) and with speed steps (the QP and the lookahead at work; there the float run's
// no-overshoot margins, which scale with eps |angle|, make it lag the double one for a while).
void drive_and_compare(bool steps) {
  const long periods = 60000 * arms::test::scaled(1);
  wheel_drive::Result f;
  wheel_drive::Result d;
  ASSERT_NO_FATAL_FAILURE(wheel_drive::drive<float>(periods, 4.0f, steps, f));
  ASSERT_NO_FATAL_FAILURE(wheel_drive::drive<double>(periods, 0.0, steps, d));
  double max_gap = 0;
  for (std::size_t i = 0; i < f.wheel.size(); ++i) max_gap = std::max(max_gap, std::fabs(f.wheel[i] - d.wheel[i]));
  std::printf("[ wheel ] %s, %.0f s (%ld periods), float with a 4 rad frame: travel %.0f rad, %lld net shifts (%ld in "
              "all), |re-based reference| <= %.3f rad, (I2)-(I3) worst %.2f ulps of S_k, reference within %.3g rad of "
              "the command; wheel angle float - double: max %.2e rad, at the end %.2e rad (double: reference within "
              "%.3g rad of the command)\n",
              steps ? "speed steps" : "feasible", static_cast<double>(periods) * 0.0005, periods, f.travel,
              static_cast<long long>(f.shifts), f.shift_events, f.max_abs_ref, f.worst_ulps, f.max_ref_gap, max_gap,
              std::fabs(f.final_wheel - d.final_wheel), d.max_ref_gap);
  EXPECT_GT(f.travel, 100.0);
  EXPECT_GT(f.shift_events, 20);
  EXPECT_LT(f.max_abs_ref, 4.0 + 0.04);  // Q + T vmax
  // After a speed step the float reference lags the double one (the no-overshoot margins,
  // eps |angle| per braking sample): 0.36 rad in 30 s, 1.02 rad in the hour.
  EXPECT_LT(f.max_ref_gap, steps ? 2.0 : 1e-3);
  EXPECT_LT(max_gap, steps ? 2.0 : 1e-3);
}

TEST(RobotController, FloatWheelDrivesForeverInItsMovingFrame) { drive_and_compare(false); }
TEST(RobotController, FloatWheelDrivesForeverThroughSpeedSteps) { drive_and_compare(true); }

// Off by default: a float robot keeps absolute wheel angles (no shift, as before) and still
// reports a command beyond its resolution range; a double robot never shifts either.
TEST(RobotController, WheelFrameIsOffByDefault) {
  const auto p = arms::robot::arms_robot<float>();
  const Angles sd = standing_angles();
  std::array<float, kJointCount> start{};
  for (std::size_t j = 0; j < kJointCount; ++j) start[j] = static_cast<float>(sd[j]);
  arms::robot::RobotController<float> robot(p, start);
  auto cmd = command_for(sd).cast<float>();
  for (int k = 0; k < 2000; ++k) {
    cmd.wheel_angle = 0.01f * static_cast<float>(k);  // 20 rad/s to 20 rad
    (void)robot.update(cmd);
  }
  EXPECT_EQ(robot.wheel_shift_count(), 0);
  EXPECT_EQ(robot.wheel_offset(), 0.0);
  EXPECT_GT(robot.trajectory().frame().current[arms::robot::kWheelIndex], 18.0f);
  cmd.wheel_angle = 30.0f;
  EXPECT_TRUE(robot.update(cmd).faults[arms::robot::kWheelIndex] & fault::kBeyondResolution);
}

// The pieces: only an unlimited motor shifts (limited ones are refused, state unchanged), and
// only exactly; both halves re-base the same angles.
TEST(RobotController, OnlyTheUnlimitedWheelShiftsAndOnlyExactly) {
  const auto p = arms::robot::arms_robot<float>();
  const Angles sd = standing_angles();
  std::array<float, kJointCount> start{};
  for (std::size_t j = 0; j < kJointCount; ++j) start[j] = static_cast<float>(sd[j]);
  start[arms::robot::kWheelIndex] = 4.5f;
  arms::robot::RobotTrajectory<float> trajectory(p, start);
  arms::robot::RobotServo<float> servo(p, start);
  for (std::size_t j = 0; j < arms::robot::kWheelIndex; ++j) {
    EXPECT_FALSE(trajectory.can_shift(j, 0.25f));
    EXPECT_FALSE(trajectory.shift(j, 0.25f));
    EXPECT_FALSE(servo.shift(j, 0.25f));
    EXPECT_EQ(trajectory.frame().current[j], start[j]);
    EXPECT_EQ(servo.psmc(j).proxy(), start[j]);
  }
  EXPECT_FALSE(trajectory.shift(arms::robot::kWheelIndex, 1024.0f));  // 4.5 - 1024 is exact, but beyond R
  EXPECT_FALSE(servo.shift(arms::robot::kWheelIndex, std::numeric_limits<float>::quiet_NaN()));
  EXPECT_TRUE(trajectory.shift(arms::robot::kWheelIndex, 4.0f));
  EXPECT_TRUE(servo.shift(arms::robot::kWheelIndex, 4.0f));
  EXPECT_EQ(trajectory.frame().current[arms::robot::kWheelIndex], 0.5f);
  EXPECT_EQ(trajectory.joint_command()[arms::robot::kWheelIndex], 0.5f);
  EXPECT_EQ(servo.psmc(arms::robot::kWheelIndex).proxy(), 0.5f);
  // 0.5 + 1e-7 - 4 is not a float: refused.
  arms::robot::RobotServo<float> other(p, [&] {
    auto s = start;
    s[arms::robot::kWheelIndex] = 0.5f + 1e-7f;
    return s;
  }());
  EXPECT_FALSE(other.can_shift(arms::robot::kWheelIndex, 4.0f));
}
