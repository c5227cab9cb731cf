// SPDX-License-Identifier: MIT
// 03: PSMC alone (paper eq. (4)): a 0.5 rad reference step on a simulated joint (arms::sim::JointPlant,
// not the controller's model), every Tc = 0.25 ms. The torque saturates at F and the joint returns
// along the sliding surface without overshoot.
#include <arms/control/psmc.hpp>
#include <arms/robot/arms_gains.hpp>
#include <arms/robot/arms_joints.hpp>
#include <arms/sim/joint_plant.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc > 1) {
    std::puts("usage: 03_psmc  (no options): PSMC on a simulated joint, a 0.5 rad step");
    return std::strcmp(argv[1], "--help") == 0 ? 0 : 2;
  }
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  const double Tc = 0.00025;  // s
  // The default gains: w = 50 rad/s, H = 3/w, J = H^2/4, F = Table I's torque.
  arms::Psmc<double> psmc(arms::robot::arms_default_gains(spec), Tc, /*measured=*/0.0);
  arms::sim::JointPlantParams<double> plant_params;  // inertia 0.03 kg m^2, friction; no gravity by default
  plant_params.dt = Tc;
  arms::sim::JointPlant<double> plant(plant_params, 0.0);

  double peak = 0.0, max_tau = 0.0;
  for (int k = 0; k < 4000; ++k) {  // 1 s
    const arms::PsmcSample<double> out = psmc.step(plant.angle(), /*reference=*/0.5);
    plant.step(out.tau);  // |out.tau| <= F, always finite
    peak = std::max(peak, plant.angle());
    max_tau = std::max(max_tau, std::fabs(out.tau));
  }
  std::printf("theta %.5f rad after 1 s, peak %.5f rad, max |tau| %.3f Nm (F = %.3f Nm)\n", plant.angle(), peak,
              max_tau, spec.limits.torque_max);
  return std::fabs(plant.angle() - 0.5) < 1e-3 && max_tau <= spec.limits.torque_max ? 0 : 1;
}
