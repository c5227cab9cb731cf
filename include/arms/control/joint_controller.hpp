// SPDX-License-Identifier: MIT
//! @file
//! One joint of Fig. 3: the trajectory modification (steps 1 and 2) at period
//! T feeding PSMC at period Tc = T / decimation, with a documented hold of
//! the reference between the two rates.
//!
//! ## Timing
//! Every T (ARMS: 0.5 ms) call update_reference(theta_cmd[k]); then, until
//! the next update, call control(theta_measured) exactly `decimation` times
//! (ARMS: 2, Tc = 0.25 ms). Sub-sample i = 1..N of period k uses the held
//! reference r_i below; a control() call beyond the N-th repeats r_N (a missed
//! trajectory period holds the last reference, it never extrapolates).
//!
//! ## The hold (ReferenceHold, control/reference_hold.hpp)
//! kLinear (default): r_i = theta_ref[k-1] + (i/N) (theta_ref[k] - theta_ref[k-1]),
//! so r_N = theta_ref[k]; (I1) and (I2) hold at Tc as well, (I3) at T.
//! kZeroOrder: r_i = theta_ref[k]. The reasoning is reference_hold.hpp's.
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstdint>

#include "arms/control/joint_config.hpp"
#include "arms/control/psmc.hpp"
#include "arms/control/reference_hold.hpp"
#include "arms/trajectory/joint_limits.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"

namespace arms {

//! One joint: trajectory modifier + hold + PSMC. Allocation-free, noexcept, O(1) per call.
template <typename Scalar = double>
class JointController {
 public:
  //! Unconfigured: config_error() is kNotConfigured, control() gives tau = 0.
  JointController() noexcept : error_(JointConfigError::kNotConfigured) {}

  //! @param config the joint's configuration (validated here; see config_error())
  //! @param measured_angle the encoder angle at start, rad: the reference starts
  //!        at rest there and PSMC is bumpless. A joint that starts outside its
  //!        angle limits is brought back by the trajectory modifier, within the
  //!        velocity and acceleration limits (status kOutsideAngleLimits), not
  //!        by a jump of the reference.
  //! @note The torque limit applied is min(gains.F, limits.torque_max), so a
  //!       joint's torque limit holds even with gains whose F is +inf.
  JointController(const JointControllerConfig<Scalar>& config, Scalar measured_angle) noexcept : config_(config) {
    config_.gains = config.applied_gains();  // F = min(F, torque_max); NaN stays NaN: rejected below
    if (config.decimation < 1) {
      error_ = JointConfigError::kDecimationInvalid;
      return;
    }
    const Scalar start = std::isfinite(measured_angle) ? measured_angle : Scalar(0);
    trajectory_ = JointTrajectoryModifier<Scalar>(config_.limits, config_.trajectory, start);
    trajectory_error_ = trajectory_.config_error();
    if (trajectory_error_ != ConfigError::kNone) {
      error_ = JointConfigError::kTrajectoryInvalid;
      return;
    }
    controller_error_ = psmc_.configure(config_.gains, config_.controller_period(), start);
    if (controller_error_ != PsmcConfigError::kNone) {
      error_ = JointConfigError::kControllerInvalid;
      return;
    }
    ref_prev_ = ref_ = start;
    error_ = JointConfigError::kNone;
  }

  [[nodiscard]] JointConfigError config_error() const noexcept { return error_; }
  //! The trajectory modifier's error (kNone if it was valid or not reached).
  [[nodiscard]] ConfigError trajectory_error() const noexcept { return trajectory_error_; }
  //! PSMC's error (kNone if it was valid or not reached).
  [[nodiscard]] PsmcConfigError controller_error() const noexcept { return controller_error_; }

  //! Every T: theta_cmd[k] in (rad), theta_ref[k] out. Starts a new hold period.
  [[nodiscard]] TrajectorySample<Scalar> update_reference(Scalar command) noexcept {
    const TrajectorySample<Scalar> s = trajectory_.step(command);
    ref_prev_ = ref_;
    ref_ = s.theta_ref;
    sub_ = 0;
    return s;
  }

  //! Every Tc: the measured angle in (rad), the torque out (|tau| <= F).
  [[nodiscard]] PsmcSample<Scalar> control(Scalar measured_angle) noexcept {
    const Scalar r = held_reference();
    if (sub_ < config_.decimation) ++sub_;
    return psmc_.step(measured_angle, r);
  }

  //! The reference the next control() call uses, rad: r_i with i = min(calls since update + 1, N).
  [[nodiscard]] Scalar held_reference() const noexcept {
    const int n = config_.decimation;
    return arms::held_reference(config_.hold, ref_prev_, ref_, sub_ < n ? sub_ + 1 : n, n);
  }

  [[nodiscard]] const JointTrajectoryModifier<Scalar>& trajectory() const noexcept { return trajectory_; }
  [[nodiscard]] const Psmc<Scalar>& psmc() const noexcept { return psmc_; }
  [[nodiscard]] const JointControllerConfig<Scalar>& config() const noexcept { return config_; }

 private:
  JointControllerConfig<Scalar> config_{};
  JointConfigError error_ = JointConfigError::kNone;
  ConfigError trajectory_error_ = ConfigError::kNone;
  PsmcConfigError controller_error_ = PsmcConfigError::kNone;
  JointTrajectoryModifier<Scalar> trajectory_{};
  Psmc<Scalar> psmc_{};
  Scalar ref_prev_ = Scalar(0);  // theta_ref[k-1]
  Scalar ref_ = Scalar(0);       // theta_ref[k]
  int sub_ = 0;                  // control() calls since the last update_reference()
};

using JointControllerd = JointController<double>;
using JointControllerf = JointController<float>;

}  // namespace arms
