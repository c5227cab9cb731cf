// SPDX-License-Identifier: MIT
// 04: the whole joint (arms::JointController): trajectory modification every T = 0.5 ms, the
// linear hold between the rates, PSMC every Tc = T / 2, on a simulated joint tracking a sine.
#include <arms/robot/arms_gains.hpp>
#include <arms/robot/arms_joints.hpp>
#include <arms/control/joint_controller.hpp>
#include <arms/sim/joint_plant.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc > 1) {
    std::puts("usage: 04_joint_controller  (no options): one joint, trajectory + hold + PSMC, a 0.5 Hz sine");
    return std::strcmp(argv[1], "--help") == 0 ? 0 : 2;
  }
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  // Limits, trajectory settings (default: T = 0.5 ms, paper mode), gains, decimation N = 2.
  const arms::JointControllerConfig<double> cfg{spec.limits, {}, arms::robot::arms_default_gains(spec),
                                                /*decimation=*/2};
  arms::JointController<double> joint(cfg, /*measured angle=*/0.0);
  arms::sim::JointPlantParams<double> plant_params;
  plant_params.dt = cfg.controller_period();
  arms::sim::JointPlant<double> plant(plant_params, 0.0);

  const double kPi = 3.14159265358979323846;
  double worst = 0.0;
  for (int k = 0; k < 8000; ++k) {  // 4 s
    const double command = 0.5 * std::sin(2 * kPi * 0.5 * k * 0.0005);
    (void)joint.update_reference(command);                                   // every T
    for (int i = 0; i < cfg.decimation; ++i) plant.step(joint.control(plant.angle()).tau);  // every Tc
    if (k > 2000) worst = std::max(worst, std::fabs(plant.angle() - joint.trajectory().reference()));
  }
  std::printf("tracking error after the first second: max %.3f mrad\n", 1e3 * worst);
  return worst < 0.01 ? 0 : 1;
}
