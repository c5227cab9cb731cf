// SPDX-License-Identifier: MIT
// The per-joint pipeline: the hold between the two rates, equivalence with a
// hand-built composition of its parts, closed loop on the mock plant, bad configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "arms/control/joint_controller.hpp"
#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/sim/joint_plant.hpp"
#include "support/test_config.hpp"

namespace {

using arms::JointController;
using arms::JointControllerConfig;
using arms::ReferenceHold;

JointControllerConfig<double> theta32_config(int decimation, ReferenceHold hold) {
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  JointControllerConfig<double> c;
  c.limits = spec.limits;
  c.gains = arms::robot::arms_default_gains(spec);
  c.decimation = decimation;
  c.hold = hold;
  return c;
}

// The controller equals trajectory modifier + hold + PSMC composed by hand,
// bit for bit, for both holds and several decimations.
TEST(JointController, EqualsItsPartsComposedByHand) {
  std::mt19937_64 rng(arms::test::kSeed + 70);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const ReferenceHold hold : {ReferenceHold::kLinear, ReferenceHold::kZeroOrder}) {
    for (const int n : {1, 2, 3, 4}) {
      const JointControllerConfig<double> c = theta32_config(n, hold);
      JointController<double> joint(c, 0.1);
      ASSERT_EQ(joint.config_error(), arms::JointConfigError::kNone);
      arms::JointTrajectoryModifier<double> traj(c.limits, c.trajectory, 0.1);
      arms::Psmc<double> psmc(c.gains, c.trajectory.period / n, 0.1);
      (void)psmc.reset(0.1, 0.1);
      double prev = 0.1;
      double theta = 0.1;
      for (int k = 0; k < 3000; ++k) {
        const double cmd = 1.5 * std::sin(0.004 * k) + 0.3 * u(rng);
        const double ref = traj.step(cmd).theta_ref;
        ASSERT_EQ(joint.update_reference(cmd).theta_ref, ref);
        for (int i = 1; i <= n; ++i) {
          const double r = (hold == ReferenceHold::kZeroOrder || i == n) ? ref : prev + (double(i) / n) * (ref - prev);
          theta += 0.01 * u(rng) * 0.01;
          ASSERT_EQ(joint.control(theta).tau, psmc.step(theta, r).tau) << "k=" << k << " i=" << i;
        }
        prev = ref;
      }
    }
  }
}

// Extra control() calls in one period (a missed trajectory update) hold r_N.
TEST(JointController, MissedUpdateHoldsTheLastReference) {
  JointController<double> joint(theta32_config(2, ReferenceHold::kLinear), 0.0);
  for (int k = 0; k < 100; ++k) {
    (void)joint.update_reference(0.5);
    (void)joint.control(0.0);
    (void)joint.control(0.0);
  }
  const double r = joint.trajectory().reference();
  EXPECT_EQ(joint.held_reference(), r);
  for (int i = 0; i < 5; ++i) {
    (void)joint.control(0.0);
    EXPECT_EQ(joint.held_reference(), r);
  }
}

// Closed loop on the mock plant: the joint follows, the torque stays within F.
TEST(JointController, TracksASineOnTheMockPlant) {
  for (const ReferenceHold hold : {ReferenceHold::kLinear, ReferenceHold::kZeroOrder}) {
    const JointControllerConfig<double> c = theta32_config(2, hold);
    JointController<double> joint(c, 0.0);
    arms::sim::JointPlantParams<double> pp;
    pp.inertia = 0.03;  // not the controller's M = 0.025: a model mismatch on purpose
    pp.dt = c.controller_period();
    arms::sim::JointPlant<double> plant(pp, 0.0);
    double worst = 0;
    double tau_max = 0;
    for (int k = 0; k < 20000; ++k) {  // 10 s
      const double t = k * c.trajectory.period;
      (void)joint.update_reference(0.8 * std::sin(2 * M_PI * 0.5 * t));
      for (int i = 0; i < c.decimation; ++i) {
        const auto s = joint.control(plant.angle());
        tau_max = std::max(tau_max, std::abs(s.tau));
        plant.step(s.tau);
      }
      if (t > 2) worst = std::max(worst, std::abs(plant.angle() - joint.trajectory().reference()));
    }
    EXPECT_LE(tau_max, c.gains.F);
    if (hold == ReferenceHold::kLinear) {
      EXPECT_LT(worst, 0.005);  // 0.8 rad at 0.5 Hz with 0.3 Nm Coulomb friction: within 5 mrad (2.7 measured)
    } else {
      // The zero-order hold's staircase (a step of up to T vmax every T) makes
      // PSMC's feed-forward and derivative terms chatter at +-F; with these gains
      // the joint does not follow. This is why kLinear is the default.
      EXPECT_GT(worst, 0.01);
    }
  }
}

TEST(JointController, RejectsBadConfiguration) {
  JointControllerConfig<double> c = theta32_config(0, ReferenceHold::kLinear);
  EXPECT_EQ(JointController<double>(c, 0.0).config_error(), arms::JointConfigError::kDecimationInvalid);
  c = theta32_config(2, ReferenceHold::kLinear);
  c.limits.acceleration_max = 0;
  JointController<double> bad_traj(c, 0.0);
  EXPECT_EQ(bad_traj.config_error(), arms::JointConfigError::kTrajectoryInvalid);
  EXPECT_EQ(bad_traj.trajectory_error(), arms::ConfigError::kAccelerationMaxNotPositive);
  EXPECT_EQ(bad_traj.controller_error(), arms::PsmcConfigError::kNone);  // not reached: no misleading error
  c = theta32_config(2, ReferenceHold::kLinear);
  c.gains.F = -1;
  JointController<double> bad_gains(c, 0.0);
  EXPECT_EQ(bad_gains.config_error(), arms::JointConfigError::kControllerInvalid);
  EXPECT_EQ(bad_gains.controller_error(), arms::PsmcConfigError::kTorqueLimitNotPositive);
  EXPECT_EQ(bad_gains.control(0.0).tau, 0.0);
  EXPECT_STRNE(arms::to_string(arms::JointConfigError::kDecimationInvalid), "");
}

// The joint's torque limit holds even when the gains carry none (F = +inf).
TEST(JointController, AppliesTheJointTorqueLimit) {
  JointControllerConfig<double> c = theta32_config(2, ReferenceHold::kLinear);
  c.gains.F = std::numeric_limits<double>::infinity();
  JointController<double> joint(c, 0.0);
  ASSERT_EQ(joint.config_error(), arms::JointConfigError::kNone);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    (void)joint.update_reference(1.5);
    for (int i = 0; i < 2; ++i) worst = std::max(worst, std::abs(joint.control(0.0).tau));  // a blocked joint
  }
  EXPECT_EQ(worst, c.limits.torque_max);
  c.gains.F = std::nan("");
  EXPECT_EQ(JointController<double>(c, 0.0).controller_error(), arms::PsmcConfigError::kNotANumber);
}

// A joint that starts beyond its angle limit is brought back by the trajectory
// modifier within the velocity and acceleration limits, not by a jump.
TEST(JointController, StartOutsideTheLimitsReturnsWithinTheRateLimits) {
  const JointControllerConfig<double> c = theta32_config(2, ReferenceHold::kLinear);
  const double start = c.limits.angle_max + 0.5;
  JointController<double> joint(c, start);
  ASSERT_EQ(joint.config_error(), arms::JointConfigError::kNone);
  EXPECT_EQ(joint.trajectory().reference(), start);
  double r1 = start;
  double r2 = start;
  bool reported = false;
  for (int k = 0; k < 4000; ++k) {
    const auto s = joint.update_reference(0.0);
    reported = reported || s.status == arms::TrajectoryStatus::kOutsideAngleLimits;
    const double t = c.trajectory.period;
    ASSERT_GE(s.theta_ref - r1, t * c.limits.velocity_min - 1e-12);
    ASSERT_GE((s.theta_ref - r1) - (r1 - r2), t * t * c.limits.acceleration_min - 1e-12);
    r2 = r1;
    r1 = s.theta_ref;
  }
  EXPECT_TRUE(reported);
  EXPECT_LT(joint.trajectory().reference(), c.limits.angle_max);
}

// The wheel: no angle filter, no angle limits, the torque still bounded.
TEST(JointController, WheelRunsWithoutAngleLimits) {
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kWheel);
  JointControllerConfig<double> c;
  c.limits = spec.limits;
  c.gains = arms::robot::arms_default_gains(spec);
  JointController<double> wheel(c, 0.0);
  ASSERT_EQ(wheel.config_error(), arms::JointConfigError::kNone);
  arms::sim::JointPlantParams<double> pp;
  pp.inertia = 0.05;
  arms::sim::JointPlant<double> plant(pp, 0.0);
  for (int k = 0; k < 8000; ++k) {
    const auto s = wheel.update_reference(20.0 * k * 0.0005);  // 20 rad/s drive
    EXPECT_FALSE(s.braking);
    for (int i = 0; i < 2; ++i) {
      const auto out = wheel.control(plant.angle());
      ASSERT_LE(std::abs(out.tau), c.gains.F);
      plant.step(out.tau);
    }
  }
  EXPECT_NEAR(plant.velocity(), 20.0, 0.5);
}

}  // namespace
