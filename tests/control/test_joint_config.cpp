// SPDX-License-Identifier: MIT
// control/joint_config.hpp and limit_torque() (control/psmc.hpp): validate() reports each part
// in its order, the applied torque limit is min(F, torque_max) (NaN kept), and a
// default-constructed JointController reports "not configured".
#include "arms/control/joint_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "arms/control/joint_controller.hpp"
#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_joints.hpp"
#include "support/test_config.hpp"

namespace {

using arms::JointConfigError;
using arms::JointControllerConfig;

JointControllerConfig<double> theta32() {
  const auto& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  JointControllerConfig<double> c;
  c.limits = spec.limits;
  c.gains = arms::robot::arms_default_gains(spec);
  return c;
}

TEST(JointControllerConfig, ValidateNamesEachPartInOrder) {
  EXPECT_EQ(theta32().validate(), JointConfigError::kNone);
  auto c = theta32();
  c.decimation = 0;
  c.limits.velocity_max = -1;  // also bad: the decimation is checked first
  EXPECT_EQ(c.validate(), JointConfigError::kDecimationInvalid);
  c = theta32();
  c.limits.velocity_max = -1;
  c.gains.M = -1;  // also bad: the trajectory part is checked first
  EXPECT_EQ(c.validate(), JointConfigError::kTrajectoryInvalid);
  c = theta32();
  c.gains.M = -1;
  EXPECT_EQ(c.validate(), JointConfigError::kControllerInvalid);
  c = theta32();
  c.gains.F = std::numeric_limits<double>::infinity();  // the joint's torque limit applies
  EXPECT_EQ(c.validate(), JointConfigError::kNone);
  c.limits.torque_max = std::numeric_limits<double>::infinity();  // neither limits: still a valid PSMC
  EXPECT_EQ(c.validate(), JointConfigError::kNone);
  // The same verdicts as the controller built from the configuration.
  for (int d = -1; d <= 3; ++d) {
    c = theta32();
    c.decimation = d;
    EXPECT_EQ(arms::JointController<double>(c, 0.0).config_error(), c.validate()) << d;
  }
}

// limit_torque: F' = min(F, torque_max) for finite, infinite and NaN values (oracle: std::fmin,
// with NaN in either kept as NaN so that validate() rejects it).
TEST(JointControllerConfig, AppliedTorqueLimitIsTheSmaller) {
  std::mt19937_64 rng(arms::test::kSeed + 95);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int n = 0; n < 1000; ++n) {
    const double f = n % 5 == 0 ? inf : u(rng);
    const double t = n % 7 == 0 ? inf : u(rng);
    auto c = theta32();
    c.gains.F = f;
    c.limits.torque_max = t;
    EXPECT_EQ(c.applied_gains().F, std::fmin(f, t)) << f << " " << t;
    EXPECT_EQ(arms::limit_torque(c.gains, t).F, std::fmin(f, t));
    EXPECT_EQ(c.applied_gains().M, c.gains.M);
  }
  auto g = theta32().gains;
  g.F = nan;
  EXPECT_TRUE(std::isnan(arms::limit_torque(g, 5.0).F));
  g.F = 5.0;
  EXPECT_EQ(arms::limit_torque(g, nan).F, 5.0);  // F kept; the limits' own check rejects the NaN
  auto c = theta32();
  c.limits.torque_max = nan;  // rejected (by the limits' own check first)
  EXPECT_NE(c.validate(), JointConfigError::kNone);
}

TEST(JointControllerConfig, DefaultConstructedControllerIsNotConfigured) {
  arms::JointController<double> joint;
  EXPECT_EQ(joint.config_error(), JointConfigError::kNotConfigured);
  EXPECT_EQ(joint.control(0.1).tau, 0.0);
  std::set<std::string> seen;
  for (const JointConfigError e : {JointConfigError::kNone, JointConfigError::kTrajectoryInvalid,
                                   JointConfigError::kControllerInvalid, JointConfigError::kDecimationInvalid,
                                   JointConfigError::kNotConfigured}) {
    EXPECT_TRUE(seen.insert(arms::to_string(e)).second) << arms::to_string(e);
  }
}

}  // namespace
