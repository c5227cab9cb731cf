// SPDX-License-Identifier: MIT
//! @file
//! The per-motor fault and event bits the ARMS robot controller reports
//! (RobotTrajectory sets the target and trajectory bits, RobotServo the
//! encoder, torque and reference bits), each with the fixed reaction the
//! controller takes, and their log names.
#pragma once

#include "arms/config.hpp"

#include <cstdint>

namespace arms::robot {

//! A motor's fault and event bits (robot::fault).
using FaultMask = std::uint32_t;

//! Per-motor fault and event bits (a FaultMask), for a firmware log.
//! Each says what the controller did about it (the reaction is fixed, documented here).
namespace fault {
//! The arm's IK target is outside its workspace: the nearest reachable point (inside the
//! joint limits) is commanded instead and the reference moves there within the rate limits.
inline constexpr FaultMask kTargetUnreachable = 1u << 0;
//! No IK branch reaches the target inside the joint limits: the clamped branch whose end point
//! is nearest the target is commanded (as kTargetUnreachable). Also set when the only answer is on
//! another branch far from the arm's present command (RobotParameters::branch_step_max): the arm's
//! last command is held, its branch kept (robot_trajectory.hpp).
inline constexpr FaultMask kTargetJointLimit = 1u << 1;
//! The target (or the wheel command) is NaN/inf, or a continuous joint's (the wheel's) command is
//! beyond its resolution range (RobotParameters::continuous_range()): the last valid joint command
//! is held, so the reference brakes to it within the rate limits.
inline constexpr FaultMask kTargetInvalid = 1u << 2;
//! The IK was singular (a joint kept at its current angle): informational.
inline constexpr FaultMask kTargetSingular = 1u << 3;
//! The reference is outside the angle limits (the joint started outside): it only moves back.
inline constexpr FaultMask kOutsideAngleLimits = 1u << 4;
//! The encoder reading is NaN/inf.
inline constexpr FaultMask kEncoderNotFinite = 1u << 5;
//! The reading is more than EncoderCheck::range_margin outside the angle limits.
inline constexpr FaultMask kEncoderOutOfRange = 1u << 6;
//! The reading is farther than n x EncoderCheck::jump_factor x vmax x Tc from the last accepted
//! reading, n samples ago.
inline constexpr FaultMask kEncoderJump = 1u << 7;
//! A rejected reading within the first hold_samples: the last torque is repeated, PSMC frozen.
inline constexpr FaultMask kTorqueHeld = 1u << 8;
//! Rejected readings persisted: the motor's torque is 0 until recovery_samples consistent readings.
inline constexpr FaultMask kTorqueZero = 1u << 9;
//! This sample re-engaged a zeroed motor: PSMC restarted bumplessly at the measured angle.
inline constexpr FaultMask kReengaged = 1u << 10;
//! No new reference once the ramp to the last one has ended (a missed or late trajectory period):
//! the last reference is held, never extrapolated.
inline constexpr FaultMask kReferenceStale = 1u << 11;
//! No new reference for StaleCheck::lost_samples samples or more: still held; the firmware should stop.
inline constexpr FaultMask kReferenceLost = 1u << 12;
//! PSMC saturated (|tau| = F): informational.
inline constexpr FaultMask kTorqueSaturated = 1u << 13;
//! The controller is not configured (RobotParameters invalid, or a non-finite start angle): torque 0.
inline constexpr FaultMask kNotConfigured = 1u << 14;
//! Lost counts: the motor was zeroed by jump rejections (kEncoderJump until the torque was zeroed),
//! so its angle can no longer be trusted. Latched: the torque stays 0 until the firmware re-homes
//! the encoder and calls RobotServo::clear_encoder_fault(). (A NaN or out-of-range fault recovers
//! by itself after recovery_samples good readings; a jump that is gone within hold_samples is a
//! glitch, ridden through.)
inline constexpr FaultMask kEncoderLost = 1u << 15;
//! The reference of a continuous joint (the wheel) is beyond its resolution range: it can no longer
//! be moved by the rate limits (see RobotParameters::continuous_range()); the command is held.
//! With the wheel's moving frame (RobotParameters::wheel_frame) the re-based reference stays far
//! below that range and this is only raised by a command beyond it.
inline constexpr FaultMask kBeyondResolution = 1u << 16;

//! The bits that mean something went wrong (not informational).
inline constexpr FaultMask kFaultBits = kTargetUnreachable | kTargetJointLimit | kTargetInvalid |
                                            kOutsideAngleLimits | kEncoderNotFinite | kEncoderOutOfRange |
                                            kEncoderJump | kTorqueHeld | kTorqueZero | kReferenceStale |
                                            kReferenceLost | kNotConfigured | kEncoderLost | kBeyondResolution;

//! Number of fault bits: bits 0 .. kCount - 1 are defined above.
inline constexpr int kCount = 17;

//! The log name of bit `bit` (0 .. kCount - 1, lowest first: 0 is "target_unreachable", the name
//! of kTargetUnreachable = 1 << 0), or nullptr for any other bit. Stable: logs and tools key on it.
[[nodiscard]] constexpr const char* name(int bit) noexcept {
  switch (bit) {
    case 0: return "target_unreachable";
    case 1: return "target_joint_limit";
    case 2: return "target_invalid";
    case 3: return "target_singular";
    case 4: return "outside_angle_limits";
    case 5: return "encoder_not_finite";
    case 6: return "encoder_out_of_range";
    case 7: return "encoder_jump";
    case 8: return "torque_held";
    case 9: return "torque_zero";
    case 10: return "reengaged";
    case 11: return "reference_stale";
    case 12: return "reference_lost";
    case 13: return "torque_saturated";
    case 14: return "not_configured";
    case 15: return "encoder_lost";
    case 16: return "beyond_resolution";
    default: return nullptr;
  }
}
}  // namespace fault

}  // namespace arms::robot
