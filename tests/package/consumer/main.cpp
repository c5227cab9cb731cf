// A minimal consumer of the installed arms_control package.
#include <arms/arms.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const arms::robot::JointSpec* spec = arms::robot::arms_joint("theta32");
  arms::JointTrajectoryModifier<double> joint(spec->limits, {}, 0.0);
  if (joint.config_error() != arms::ConfigError::kNone) return 1;
  double last = 0.0;
  for (int k = 0; k < 4000; ++k) last = joint.step(10.0).theta_ref;  // far beyond the limit
  const bool inside = last <= spec->limits.angle_max && std::isfinite(last);
  std::printf("theta_ref %s: %.6f rad (limit %.6f)\n", inside ? "ok" : "VIOLATED", last, spec->limits.angle_max);
  return inside ? 0 : 1;
}
