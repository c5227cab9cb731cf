// SPDX-License-Identifier: MIT
// The README's "Using the components" code, as a program that runs: one ARMS
// joint (theta32) through each component, then through the whole pipeline on
// the mock plant. Build: the `quickstart` target; run: build/examples/quickstart/quickstart
#include <arms/arms.hpp>

#include <cmath>
#include <cstdio>

int main() {
  // The ARMS joint set (Table I, plus assumed acceleration limits).
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);

  // Steps 1 + 2 for one joint, every T = 0.5 ms. The reference lags the command by two samples.
  arms::JointTrajectoryModifier<double> traj(spec.limits, arms::TrajectorySettings<double>{0.0005, 1.0, 1.0},
                                             /*initial angle, rad=*/0.0);
  if (traj.config_error() != arms::ConfigError::kNone) {
    std::puts(arms::to_string(traj.config_error()));
    return 1;
  }
  const double theta_cmd = 5.0;  // far beyond the 1.92 rad limit
  arms::TrajectorySample<double> s{};
  for (int k = 0; k < 4000; ++k) s = traj.step(theta_cmd);
  std::printf("trajectory: theta_ref %.6f rad (limit %.6f), braking %d, status \"%s\"\n", s.theta_ref,
              spec.limits.angle_max, s.braking, arms::to_string(s.status));

  // The QP alone (any horizon N; the spec's is 3).
  const double t = 0.0005, r1 = 0.0, r2 = 0.0;
  const arms::qp::RateQpProblem<double, 3> p{/*command=*/{1.0, 1.0, 1.0}, r1, r2, /*weight=*/{1, 1, 1},
                                             t * spec.limits.velocity_min, t * spec.limits.velocity_max,
                                             t * t * spec.limits.acceleration_min, t * t * spec.limits.acceleration_max};
  const arms::qp::RateQpSolution<double, 3> x = arms::qp::solve(p);
  std::printf("qp: phi = %.3e %.3e %.3e rad, active rows 0x%03x\n", x.phi[0], x.phi[1], x.phi[2],
              static_cast<unsigned>(x.active_rows));

  // PSMC alone, every Tc = 0.25 ms.
  arms::Psmc<double> psmc(arms::robot::arms_default_gains(spec), /*Tc=*/0.00025, /*measured=*/0.0);
  const arms::PsmcSample<double> out = psmc.step(/*measured=*/0.0, /*reference=*/0.1);
  std::printf("psmc: tau %.3f Nm (|tau| <= %.1f), saturated %d\n", out.tau, spec.limits.torque_max, out.saturated);

  // The whole joint: trajectory at T, linear hold, PSMC at T / decimation, on the mock plant.
  const arms::JointControllerConfig<double> cfg{spec.limits, {}, arms::robot::arms_default_gains(spec),
                                                /*decimation=*/2};
  arms::JointController<double> joint(cfg, /*measured angle=*/0.0);
  arms::sim::JointPlantParams<double> plant_params;
  plant_params.dt = cfg.controller_period();
  arms::sim::JointPlant<double> plant(plant_params, 0.0);
  for (int k = 0; k < 4000; ++k) {                                    // 2 s
    (void)joint.update_reference(0.5 * std::sin(2 * 3.14159265358979 * 0.5 * k * 0.0005));  // every 0.5 ms
    for (int i = 0; i < cfg.decimation; ++i) plant.step(joint.control(plant.angle()).tau);  // every 0.25 ms
  }
  std::printf("joint: theta %.4f rad, theta_ref %.4f rad\n", plant.angle(), joint.trajectory().reference());
  return std::fabs(plant.angle() - joint.trajectory().reference()) < 0.01 ? 0 : 1;
}
