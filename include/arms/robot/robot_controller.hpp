// SPDX-License-Identifier: MIT
//! @file
//! The ARMS robot controller of the paper's Fig. 3 in one object, for a
//! firmware with one control loop (the two-thread wiring is
//! examples/rt_runner: RobotTrajectory and RobotServo on their own threads
//! with a robot::LatestValue between them).
//!
//! @code
//!   arms::robot::RobotController<double> robot(arms::robot::arms_robot<double>(), read_encoders());
//!   if (!robot.config().ok()) { log(to_string(robot.config().error)); return; }
//!   arms::robot::ServoOutput<double> out;
//!   for (;;) {                                   // every T = 0.5 ms
//!     robot.update(motion_generator.sample(t));  // IK + trajectory modification of 12 motors
//!     for (int i = 0; i < 2; ++i) {              // every Tc = 0.25 ms
//!       robot.control(read_encoders(), out);     // PSMC of 12 motors
//!       write_torques(out.tau);                  // |tau_j| <= F_j; out.faults for the log
//!     }
//!   }
//! @endcode
//! Reactions to faults: robot_trajectory.hpp (targets) and robot_servo.hpp
//! (encoders, missed periods); the bits are robot::fault's.
#pragma once

#include "arms/config.hpp"

#include <array>

#include "arms/robot/reference_frame.hpp"
#include "arms/robot/robot_command.hpp"
#include "arms/robot/robot_parameters.hpp"
#include "arms/robot/robot_servo.hpp"
#include "arms/robot/robot_trajectory.hpp"

namespace arms::robot {

//! RobotTrajectory + RobotServo on one thread. Allocation-free, noexcept, O(1) per call.
template <typename Scalar = double>
class RobotController {
 public:
  using Parameters = RobotParameters<Scalar>;
  using Command = RobotCommand<Scalar>;
  using Angles = std::array<Scalar, kJointCount>;
  using Output = ServoOutput<Scalar>;

  RobotController() = default;
  //! @param parameters validated here (see config())  @param measured encoder angles at start, rad
  RobotController(const Parameters& parameters, const Angles& measured) noexcept
      : trajectory_(parameters, measured), servo_(parameters, measured) {}

  [[nodiscard]] const RobotConfigResult& config() const noexcept { return trajectory_.config(); }

  //! Every T: the motion generator's command -> IK -> 12 references (handed to the servo).
  const ReferenceFrame<Scalar>& update(const Command& command) noexcept {
    const ReferenceFrame<Scalar>& frame = trajectory_.step(command);
    (void)servo_.set_reference(frame);
    return frame;
  }

  //! Every Tc (N times per update): 12 measured angles (rad) -> 12 torques (Nm) in `out`.
  void control(const Angles& measured, Output& out) noexcept { servo_.control(measured, out); }

  [[nodiscard]] const RobotTrajectory<Scalar>& trajectory() const noexcept { return trajectory_; }
  [[nodiscard]] const RobotServo<Scalar>& servo() const noexcept { return servo_; }

 private:
  RobotTrajectory<Scalar> trajectory_{};
  RobotServo<Scalar> servo_{};
};

}  // namespace arms::robot
