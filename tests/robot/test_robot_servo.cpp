// SPDX-License-Identifier: MIT
// robot/robot_servo.hpp: the controller rate. Each encoder reaction on one motor (against a
// twin fed clean readings), missed, repeated, late and skipped frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "arms/robot/reference_frame.hpp"
#include "arms/robot/robot_controller.hpp"
#include "arms/robot/robot_servo.hpp"
#include "arms/robot/robot_trajectory.hpp"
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

// Encoder reactions on one motor, against a twin controller fed clean readings (the other
// motors must not notice) and the documented sequence: held torque, then zero, then re-engaged.
TEST(RobotServo, EncoderFaultHoldsThenZeroesThenReengages) {
  const auto p = arms::robot::arms_robot<double>();
  for (int kind = 0; kind < 2; ++kind) {  // NaN, out of range (a persistent jump: the next test)
    const Angles start = standing_angles();
    arms::robot::RobotController<double> robot(p, start), twin(p, start);
    Plants plants(start);
    arms::robot::ServoOutput<double> out, twin_out;
    Angles goal = start;
    goal[4] += 0.3;
    const auto cmd = command_for(goal);
    const std::size_t bad = 4;  // theta22
    const int fault_from = 400, fault_to = 440;  // 40 control samples of bad readings
    double last_good_torque = 0;
    int sample = 0;
    for (int k = 0; k < 400; ++k) {
      (void)robot.update(cmd);
      (void)twin.update(cmd);
      for (int i = 0; i < 2; ++i, ++sample) {
        const Angles m = plants.angles();
        Angles corrupted = m;
        const bool faulty = sample >= fault_from && sample < fault_to;
        if (faulty) {
          if (kind == 0) corrupted[bad] = std::numeric_limits<double>::quiet_NaN();
          if (kind == 1) corrupted[bad] = p.joints[bad].limits.angle_max + 0.5;
        }
        robot.control(corrupted, out);
        twin.control(m, twin_out);
        for (std::size_t j = 0; j < kJointCount; ++j) {
          if (j != bad && sample < fault_from) { ASSERT_EQ(out.tau[j], twin_out.tau[j]); }
          ASSERT_LE(std::fabs(out.tau[j]), p.joints[j].limits.torque_max);
        }
        const int n = sample - fault_from;  // index of the bad reading
        const arms::robot::FaultMask f = out.faults[bad];
        if (faulty) {
          const arms::robot::FaultMask expected = kind == 0 ? fault::kEncoderNotFinite : fault::kEncoderOutOfRange;
          ASSERT_TRUE(f & expected) << "kind " << kind << " n " << n;
          if (n < p.encoder.hold_samples) {
            ASSERT_TRUE(f & fault::kTorqueHeld) << n;
            ASSERT_EQ(out.tau[bad], last_good_torque) << n;
          } else {
            ASSERT_TRUE(f & fault::kTorqueZero) << n;
            ASSERT_EQ(out.tau[bad], 0.0) << n;
          }
        } else if (sample >= fault_to && sample < fault_to + p.encoder.recovery_samples - 1) {
          // recovery_samples accepted readings in a row re-engage the motor, the last of them included.
          ASSERT_TRUE(f & fault::kTorqueZero) << "recovery " << sample - fault_to;
          ASSERT_EQ(out.tau[bad], 0.0);
        } else if (sample == fault_to + p.encoder.recovery_samples - 1) {
          ASSERT_TRUE(f & fault::kReengaged) << "kind " << kind << " faults " << f;
          ASSERT_FALSE(f & fault::kTorqueZero);
        } else if (sample < fault_from) {
          last_good_torque = out.tau[bad];
        }
        // Other motors never see the fault.
        for (std::size_t j = 0; j < kJointCount; ++j) {
          if (j != bad) { ASSERT_EQ(out.faults[j] & ~fault::kTorqueSaturated, 0) << j; }
        }
        plants.step(out.tau);
      }
    }
    // After re-engaging, the joint returns to the reference (PSMC's sliding-mode return).
    EXPECT_NEAR(plants.joints[bad].angle(), goal[bad], 5e-3) << "kind " << kind;
  }
}

// Lost counts: the reading jumps by 0.3 rad and stays there. The jump outlasts the hold, so the
// motor is zeroed and latched (kEncoderLost): the offset reading is never accepted, however long
// it lasts (the jump window grows with time, but a latched motor is not re-engaged by it), until
// clear_encoder_fault() after re-homing; then it re-engages after recovery_samples readings.
TEST(RobotServo, PersistentJumpLatchesEncoderLostUntilCleared) {
  const auto p = arms::robot::arms_robot<double>();
  const Angles start = standing_angles();
  arms::robot::RobotServo<double> servo(p, start);
  arms::robot::ReferenceFrame<double> frame;
  frame.sequence = 1;
  frame.previous = frame.current = start;
  ASSERT_TRUE(servo.set_reference(frame));
  arms::robot::ServoOutput<double> out;
  Angles m = start;
  const std::size_t bad = 4;
  int sample = 0;
  for (; sample < 10; ++sample) servo.control(m, out);
  m[bad] += 0.3;  // lost counts from here on
  for (int n = 0; n < 2000; ++n, ++sample) {
    if (sample % 2 == 0) {
      ++frame.sequence;
      (void)servo.set_reference(frame);
    }
    servo.control(m, out);
    const arms::robot::FaultMask f = out.faults[bad];
    if (n < p.encoder.hold_samples) {
      ASSERT_TRUE(f & fault::kEncoderJump) << n;
      ASSERT_TRUE(f & fault::kTorqueHeld) << n;
    } else {
      ASSERT_TRUE(f & fault::kEncoderLost) << n;
      ASSERT_TRUE(f & fault::kTorqueZero) << n;
      ASSERT_EQ(out.tau[bad], 0.0) << n;
    }
  }
  servo.clear_encoder_fault(bad);  // re-homed: the offset reading is now the truth
  for (int n = 0; n < p.encoder.recovery_samples; ++n) {
    servo.control(m, out);
    const bool last = n == p.encoder.recovery_samples - 1;
    EXPECT_EQ(static_cast<bool>(out.faults[bad] & fault::kReengaged), last) << n;
    EXPECT_EQ(static_cast<bool>(out.faults[bad] & fault::kTorqueZero), !last) << n;
    EXPECT_FALSE(out.faults[bad] & fault::kEncoderLost) << n;
  }
}

// A recovery interrupted by one bad reading starts counting again; hold_samples = 0 zeroes at once.
TEST(RobotServo, RecoveryCountRestartsAndZeroHoldZeroesAtOnce) {
  auto p = arms::robot::arms_robot<double>();
  p.encoder.hold_samples = 0;
  const Angles start = standing_angles();
  arms::robot::RobotServo<double> servo(p, start);
  arms::robot::ServoOutput<double> out;
  Angles m = start;
  m[2] = std::numeric_limits<double>::quiet_NaN();
  servo.control(m, out);
  EXPECT_TRUE(out.faults[2] & fault::kTorqueZero);  // no hold with hold_samples = 0
  EXPECT_EQ(out.tau[2], 0.0);
  m[2] = start[2];
  for (int n = 0; n < p.encoder.recovery_samples - 1; ++n) {
    servo.control(m, out);
    EXPECT_TRUE(out.faults[2] & fault::kTorqueZero);
  }
  m[2] = std::numeric_limits<double>::infinity();  // one bad reading: the count restarts
  servo.control(m, out);
  m[2] = start[2];
  int reengaged_after = -1;
  for (int n = 0; n < 3 * p.encoder.recovery_samples && reengaged_after < 0; ++n) {
    servo.control(m, out);
    if (out.faults[2] & fault::kReengaged) reengaged_after = n + 1;
  }
  EXPECT_EQ(reengaged_after, p.encoder.recovery_samples);
}

TEST(RobotServo, ShortGlitchIsRiddenThroughBumplessly) {
  const auto p = arms::robot::arms_robot<double>();
  const Angles start = standing_angles();
  arms::robot::RobotController<double> robot(p, start);
  Plants plants(start);
  arms::robot::ServoOutput<double> out;
  const auto cmd = command_for(start);
  int zeroed = 0;
  for (int k = 0; k < 600; ++k) {
    (void)robot.update(cmd);
    for (int i = 0; i < 2; ++i) {
      Angles m = plants.angles();
      if (k == 300 && i == 0) m[7] = std::numeric_limits<double>::quiet_NaN();  // one bad sample
      robot.control(m, out);
      if (out.faults[7] & fault::kTorqueZero) ++zeroed;
      if (k == 300 && i == 0) { EXPECT_TRUE(out.faults[7] & fault::kTorqueHeld); }
      if (k == 300 && i == 1) { EXPECT_EQ(out.faults[7] & fault::kFaultBits, 0); }  // accepted again at once
      plants.step(out.tau);
    }
  }
  EXPECT_EQ(zeroed, 0);
  EXPECT_NEAR(plants.joints[7].angle(), start[7], 1e-3);
}

TEST(RobotServo, MissedTrajectoryPeriodsHoldTheLastReference) {
  auto p = arms::robot::arms_robot<double>();
  p.stale.lost_samples = 20;
  const Angles start = standing_angles();
  arms::robot::RobotController<double> robot(p, start);
  Angles goal = start;
  goal[0] += 0.2;
  arms::robot::ServoOutput<double> out;
  const arms::robot::ReferenceFrame<double>* frame = nullptr;
  for (int k = 0; k < 50; ++k) {
    frame = &robot.update(command_for(goal));
    robot.control(start, out);
    robot.control(start, out);
  }
  const double r_n = frame->current[0];
  ASSERT_NE(r_n, start[0]);
  for (int i = 0; i < 40; ++i) {  // the trajectory thread stops
    robot.control(start, out);
    EXPECT_EQ(out.reference[0], r_n) << i;  // r_N, never extrapolated
    EXPECT_TRUE(out.faults[0] & fault::kReferenceStale) << i;
    EXPECT_EQ(static_cast<bool>(out.faults[0] & fault::kReferenceLost), i + 2 >= 20) << i;
  }
  (void)robot.update(command_for(goal));  // it comes back: stale cleared
  robot.control(start, out);
  EXPECT_EQ(out.faults[0] & (fault::kReferenceStale | fault::kReferenceLost), 0);
}

TEST(RobotServo, RepeatedFramesAreIgnoredRestartedOnesTaken) {
  const auto p = arms::robot::arms_robot<double>();
  arms::robot::RobotServo<double> servo(p, standing_angles());
  arms::robot::ReferenceFrame<double> f;
  f.sequence = 5;
  f.previous = f.current = standing_angles();
  EXPECT_TRUE(servo.set_reference(f));
  EXPECT_FALSE(servo.set_reference(f));  // the same frame again (no new one published)
  f.sequence = 1;                        // the trajectory side restarted
  EXPECT_TRUE(servo.set_reference(f));
  f.sequence = 2;
  EXPECT_TRUE(servo.set_reference(f));
}

// Late and skipped frames (the two-thread runner's jitter): the servo's reference stays continuous,
// inside the angle limits and within vmax (1 + 1/64) per Tc, recomputed from the output
// references; frames on time give the linear hold exactly (the JointController comparison above).
TEST(RobotServo, LateAndSkippedFramesKeepTheReferenceContinuous) {
  const auto p = arms::robot::arms_robot<double>();
  std::mt19937_64 rng(arms::test::kSeed + 9);
  for (long run = 0; run < arms::test::scaled(4); ++run) {
    const Angles start = random_angles(rng, 0.3);
    arms::robot::RobotTrajectory<double> traj(p, start);
    arms::robot::RobotServo<double> servo(p, start);
    Plants plants(start);
    arms::robot::ServoOutput<double> out;
    Angles last = start;
    auto cmd = command_for(random_angles(rng, 0.3));
    int late = 0, skipped = 0, stretched = 0;
    const auto sample = [&](int k) {
      servo.control(plants.angles(), out);
      plants.step(out.tau);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const auto& l = p.joints[j].limits;
        const double r = out.reference[j];
        ASSERT_GE(r, l.angle_min);
        ASSERT_LE(r, l.angle_max);
        const double vmax = std::fmax(-l.velocity_min, l.velocity_max);
        ASSERT_LE(std::fabs(r - last[j]), vmax * p.controller_period() * (1.0 + 1.0 / 64) + 1e-12)
            << "motor " << j << " k " << k;
        if (servo.span(j) > 2) ++stretched;
        last[j] = r;
      }
    };
    for (int k = 0; k < 3000; ++k) {
      if (k % 300 == 0) cmd = command_for(random_angles(rng, 0.3));  // steps: the references move at vmax
      const auto& frame = traj.step(cmd);
      const unsigned dice = static_cast<unsigned>(rng() % 10);
      const int arrives = dice == 0 ? 2 : (dice == 1 ? 1 : 0);  // 2: never (overwritten by the next)
      skipped += arrives == 2;
      late += arrives == 1;
      for (int i = 0; i < 2; ++i) {
        if (i == arrives) (void)servo.set_reference(frame);
        sample(k);
        if (HasFatalFailure()) return;
      }
    }
    EXPECT_GT(late, 100);
    EXPECT_GT(skipped, 100);
    EXPECT_GT(stretched, 0);  // the velocity limit did stretch ramps
  }
}

// Frames on time: sub-sample i of N is previous + (i/N) (current - previous) (linear hold,
// oracle in long double, the last sub-sample exactly current), or current (zero-order hold).
TEST(RobotServo, FramesOnTimeGiveTheHold) {
  std::mt19937_64 rng(arms::test::kSeed + 11);
  for (const arms::ReferenceHold hold : {arms::ReferenceHold::kLinear, arms::ReferenceHold::kZeroOrder}) {
    for (const int n : {1, 2, 3, 5}) {
      auto p = arms::robot::arms_robot<double>();
      p.hold = hold;
      p.decimation = n;
      p.period = 0.00025 * n;  // Tc stays 0.25 ms
      const Angles start = random_angles(rng, 0.3);
      arms::robot::RobotTrajectory<double> traj(p, start);
      arms::robot::RobotServo<double> servo(p, start);
      ASSERT_TRUE(servo.config().ok());
      Plants plants(start);
      arms::robot::ServoOutput<double> out;
      auto cmd = command_for(random_angles(rng, 0.3));
      for (int k = 0; k < 400; ++k) {
        if (k % 100 == 0) cmd = command_for(random_angles(rng, 0.3));
        const auto& frame = traj.step(cmd);
        ASSERT_TRUE(servo.set_reference(frame));
        for (int i = 1; i <= n; ++i) {
          servo.control(plants.angles(), out);
          plants.step(out.tau);
          for (std::size_t j = 0; j < kJointCount; ++j) {
            const long double a = frame.previous[j], b = frame.current[j];
            const long double r = (hold == arms::ReferenceHold::kZeroOrder || i == n)
                                      ? b
                                      : a + (static_cast<long double>(i) / n) * (b - a);
            if (i == n || hold == arms::ReferenceHold::kZeroOrder) {
              ASSERT_EQ(out.reference[j], frame.current[j]) << "k " << k << " i " << i << " j " << j;
            } else {
              const long double tol = 4.0L * std::numeric_limits<double>::epsilon() *
                                      std::max({1.0L, std::fabs(a), std::fabs(b)});
              ASSERT_LE(std::fabs(static_cast<long double>(out.reference[j]) - r), tol)
                  << "k " << k << " i " << i << " j " << j;
            }
          }
        }
      }
    }
  }
}

TEST(RobotServo, DefaultConstructedIsNotConfigured) {
  arms::robot::RobotServo<double> servo;
  EXPECT_EQ(servo.config().error, arms::robot::RobotConfigError::kNotConfigured);
  arms::robot::ReferenceFrame<double> frame;
  frame.sequence = 1;
  EXPECT_FALSE(servo.set_reference(frame));
  arms::robot::ServoOutput<double> out;
  servo.control(standing_angles(), out);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(out.tau[j], 0.0);
    EXPECT_EQ(out.faults[j], fault::kNotConfigured);
  }
}

}  // namespace
