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
#include <limits>
#include <random>
#include <vector>

#include "arms/control/joint_controller.hpp"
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
TEST(RobotController, EqualsTwelveJointControllersOnExactTargets) {
  std::mt19937_64 rng(arms::test::kSeed);
  const auto p = arms::robot::arms_robot<double>();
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
