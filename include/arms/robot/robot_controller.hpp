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
//!
//! ## The wheel's moving frame (RobotParameters::wheel_frame = Q > 0)
//! After each update(), if the wheel's reference is at |theta_ref| >= Q, the
//! wheel is re-based by s = +-Q (the sign of the reference) on both halves at
//! once (RobotTrajectory::shift(), RobotServo::shift(); exact by
//! detail/exact_shift.hpp: the references are >= Q/2 in magnitude, and the
//! proxy and the hold's ramp lie within the tracking error of them; if one of
//! them is not exact, e.g. a proxy far off after a collision, the shift waits
//! for a later period). So the re-based reference stays within Q + T vmax of 0
//! and never reaches the resolution limit (no kBeyondResolution, no stall).
//! The trajectory modifier's and PSMC's proofs carry over across a shift
//! (their headers): (I1)-(I3) hold on the re-based reference.
//! The offset is n Q after n net shifts: wheel_shift_count() (an integer, never
//! rounded) and wheel_offset() = n Q in double (exact while |n| < 2^53).
//! Every wheel angle the controller takes or gives is relative to the offset
//! at the time of the call: the command's wheel_angle, the measured wheel
//! angle (io::count_to_angle(channel, count, wheel_offset()) turns the
//! encoder's unwrapped 64-bit count into it, exactly rounded; the counter words
//! and their unwrapping are not touched by a shift), and the frame's and the
//! output's wheel references. The total wheel angle is wheel_offset() + the
//! re-based one (in double); a float-only motion generator instead keeps its
//! wheel command in the frame and subtracts wheel_shift() (the s of the last
//! update, 0 if none) after each update(). Q = 0 (the default): no shift ever.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstdint>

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
  //! With a wheel frame, the wheel is then re-based when its reference passed |Q| (file
  //! comment): the returned frame is the re-based one (offset wheel_offset() after the call).
  const ReferenceFrame<Scalar>& update(const Command& command) noexcept {
    const ReferenceFrame<Scalar>& frame = trajectory_.step(command);
    (void)servo_.set_reference(frame);
    rebase_wheel();
    return frame;
  }

  //! Every Tc (N times per update): 12 measured angles (rad) -> 12 torques (Nm) in `out`.
  void control(const Angles& measured, Output& out) noexcept { servo_.control(measured, out); }

  [[nodiscard]] const RobotTrajectory<Scalar>& trajectory() const noexcept { return trajectory_; }
  [[nodiscard]] const RobotServo<Scalar>& servo() const noexcept { return servo_; }

  //! The wheel frame's offset, rad: the total wheel angle is wheel_offset() + the re-based one.
  //! n Q for n = wheel_shift_count(), exact in double while |n| < 2^53.
  [[nodiscard]] double wheel_offset() const noexcept {
    return static_cast<double>(wheel_shifts_) * static_cast<double>(trajectory_.parameters().wheel_frame);
  }
  //! Net number of shifts of the wheel frame (+1 per +Q, -1 per -Q).
  [[nodiscard]] std::int64_t wheel_shift_count() const noexcept { return wheel_shifts_; }
  //! The shift the last update() applied, rad: +-Q, or 0 (exact in Scalar: Q is a power of two).
  [[nodiscard]] Scalar wheel_shift() const noexcept { return wheel_shift_; }

 private:
  void rebase_wheel() noexcept {
    wheel_shift_ = Scalar(0);
    const Scalar q = trajectory_.parameters().wheel_frame;
    if (!config().ok() || !(q > Scalar(0))) return;
    const Scalar r = trajectory_.frame().current[kWheelIndex];
    if (!(std::fabs(r) >= q)) return;
    const Scalar s = r > Scalar(0) ? q : -q;
    if (!trajectory_.can_shift(kWheelIndex, s) || !servo_.can_shift(kWheelIndex, s)) return;  // retried next period
    (void)trajectory_.shift(kWheelIndex, s);
    (void)servo_.shift(kWheelIndex, s);
    wheel_shifts_ += r > Scalar(0) ? 1 : -1;
    wheel_shift_ = s;
  }

  RobotTrajectory<Scalar> trajectory_{};
  RobotServo<Scalar> servo_{};
  std::int64_t wheel_shifts_ = 0;
  Scalar wheel_shift_ = Scalar(0);
};

}  // namespace arms::robot
