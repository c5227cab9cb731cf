// SPDX-License-Identifier: MIT
//! @file
//! The controller-rate half of the ARMS robot controller (Fig. 3, every
//! Tc = 0.25 ms): the held reference of every motor and PSMC on the 12
//! measured angles -> 12 bounded torques, with the encoder and missed-period
//! reactions.
//!
//! ## The hold between frames
//! Frame k (theta_ref[k] of every motor, from RobotTrajectory) is reached by a
//! linear ramp from the reference the servo output last (not from
//! theta_ref[k-1]), over `span` samples: N = T / Tc normally, so that with
//! frames on time the output is the single joint's linear hold exactly
//! (r_i = theta_ref[k-1] + (i/N) (theta_ref[k] - theta_ref[k-1]), bit for bit:
//! both are held_reference() of control/reference_hold.hpp).
//! Starting from the last output keeps the reference continuous when a frame
//! comes late or frames are skipped; the span of a motor is stretched beyond N
//! only when the ramp would be faster than its velocity limit (by more than
//! 1/64: rounding), to at most 8 periods. So r is continuous, a convex
//! combination of references inside the angle limits ((I1) at Tc), and moves
//! at most vmax (1 + 1/64) per Tc ((I2) at Tc) unless more than 8 periods of
//! motion pile up (7 frames lost in a row: then the ramp is 8 periods long and
//! faster); (I3) holds at T (the ramps' slopes change at frame boundaries, see
//! reference_hold.hpp). With a
//! zero-order hold (ReferenceHold::kZeroOrder) the newest theta_ref is output.
//!
//! ## Guarantees (each tested in tests/robot/test_robot_servo.cpp or test_robot_controller.cpp)
//! * |tau_j| <= min(F_j, torque_max_j) and finite, always: PSMC's own bound
//!   (psmc.hpp) with F = limit_torque(F_j, torque_max_j), a held torque is an
//!   earlier PSMC output, and 0 otherwise.
//! * A rejected encoder reading never reaches PSMC. Rejected: NaN/inf; more
//!   than range_margin outside the angle limits (for a joint that starts
//!   outside them, outside a window from its start angle that closes as it
//!   comes back); or farther than n x jump_factor x vmax x Tc from the last
//!   accepted reading, n samples ago (a joint cannot move faster).
//!   For the first hold_samples rejected readings in a row PSMC is given NaN,
//!   which freezes its state and repeats its last torque (kTorqueHeld: a
//!   glitch is ridden through, a standing robot does not drop). After that the
//!   motor's torque is 0 (kTorqueZero: a blind joint is not driven):
//!   - if the reading that zeroed it was a jump, counts were lost and the
//!     angle cannot be trusted: kEncoderLost, latched, torque 0 until the
//!     firmware re-homes the encoder and calls clear_encoder_fault(j);
//!   - otherwise (NaN, out of range) until recovery_samples readings in a row
//!     are accepted.
//!   Then PSMC restarts bumplessly at the measured angle, off the reference
//!   (Psmc::reset(theta, r), kReengaged), so a joint that moved while
//!   unpowered returns along PSMC's sliding surface with |tau| <= F, not by a
//!   PID kick.
//! * A missed trajectory period (no new frame after the span) holds the last
//!   reference, never extrapolated (kReferenceStale); from
//!   StaleCheck::lost_samples on it is flagged kReferenceLost and still held.
//!   A frame with the sequence number of the last accepted one is ignored; any
//!   other is taken (a smaller one: the trajectory side was restarted).
//! Other motors are unaffected by one motor's fault.
//!
//! Its include closure is the parameters (plain data), PSMC, the hold, the
//! fault bits and the frame: no kinematics solver and no trajectory
//! modification (checked by the `layers` test).
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "arms/control/psmc.hpp"
#include "arms/control/reference_hold.hpp"
#include "arms/detail/exact_shift.hpp"
#include "arms/robot/faults.hpp"
#include "arms/robot/reference_frame.hpp"
#include "arms/robot/robot_parameters.hpp"

namespace arms::robot {

//! One control sample of the 12 motors.
template <typename Scalar = double>
struct ServoOutput {
  std::array<Scalar, kJointCount> tau{};        ///< torque, Nm, |tau_j| <= min(F_j, torque_max_j), finite
  std::array<Scalar, kJointCount> reference{};  ///< the held reference r given to PSMC, rad
  std::array<FaultMask, kJointCount> faults{};  ///< robot::fault bits (the frame's trajectory bits included)
  FaultMask any = 0;                            ///< OR of `faults`
};

//! The controller rate of the ARMS controller. Allocation-free, noexcept, O(1) per sample.
template <typename Scalar = double>
class RobotServo {
 public:
  using Parameters = RobotParameters<Scalar>;
  using Frame = ReferenceFrame<Scalar>;
  using Angles = std::array<Scalar, kJointCount>;
  using Output = ServoOutput<Scalar>;

  //! Unconfigured: every sample outputs zero torque with kNotConfigured.
  RobotServo() noexcept : config_(not_configured()) {}

  //! @param parameters validated here (see config())
  //! @param measured the encoder angles at start, rad: the references start there at rest. All
  //!        must be finite (else config() reports kStartNotFinite and the motor).
  RobotServo(const Parameters& parameters, const Angles& measured) noexcept
      : p_(parameters), config_(validate(parameters, measured)) {
    if (!config_.ok()) return;
    n_ = p_.decimation;
    const Scalar tc = p_.controller_period();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      MotorConfig<Scalar>& c = p_.joints[j];
      c.gains = limit_torque(c.gains, c.limits.torque_max);
      (void)psmc_[j].configure(c.gains, tc, measured[j]);
      start_[j] = target_[j] = output_[j] = measured[j];
      span_[j] = n_;
      last_good_[j] = measured[j];
      since_good_[j] = 1;
      vmax_[j] = std::fmax(-c.limits.velocity_min, c.limits.velocity_max);
      jump_max_[j] = p_.encoder.jump_factor * vmax_[j] * tc;
      // The range window: the limits widened by the margin, and by the start angle of a joint
      // that starts outside them (it closes as the joint comes back, see control_one()).
      low_[j] = std::fmin(c.limits.angle_min, measured[j]) - p_.encoder.range_margin;
      high_[j] = std::fmax(c.limits.angle_max, measured[j]) + p_.encoder.range_margin;
    }
    max_span_ = 8 * n_;
  }

  [[nodiscard]] const RobotConfigResult& config() const noexcept { return config_; }
  [[nodiscard]] const Psmc<Scalar>& psmc(std::size_t j) const noexcept { return psmc_[j]; }
  //! Control samples since the last accepted frame.
  [[nodiscard]] int samples_since_frame() const noexcept { return since_frame_; }
  //! Motor j's current ramp length, samples (N unless stretched by the velocity limit).
  [[nodiscard]] int span(std::size_t j) const noexcept { return span_[j]; }

  //! Takes a frame whose sequence number differs from the last accepted one; returns whether it did.
  bool set_reference(const Frame& frame) noexcept {
    if (!config_.ok() || frame.sequence == sequence_) return false;
    const Scalar tc = p_.controller_period();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      start_[j] = output_[j];
      target_[j] = frame.current[j];
      // Stretch the ramp only if N samples would exceed vmax (by more than rounding).
      const Scalar needed = std::fabs(target_[j] - start_[j]) / (vmax_[j] * tc);
      int span = n_;
      if (needed > static_cast<Scalar>(n_) * (Scalar(1) + Scalar(1) / Scalar(64))) {
        span = needed < static_cast<Scalar>(max_span_) ? static_cast<int>(std::ceil(needed)) : max_span_;
      }
      span_[j] = span;
    }
    sequence_ = frame.sequence;
    trajectory_faults_ = frame.faults;
    since_frame_ = 0;
    return true;
  }

  //! Every Tc: the 12 measured angles in (rad), the 12 torques out (Nm).
  void control(const Angles& measured, Output& out) noexcept {
    out.any = 0;
    if (!config_.ok()) {
      out.tau.fill(Scalar(0));
      out.reference.fill(Scalar(0));
      out.faults.fill(fault::kNotConfigured);
      out.any = fault::kNotConfigured;
      return;
    }
    const int i = since_frame_ + 1;  // this sample's index in the ramp
    FaultMask stale = 0;
    if (since_frame_ >= p_.stale.lost_samples) stale |= fault::kReferenceLost;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const Scalar r = held_reference(p_.hold, start_[j], target_[j], i, span_[j]);
      output_[j] = r;
      out.reference[j] = r;
      FaultMask bits = trajectory_faults_[j] | stale;
      if (since_frame_ >= span_[j]) bits |= fault::kReferenceStale;
      out.tau[j] = control_one(j, measured[j], r, bits);
      out.faults[j] = bits;
      out.any |= bits;
    }
    if (since_frame_ < p_.stale.lost_samples) ++since_frame_;
  }

  //! Whether shift(j, offset) would be taken: motor j has no angle limits, and its PSMC and the
  //! hold's start, target and last output shift exactly by `offset`.
  [[nodiscard]] bool can_shift(std::size_t j, Scalar offset) const noexcept {
    if (!config_.ok() || j >= kJointCount) return false;
    const JointLimits<Scalar>& lim = p_.joints[j].limits;
    if (std::isfinite(lim.angle_min) || std::isfinite(lim.angle_max)) return false;
    Scalar x = Scalar(0);
    return psmc_[j].can_shift(offset) && arms::detail::shifted_exactly(start_[j], offset, x) &&
           arms::detail::shifted_exactly(target_[j], offset, x) && arms::detail::shifted_exactly(output_[j], offset, x);
  }

  //! Re-bases motor j (an unlimited joint: the wheel) by -offset, rad: PSMC (Psmc::shift(): the
  //! torque law depends on differences only), the hold's ramp (start, target, last output:
  //! exact, so the ramp's remaining samples are the old ones minus offset to rounding) and the
  //! encoder's last accepted reading (rounded to nearest; the jump check compares differences
  //! with a margin of jump_factor vmax Tc, far above an ulp). The range window is infinite for
  //! such a joint. Later readings of motor j are taken in the new frame. false, nothing
  //! changed, unless can_shift(j, offset).
  [[nodiscard]] bool shift(std::size_t j, Scalar offset) noexcept {
    if (!can_shift(j, offset)) return false;
    (void)psmc_[j].shift(offset);
    start_[j] -= offset;
    target_[j] -= offset;
    output_[j] -= offset;
    last_good_[j] -= offset;  // NaN (no reading since clear_encoder_fault()) stays NaN
    return true;
  }

  //! After re-homing motor j's encoder: clears a latched kEncoderLost. The motor then re-engages
  //! after recovery_samples accepted readings (the first is taken as the new baseline).
  void clear_encoder_fault(std::size_t j) noexcept {
    if (j >= kJointCount || !lost_[j]) return;
    lost_[j] = false;
    good_[j] = 0;
    last_good_[j] = std::numeric_limits<Scalar>::quiet_NaN();
    since_good_[j] = 1;
  }

 private:
  static constexpr int kSinceGoodMax = 1 << 20;  // saturates: beyond it any finite in-range reading is plausible

  //! One motor's reading check, reaction and PSMC sample; returns the torque.
  Scalar control_one(std::size_t j, Scalar theta, Scalar r, FaultMask& bits) noexcept {
    const JointLimits<Scalar>& lim = p_.joints[j].limits;
    const Scalar margin = p_.encoder.range_margin;
    FaultMask reject = 0;
    if (lost_[j]) {
      bits |= fault::kTorqueZero | fault::kEncoderLost;
      return Scalar(0);
    }
    if (!std::isfinite(theta)) {
      reject = fault::kEncoderNotFinite;
    } else if (theta < low_[j] || theta > high_[j]) {
      reject = fault::kEncoderOutOfRange;
    } else if (std::isfinite(last_good_[j]) &&
               std::fabs(theta - last_good_[j]) > jump_max_[j] * static_cast<Scalar>(since_good_[j])) {
      // Against the last accepted reading, n samples ago: a joint moves at most n jumps in n samples.
      reject = fault::kEncoderJump;
    }
    const bool accepted = reject == 0;
    if (accepted) {
      last_good_[j] = theta;
      since_good_[j] = 1;
      // Close the window behind a joint returning from outside its limits: it never widens
      // again, and it is the nominal window once the joint is inside the limits.
      low_[j] = std::fmax(low_[j], std::fmin(lim.angle_min, theta) - margin);
      high_[j] = std::fmin(high_[j], std::fmax(lim.angle_max, theta) + margin);
    } else if (since_good_[j] < kSinceGoodMax) {
      ++since_good_[j];
    }
    bits |= reject;

    if (zeroed_[j]) {
      good_[j] = accepted ? good_[j] + 1 : 0;
      if (good_[j] < p_.encoder.recovery_samples) {
        bits |= fault::kTorqueZero;
        return Scalar(0);
      }
      // Re-engage: bumpless restart off the reference at the measured angle.
      (void)psmc_[j].reset(theta, r);
      zeroed_[j] = false;
      bad_[j] = 0;
      good_[j] = 0;
      bits |= fault::kReengaged;
    } else if (!accepted) {
      if (++bad_[j] > p_.encoder.hold_samples) {
        zeroed_[j] = true;
        good_[j] = 0;
        bits |= fault::kTorqueZero;
        if (reject == fault::kEncoderJump) {
          lost_[j] = true;  // a jump that outlasted the hold: lost counts, latched
          bits |= fault::kEncoderLost;
        }
        return Scalar(0);
      }
      bits |= fault::kTorqueHeld;
      theta = std::numeric_limits<Scalar>::quiet_NaN();  // PSMC: freeze the state, repeat the last torque
    } else {
      bad_[j] = 0;
    }
    const PsmcSample<Scalar> s = psmc_[j].step(theta, r);
    if (s.saturated) bits |= fault::kTorqueSaturated;
    return s.tau;
  }

  Parameters p_{};
  RobotConfigResult config_{};  // declared after p_: initialised from it
  std::array<Psmc<Scalar>, kJointCount> psmc_{};
  Angles start_{};   // the ramp's start: the reference output when the frame was taken, rad
  Angles target_{};  // theta_ref[k] of the newest frame, rad
  Angles output_{};  // the last reference output, rad
  std::array<int, kJointCount> span_{};
  std::array<FaultMask, kJointCount> trajectory_faults_{};
  Angles vmax_{};       // max(|velocity_min|, velocity_max), rad/s
  Angles last_good_{};  // the last accepted reading, rad (NaN: none since clear_encoder_fault())
  std::array<int, kJointCount> since_good_{};  // samples since it
  Angles jump_max_{};
  Angles low_{};  // accepted range of the readings, rad
  Angles high_{};
  std::array<bool, kJointCount> zeroed_{};
  std::array<bool, kJointCount> lost_{};
  std::array<int, kJointCount> bad_{};
  std::array<int, kJointCount> good_{};
  std::uint64_t sequence_ = 0;
  int n_ = 2;
  int max_span_ = 16;  // 8 trajectory periods: bounds the lag of a stretched ramp (a longer one moves faster)
  int since_frame_ = 0;
};

}  // namespace arms::robot
