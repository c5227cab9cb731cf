// SPDX-License-Identifier: MIT
//! @file
//! Joint limits (angle, velocity, acceleration, torque) and the trajectory
//! modifier's settings, with validation that never throws or allocates.
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace arms {

//! Why a set of limits or settings was rejected. `kNone` means valid.
enum class ConfigError : std::uint8_t {
  kNone = 0,                      ///< valid
  kNotANumber,                    ///< a field is NaN
  kInfiniteRate,                  ///< a velocity or acceleration bound, the sample period or a weight is infinite
  kAngleRangeEmpty,               ///< angle_min >= angle_max
  kVelocityMinNotNegative,        ///< velocity_min >= 0
  kVelocityMaxNotPositive,        ///< velocity_max <= 0
  kAccelerationMinNotNegative,    ///< acceleration_min >= 0
  kAccelerationMaxNotPositive,    ///< acceleration_max <= 0
  kTorqueMaxNotPositive,          ///< torque_max <= 0 (torque_max may be +inf: no torque limit)
  kSamplePeriodNotPositive,       ///< sample period <= 0
  kSamplePeriodTooSmall,          ///< T^2 * |acceleration bound| underflows to a subnormal or zero
  kWeightNotPositive,             ///< a QP weight <= 0
  kBrakingHorizonTooLong,         ///< a full-speed stop takes more than kMaxBrakingSamples samples
  kBelowResolution,               ///< T^2 * |acceleration bound| is below kMinResolutionUlps ulps of the angle range
  kUnknownMode,                   ///< TrajectorySettings::mode is not a TrajectoryMode enumerator
  kNotConfigured,                 ///< a default-constructed component: no limits were given
  kWeightOutOfRange,              ///< a QP weight lies outside [kMinWeight, kMaxWeight]
  kMagnitudeTooLarge,             ///< a finite angle limit, T |v| or T^2 |a| exceeds kMaxMagnitude of the scalar type
};

//! A short English description of `error`, for logs and command-line tools.
[[nodiscard]] constexpr const char* to_string(ConfigError error) noexcept {
  switch (error) {
    case ConfigError::kNone: return "valid";
    case ConfigError::kNotANumber: return "a field is NaN";
    case ConfigError::kInfiniteRate: return "velocity/acceleration bounds, sample period and weights must be finite";
    case ConfigError::kAngleRangeEmpty: return "angle_min must be less than angle_max";
    case ConfigError::kVelocityMinNotNegative: return "velocity_min must be negative";
    case ConfigError::kVelocityMaxNotPositive: return "velocity_max must be positive";
    case ConfigError::kAccelerationMinNotNegative: return "acceleration_min must be negative";
    case ConfigError::kAccelerationMaxNotPositive: return "acceleration_max must be positive";
    case ConfigError::kTorqueMaxNotPositive: return "torque_max must be positive";
    case ConfigError::kSamplePeriodNotPositive: return "the sample period must be positive";
    case ConfigError::kSamplePeriodTooSmall: return "the sample period is so small that T^2 * acceleration underflows";
    case ConfigError::kWeightNotPositive: return "the QP weights w1, w2 must be positive";
    case ConfigError::kBrakingHorizonTooLong:
      return "a stop from full speed would take more than 10^6 samples (velocity/acceleration ratio too large for T)";
    case ConfigError::kBelowResolution:
      return "T^2 * acceleration is below the angle resolution of this floating-point type (use double or a larger T)";
    case ConfigError::kUnknownMode: return "unknown trajectory mode";
    case ConfigError::kNotConfigured: return "not configured (default-constructed)";
    case ConfigError::kWeightOutOfRange: return "the QP weights w1, w2 must lie in [1e-6, 1e6]";
    case ConfigError::kMagnitudeTooLarge:
      return "an angle limit, T * velocity or T^2 * acceleration is too large for the arithmetic of this floating-point type";
  }
  return "unknown error";
}

//! The longest stop (in samples) the angle-limit lookahead is asked to predict.
//! Bounds the lookahead horizon L so that it stays exact in `float`.
inline constexpr double kMaxBrakingSamples = 1.0e6;

//! How many ulps of the angle scale max(1, |angle_min|, |angle_max|) one
//! sample's largest velocity change T^2 |a| must span at least. Below it the
//! acceleration rows are rounding noise: the state's own velocity, a
//! difference of two angles, is only known to about one ulp of the angle.
//! In double this never binds in practice (about 1e-13 / T^2 rad/s^2). In
//! float on a +-pi joint it rejects |a| below about 24 rad/s^2 at T = 0.5 ms
//! and below about 600 rad/s^2 at T = 0.1 ms.
inline constexpr double kMinResolutionUlps = 16.0;

//! The smallest and largest QP weight TrajectorySettings::validate() accepts.
//! Only the ratio of the weights matters to the optimum; the bounds keep every
//! product the QP forms finite.
inline constexpr double kMinWeight = 1e-6;
inline constexpr double kMaxWeight = 1e6;

//! The largest finite angle limit, T |v| and T^2 |a| TrajectorySettings::validate()
//! accepts: sqrt(max) / 2^20 (about 1.7e13 in float, 1.3e148 in double). The
//! stop prediction of eq. (3) multiplies such a quantity by up to
//! (kMaxBrakingSamples + 2)^2 and the QP by up to 3 kMaxWeight: both stay far
//! from overflow.
template <typename Scalar>
[[nodiscard]] inline Scalar max_magnitude() noexcept {
  return std::sqrt(std::numeric_limits<Scalar>::max()) / Scalar(1048576);
}

//! Limits of one joint. All angles in rad, velocities in rad/s, accelerations
//! in rad/s^2, torque in Nm. An aggregate: `JointLimits<double>{-1, 1, -2, 2, -10, 10, 5}`.
//! @note A joint without angle limits (the ARMS wheel) uses angle_min = -inf,
//!       angle_max = +inf; the angle-limit filter is then skipped.
template <typename Scalar = double>
struct JointLimits {
  Scalar angle_min = -std::numeric_limits<Scalar>::infinity();  ///< rad
  Scalar angle_max = std::numeric_limits<Scalar>::infinity();   ///< rad
  Scalar velocity_min = Scalar(-1);                             ///< rad/s, < 0
  Scalar velocity_max = Scalar(1);                              ///< rad/s, > 0
  Scalar acceleration_min = Scalar(-1);                         ///< rad/s^2, < 0
  Scalar acceleration_max = Scalar(1);                          ///< rad/s^2, > 0
  Scalar torque_max = std::numeric_limits<Scalar>::infinity();  ///< Nm, > 0 (symmetric: |tau| <= torque_max)

  //! True when the joint has finite angle limits (step 2 applies).
  [[nodiscard]] constexpr bool has_angle_limits() const noexcept {
    return angle_min > -std::numeric_limits<Scalar>::infinity() ||
           angle_max < std::numeric_limits<Scalar>::infinity();
  }

  //! Checks the limits on their own (no sample period).
  [[nodiscard]] ConfigError validate() const noexcept {
    using std::isfinite;
    using std::isnan;
    if (isnan(angle_min) || isnan(angle_max) || isnan(velocity_min) || isnan(velocity_max) ||
        isnan(acceleration_min) || isnan(acceleration_max) || isnan(torque_max)) {
      return ConfigError::kNotANumber;
    }
    if (!isfinite(velocity_min) || !isfinite(velocity_max) || !isfinite(acceleration_min) ||
        !isfinite(acceleration_max)) {
      return ConfigError::kInfiniteRate;
    }
    if (!(angle_min < angle_max)) return ConfigError::kAngleRangeEmpty;
    if (!(velocity_min < Scalar(0))) return ConfigError::kVelocityMinNotNegative;
    if (!(velocity_max > Scalar(0))) return ConfigError::kVelocityMaxNotPositive;
    if (!(acceleration_min < Scalar(0))) return ConfigError::kAccelerationMinNotNegative;
    if (!(acceleration_max > Scalar(0))) return ConfigError::kAccelerationMaxNotPositive;
    if (!(torque_max > Scalar(0))) return ConfigError::kTorqueMaxNotPositive;
    return ConfigError::kNone;
  }

  //! The same limits in another scalar type.
  template <typename Other>
  [[nodiscard]] constexpr JointLimits<Other> cast() const noexcept {
    return {static_cast<Other>(angle_min),        static_cast<Other>(angle_max),
            static_cast<Other>(velocity_min),     static_cast<Other>(velocity_max),
            static_cast<Other>(acceleration_min), static_cast<Other>(acceleration_max),
            static_cast<Other>(torque_max)};
  }
};

//! Which per-joint trajectory modification TrajectorySettings selects.
enum class TrajectoryMode : std::uint8_t {
  kPaper = 0,    ///< the paper's eq. (1)-(3): step 1 QP, then step 2 angle-limit lookahead (the default)
  kNoOvershoot,  ///< beyond the paper: a target lookahead between steps 1 and 2 so that steps and
                 ///< steep ramps are not overshot (trajectory/target_lookahead.hpp)
};

//! The command-line spelling of `mode`: "paper" or "no-overshoot".
[[nodiscard]] constexpr const char* to_string(TrajectoryMode mode) noexcept {
  switch (mode) {
    case TrajectoryMode::kPaper: return "paper";
    case TrajectoryMode::kNoOvershoot: return "no-overshoot";
  }
  return "unknown";
}

//! Settings of the per-joint trajectory modification (paper eq. (1)-(3)).
template <typename Scalar = double>
struct TrajectorySettings {
  Scalar period = Scalar(0.0005);  ///< T, the sample period of the trajectory modification, s (ARMS: 0.5 ms)
  Scalar w1 = Scalar(1);           ///< weight of (e1 - e0)^2 in the QP objective, dimensionless, > 0
  Scalar w2 = Scalar(1);           ///< weight of (e2 - e1)^2 in the QP objective, dimensionless, > 0
  TrajectoryMode mode = TrajectoryMode::kPaper;  ///< kPaper (eq. (1)-(3), default) or kNoOvershoot (beyond the paper)

  //! Checks the settings and their combination with `limits`.
  [[nodiscard]] ConfigError validate(const JointLimits<Scalar>& limits) const noexcept {
    using std::isfinite;
    using std::isnan;
    if (const ConfigError e = limits.validate(); e != ConfigError::kNone) return e;
    if (isnan(period) || isnan(w1) || isnan(w2)) return ConfigError::kNotANumber;
    if (!isfinite(period) || !isfinite(w1) || !isfinite(w2)) return ConfigError::kInfiniteRate;
    if (!(period > Scalar(0))) return ConfigError::kSamplePeriodNotPositive;
    if (!(w1 > Scalar(0)) || !(w2 > Scalar(0))) return ConfigError::kWeightNotPositive;
    const auto weight_ok = [](Scalar w) noexcept {
      return w >= static_cast<Scalar>(kMinWeight) && w <= static_cast<Scalar>(kMaxWeight);
    };
    if (!weight_ok(w1) || !weight_ok(w2)) return ConfigError::kWeightOutOfRange;
    if (mode != TrajectoryMode::kPaper && mode != TrajectoryMode::kNoOvershoot) return ConfigError::kUnknownMode;
    const Scalar t2 = period * period;
    const Scalar smallest_acceleration = std::fmin(-limits.acceleration_min, limits.acceleration_max);
    {
      using std::fabs;
      const Scalar big = max_magnitude<Scalar>();
      const auto too_large = [big](Scalar x) noexcept { return std::isfinite(x) && !(fabs(x) <= big); };
      if (too_large(limits.angle_min) || too_large(limits.angle_max) || !(period * limits.velocity_max <= big) ||
          !(period * -limits.velocity_min <= big) || !(t2 * -limits.acceleration_min <= big) ||
          !(t2 * limits.acceleration_max <= big)) {
        return ConfigError::kMagnitudeTooLarge;
      }
    }
    // T^2 a must be a normal number, or the acceleration rows of the QP collapse to [0, 0].
    if (!(t2 * smallest_acceleration >= std::numeric_limits<Scalar>::min())) return ConfigError::kSamplePeriodTooSmall;
    // A stop from full speed takes about v / (T |a|) samples, after the one
    // accelerating sample eq. (3) predicts first; keep that horizon exact.
    const Scalar max_samples = static_cast<Scalar>(kMaxBrakingSamples);
    if (limits.velocity_max + period * limits.acceleration_max > max_samples * period * -limits.acceleration_min ||
        -limits.velocity_min - period * limits.acceleration_min > max_samples * period * limits.acceleration_max) {
      return ConfigError::kBrakingHorizonTooLong;
    }
    // Joints with angle limits: T^2 |a| must be resolvable next to the angle.
    if (limits.has_angle_limits()) {
      using std::fabs;
      Scalar scale = Scalar(1);
      if (isfinite(limits.angle_min)) scale = std::fmax(scale, fabs(limits.angle_min));
      if (isfinite(limits.angle_max)) scale = std::fmax(scale, fabs(limits.angle_max));
      const Scalar resolution = static_cast<Scalar>(kMinResolutionUlps) * std::numeric_limits<Scalar>::epsilon() * scale;
      if (t2 * smallest_acceleration < resolution) return ConfigError::kBelowResolution;
    }
    return ConfigError::kNone;
  }

  //! The joint's range R: the largest |angle| at which the smallest velocity
  //! change per sample, T^2 min(|amin|, amax), still spans kMinResolutionUlps
  //! ulps (R = T^2 min|a| / (kMinResolutionUlps eps), at most max_magnitude()).
  //! validate() requires every finite angle limit to lie within it; the
  //! trajectory modifier clamps commands into [-R, R] (kCommandOutOfRange),
  //! so a joint without one or both angle limits keeps finite, movable
  //! references: beyond R the rate limits are below the angle's rounding.
  //! Only meaningful for settings that validate.
  [[nodiscard]] Scalar range(const JointLimits<Scalar>& limits) const noexcept {
    const Scalar a = std::fmin(-limits.acceleration_min, limits.acceleration_max);
    const Scalar r = period * period * a /
                     (static_cast<Scalar>(kMinResolutionUlps) * std::numeric_limits<Scalar>::epsilon());
    return std::fmin(r, max_magnitude<Scalar>());
  }
};

using JointLimitsd = JointLimits<double>;
using JointLimitsf = JointLimits<float>;
using TrajectorySettingsd = TrajectorySettings<double>;
using TrajectorySettingsf = TrajectorySettings<float>;

}  // namespace arms
