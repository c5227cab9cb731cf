// SPDX-License-Identifier: MIT
//! @file
//! Wheeled locomotion of ARMS as a tricycle: the active wheel at the tip of
//! Arm 1, steered by theta13 and driven by theta_w, and the two passive wheels
//! on the torso (paper Sec. II, "wheeled driving ... with the active and
//! passive wheels"). Body twist (v, omega) <-> steering angle, theta13 and
//! wheel rotation rate, with Table I's theta13 range and wheel speed limit.
//!
//! ## Model (frame A: origin at the midpoint of the passive wheels' axle, x forward, y left, on the ground)
//! No lateral slip of the passive wheels: A moves along x_A only, twist (v, 0, omega).
//! The active wheel's contact point C = (a, b) then moves at
//! @code
//!   c_dot = (v - omega b,  omega a)                       (rigid body, in A)
//!   no slip of the active wheel:  c_dot = r w (cos delta, sin delta)
//!   inverse:  delta = atan2(omega a, v - omega b) (mod pi),  w = +-|c_dot| / r
//!   forward:  omega = r w sin(delta) / a,  v = r w cos(delta) + b omega
//!   theta13 = steering_sign delta + steering_offset
//! @endcode
//! delta is the wheel's rolling direction in A, from x_A towards y_A; w > 0
//! rolls the wheel along +(cos delta, sin delta). The instantaneous centre of
//! rotation is (0, v / omega): on the passive axle, and on the active wheel's
//! axle line because c_dot is perpendicular to C - ICR = (a, b - v / omega).
//!
//! ## Steering beyond +-90 deg (proof sketch of the choice)
//! (delta, w) and (delta + k pi, (-1)^k w) give the same contact velocity for
//! every integer k. The candidates considered are k = -3..3 around the canonical
//! delta_0 in [-pi/2, pi/2]; the one whose theta13 is inside
//! [steering_min, steering_max] and whose delta is nearest `previous_steering`
//! is taken (ties: the smaller |k|, i.e. rolling forward first). So with
//! Table I's +-180 deg, offset 0 and previous = 0 the wheel steers within
//! +-90 deg and reverses its rotation to back up; a wheel already turned past
//! 90 deg (previous near +-pi) keeps turning there instead of swinging the
//! steering joint through 180 deg at 14.97 rad/s. Because a valid geometry has
//! |steering_offset| <= pi and limits inside [-2 pi, 2 pi], every theta13 the
//! joint can reach is some candidate: if none is inside the limits, none exists.
//!
//! ## Limits (clamp and report)
//! * No candidate inside the steering limits: theta13 is clamped into them
//!   (the candidate nearest the range), the wheel rate is the requested
//!   contact velocity projected on the reachable rolling direction, the
//!   realised twist is forward() of that (status kSteeringLimit).
//! * |w| above wheel_rate_max (Table I: 62.83 rad/s): w is clamped and the
//!   realised twist is the requested one scaled by the same factor, so the
//!   path's curvature (and the steering) is kept (status kWheelSpeedLimit).
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "arms/detail/exact_compare.hpp"
#include "arms/robot/arms_joints.hpp"

namespace arms::robot {

//! Why a TricycleGeometry was rejected. `kNone` means valid.
enum class TricycleError : std::uint8_t {
  kNone = 0,              ///< valid
  kNotFinite,             ///< a length, the offset or a steering limit is NaN or infinite (wheel_rate_max NaN)
  kRadiusNotPositive,     ///< wheel_radius <= 0
  kContactOnAxle,         ///< contact_x == 0: the active wheel on the passive axle line cannot produce yaw
  kTrackNotPositive,      ///< track_width <= 0
  kSignNotUnit,           ///< steering_sign is not +1 or -1
  kOffsetTooLarge,        ///< |steering_offset| > pi
  kSteeringRangeEmpty,    ///< steering_min >= steering_max
  kSteeringRangeTooWide,  ///< a steering limit outside [-2 pi, 2 pi]
  kRateMaxNotPositive,    ///< wheel_rate_max <= 0 (+inf: no limit)
};

//! A short English description of `error`, for logs and command-line tools.
[[nodiscard]] constexpr const char* to_string(TricycleError error) noexcept {
  switch (error) {
    case TricycleError::kNone: return "valid";
    case TricycleError::kNotFinite: return "a length, the steering offset or a steering limit is not finite";
    case TricycleError::kRadiusNotPositive: return "wheel_radius must be positive";
    case TricycleError::kContactOnAxle: return "contact_x must be nonzero (the active wheel is on the passive axle)";
    case TricycleError::kTrackNotPositive: return "track_width must be positive";
    case TricycleError::kSignNotUnit: return "steering_sign must be +1 or -1";
    case TricycleError::kOffsetTooLarge: return "|steering_offset| must be at most pi";
    case TricycleError::kSteeringRangeEmpty: return "steering_min must be less than steering_max";
    case TricycleError::kSteeringRangeTooWide: return "the steering limits must lie inside [-2 pi, 2 pi]";
    case TricycleError::kRateMaxNotPositive: return "wheel_rate_max must be positive";
  }
  return "unknown error";
}

//! Geometry of the tricycle. An aggregate; the defaults are the ARMS values,
//! ASSUMED where the paper gives none (see each field).
template <typename Scalar = double>
struct TricycleGeometry {
  //! m, > 0. Assumed 0.06 m, as arms_arm1() and docs/kinematics.md.
  Scalar wheel_radius = Scalar(0.06);
  //! Active wheel's ground contact ahead of the passive axle midpoint, m, != 0. ASSUMED 0.40 m: Arm 1 is
  //! mounted at x_B = 0.20 m (arms_arm1()), the passive wheels are taken at the rear, x_B = -0.15 m, and the
  //! driving posture puts the wheel about 0.05 m ahead of the mount. It depends on theta11/theta12:
  //! recompute it from WheelArm::fk() for the posture actually driven.
  Scalar contact_x = Scalar(0.40);
  //! Contact point's lateral offset (y left), m. Assumed 0: Arm 1 in the torso's mid-plane.
  Scalar contact_y = Scalar(0);
  //! Distance between the passive wheels' contact points, m, > 0. ASSUMED 0.30 m (only reported speeds use it).
  Scalar track_width = Scalar(0.30);
  //! +1 or -1: theta13 = steering_sign delta + steering_offset. Assumed +1 (arms_arm1()'s axis sign, shank
  //! vertical, where the wheel heading equals phi13; a tilted shank s gives atan2(sin phi, cos phi cos s)).
  Scalar steering_sign = Scalar(1);
  Scalar steering_offset = Scalar(0);  ///< theta13 at delta = 0, rad, |.| <= pi. Assumed 0.
  Scalar steering_min = static_cast<Scalar>(arms_joint(Joint::kTheta13).limits.angle_min);  ///< theta13, rad (Table I)
  Scalar steering_max = static_cast<Scalar>(arms_joint(Joint::kTheta13).limits.angle_max);  ///< theta13, rad (Table I)
  //! |theta_w dot| limit, rad/s, > 0 (may be +inf). Table I: 62.83 rad/s (3.77 m/s at r = 0.06 m).
  Scalar wheel_rate_max = static_cast<Scalar>(arms_joint(Joint::kWheel).limits.velocity_max);

  //! Checks every field; never throws or allocates.
  [[nodiscard]] TricycleError validate() const noexcept {
    using std::isfinite;
    constexpr Scalar pi = Scalar(3.14159265358979323846);
    if (!isfinite(wheel_radius) || !isfinite(contact_x) || !isfinite(contact_y) || !isfinite(track_width) ||
        !isfinite(steering_sign) || !isfinite(steering_offset) || !isfinite(steering_min) ||
        !isfinite(steering_max) || std::isnan(wheel_rate_max)) {
      return TricycleError::kNotFinite;
    }
    if (!(wheel_radius > Scalar(0))) return TricycleError::kRadiusNotPositive;
    if (arms::detail::exactly_equal(contact_x, Scalar(0))) return TricycleError::kContactOnAxle;
    if (!(track_width > Scalar(0))) return TricycleError::kTrackNotPositive;
    if (!arms::detail::exactly_equal(steering_sign, Scalar(1)) && !arms::detail::exactly_equal(steering_sign, Scalar(-1))) {
      return TricycleError::kSignNotUnit;
    }
    if (std::fabs(steering_offset) > pi) return TricycleError::kOffsetTooLarge;
    if (!(steering_min < steering_max)) return TricycleError::kSteeringRangeEmpty;
    if (steering_min < Scalar(-2) * pi || steering_max > Scalar(2) * pi) return TricycleError::kSteeringRangeTooWide;
    if (!(wheel_rate_max > Scalar(0))) return TricycleError::kRateMaxNotPositive;
    return TricycleError::kNone;
  }

  //! The same geometry in another scalar type.
  template <typename Other>
  [[nodiscard]] constexpr TricycleGeometry<Other> cast() const noexcept {
    return {static_cast<Other>(wheel_radius),    static_cast<Other>(contact_x),     static_cast<Other>(contact_y),
            static_cast<Other>(track_width),     static_cast<Other>(steering_sign), static_cast<Other>(steering_offset),
            static_cast<Other>(steering_min),    static_cast<Other>(steering_max),  static_cast<Other>(wheel_rate_max)};
  }
};

//! Outcome of Tricycle::inverse(). The command is always inside the limits and never NaN.
enum class TricycleStatus : std::uint8_t {
  kOk = 0,           ///< the requested twist is realised exactly (to rounding)
  kWheelSpeedLimit,  ///< |wheel rate| clamped to wheel_rate_max; the twist is scaled down, curvature kept
  kSteeringLimit,    ///< no equivalent steering angle inside the theta13 limits: theta13 clamped
                     ///< (speed_limited tells whether the wheel rate was clamped as well)
  kInvalidInput,     ///< v, omega or previous_steering NaN/infinite: wheel stopped, steering held
};

//! A short English description of `status`, for logs and command-line tools.
[[nodiscard]] constexpr const char* to_string(TricycleStatus status) noexcept {
  switch (status) {
    case TricycleStatus::kOk: return "ok";
    case TricycleStatus::kWheelSpeedLimit: return "wheel speed limited";
    case TricycleStatus::kSteeringLimit: return "steering limited";
    case TricycleStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

//! The wheel command for a body twist, with what was actually realised.
template <typename Scalar = double>
struct TricycleCommand {
  Scalar steering = Scalar(0);       ///< delta, the kinematic steering angle (rolling direction in A), rad
  Scalar theta13 = Scalar(0);        ///< steering joint command, rad, inside [steering_min, steering_max]
  Scalar wheel_rate = Scalar(0);     ///< theta_w dot, rad/s, |.| <= wheel_rate_max (> 0 rolls along delta)
  Scalar passive_left = Scalar(0);   ///< ground speed of the left passive wheel (y = +track/2), m/s
  Scalar passive_right = Scalar(0);  ///< ground speed of the right passive wheel (y = -track/2), m/s
  Scalar v = Scalar(0);              ///< realised forward speed of the axle midpoint, m/s
  Scalar omega = Scalar(0);          ///< realised yaw rate, rad/s
  Scalar speed_scale = Scalar(1);    ///< wheel_rate_max / |requested rate| when clamped, else 1
  TricycleStatus status = TricycleStatus::kOk;
  bool steering_held = false;    ///< zero twist (or invalid input): the steering angle kept from `previous_steering`
  bool reversed = false;         ///< the chosen delta is outside [-pi/2, pi/2] (rotation reversed w.r.t. delta_0)
  bool steering_limited = false;  ///< theta13 clamped into its limits
  bool speed_limited = false;     ///< wheel rate clamped to wheel_rate_max
};

//! The body twist of the axle midpoint: forward speed and yaw rate.
template <typename Scalar = double>
struct BodyTwist {
  Scalar v = Scalar(0);      ///< m/s, along x_A
  Scalar omega = Scalar(0);  ///< rad/s, about z (counter-clockwise seen from above)
};

//! Tricycle kinematics of ARMS's wheeled driving. Per-sample calls are noexcept and allocation-free.
template <typename Scalar = double>
class Tricycle {
 public:
  using Geometry = TricycleGeometry<Scalar>;
  using Command = TricycleCommand<Scalar>;
  using Twist = BodyTwist<Scalar>;

  Tricycle() = default;
  //! @param geometry checked by the caller with geometry.validate() (not re-checked per sample)
  explicit Tricycle(const Geometry& geometry) noexcept : g_(geometry) {}

  [[nodiscard]] const Geometry& geometry() const noexcept { return g_; }

  //! theta13 for a kinematic steering angle delta (rad): steering_sign delta + steering_offset.
  [[nodiscard]] Scalar joint_from_steering(Scalar delta) const noexcept {
    return g_.steering_sign * delta + g_.steering_offset;
  }
  //! The kinematic steering angle delta (rad) for a theta13 (rad).
  [[nodiscard]] Scalar steering_from_joint(Scalar theta13) const noexcept {
    return g_.steering_sign * (theta13 - g_.steering_offset);
  }

  //! Body twist from the wheel's steering and rotation rate (no slip of any wheel).
  //! @param delta kinematic steering angle, rad
  //! @param wheel_rate theta_w dot, rad/s
  [[nodiscard]] Twist forward(Scalar delta, Scalar wheel_rate) const noexcept {
    const Scalar u = g_.wheel_radius * wheel_rate;
    const Scalar omega = u * std::sin(delta) / g_.contact_x;
    return {u * std::cos(delta) + g_.contact_y * omega, omega};
  }

  //! Body twist from the steering joint angle theta13 (rad) and the wheel rate (rad/s).
  [[nodiscard]] Twist forward_joint(Scalar theta13, Scalar wheel_rate) const noexcept {
    return forward(steering_from_joint(theta13), wheel_rate);
  }

  //! Steering, theta13 and wheel rate that realise the body twist (v, omega), clamped into the limits.
  //! @param v forward speed of the passive axle midpoint, m/s
  //! @param omega yaw rate, rad/s
  //! @param previous_steering the present kinematic steering angle delta, rad: kept at zero twist, and the
  //!        equivalent angle nearest to it is chosen (see the file comment)
  [[nodiscard]] Command inverse(Scalar v, Scalar omega, Scalar previous_steering = Scalar(0)) const noexcept {
    using std::fabs;
    Command out;
    if (!std::isfinite(v) || !std::isfinite(omega) || !std::isfinite(previous_steering)) {
      hold(out, std::isfinite(previous_steering) ? previous_steering : Scalar(0));
      out.v = Scalar(0);
      out.omega = Scalar(0);
      out.status = TricycleStatus::kInvalidInput;
      return out;
    }
    // Requested contact velocity in A.
    const Scalar cx = v - omega * g_.contact_y;
    const Scalar cy = omega * g_.contact_x;
    if (arms::detail::exactly_equal(cx, Scalar(0)) && arms::detail::exactly_equal(cy, Scalar(0))) {
      // Zero twist (a != 0 makes this v = omega = 0): any steering is exact; keep the present one.
      hold(out, previous_steering);
      out.v = v;
      out.omega = omega;
      out.status = out.steering_limited ? TricycleStatus::kSteeringLimit : TricycleStatus::kOk;
      return out;
    }
    const Scalar speed = std::hypot(cx, cy) / g_.wheel_radius;
    // Canonical representative in [-pi/2, pi/2]: atan2 with a nonnegative x argument.
    const bool back = cx < Scalar(0);
    const Scalar delta0 = back ? std::atan2(-cy, -cx) : std::atan2(cy, cx);
    const Scalar rate0 = back ? -speed : speed;

    // Candidates delta0 + k pi, k = -3..3: inside the limits and nearest previous_steering.
    int best_k = 0;
    Scalar best_cost = std::numeric_limits<Scalar>::infinity();
    bool found = false;
    int near_k = 0;  // nearest to the range when none is inside
    Scalar near_gap = std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < 7; ++i) {
      const int k = (i + 1) / 2 * (i % 2 == 1 ? 1 : -1);  // 0, 1, -1, 2, -2, 3, -3: smaller |k| first
      const Scalar delta = delta0 + static_cast<Scalar>(k) * kPi;
      const Scalar q = joint_from_steering(delta);
      if (q >= g_.steering_min && q <= g_.steering_max) {
        const Scalar cost = fabs(delta - previous_steering);
        if (cost < best_cost) {
          best_cost = cost;
          best_k = k;
          found = true;
        }
      } else {
        const Scalar gap = q < g_.steering_min ? g_.steering_min - q : q - g_.steering_max;
        if (gap < near_gap) {
          near_gap = gap;
          near_k = k;
        }
      }
    }
    Scalar rate;
    Twist realised{v, omega};
    if (found) {
      out.steering = delta0 + static_cast<Scalar>(best_k) * kPi;
      out.theta13 = joint_from_steering(out.steering);
      rate = (best_k % 2 == 0) ? rate0 : -rate0;
      out.reversed = fabs(out.steering) > kPi / Scalar(2);
    } else {
      const Scalar q = joint_from_steering(delta0 + static_cast<Scalar>(near_k) * kPi);
      out.theta13 = clamp(q);
      out.steering = steering_from_joint(out.theta13);
      // Project the requested contact velocity on the reachable rolling direction.
      rate = (cx * std::cos(out.steering) + cy * std::sin(out.steering)) / g_.wheel_radius;
      out.reversed = fabs(out.steering) > kPi / Scalar(2);
      out.steering_limited = true;
      realised = forward(out.steering, rate);
    }
    if (fabs(rate) > g_.wheel_rate_max) {
      out.speed_scale = g_.wheel_rate_max / fabs(rate);
      rate = std::copysign(g_.wheel_rate_max, rate);
      realised.v *= out.speed_scale;
      realised.omega *= out.speed_scale;
      out.speed_limited = true;
    }
    out.wheel_rate = rate;
    out.v = realised.v;
    out.omega = realised.omega;
    passive(out);
    out.status = out.steering_limited ? TricycleStatus::kSteeringLimit
                 : out.speed_limited  ? TricycleStatus::kWheelSpeedLimit
                                      : TricycleStatus::kOk;
    return out;
  }

  //! inverse() of a BodyTwist.
  [[nodiscard]] Command inverse(const Twist& twist, Scalar previous_steering = Scalar(0)) const noexcept {
    return inverse(twist.v, twist.omega, previous_steering);
  }

 private:
  static constexpr Scalar kPi = Scalar(3.14159265358979323846);

  [[nodiscard]] Scalar clamp(Scalar q) const noexcept {
    return q < g_.steering_min ? g_.steering_min : (q > g_.steering_max ? g_.steering_max : q);
  }

  //! Wheel stopped, steering kept at `previous` (clamped into the limits).
  void hold(Command& out, Scalar previous) const noexcept {
    const Scalar q = joint_from_steering(previous);
    out.theta13 = clamp(q);
    out.steering_limited = !arms::detail::exactly_equal(out.theta13, q);  // the clamp acted
    out.steering = out.steering_limited ? steering_from_joint(out.theta13) : previous;
    out.wheel_rate = Scalar(0);
    out.steering_held = true;
    out.reversed = std::fabs(out.steering) > kPi / Scalar(2);
    out.passive_left = Scalar(0);
    out.passive_right = Scalar(0);
  }

  void passive(Command& out) const noexcept {
    const Scalar half = g_.track_width / Scalar(2);
    out.passive_left = out.v - out.omega * half;
    out.passive_right = out.v + out.omega * half;
  }

  Geometry g_{};
};

using TricycleGeometryd = TricycleGeometry<double>;
using TricycleGeometryf = TricycleGeometry<float>;
using TricycleCommandd = TricycleCommand<double>;
using TricycleCommandf = TricycleCommand<float>;
using BodyTwistd = BodyTwist<double>;
using BodyTwistf = BodyTwist<float>;
using Tricycled = Tricycle<double>;
using Tricyclef = Tricycle<float>;

}  // namespace arms::robot
