// SPDX-License-Identifier: MIT
// 06: the whole robot for one 0.5 ms period (arms::robot::RobotController): the motion
// generator's targets -> IK of the four arms -> trajectory modification of 12 motors, then two
// 0.25 ms servo samples -> 12 bounded torques and the fault bits.
#include <arms/motion.hpp>
#include <arms/robot.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc > 1) {
    std::puts("usage: 06_robot_controller  (no options): one period of the 12-motor controller");
    return std::strcmp(argv[1], "--help") == 0 ? 0 : 2;
  }
  namespace robot = arms::robot;
  // The robot at rest in the motion generator's nominal posture (11 arm joints + the wheel at 0).
  std::array<double, robot::kJointCount> measured{};
  const auto nominal = arms::motion::nominal_joints();
  for (std::size_t j = 0; j + 1 < robot::kJointCount; ++j) measured[j] = nominal[static_cast<Eigen::Index>(j)];

  robot::RobotController<double> controller(robot::arms_robot<double>(), measured);
  if (!controller.config().ok()) {
    std::printf("invalid parameters: %s\n", robot::to_string(controller.config().error));
    return 1;
  }
  // The first sample of the built-in demo scenario (stand up, stand down, walk, drive).
  const arms::motion::Scenario scenario = arms::motion::demo().scenario;
  const arms::motion::Sampler<double> sampler(scenario);
  const robot::RobotCommand<double> command = sampler.sample_const(sampler.start_time()).command;

  (void)controller.update(command);  // every T: IK + 12 trajectory steps
  robot::ServoOutput<double> out;
  for (int i = 0; i < 2; ++i) controller.control(measured, out);  // every Tc: 12 PSMC samples
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    std::printf("%-8s reference %8.4f rad  torque %7.3f Nm  faults 0x%x\n",
                std::string(robot::kArmsJoints[j].name).c_str(), out.reference[j], out.tau[j],
                static_cast<unsigned>(out.faults[j]));
  }
  return out.any == 0 ? 0 : 1;
}
