// SPDX-License-Identifier: MIT
//! @file
//! The configuration of one joint of Fig. 3 (limits, trajectory settings,
//! PSMC gains, decimation and hold) and its validation: plain data, shared by
//! the single-joint pipeline (control/joint_controller.hpp) and the robot's
//! parameters (robot/robot_parameters.hpp) without pulling the pipeline itself.
#pragma once

#include "arms/config.hpp"

#include <cstdint>

#include "arms/control/psmc.hpp"
#include "arms/control/reference_hold.hpp"
#include "arms/trajectory/joint_limits.hpp"

namespace arms {

//! Why a joint controller configuration was rejected.
enum class JointConfigError : std::uint8_t {
  kNone = 0,             ///< valid
  kTrajectoryInvalid,    ///< limits or trajectory settings: see JointController::trajectory_error()
  kControllerInvalid,    ///< PSMC gains or Tc: see JointController::controller_error()
  kDecimationInvalid,    ///< decimation < 1
  kNotConfigured,        ///< a default-constructed JointController: no configuration was given
};

//! A short English description of `error`.
[[nodiscard]] constexpr const char* to_string(JointConfigError error) noexcept {
  switch (error) {
    case JointConfigError::kNone: return "valid";
    case JointConfigError::kTrajectoryInvalid: return "invalid joint limits or trajectory settings";
    case JointConfigError::kControllerInvalid: return "invalid PSMC gains or controller period";
    case JointConfigError::kDecimationInvalid: return "decimation (controller samples per trajectory sample) must be >= 1";
    case JointConfigError::kNotConfigured: return "not configured (default-constructed)";
  }
  return "unknown error";
}

//! Everything one joint needs.
template <typename Scalar = double>
struct JointControllerConfig {
  JointLimits<Scalar> limits{};               ///< rad, rad/s, rad/s^2, Nm
  TrajectorySettings<Scalar> trajectory{};    ///< T (s), w1, w2, mode
  PsmcGains<Scalar> gains{};                  ///< eq. (4); the torque is limited to min(gains.F, limits.torque_max), Nm
  int decimation = 2;                         ///< N = T / Tc, controller samples per trajectory sample (ARMS: 2)
  ReferenceHold hold = ReferenceHold::kLinear;

  //! Tc = T / N, s.
  [[nodiscard]] Scalar controller_period() const noexcept {
    return trajectory.period / static_cast<Scalar>(decimation > 0 ? decimation : 1);
  }

  //! The gains PSMC runs with: `gains` with F = min(F, limits.torque_max) (limit_torque()).
  [[nodiscard]] PsmcGains<Scalar> applied_gains() const noexcept { return limit_torque(gains, limits.torque_max); }

  //! Checks every field, in the order: decimation, limits + trajectory settings
  //! (TrajectorySettings::validate()), the applied gains at Tc (PsmcGains::validate()).
  //! Never throws or allocates.
  [[nodiscard]] JointConfigError validate() const noexcept {
    if (decimation < 1) return JointConfigError::kDecimationInvalid;
    if (trajectory.validate(limits) != ConfigError::kNone) return JointConfigError::kTrajectoryInvalid;
    if (applied_gains().validate(controller_period()) != PsmcConfigError::kNone) {
      return JointConfigError::kControllerInvalid;
    }
    return JointConfigError::kNone;
  }
};

using JointControllerConfigd = JointControllerConfig<double>;
using JointControllerConfigf = JointControllerConfig<float>;

}  // namespace arms
