// SPDX-License-Identifier: MIT
//! @file
//! A mock joint for closed-loop tests and examples: inertia, viscous and
//! Coulomb friction with stiction, optional gravity, and a switchable contact
//! stop. Not part of the control path; it exists so that the controllers can
//! be exercised against a plant that is *not* their own discretisation.
//!
//! Dynamics: J theta'' = tau - b theta' - f_c sgn(theta') - m g l sin(theta + gravity_offset) + tau_wall,
//! with sgn set-valued at zero (stiction: the joint stays at rest while the
//! other torques are below f_c in magnitude).
//!
//! Integration: `substeps` semi-implicit Euler steps per call, each of
//! h = dt / substeps. Friction is integrated *implicitly* (backward Euler of
//! the set-valued law, solved in closed form): with
//! v* = v + h (tau_other) / J, the new velocity is
//!     v+ = 0                                  if |v*| <= h f_c / J   (stick)
//!     v+ = (v* - sgn(v*) h f_c / J) / (1 + h b / J)   otherwise     (slip)
//! which never chatters around zero velocity, whatever h (the classic
//! explicit sgn(v) model does). The wall is a spring-damper
//! tau_wall = -k (theta - theta_wall) - d theta' acting only while the joint
//! is past the wall; its stiffness must satisfy h sqrt(k / J) < 1 for the
//! explicit spring part to be stable (checked by validate()).
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstdint>

namespace arms::sim {

//! Why plant parameters were rejected.
enum class PlantError : std::uint8_t {
  kNone = 0,           ///< valid
  kNotFinite,          ///< a parameter is NaN or infinite
  kInertiaNotPositive, ///< inertia <= 0
  kNegativeParameter,  ///< a friction, gravity, or wall coefficient is negative
  kStepNotPositive,    ///< dt <= 0 or substeps < 1
  kWallTooStiff,       ///< h sqrt(k/J) >= 1: the substep is too long for the wall spring
};

//! A short English description of `error`.
[[nodiscard]] constexpr const char* to_string(PlantError error) noexcept {
  switch (error) {
    case PlantError::kNone: return "valid";
    case PlantError::kNotFinite: return "a plant parameter is not finite";
    case PlantError::kInertiaNotPositive: return "the inertia must be positive";
    case PlantError::kNegativeParameter: return "friction, gravity and wall coefficients must be >= 0";
    case PlantError::kStepNotPositive: return "dt must be positive and substeps >= 1";
    case PlantError::kWallTooStiff: return "the integration substep is too long for the wall stiffness";
  }
  return "unknown";
}

//! Which side of the wall angle is blocked.
enum class WallSide : std::uint8_t {
  kBelow = 0,  ///< the wall stops motion below theta_wall (the joint is pushed up while theta < theta_wall)
  kAbove,      ///< the wall stops motion above theta_wall
};

//! Physical parameters of the mock joint (SI units at the joint).
template <typename Scalar = double>
struct JointPlantParams {
  Scalar inertia = Scalar(0.025);      ///< J, kg m^2 (reflected motor + link)
  Scalar viscous = Scalar(0.05);       ///< b, Nm s/rad
  Scalar coulomb = Scalar(0.3);        ///< f_c, Nm (breakaway = sliding friction)
  Scalar gravity = Scalar(0);          ///< m g l, Nm (0: no gravity)
  Scalar gravity_offset = Scalar(0);   ///< rad, gravity torque is -m g l sin(theta + offset)
  Scalar wall_stiffness = Scalar(2e4); ///< k, Nm/rad (stiff ground)
  Scalar wall_damping = Scalar(20);    ///< d, Nm s/rad (about half critical for J = 0.025; acts only inside the wall)
  Scalar wall_angle = Scalar(0);       ///< theta_wall, rad
  WallSide wall_side = WallSide::kBelow;
  Scalar dt = Scalar(0.00025);         ///< s, one call of step() (the controller period)
  int substeps = 10;                   ///< integration substeps per call (h = dt / substeps)

  [[nodiscard]] PlantError validate() const noexcept {
    using std::isfinite;
    if (!isfinite(inertia) || !isfinite(viscous) || !isfinite(coulomb) || !isfinite(gravity) ||
        !isfinite(gravity_offset) || !isfinite(wall_stiffness) || !isfinite(wall_damping) || !isfinite(wall_angle) ||
        !isfinite(dt)) {
      return PlantError::kNotFinite;
    }
    if (!(inertia > Scalar(0))) return PlantError::kInertiaNotPositive;
    if (viscous < Scalar(0) || coulomb < Scalar(0) || gravity < Scalar(0) || wall_stiffness < Scalar(0) ||
        wall_damping < Scalar(0)) {
      return PlantError::kNegativeParameter;
    }
    if (!(dt > Scalar(0)) || substeps < 1) return PlantError::kStepNotPositive;
    const Scalar h = dt / static_cast<Scalar>(substeps);
    if (h * std::sqrt(wall_stiffness / inertia) >= Scalar(1) || h * wall_damping / inertia >= Scalar(1)) {
      return PlantError::kWallTooStiff;
    }
    return PlantError::kNone;
  }
};

//! The mock joint. Allocation-free; step() is noexcept and O(substeps).
template <typename Scalar = double>
class JointPlant {
 public:
  //! @param params validated parameters (see config_error())
  //! @param angle initial angle, rad; @param velocity initial velocity, rad/s
  explicit JointPlant(const JointPlantParams<Scalar>& params = {}, Scalar angle = Scalar(0),
                      Scalar velocity = Scalar(0)) noexcept
      : params_(params), error_(params.validate()), angle_(angle), velocity_(velocity) {}

  [[nodiscard]] PlantError config_error() const noexcept { return error_; }

  //! Switches the contact stop on or off (e.g. the ground during 6-10 s of Exp. 1).
  void set_wall(bool active) noexcept { wall_active_ = active; }
  [[nodiscard]] bool wall_active() const noexcept { return wall_active_; }

  //! Advances by dt with the motor torque `tau` (Nm) held constant (zero-order hold, as a D/A board does).
  //! A non-finite torque is treated as 0 (a real amplifier would fault).
  void step(Scalar tau) noexcept {
    if (error_ != PlantError::kNone) return;
    if (!std::isfinite(tau)) tau = Scalar(0);
    const JointPlantParams<Scalar>& p = params_;
    const Scalar h = p.dt / static_cast<Scalar>(p.substeps);
    const Scalar stick = h * p.coulomb / p.inertia;
    for (int i = 0; i < p.substeps; ++i) {
      Scalar other = tau - p.gravity * std::sin(angle_ + p.gravity_offset) + wall_torque();
      const Scalar v_star = velocity_ + h * other / p.inertia;
      if (std::fabs(v_star) <= stick) {
        velocity_ = Scalar(0);
      } else {
        const Scalar slip = v_star > Scalar(0) ? v_star - stick : v_star + stick;
        velocity_ = slip / (Scalar(1) + h * p.viscous / p.inertia);
      }
      angle_ += h * velocity_;  // semi-implicit: the new velocity moves the angle
    }
    time_ += p.dt;
  }

  [[nodiscard]] Scalar angle() const noexcept { return angle_; }        ///< rad
  [[nodiscard]] Scalar velocity() const noexcept { return velocity_; }  ///< rad/s
  [[nodiscard]] Scalar time() const noexcept { return time_; }          ///< s since construction
  //! The torque the wall exerts now, Nm (0 when off or not in contact).
  [[nodiscard]] Scalar wall_torque() const noexcept {
    if (!wall_active_) return Scalar(0);
    const JointPlantParams<Scalar>& p = params_;
    const Scalar penetration = p.wall_side == WallSide::kBelow ? p.wall_angle - angle_ : angle_ - p.wall_angle;
    if (penetration <= Scalar(0)) return Scalar(0);
    const Scalar sign = p.wall_side == WallSide::kBelow ? Scalar(1) : Scalar(-1);
    // Spring pushes out; the damper only resists, and never pulls the joint into the wall.
    Scalar torque = sign * p.wall_stiffness * penetration - p.wall_damping * velocity_;
    if (sign * torque < Scalar(0)) torque = Scalar(0);
    return torque;
  }
  [[nodiscard]] const JointPlantParams<Scalar>& params() const noexcept { return params_; }

 private:
  JointPlantParams<Scalar> params_;
  PlantError error_;
  Scalar angle_;
  Scalar velocity_;
  Scalar time_ = Scalar(0);
  bool wall_active_ = false;
};

}  // namespace arms::sim
