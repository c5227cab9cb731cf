// SPDX-License-Identifier: MIT
// Fuzz target: the whole robot controller (robot/robot_controller.hpp) with the ARMS parameters
// in either trajectory mode, with or without the wheel's moving frame, any start angles near the limits, and any sequence of commands
// (targets near the standing pose, far, raw bit patterns, NaN/inf) and encoder readings (near
// the references, raw, NaN/inf, jumps). The promise checked: every torque is finite and within
// min(F, torque_max) of its motor; every reference is finite and inside the joint's angle
// limits (to rounding) unless the joint started outside them.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "arms/robot.hpp"
#include "fuzz_input.hpp"

namespace {

using arms::fuzz::Input;

template <typename Scalar>
void run(Input& in) {
  using Controller = arms::robot::RobotController<Scalar>;
  arms::robot::RobotParameters<Scalar> params = arms::robot::arms_robot<Scalar>();
  const std::uint8_t how = in.byte();
  if (how & 1) {
    for (auto& j : params.joints) j.mode = arms::TrajectoryMode::kPaper;
  }
  if (how & 2) params.wheel_frame = Scalar(4);  // the wheel's moving frame: shifts by +-4 rad
  typename Controller::Angles measured{};
  for (std::size_t j = 0; j < measured.size(); ++j) {
    const auto& l = params.joints[j].limits;
    const double lo = std::isfinite(l.angle_min) ? static_cast<double>(l.angle_min) : -3.0;
    const double hi = std::isfinite(l.angle_max) ? static_cast<double>(l.angle_max) : 3.0;
    measured[j] = static_cast<Scalar>(in.uniform(lo, hi));
  }
  Controller robot(params, measured);
  if (!robot.config().ok()) return;  // the ARMS parameters validate; nothing to check otherwise
  typename Controller::Command command;
  typename Controller::Output out;
  const int decimation = params.decimation;
  int updates = 0;  // at most 4000 trajectory periods per input (2 s of robot time)
  for (int k = 0; k < 3000 && !in.empty() && updates < 4000; ++k) {
    const std::uint8_t tag = in.byte();
    if (tag & 1) {
      command.arm1.position = {in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3))};
      command.arm1.heading = in.any<Scalar>(Scalar(3));
    }
    if (tag & 2) command.arm2 = {in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3))};
    if (tag & 4) command.arm3 = {in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3))};
    if (tag & 8) command.arm4 = {in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3))};
    if (tag & 16) command.wheel_angle = in.any<Scalar>(Scalar(10));
    const int run = (tag & 32) ? 1 + in.byte() : 1;
    for (int i = 0; i < run && updates < 4000; ++i, ++updates) {
      const arms::robot::ReferenceFrame<Scalar>& frame = robot.update(command);
      for (std::size_t j = 0; j < measured.size(); ++j) {
        const auto& l = params.joints[j].limits;
        const Scalar r = frame.current[j];
        ARMS_FUZZ_CHECK(std::isfinite(r));
        const double tol = 16 * static_cast<double>(std::numeric_limits<Scalar>::epsilon()) *
                           std::max({1.0, std::fabs(static_cast<double>(r)), arms::fuzz::finite_abs(l.angle_min),
                                     arms::fuzz::finite_abs(l.angle_max)});
        ARMS_FUZZ_CHECK(static_cast<double>(r) >= static_cast<double>(l.angle_min) - tol);
        ARMS_FUZZ_CHECK(static_cast<double>(r) <= static_cast<double>(l.angle_max) + tol);
      }
      for (int c = 0; c < decimation; ++c) {
        const std::uint8_t enc = in.byte();
        for (std::size_t j = 0; j < measured.size(); ++j) {
          if (enc & 1) {
            measured[j] = in.any<Scalar>(Scalar(2));
          } else {  // the joint follows its reference, with a little noise
            measured[j] = frame.current[j] + static_cast<Scalar>((enc & 2) ? in.uniform(-0.01, 0.01) : 0.0);
          }
        }
        robot.control(measured, out);
        for (std::size_t j = 0; j < measured.size(); ++j) {
          const Scalar bound = std::min(params.joints[j].gains.F, params.joints[j].limits.torque_max);
          ARMS_FUZZ_CHECK(std::isfinite(out.tau[j]));
          ARMS_FUZZ_CHECK(std::fabs(out.tau[j]) <= bound);
        }
      }
    }
  }
}

}  // namespace

ARMS_FUZZ_FLOAT_OR_DOUBLE(run)
