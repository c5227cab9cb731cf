// SPDX-License-Identifier: MIT
//! @file
//! The ARMS robot as data: the 12 motors (Table I limits, trajectory mode
//! and weights, PSMC gains), the two rates and the hold (once, for the
//! robot), the geometry of the four arms and the fault-handling thresholds,
//! in one aggregate a user overrides field by field.
//!
//! Motor order is robot::Joint's (Table I): theta11 theta12 theta13 | theta21
//! theta22 theta23 | theta31 theta32 theta33 | theta41 theta42 | theta_w. The
//! arms' kinematic joints map one to one: Arm 1's q = (theta11, theta12,
//! theta13), Arm 2's (theta21..23), Arm 3's (theta31..33), Arm 4's (theta41,
//! theta42); the wheel has no kinematics (its angle command is passed through).
//!
//! ## One owner per fact
//! * T, the decimation N and the hold are the robot's (period, decimation,
//!   hold): every motor runs at the same two rates.
//! * A motor's angle limits are the IK's joint range too: ik_geometry() is
//!   `kinematics` with every arm joint's range cut to the motor's limits. An
//!   arm's own range in `kinematics` narrows the IK further on purpose;
//!   arms_robot() leaves it at the full circle [-pi, pi] ("the motor's").
//!   Narrowing a motor's limit is then one edit. A bound set inside (-pi, pi)
//!   but outside the motor's limits is refused (kKinematicsLimitsWider): the
//!   IK would answer angles the trajectory stops short of.
//!
//! Includes no solver: the servo (robot_servo.hpp) holds these parameters
//! without the kinematics or the trajectory modification.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "arms/control/joint_config.hpp"
#include "arms/control/psmc.hpp"
#include "arms/control/reference_hold.hpp"
#include "arms/detail/exact_compare.hpp"
#include "arms/kinematics/arm_geometry.hpp"
#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_limits.hpp"

namespace arms::robot {

//! Which motors belong to which arm: the first motor index and the count.
struct ArmSlice {
  std::size_t first;  ///< index of the arm's first motor (robot::Joint order)
  std::size_t count;  ///< joints of the arm
};
inline constexpr std::array<ArmSlice, 4> kArmSlices = {{{0, 3}, {3, 3}, {6, 3}, {9, 2}}};
inline constexpr std::size_t kWheelIndex = static_cast<std::size_t>(Joint::kWheel);

//! When an encoder reading is rejected, and how the controller reacts (RobotServo).
template <typename Scalar = double>
struct EncoderCheck {
  //! A reading more than this outside [angle_min, angle_max] is out of range, rad (>= 0).
  //! The trajectory keeps the reference inside the limits, so a real joint only passes
  //! them by its tracking error; 0.1 rad (5.7 deg) is several times PSMC's worst transient.
  Scalar range_margin = Scalar(0.1);
  //! A reading farther than n x `jump_factor` x the joint's largest |velocity limit| x Tc
  //! from the last accepted one, n samples ago, is a jump (a glitch or lost counts),
  //! dimensionless (> 1). ARMS: 4 x 14.97 rad/s x 0.25 ms = 15 mrad per sample. A jump that
  //! persists until the torque is zeroed is taken as lost counts: fault::kEncoderLost, latched.
  Scalar jump_factor = Scalar(4);
  //! Consecutive rejected readings ridden through with the last torque (PSMC frozen), samples (>= 0).
  //! 4 samples = 1 ms at Tc = 0.25 ms: one glitch does not drop a standing robot. At most 10^6.
  int hold_samples = 4;
  //! Consecutive accepted readings that re-engage a motor whose torque was zeroed, samples (1..10^6).
  int recovery_samples = 8;
};

//! After how long without a new reference the servo reports what (a missed trajectory period).
struct StaleCheck {
  //! Control samples after the last reference frame beyond which it is reported lost (kReferenceLost),
  //! samples (> decimation). 400 = 100 ms at Tc = 0.25 ms. The servo keeps holding the last
  //! reference either way (the joints hold their position): dropping the torque of a standing
  //! robot is the watchdog's call, not the servo's.
  int lost_samples = 400;
};

//! One motor of the robot: what differs between motors (the rates and the hold are the robot's).
template <typename Scalar = double>
struct MotorConfig {
  JointLimits<Scalar> limits{};                  ///< rad, rad/s, rad/s^2, Nm (also the IK's joint range)
  TrajectoryMode mode = TrajectoryMode::kPaper;  ///< the trajectory modification (TrajectorySettings::mode)
  Scalar w1 = Scalar(1);                         ///< QP weight of (e1 - e0)^2, > 0 (TrajectorySettings::w1)
  Scalar w2 = Scalar(1);                         ///< QP weight of (e2 - e1)^2, > 0 (TrajectorySettings::w2)
  PsmcGains<Scalar> gains{};  ///< eq. (4); the torque is limited to min(gains.F, limits.torque_max), Nm
};

//! Everything the ARMS robot controller needs. arms_robot() gives the ARMS defaults.
template <typename Scalar = double>
struct RobotParameters {
  std::array<MotorConfig<Scalar>, kJointCount> joints{};  ///< per motor, robot::Joint order
  Scalar period = Scalar(0.0005);               ///< T, the trajectory period, s (ARMS: 0.5 ms)
  int decimation = 2;                           ///< N = T / Tc, controller samples per trajectory period (ARMS: 2)
  ReferenceHold hold = ReferenceHold::kLinear;  ///< how the servo holds the T-rate reference (reference_hold.hpp)
  //! The four arms' geometry (torso frame). Their joint ranges only narrow the motors' limits
  //! (see the file comment and ik_geometry()).
  kinematics::WholeBodyParameters<Scalar> kinematics{};
  EncoderCheck<Scalar> encoder{};
  StaleCheck stale{};
  //! The wheel's moving frame Q, rad: 0 (the default) keeps every angle absolute. A power of
  //! two Q > 0 makes RobotController re-base the wheel (theta_w) by +-Q whenever its reference
  //! passes |Q|, so that a float controller can drive forever (continuous_range() caps an
  //! absolute wheel angle at 26 rad in float); the wheel's angles in the command, the
  //! measurements and the outputs are then relative to RobotController::wheel_offset(). Valid:
  //! the wheel without angle limits, 2 T vmax <= Q <= continuous_range() / 4. ARMS in float: 4.
  Scalar wheel_frame = Scalar(0);
  //! The largest change of any one joint command (rad) by which an arm's command goes to another IK
  //! branch in one trajectory period; an answer on another branch farther than that is not taken,
  //! the arm's last command is held (kTargetJointLimit; robot_trajectory.hpp, "No branch change far
  //! from the present one"). 0.1 rad by default: branches meet only where the arm is singular, and
  //! a continuous target passes there within it. +inf: the IK's own choice, any branch at any
  //! distance (a far branch change is then a step command under load). NaN or < 0 act as 0.
  Scalar branch_step_max = Scalar(0.1);

  [[nodiscard]] Scalar trajectory_period() const noexcept { return period; }  ///< T, s
  //! Tc = T / N, s.
  [[nodiscard]] Scalar controller_period() const noexcept {
    return period / static_cast<Scalar>(decimation > 0 ? decimation : 1);
  }

  //! Motor j's trajectory settings: the robot's T with the motor's mode and weights.
  [[nodiscard]] TrajectorySettings<Scalar> trajectory_settings(std::size_t j) const noexcept {
    TrajectorySettings<Scalar> t;
    t.period = period;
    t.w1 = joints[j].w1;
    t.w2 = joints[j].w2;
    t.mode = joints[j].mode;
    return t;
  }

  //! Motor j as a single joint (control/joint_controller.hpp): the same limits, settings,
  //! gains, decimation and hold. validate() checks every motor through it.
  [[nodiscard]] JointControllerConfig<Scalar> joint_config(std::size_t j) const noexcept {
    JointControllerConfig<Scalar> c;
    c.limits = joints[j].limits;
    c.trajectory = trajectory_settings(j);
    c.gains = joints[j].gains;
    c.decimation = decimation;
    c.hold = hold;
    return c;
  }

  //! The geometry the IK runs with: `kinematics` with every arm joint's range cut to
  //! [max(range_min, angle_min), min(range_max, angle_max)] of its motor.
  [[nodiscard]] kinematics::WholeBodyParameters<Scalar> ik_geometry() const noexcept {
    kinematics::WholeBodyParameters<Scalar> g = kinematics;
    const auto cut = [this](auto& arm, std::size_t first) {
      for (std::size_t i = 0; i < arm.angle_min.size(); ++i) {
        const JointLimits<Scalar>& l = joints[first + i].limits;
        arm.angle_min[i] = std::fmax(arm.angle_min[i], l.angle_min);
        arm.angle_max[i] = std::fmin(arm.angle_max[i], l.angle_max);
      }
    };
    cut(g.arm1, kArmSlices[0].first);
    cut(g.arm2, kArmSlices[1].first);
    cut(g.arm3, kArmSlices[2].first);
    cut(g.arm4, kArmSlices[3].first);
    return g;
  }

  //! The resolution range of motor `j` if it is a continuous joint (infinite angle limits: the
  //! wheel), rad: the largest |angle| at which T^2 min(|amin|, amax) is still 16 ulps, the rule
  //! JointLimits::validate() applies to finite limits (kBelowResolution). Beyond it the rate
  //! limits cannot move the reference any more (it would stall). Double: about 3.5e9 rad; float:
  //! about 26 rad (4 wheel turns), so a float controller re-bases a driving wheel's angle
  //! (wheel_frame).
  //! +inf for a joint with finite limits (validate() already holds it to the rule).
  [[nodiscard]] Scalar continuous_range(std::size_t j) const noexcept {
    const JointLimits<Scalar>& l = joints[j].limits;
    if (std::isfinite(l.angle_min) && std::isfinite(l.angle_max)) return std::numeric_limits<Scalar>::infinity();
    const Scalar a = std::fmin(-l.acceleration_min, l.acceleration_max);
    return period * period * a / (Scalar(16) * std::numeric_limits<Scalar>::epsilon());
  }
};

namespace detail {
//! An arm's joint range that leaves the motor's limits alone: the full circle [-pi, pi].
template <typename Scalar, std::size_t N>
inline void full_circle(std::array<Scalar, N>& angle_min, std::array<Scalar, N>& angle_max) noexcept {
  angle_min.fill(-kinematics::detail::kPi<Scalar>);
  angle_max.fill(kinematics::detail::kPi<Scalar>);
}
}  // namespace detail

//! The ARMS robot: Table I, the assumed accelerations and inertias (arms_joints.hpp), the ARMS
//! default PSMC gains (arms_gains.hpp), T = 0.5 ms, N = 2 (Tc = 0.25 ms, the paper's 2 kHz /
//! 4 kHz), the linear hold, and the assumed geometry of arms_geometry.hpp with the joint ranges
//! left to the motors (full circle; the IK then uses Table I's limits, see ik_geometry()).
//! The trajectory mode is TrajectoryMode::kNoOvershoot, not the paper's kPaper: the robot's
//! fault reactions (hold the last valid command, go to the nearest reachable point) and an
//! IK branch change are step commands, and the paper's step 1 overshoots a step and rings at
//! +-amax for about 2 s (docs/design.md); kNoOvershoot lands a step without overshoot and
//! passes the motion generator's smooth commands like kPaper does.
//! Set joints[j].mode = TrajectoryMode::kPaper for the paper's behaviour.
template <typename Scalar = double>
[[nodiscard]] RobotParameters<Scalar> arms_robot() noexcept {
  RobotParameters<Scalar> p;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    MotorConfig<Scalar>& c = p.joints[j];
    c.limits = kArmsJoints[j].limits.template cast<Scalar>();
    c.mode = TrajectoryMode::kNoOvershoot;
    c.gains = arms_default_gains<Scalar>(kArmsJoints[j]);
  }
  p.period = Scalar(0.0005);
  p.decimation = 2;
  p.hold = ReferenceHold::kLinear;
  p.kinematics = arms_whole_body<Scalar>();
  detail::full_circle(p.kinematics.arm1.angle_min, p.kinematics.arm1.angle_max);
  detail::full_circle(p.kinematics.arm2.angle_min, p.kinematics.arm2.angle_max);
  detail::full_circle(p.kinematics.arm3.angle_min, p.kinematics.arm3.angle_max);
  detail::full_circle(p.kinematics.arm4.angle_min, p.kinematics.arm4.angle_max);
  return p;
}

//! Why RobotParameters were rejected. `kNone` means valid; RobotConfigResult says which motor or arm.
enum class RobotConfigError : std::uint8_t {
  kNone = 0,
  kNotConfigured,          ///< a default-constructed RobotTrajectory / RobotServo / RobotController
  kDecimationInvalid,      ///< decimation < 1
  kJointInvalid,           ///< a motor's limits, settings or gains: see RobotConfigResult::joint_error
  kKinematicsInvalid,      ///< an arm's geometry (as cut by ik_geometry()): see RobotConfigResult::geometry_error
  kEncoderCheckInvalid,    ///< range_margin < 0 or NaN, jump_factor <= 1 or NaN, hold_samples or recovery_samples outside [0|1, 10^6]
  kStaleCheckInvalid,      ///< lost_samples <= decimation or > 10^9
  kKinematicsLimitsWider,  ///< an arm's joint range, set inside (-pi, pi), is wider than the motor's angle limits (index: the motor)
  kStartNotFinite,         ///< a start (measured) angle is NaN/inf (index: the motor); RobotTrajectory/RobotServo only
  kWheelFrameInvalid,      ///< wheel_frame is not 0 nor a power of two in [2 T vmax, continuous_range() / 4], or the wheel has angle limits
};

//! A short English description of `error`.
[[nodiscard]] constexpr const char* to_string(RobotConfigError error) noexcept {
  switch (error) {
    case RobotConfigError::kNone: return "valid";
    case RobotConfigError::kNotConfigured: return "not configured (default-constructed)";
    case RobotConfigError::kDecimationInvalid: return "the decimation (controller samples per trajectory period) must be >= 1";
    case RobotConfigError::kJointInvalid: return "a motor's limits, trajectory settings or gains are invalid";
    case RobotConfigError::kKinematicsInvalid: return "an arm's geometry is invalid";
    case RobotConfigError::kEncoderCheckInvalid:
      return "encoder check: range_margin >= 0, jump_factor > 1, 0 <= hold_samples <= 1e6, 1 <= recovery_samples <= 1e6";
    case RobotConfigError::kStaleCheckInvalid: return "stale check: lost_samples must exceed the decimation (and be <= 1e9)";
    case RobotConfigError::kKinematicsLimitsWider:
      return "an arm's kinematic joint range must lie inside the motor's angle limits (the IK would command "
             "angles the trajectory stops short of)";
    case RobotConfigError::kStartNotFinite: return "a start angle (encoder reading) is not finite";
    case RobotConfigError::kWheelFrameInvalid:
      return "wheel_frame must be 0 (off) or a power of two in [2 T vmax, continuous range / 4] rad, for a wheel "
             "without angle limits";
  }
  return "unknown error";
}

//! The outcome of validating RobotParameters.
struct RobotConfigResult {
  RobotConfigError error = RobotConfigError::kNone;
  std::size_t index = 0;  ///< the motor (kJointInvalid, kKinematicsLimitsWider, kStartNotFinite)
                          ///< or the arm 0..3 (kKinematicsInvalid)
  JointConfigError joint_error = JointConfigError::kNone;     ///< kJointInvalid: which part
  ConfigError trajectory_error = ConfigError::kNone;          ///< kJointInvalid + kTrajectoryInvalid
  PsmcConfigError controller_error = PsmcConfigError::kNone;  ///< kJointInvalid + kControllerInvalid
  kinematics::GeometryError geometry_error = kinematics::GeometryError::kNone;  ///< kKinematicsInvalid

  [[nodiscard]] bool ok() const noexcept { return error == RobotConfigError::kNone; }
};

namespace detail {
//! The first invalid arm of `g` into `r` (kKinematicsInvalid); true if there is one.
template <typename Scalar>
[[nodiscard]] bool check_geometry(const kinematics::WholeBodyParameters<Scalar>& g, RobotConfigResult& r) noexcept {
  const kinematics::GeometryError arm_errors[4] = {g.arm1.validate(), g.arm2.validate(), g.arm3.validate(),
                                                   g.arm4.validate()};
  for (std::size_t a = 0; a < 4; ++a) {
    if (arm_errors[a] != kinematics::GeometryError::kNone) {
      r.error = RobotConfigError::kKinematicsInvalid;
      r.index = a;
      r.geometry_error = arm_errors[a];
      return true;
    }
  }
  return false;
}

//! RobotParameters::wheel_frame: 0, or a power of two Q with 2 T vmax <= Q <= continuous_range() / 4
//! for a wheel without angle limits. Why these bounds: at a shift |theta_ref[k-1]| >= Q and
//! theta_ref[k-2] is within T vmax <= Q / 2 of it, so both shift exactly (detail/exact_shift.hpp);
//! the re-based reference stays below Q + T vmax << continuous_range(), where the rate limits still
//! span 16 ulps.
template <typename Scalar>
[[nodiscard]] bool wheel_frame_valid(const RobotParameters<Scalar>& p) noexcept {
  const Scalar q = p.wheel_frame;
  if (arms::detail::exactly_equal(q, Scalar(0))) return true;
  const JointLimits<Scalar>& l = p.joints[kWheelIndex].limits;
  if (!(q > Scalar(0)) || !std::isfinite(q) || std::isfinite(l.angle_min) || std::isfinite(l.angle_max)) return false;
  int exponent = 0;
  if (!arms::detail::exactly_equal(std::frexp(q, &exponent), Scalar(0.5))) return false;  // a power of two
  const Scalar step = p.period * std::fmax(-l.velocity_min, l.velocity_max);
  return Scalar(2) * step <= q && q <= p.continuous_range(kWheelIndex) / Scalar(4);
}
}  // namespace detail

//! Checks every field of `p`. Never throws or allocates.
template <typename Scalar>
[[nodiscard]] RobotConfigResult validate(const RobotParameters<Scalar>& p) noexcept {
  RobotConfigResult r;
  if (p.decimation < 1) {
    r.error = RobotConfigError::kDecimationInvalid;
    return r;
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const JointControllerConfig<Scalar> c = p.joint_config(j);
    const JointConfigError e = c.validate();
    if (e != JointConfigError::kNone) {
      r.error = RobotConfigError::kJointInvalid;
      r.index = j;
      r.joint_error = e;
      if (e == JointConfigError::kTrajectoryInvalid) r.trajectory_error = c.trajectory.validate(c.limits);
      if (e == JointConfigError::kControllerInvalid) r.controller_error = c.applied_gains().validate(c.controller_period());
      return r;
    }
  }
  if (detail::check_geometry(p.kinematics, r)) return r;  // as given (NaN ranges included)
  // An arm's own range set inside (-pi, pi) must not be wider than its motor's limits; at
  // +-pi (the full circle, arms_robot()'s) it leaves the motor's limits alone.
  const auto check_range = [&](std::size_t motor, Scalar lo, Scalar hi) {
    const Scalar pi = kinematics::detail::kPi<Scalar>;
    const JointLimits<Scalar>& l = p.joints[motor].limits;
    if (r.ok() && ((lo > -pi && lo < l.angle_min) || (hi < pi && hi > l.angle_max))) {
      r.error = RobotConfigError::kKinematicsLimitsWider;
      r.index = motor;
    }
  };
  for (std::size_t i = 0; i < 3; ++i) {
    check_range(i, p.kinematics.arm1.angle_min[i], p.kinematics.arm1.angle_max[i]);
    check_range(3 + i, p.kinematics.arm2.angle_min[i], p.kinematics.arm2.angle_max[i]);
    check_range(6 + i, p.kinematics.arm3.angle_min[i], p.kinematics.arm3.angle_max[i]);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    check_range(9 + i, p.kinematics.arm4.angle_min[i], p.kinematics.arm4.angle_max[i]);
  }
  if (!r.ok()) return r;
  // The IK's geometry: the ranges cut to the motors' limits (an empty cut: kAngleRangeEmpty).
  if (detail::check_geometry(p.ik_geometry(), r)) return r;
  const EncoderCheck<Scalar>& e = p.encoder;
  constexpr int kMaxSamples = 1000000;  // keeps the counters far from overflow
  if (!(e.range_margin >= Scalar(0)) || !std::isfinite(e.range_margin) || !(e.jump_factor > Scalar(1)) ||
      !std::isfinite(e.jump_factor) || e.hold_samples < 0 || e.hold_samples > kMaxSamples ||
      e.recovery_samples < 1 || e.recovery_samples > kMaxSamples) {
    r.error = RobotConfigError::kEncoderCheckInvalid;
    return r;
  }
  if (p.stale.lost_samples <= p.decimation || p.stale.lost_samples > 1000000000) {
    r.error = RobotConfigError::kStaleCheckInvalid;
    return r;
  }
  if (!detail::wheel_frame_valid(p)) r.error = RobotConfigError::kWheelFrameInvalid;
  return r;
}

//! validate(p), then the start (measured) angles: every one must be finite (kStartNotFinite and
//! the motor), a reference cannot start at an unknown angle. What RobotTrajectory and RobotServo check.
template <typename Scalar>
[[nodiscard]] RobotConfigResult validate(const RobotParameters<Scalar>& p,
                                         const std::array<Scalar, kJointCount>& start) noexcept {
  RobotConfigResult r = validate(p);
  for (std::size_t j = 0; j < kJointCount && r.ok(); ++j) {
    if (!std::isfinite(start[j])) {
      r.error = RobotConfigError::kStartNotFinite;
      r.index = j;
    }
  }
  return r;
}

//! The result a default-constructed controller reports.
[[nodiscard]] inline RobotConfigResult not_configured() noexcept {
  RobotConfigResult r;
  r.error = RobotConfigError::kNotConfigured;
  return r;
}

}  // namespace arms::robot
