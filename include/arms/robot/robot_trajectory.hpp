// SPDX-License-Identifier: MIT
//! @file
//! The trajectory-rate half of the ARMS robot controller (Fig. 3, every
//! T = 0.5 ms): the motion generator's alpha_i^cmd -> closed-form IK of each
//! arm -> steps 1 and 2 of every motor -> a ReferenceFrame for the servo.
//!
//! ## Reactions (per arm; the bits are robot::fault's)
//! * IK kOk: the IK's angles are the motors' commands.
//! * kUnreachable / kJointLimit: the IK's nearest answer, which is inside the
//!   joint limits, is commanded (kTargetUnreachable / kTargetJointLimit); the
//!   reference moves there within the rate limits like any command (unless it
//!   is on a far branch: next item).
//! * No branch change far from the present one (RobotParameters::branch_step_max,
//!   d = 0.1 rad by default). Each arm's IK is given its present branch (the
//!   branch of its last command; at the start the branch of the measured angles)
//!   as the preferred one, which it takes while it reaches the target inside the
//!   limits. Where it leaves them the IK takes any feasible branch, however far
//!   (Arm 1's elbow mirrored from theta12 = +1.6 to -1.7 rad: the arm swinging
//!   through under load). An answer on another branch than the present one
//!   whose joints are more than d from the present command is not taken:
//!   the arm's last command (on the present branch, inside the limits, the
//!   nearest answer to the target the arm had) is held, reported as kJointLimit
//!   (kTargetJointLimit), and the present branch kept. Why it holds: the
//!   command changes branch only by an answer within d of it in every joint, so
//!   between two periods no joint command moves by more than d unless the
//!   branch stays the same; branches meet only where the arm is
//!   singular (a straight knee, a vertical pointing), and there a continuous
//!   target passes from one to the other within the bound. A target that comes
//!   back inside the present branch's limits is followed again at once.
//! * A NaN/inf target (or wheel command): the arm's last valid joint commands
//!   are held (kTargetInvalid); the reference comes to rest at them within the
//!   rate limits (holding a command is the braking the trajectory modifier does).
//! * A wheel command beyond the wheel's resolution range
//!   (RobotParameters::continuous_range(): 3.5e9 rad in double, 26 rad in float)
//!   is held the same way (kTargetInvalid | kBeyondResolution): there the rate
//!   limits are below the angle's rounding and the reference would stall or
//!   turn NaN. A float controller on a driving robot re-bases the wheel angle:
//!   RobotParameters::wheel_frame, driven by RobotController through shift().
//! The guarantees (I1)-(I3) of every motor are those of its
//! JointTrajectoryModifier: every command it sees is finite, so every reference
//! sample is inside the angle, velocity and acceleration limits (unless the
//! joint started outside, kOutsideAngleLimits: then it only moves back).
//!
//! ## Cost
//! Four closed-form IKs and 12 trajectory steps: O(1), noexcept, allocation-free.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "arms/detail/exact_shift.hpp"
#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/wheel_arm.hpp"
#include "arms/robot/faults.hpp"
#include "arms/robot/reference_frame.hpp"
#include "arms/robot/robot_command.hpp"
#include "arms/robot/robot_parameters.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"

namespace arms::robot {

//! The trajectory rate of the ARMS controller. Allocation-free, noexcept, O(1) per step.
template <typename Scalar = double>
class RobotTrajectory {
 public:
  using Parameters = RobotParameters<Scalar>;
  using Command = RobotCommand<Scalar>;
  using Frame = ReferenceFrame<Scalar>;
  using Angles = std::array<Scalar, kJointCount>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  //! Unconfigured: steps report kNotConfigured and keep the frame at zero.
  RobotTrajectory() noexcept : config_(not_configured()) {}

  //! @param parameters validated here (see config())
  //! @param measured the encoder angles at start, rad: every reference starts at rest there, and
  //!        the IK's branch choice starts from them. All must be finite (else config() reports
  //!        kStartNotFinite and the motor: a reference cannot start at an unknown angle).
  //! The arms' IK runs with parameters.ik_geometry(): the joint ranges are the motors' limits.
  RobotTrajectory(const Parameters& parameters, const Angles& measured) noexcept
      : p_(parameters), config_(validate(parameters, measured)) {
    if (!config_.ok()) return;
    const kinematics::WholeBodyParameters<Scalar> g = p_.ik_geometry();
    arm1_ = kinematics::WheelArm<Scalar>(g.arm1);
    arm2_ = kinematics::LegArm<Scalar>(g.arm2);
    arm3_ = kinematics::LegArm<Scalar>(g.arm3);
    arm4_ = kinematics::PanTiltArm<Scalar>(g.arm4);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      joints_[j] = JointTrajectoryModifier<Scalar>(p_.joints[j].limits, p_.trajectory_settings(j), measured[j]);
      command_[j] = measured[j];
      range_[j] = p_.continuous_range(j);
      frame_.previous[j] = frame_.current[j] = measured[j];
    }
    // The start's branches: each arm's IK of its own FK from the measured angles is the measured
    // angles' branch (distance 0), where they are inside the limits; else unknown (the first answer's).
    start_branch(0, arm1_.ik(arm1_.fk(current3(0)), current3(0)));
    start_branch(1, arm2_.ik(arm2_.fk(current3(3)), current3(3)));
    start_branch(2, arm3_.ik(arm3_.fk(current3(6)), current3(6)));
    const Vector2 q4(command_[9], command_[10]);
    start_branch(3, arm4_.ik(arm4_.fk(q4), q4));
  }

  [[nodiscard]] const RobotConfigResult& config() const noexcept { return config_; }
  [[nodiscard]] const Parameters& parameters() const noexcept { return p_; }
  //! The latest frame (sequence 0: the start, both references at the start angles).
  [[nodiscard]] const Frame& frame() const noexcept { return frame_; }
  //! The joint commands the last step fed the trajectory modifiers (after IK and fault handling), rad.
  [[nodiscard]] const Angles& joint_command() const noexcept { return command_; }
  //! Each arm's IK status in the last step (Arms 1-4).
  [[nodiscard]] const std::array<kinematics::IkStatus, 4>& arm_status() const noexcept { return arm_status_; }
  //! Each arm's present IK branch (the branch of its last command; kinematics::kClosestBranch while
  //! unknown: a start outside the limits or at a singular pose, until the first answer).
  [[nodiscard]] const std::array<std::uint8_t, 4>& arm_branch() const noexcept { return branch_; }
  //! The last step's trajectory sample of motor `j` (velocity, acceleration, QP diagnostics).
  [[nodiscard]] const TrajectorySample<Scalar>& sample(std::size_t j) const noexcept { return samples_[j]; }

  //! Whether shift(j, offset) would be taken: motor j has no angle limits and its modifier and
  //! the frame's two references shift exactly (JointTrajectoryModifier::can_shift()).
  [[nodiscard]] bool can_shift(std::size_t j, Scalar offset) const noexcept {
    if (!config_.ok() || j >= kJointCount) return false;
    Scalar x = Scalar(0);
    return joints_[j].can_shift(offset) && arms::detail::shifted_exactly(frame_.previous[j], offset, x) &&
           arms::detail::shifted_exactly(frame_.current[j], offset, x);
  }

  //! Re-bases motor j (an unlimited joint: the wheel) by -offset, rad: its trajectory modifier
  //! (JointTrajectoryModifier::shift(), which proves (I1)-(I3) across it), the frame's two
  //! references, the held joint command and the last sample's angles (the commands rounded to
  //! nearest: exact near the reference). Later commands of motor j are taken in the new frame.
  //! RobotController drives it (RobotParameters::wheel_frame). false, nothing changed, unless
  //! can_shift(j, offset).
  [[nodiscard]] bool shift(std::size_t j, Scalar offset) noexcept {
    if (!can_shift(j, offset)) return false;
    (void)joints_[j].shift(offset);
    frame_.previous[j] -= offset;
    frame_.current[j] -= offset;
    command_[j] -= offset;
    samples_[j].phi_ref -= offset;
    samples_[j].theta_ref -= offset;
    return true;
  }

  //! Every T: one trajectory period. Returns the new frame (also frame()).
  const Frame& step(const Command& command) noexcept {
    if (!config_.ok()) {
      for (FaultMask& f : frame_.faults) f = fault::kNotConfigured;
      return frame_;
    }
    std::array<FaultMask, kJointCount> faults{};
    // Arm 1: wheel centre + heading.
    {
      const bool finite = command.arm1.position.allFinite() && std::isfinite(command.arm1.heading);
      apply_arm(0, finite, finite ? arm1_.ik(command.arm1, current3(0), branch_[0]) : kinematics::IkResult<Scalar, 3>{},
                faults);
    }
    apply_arm(1, command.arm2.allFinite(),
              command.arm2.allFinite() ? arm2_.ik(command.arm2, current3(3), branch_[1]) : kinematics::IkResult<Scalar, 3>{},
              faults);
    apply_arm(2, command.arm3.allFinite(),
              command.arm3.allFinite() ? arm3_.ik(command.arm3, current3(6), branch_[2]) : kinematics::IkResult<Scalar, 3>{},
              faults);
    apply_arm(3, command.arm4.allFinite(),
              command.arm4.allFinite() ? arm4_.ik(command.arm4, Vector2(command_[9], command_[10]), branch_[3])
                                       : kinematics::IkResult<Scalar, 2>{},
              faults);
    if (!std::isfinite(command.wheel_angle)) {
      faults[kWheelIndex] |= fault::kTargetInvalid;
    } else if (std::fabs(command.wheel_angle) > range_[kWheelIndex]) {
      faults[kWheelIndex] |= fault::kTargetInvalid | fault::kBeyondResolution;
    } else {
      command_[kWheelIndex] = command.wheel_angle;
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      samples_[j] = joints_[j].step(command_[j]);
      if (samples_[j].status == TrajectoryStatus::kOutsideAngleLimits) faults[j] |= fault::kOutsideAngleLimits;
      if (std::fabs(samples_[j].theta_ref) > range_[j]) faults[j] |= fault::kBeyondResolution;
      frame_.previous[j] = frame_.current[j];
      frame_.current[j] = samples_[j].theta_ref;
    }
    frame_.faults = faults;
    ++frame_.sequence;
    return frame_;
  }

 private:
  [[nodiscard]] Vector3 current3(std::size_t first) const noexcept {
    return {command_[first], command_[first + 1], command_[first + 2]};
  }

  template <int N>
  void apply_arm(std::size_t arm, bool finite, const kinematics::IkResult<Scalar, N>& ik,
                 std::array<FaultMask, kJointCount>& faults) noexcept {
    const ArmSlice slice = kArmSlices[arm];
    FaultMask bits = 0;
    if (!finite) {
      bits = fault::kTargetInvalid;  // hold the last valid commands
      arm_status_[arm] = kinematics::IkStatus::kInvalidTarget;
    } else if (far_branch(arm, ik)) {
      // Another branch, far from the present command: hold the command, keep the branch (file comment).
      bits = fault::kTargetJointLimit;
      arm_status_[arm] = kinematics::IkStatus::kJointLimit;
    } else {
      branch_[arm] = ik.branch;
      arm_status_[arm] = ik.status;
      if (ik.status == kinematics::IkStatus::kUnreachable) bits |= fault::kTargetUnreachable;
      if (ik.status == kinematics::IkStatus::kJointLimit) bits |= fault::kTargetJointLimit;
      if (ik.singular) bits |= fault::kTargetSingular;
      // kInvalidTarget cannot come back for a finite target and finite current angles; if it
      // did, the IK returned the (clamped) current angles, which are held below either way.
      if (ik.status == kinematics::IkStatus::kInvalidTarget) bits |= fault::kTargetInvalid;
      for (std::size_t i = 0; i < slice.count; ++i) command_[slice.first + i] = ik.q[static_cast<Eigen::Index>(i)];
    }
    for (std::size_t i = 0; i < slice.count; ++i) faults[slice.first + i] |= bits;
  }

  //! Whether `ik` is on another branch than arm `arm`'s present one and more than branch_step_max
  //! from its present command in some joint.
  template <int N>
  [[nodiscard]] bool far_branch(std::size_t arm, const kinematics::IkResult<Scalar, N>& ik) const noexcept {
    return branch_[arm] != kinematics::kClosestBranch && ik.branch != branch_[arm] &&
           far_from_command(arm, ik.q, p_.branch_step_max);
  }
  //! Whether some joint of `q` is more than `step` from arm `arm`'s present command (NaN: far).
  template <int N>
  [[nodiscard]] bool far_from_command(std::size_t arm, const Eigen::Matrix<Scalar, N, 1>& q,
                                      Scalar step) const noexcept {
    const ArmSlice slice = kArmSlices[arm];
    const Scalar d = step > Scalar(0) ? step : Scalar(0);  // NaN and < 0: 0
    for (std::size_t i = 0; i < slice.count; ++i) {
      if (!(std::fabs(q[static_cast<Eigen::Index>(i)] - command_[slice.first + i]) <= d)) return true;
    }
    return false;
  }
  template <int N>
  void start_branch(std::size_t arm, const kinematics::IkResult<Scalar, N>& ik) noexcept {
    // The IK of the measured angles' own FK returns them (to rounding) on their branch. 1e-6 rad is
    // far above that rounding in double; a float round trip that misses by more leaves the branch
    // unknown (then the first answer's, as at a singular start).
    const bool known = ik.status == kinematics::IkStatus::kOk && !far_from_command(arm, ik.q, Scalar(1e-6));
    branch_[arm] = known ? ik.branch : kinematics::kClosestBranch;
  }

  Parameters p_{};
  RobotConfigResult config_{};  // declared after p_: initialised from it
  kinematics::WheelArm<Scalar> arm1_{kinematics::WheelArmParameters<Scalar>{}};
  kinematics::LegArm<Scalar> arm2_{kinematics::LegArmParameters<Scalar>{}};
  kinematics::LegArm<Scalar> arm3_{kinematics::LegArmParameters<Scalar>{}};
  kinematics::PanTiltArm<Scalar> arm4_{kinematics::PanTiltArmParameters<Scalar>{}};
  std::array<JointTrajectoryModifier<Scalar>, kJointCount> joints_{};
  std::array<TrajectorySample<Scalar>, kJointCount> samples_{};
  Angles command_{};
  Angles range_{};  // continuous_range() per motor, rad
  std::array<kinematics::IkStatus, 4> arm_status_{};
  std::array<std::uint8_t, 4> branch_{{kinematics::kClosestBranch, kinematics::kClosestBranch,
                                        kinematics::kClosestBranch, kinematics::kClosestBranch}};
  Frame frame_{};
};

}  // namespace arms::robot
