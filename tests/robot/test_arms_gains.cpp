// SPDX-License-Identifier: MIT
// robot/arms_gains.hpp: the ARMS default gains of every motor against the tuning rule written
// out here in long double (B = 3 M w, K = 3 M w^2, L = M w^3, H = 3/w, J = H^2/4, F = Table I's
// torque, M = the assumed inertia, w = 50 rad/s), valid at Tc = 0.25 ms in double and float.
#include "arms/robot/arms_gains.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "arms/robot/arms_joints.hpp"

namespace {

TEST(ArmsGains, EveryMotorFollowsTheTuningRule) {
  EXPECT_EQ(arms::robot::kDefaultBandwidth, 50.0);
  const long double w = 50.0L;
  for (const arms::robot::JointSpec& spec : arms::robot::kArmsJoints) {
    SCOPED_TRACE(std::string(spec.name));
    const auto g = arms::robot::arms_default_gains<double>(spec);
    const long double m = spec.inertia;
    const long double h = 3.0L / w;
    const auto near = [](double x, long double oracle) {
      const double o = static_cast<double>(oracle);
      EXPECT_NEAR(x, o, 1e-13 * (1.0 + std::fabs(o)));
    };
    near(g.M, m);
    near(g.B, 3.0L * m * w);
    near(g.K, 3.0L * m * w * w);
    near(g.L, m * w * w * w);
    near(g.H, h);
    near(g.J, h * h / 4.0L);
    EXPECT_EQ(g.F, spec.limits.torque_max);
    EXPECT_EQ(g.validate(0.00025), arms::PsmcConfigError::kNone);
    EXPECT_EQ(arms::robot::arms_default_gains<float>(spec).validate(0.00025f), arms::PsmcConfigError::kNone);
  }
}

}  // namespace
