// SPDX-License-Identifier: MIT
// 01: the trajectory modification of one joint (steps 1 + 2, paper eq. (1)-(3)).
//
// A command far beyond theta32's angle limit, sent every T = 0.5 ms: the reference goes to the
// limit without ever exceeding the angle, velocity or acceleration limits, and stays there.
#include <arms/robot/arms_joints.hpp>
#include <arms/trajectory/joint_trajectory_modifier.hpp>

#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc > 1) {  // --help, or anything else: say what this is
    std::puts("usage: 01_joint_trajectory  (no options): one joint's trajectory modification, a far command");
    return std::strcmp(argv[1], "--help") == 0 ? 0 : 2;
  }
  // Table I's theta32 (angles in rad) with the library's assumed acceleration limit.
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);

  // T = 0.5 ms, QP weights w1 = w2 = 1; the joint starts at rest at 0 rad.
  arms::JointTrajectoryModifier<double> joint(spec.limits, arms::TrajectorySettings<double>{0.0005, 1.0, 1.0}, 0.0);
  if (joint.config_error() != arms::ConfigError::kNone) {  // invalid limits or settings: a reason, never a NaN
    std::printf("invalid configuration: %s\n", arms::to_string(joint.config_error()));
    return 1;
  }

  const double command = 5.0;  // rad, far beyond angle_max = 1.92 rad
  arms::TrajectorySample<double> s{};
  for (int k = 0; k < 4000; ++k) {  // 2 s
    s = joint.step(command);        // theta_ref lags a feasible command by exactly two samples
    if (k % 500 == 0) {
      std::printf("t %.2f s  theta_ref %8.5f rad  velocity %7.3f rad/s  acceleration %8.2f rad/s^2\n", k * 0.0005,
                  s.theta_ref, s.velocity, s.acceleration);
    }
  }
  std::printf("at rest at %.6f rad (angle_max %.6f), status \"%s\"\n", s.theta_ref, spec.limits.angle_max,
              arms::to_string(s.status));
  return s.theta_ref <= spec.limits.angle_max ? 0 : 1;
}
