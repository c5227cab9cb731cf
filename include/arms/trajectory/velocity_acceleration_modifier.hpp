// SPDX-License-Identifier: MIT
//! @file
//! Step 1 of the trajectory modification: the velocity/acceleration QP
//! applied to a command stream (paper eq. (1)-(2)).
//!
//! **The output lags the command by two samples.** phi_ref[k] = theta_cmd[k-2] + e_k:
//! the QP looks two samples ahead (theta_cmd[k-1], theta_cmd[k]) to smooth the
//! reference, and that lookahead is paid for with a 2-sample (1 ms at
//! T = 0.5 ms) delay. A command that respects the limits comes out
//! bit-identical, two samples late, once the reference is on it: feasibility
//! is judged against the final references, so after a modification (or a
//! step-2 braking) a feasible command is still bent until the reference has
//! caught up with it.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "arms/detail/register_barrier.hpp"
#include "arms/qp/rate_qp.hpp"
#include "arms/trajectory/braking.hpp"
#include "arms/trajectory/joint_limits.hpp"

namespace arms {

//! Result of step 1 for one sample.
template <typename Scalar>
struct VelocityAccelerationResult {
  Scalar phi_ref = Scalar(0);        ///< phi_ref[k] = theta_cmd[k-2] + e_k, rad
  std::uint32_t active_rows = 0;     ///< QP rows holding with equality, bit qp::row_bit(h, kind)
  qp::RateQpStatus qp_status = qp::RateQpStatus::kUnmodified;
  bool command_rejected = false;     ///< a non-finite command is in the window: phi_ref brakes instead
};

//! Step 1 with the spec's indexing. State: the two previous commands
//! theta_cmd[k-2], theta_cmd[k-1] and the two previous *final* references
//! theta_ref[k-1], theta_ref[k-2] (after step 2).
//!
//! Per sample call propose(cmd) (shifts the command window and solves the
//! QP), then accept(theta_ref) with the final reference (shifts the
//! reference history). A joint without step 2 calls step(cmd), which accepts
//! phi_ref itself.
//!
//! Non-finite commands: a sample whose window theta_cmd[k-2..k] holds a NaN
//! or inf does not solve the QP; phi_ref is one braking step towards rest
//! (trajectory/braking.hpp). Exactly the three samples whose windows
//! contain that command brake, then the QP resumes from the braked state,
//! whose velocity is inside the limits, so (I2)-(I3) hold throughout.
template <typename Scalar = double>
class VelocityAccelerationModifier {
 public:
  VelocityAccelerationModifier() = default;

  //! @param limits validated joint limits
  //! @param settings validated settings (T, w1, w2)
  //! @param angle the initial angle at rest, rad
  VelocityAccelerationModifier(const JointLimits<Scalar>& limits, const TrajectorySettings<Scalar>& settings,
                               Scalar angle = Scalar(0)) noexcept
      : period_(settings.period),
        acceleration_min_(limits.acceleration_min),
        acceleration_max_(limits.acceleration_max) {
    const Scalar t = settings.period;
    problem_.weight = {Scalar(1), settings.w1, settings.w2};
    problem_.step_min = t * limits.velocity_min;
    problem_.step_max = t * limits.velocity_max;
    problem_.curvature_min = t * t * limits.acceleration_min;
    problem_.curvature_max = t * t * limits.acceleration_max;
    constants_ = qp::detail::Rate3Constants<Scalar>(problem_);
    reset(angle);
  }

  //! Puts the modifier at rest at `angle` (rad): both commands and both
  //! references equal `angle`. The caller guarantees `angle` is finite.
  void reset(Scalar angle) noexcept {
    problem_.command[1] = angle;
    problem_.command[2] = angle;
    problem_.ref1 = angle;
    problem_.ref2 = angle;
  }

  //! Shifts in theta_cmd[k] and solves the QP for phi_ref[k]. Follow with accept().
  [[nodiscard]] VelocityAccelerationResult<Scalar> propose(Scalar command) noexcept {
    using std::isfinite;
    // The window and the references live in problem_ itself: shifted in place,
    // not copied in from separate members every sample. The two loads are kept
    // apart (detail/register_barrier.hpp says why).
    const Scalar previous = problem_.command[1];
    Scalar latest = problem_.command[2];
    detail::register_barrier(latest);
    problem_.command[0] = previous;
    problem_.command[1] = latest;
    problem_.command[2] = command;
    VelocityAccelerationResult<Scalar> out;
    if (!isfinite(problem_.command[0]) || !isfinite(problem_.command[1]) || !isfinite(problem_.command[2])) {
      out.command_rejected = true;
      out.phi_ref = brake_step(problem_.ref1, problem_.ref2, period_, acceleration_min_, acceleration_max_);
      return out;
    }
    const qp::detail::RateQpFirst<Scalar> solution = qp::detail::solve_first(problem_, constants_);
    out.phi_ref = solution.phi0;
    out.active_rows = solution.active_rows;
    out.qp_status = solution.status;
    return out;
  }

  //! Records the final reference theta_ref[k] (after step 2).
  void accept(Scalar theta_ref) noexcept {
    problem_.ref2 = problem_.ref1;
    problem_.ref1 = theta_ref;
  }

  //! Re-bases every stored angle (both commands, both references) by -offset, rad: the moving
  //! frame of an unlimited joint (JointTrajectoryModifier::shift() checks exactness and owns
  //! the proof). Each is rounded to nearest; the caller has checked the references are exact.
  void shift(Scalar offset) noexcept {
    problem_.command[1] -= offset;
    problem_.command[2] -= offset;
    problem_.ref1 -= offset;
    problem_.ref2 -= offset;
  }

  //! propose() then accept(phi_ref): step 1 alone (the wheel).
  [[nodiscard]] VelocityAccelerationResult<Scalar> step(Scalar command) noexcept {
    const VelocityAccelerationResult<Scalar> out = propose(command);
    accept(out.phi_ref);
    return out;
  }

  [[nodiscard]] Scalar ref1() const noexcept { return problem_.ref1; }  ///< theta_ref[k-1], rad
  [[nodiscard]] Scalar ref2() const noexcept { return problem_.ref2; }  ///< theta_ref[k-2], rad
  [[nodiscard]] Scalar period() const noexcept { return period_; }  ///< T, s

 private:
  // The QP instance, which is also the state: command[1], command[2] are theta_cmd[k-2],
  // theta_cmd[k-1] before the next propose(); ref1, ref2 are theta_ref[k-1], theta_ref[k-2].
  qp::RateQpProblem<Scalar, 3> problem_{};
  qp::detail::Rate3Constants<Scalar> constants_{};  // what the QP forms from problem_'s bounds and weights, once
  Scalar period_ = Scalar(1);
  Scalar acceleration_min_ = Scalar(-1);
  Scalar acceleration_max_ = Scalar(1);
};

}  // namespace arms
