// SPDX-License-Identifier: MIT
//! @file
//! The hold of a T-rate reference for a controller that samples N = T / Tc
//! times faster (Fig. 3 of the paper: the trajectory modification at 2 kHz,
//! PSMC at 4 kHz). One implementation, used by the single joint
//! (control/joint_controller.hpp) and by the 12-motor servo
//! (robot/robot_servo.hpp).
//!
//! ## The holds
//! * kLinear (default): sub-sample i = 1..span of a ramp from `start` to
//!   `target` is r_i = start + (i/span) (target - start), and r_i = target from
//!   i = span on. With start = theta_ref[k-1], target = theta_ref[k] and
//!   span = N the reference PSMC sees is continuous and its Tc-rate velocity
//!   is the T-rate velocity of theta_ref, so (I1) and (I2) hold at Tc as well
//!   (r_i is a convex combination of two samples inside the limits); the
//!   Tc-rate acceleration is concentrated at the period boundaries, where the
//!   velocity changes by at most T amax within one Tc, so (I3) holds at the T
//!   rate but the Tc-rate second difference reaches N amax there (2 amax for
//!   ARMS). Cost: the reference reaches PSMC (N-1)/N T later than with a
//!   zero-order hold.
//! * kZeroOrder: r_i = target. No added delay, but a staircase: PSMC's
//!   inertia feed-forward M p'' and its derivative term see a step of up to
//!   T vmax every T, i.e. torque spikes of about M T vmax / Tc^2 (0.025 kg m^2,
//!   14.97 rad/s: ~3000 Nm, clipped at F): chattering at 1/T. docs/exp1.md
//!   has the measurement (examples/exp1_joint_control).
#pragma once

#include "arms/config.hpp"

#include <cstdint>

namespace arms {

//! How the T-rate reference is held for the Tc-rate controller.
enum class ReferenceHold : std::uint8_t {
  kLinear = 0,  ///< linear interpolation between the last two references (default)
  kZeroOrder,   ///< the newest reference, constant over the period
};

//! The command-line spelling of `hold`: "linear" or "zero-order".
[[nodiscard]] constexpr const char* to_string(ReferenceHold hold) noexcept {
  switch (hold) {
    case ReferenceHold::kLinear: return "linear";
    case ReferenceHold::kZeroOrder: return "zero-order";
  }
  return "unknown";
}

//! Sub-sample `i` (1-based) of the hold from `start` to `target` over `span` >= 1 samples, rad:
//! start + (i/span) (target - start) for kLinear and i < span, else `target` (exactly, so a
//! ramp ends on the T-rate reference bit for bit). O(1), noexcept.
template <typename Scalar>
[[nodiscard]] constexpr Scalar held_reference(ReferenceHold hold, Scalar start, Scalar target, int i,
                                              int span) noexcept {
  if (hold != ReferenceHold::kLinear || i >= span) return target;
  const Scalar f = static_cast<Scalar>(i) / static_cast<Scalar>(span);
  return start + f * (target - start);
}

}  // namespace arms
