// SPDX-License-Identifier: MIT
//! @file
//! The default PSMC gains of the ARMS motors: a gain policy built on the assumed inertias of
//! Table I's rows (robot/arms_joints.hpp) and the tuning rule of control/psmc.hpp.
#pragma once

#include "arms/config.hpp"

#include "arms/control/psmc.hpp"
#include "arms/robot/arms_joints.hpp"

namespace arms::robot {

//! The PSMC bandwidth w of the ARMS default gains, rad/s (see arms_default_gains()).
inline constexpr double kDefaultBandwidth = 50.0;

//! Default PSMC gains of one ARMS motor: tune_psmc() with M = the assumed
//! inertia, w = kDefaultBandwidth = 50 rad/s (a 20 ms time constant, 80 Tc
//! at Tc = 0.25 ms), H = 3/w = 60 ms (overshoot after saturation was measured
//! for H <= 1/w and none from 2.5/w at this w; 3/w leaves a margin) and
//! J = H^2/4 (critically damped return), F = Table I's torque.
//! B = 3 M w, K = 3 M w^2, L = M w^3.
template <typename Scalar = double>
[[nodiscard]] constexpr PsmcGains<Scalar> arms_default_gains(const JointSpec& spec) noexcept {
  return tune_psmc(static_cast<Scalar>(spec.inertia), static_cast<Scalar>(kDefaultBandwidth), Scalar(0),
                   static_cast<Scalar>(spec.limits.torque_max));
}

}  // namespace arms::robot
