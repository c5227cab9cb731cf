// SPDX-License-Identifier: MIT
//! @file
//! Scenarios as data: keyframes of the four arms' position commands alpha_i^cmd (torso frame) and of
//! the wheel rate in time, validated as they are added, and their concatenation. The paper's motion
//! generator "is designed prior to experiments according to experimental scenarios" (Sec. III): this
//! is that design, stored as data. Its CSV form is scenario_csv.hpp, its real-time interpolation
//! scenario_sampler.hpp, the generators of the paper's configurations generators.hpp.
//!
//! ## Channels
//! A keyframe holds a time t (s) and 14 channel values (channel::): Arm 1's wheel centre (m, torso
//! frame) and wheel heading (rad, kinematics::WheelTarget::heading), the feet of Arms 2 and 3 and
//! Arm 4's end-effector point (m, torso frame), and the wheel rate theta_w dot (rad/s).
//!
//! ## What a Scenario holds (checked by add())
//! Keyframes that are finite, strictly increasing in time, with |t| and every |value| at most
//! kKeyframeMagnitudeMax = 1e150 and every channel's secant slope |y_k - y_{k-1}| / (t_k - t_{k-1}) at
//! most kKeyframeSlopeMax = 1e150 (units per s). No physical scenario comes near either bound; they
//! make every quantity the sampler derives finite (scenario_sampler.hpp has the proof sketch): time
//! steps and value differences (<= 2e150), slopes and tangents (<= 3e150), the Hermite sums, and the
//! wheel angle's integral (<= |rate| x duration <= 4e300 < 1.8e308). Keyframes a finite double can
//! hold but those bounds refuse (0 to 1e308 in 1e-10 s) are refused with a named error, never
//! sampled as NaN or infinity.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "arms/detail/exact_compare.hpp"
#include "arms/robot/robot_command.hpp"

namespace arms::motion {

//! Interpolated channels of a keyframe (every column but t).
inline constexpr std::size_t kChannelCount = 14;

//! Channel indices into Keyframe::value.
namespace channel {
inline constexpr std::size_t kArm1 = 0;        ///< a1x, a1y, a1z: Arm 1's wheel centre, m
inline constexpr std::size_t kHeading = 3;     ///< a1h: the wheel heading, rad
inline constexpr std::size_t kArm2 = 4;        ///< a2x, a2y, a2z, m
inline constexpr std::size_t kArm3 = 7;        ///< a3x, a3y, a3z, m
inline constexpr std::size_t kArm4 = 10;       ///< a4x, a4y, a4z, m
inline constexpr std::size_t kWheelRate = 13;  ///< wheel_rate, rad/s
}  // namespace channel

//! The largest |t| (s) and |value| (m, rad or rad/s) a keyframe may hold (file comment).
inline constexpr double kKeyframeMagnitudeMax = 1e150;
//! The largest secant slope |y_k - y_{k-1}| / (t_k - t_{k-1}) of a channel between two keyframes,
//! per s (file comment).
inline constexpr double kKeyframeSlopeMax = 1e150;

//! One keyframe: a time and the 14 channel values (units per channel::).
struct Keyframe {
  double t = 0.0;                               ///< s
  std::array<double, kChannelCount> value{};    ///< in column order a1x ... wheel_rate

  //! The keyframe of a command: its arm targets (the wheel angle is not stored: it is integrated).
  //! @param time s  @param wheel_rate rad/s
  [[nodiscard]] static Keyframe from_command(double time, const robot::RobotCommand<double>& command,
                                             double wheel_rate) noexcept {
    Keyframe k;
    k.t = time;
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<std::size_t>(i);
      k.value[channel::kArm1 + u] = command.arm1.position[i];
      k.value[channel::kArm2 + u] = command.arm2[i];
      k.value[channel::kArm3 + u] = command.arm3[i];
      k.value[channel::kArm4 + u] = command.arm4[i];
    }
    k.value[channel::kHeading] = command.arm1.heading;
    k.value[channel::kWheelRate] = wheel_rate;
    return k;
  }

  //! Arm `arm` (1..4)'s point, m (Arm 1: the wheel centre).
  [[nodiscard]] Eigen::Vector3d point(int arm) const noexcept {
    const std::size_t base = arm == 1 ? channel::kArm1 : (arm == 2 ? channel::kArm2 : (arm == 3 ? channel::kArm3 : channel::kArm4));
    return {value[base], value[base + 1], value[base + 2]};
  }

  [[nodiscard]] bool finite() const noexcept {
    if (!std::isfinite(t)) return false;
    for (const double v : value) {
      if (!std::isfinite(v)) return false;
    }
    return true;
  }

  //! Exactly the same time and values (a written and re-read scenario compares equal: the CSV round trip is exact).
  [[nodiscard]] bool operator==(const Keyframe& other) const noexcept {
    return arms::detail::exactly_equal(t, other.t) && value == other.value;
  }
  [[nodiscard]] bool operator!=(const Keyframe& other) const noexcept { return !(*this == other); }
};

//! Why a keyframe could not be added to a Scenario.
enum class KeyframeError : std::uint8_t {
  kNone = 0,            ///< added
  kNotFinite,           ///< t or a value is NaN or infinite
  kTimeNotIncreasing,   ///< t <= the last keyframe's time
  kOutOfRange,          ///< |t| or a |value| is beyond kKeyframeMagnitudeMax
  kSlopeTooLarge,       ///< a channel changes faster than kKeyframeSlopeMax per s from the last keyframe
};

//! A short English description of `error`.
[[nodiscard]] constexpr const char* to_string(KeyframeError error) noexcept {
  switch (error) {
    case KeyframeError::kNone: return "added";
    case KeyframeError::kNotFinite: return "time or value not finite";
    case KeyframeError::kTimeNotIncreasing: return "time not increasing";
    case KeyframeError::kOutOfRange: return "time or value beyond 1e150";
    case KeyframeError::kSlopeTooLarge: return "value changes faster than 1e150 per second from the previous keyframe";
  }
  return "unknown error";
}

//! A validated, time-ordered list of keyframes (at least one for a Sampler).
class Scenario {
 public:
  //! Appends `keyframe` if check() accepts it; else leaves the scenario unchanged.
  [[nodiscard]] KeyframeError add(const Keyframe& keyframe) {
    const KeyframeError e = check(keyframe);
    if (e == KeyframeError::kNone) keyframes_.push_back(keyframe);
    return e;
  }

  //! Whether `keyframe` may follow the last keyframe (the file comment's rules, in this order: finite,
  //! later, within the magnitude bound, within the slope bound), kNone if so.
  //! @param field if not null, receives the first offending field: 0 for t, 1 + c for channel c
  //!        (the CSV column minus one), 0 as well when the error is kNone
  [[nodiscard]] KeyframeError check(const Keyframe& keyframe, std::size_t* field = nullptr) const noexcept {
    std::size_t where = 0;
    const KeyframeError e = check_at(keyframe, where);
    if (field != nullptr) *field = where;
    return e;
  }

  [[nodiscard]] const std::vector<Keyframe>& keyframes() const noexcept { return keyframes_; }
  [[nodiscard]] std::size_t size() const noexcept { return keyframes_.size(); }
  [[nodiscard]] bool empty() const noexcept { return keyframes_.empty(); }
  //! First keyframe's time, s (0 when empty).
  [[nodiscard]] double start_time() const noexcept { return keyframes_.empty() ? 0.0 : keyframes_.front().t; }
  //! Last keyframe's time, s (0 when empty).
  [[nodiscard]] double end_time() const noexcept { return keyframes_.empty() ? 0.0 : keyframes_.back().t; }
  [[nodiscard]] double duration() const noexcept { return end_time() - start_time(); }
  [[nodiscard]] const Keyframe& front() const noexcept { return keyframes_.front(); }
  [[nodiscard]] const Keyframe& back() const noexcept { return keyframes_.back(); }
  void clear() noexcept { keyframes_.clear(); }

  [[nodiscard]] bool operator==(const Scenario& other) const noexcept { return keyframes_ == other.keyframes_; }

 private:
  [[nodiscard]] KeyframeError check_at(const Keyframe& k, std::size_t& field) const noexcept {
    field = 0;
    if (!std::isfinite(k.t)) return KeyframeError::kNotFinite;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      field = 1 + c;
      if (!std::isfinite(k.value[c])) return KeyframeError::kNotFinite;
    }
    field = 0;
    if (!keyframes_.empty() && !(k.t > keyframes_.back().t)) return KeyframeError::kTimeNotIncreasing;
    if (!(std::fabs(k.t) <= kKeyframeMagnitudeMax)) return KeyframeError::kOutOfRange;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      field = 1 + c;
      if (!(std::fabs(k.value[c]) <= kKeyframeMagnitudeMax)) return KeyframeError::kOutOfRange;
    }
    field = 0;
    if (keyframes_.empty()) return KeyframeError::kNone;
    // Both times within 1e150: h is finite and > 0; each difference is finite (<= 2e150). The slope is
    // computed exactly as the sampler computes its secants, so the sampler sees the value checked here.
    const Keyframe& last = keyframes_.back();
    const double h = k.t - last.t;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      field = 1 + c;
      if (!(std::fabs((k.value[c] - last.value[c]) / h) <= kKeyframeSlopeMax)) return KeyframeError::kSlopeTooLarge;
    }
    field = 0;
    return KeyframeError::kNone;
  }

  std::vector<Keyframe> keyframes_;
};

//! Why two scenarios could not be concatenated.
enum class ConcatError : std::uint8_t {
  kNone = 0,         ///< joined
  kEmpty,            ///< one of the scenarios has no keyframe
  kGapInvalid,       ///< gap NaN, infinite or negative
  kDiscontinuous,    ///< gap 0 but b does not start where a ends (some channel differs by more than the tolerance)
  kKeyframeRefused,  ///< a shifted keyframe of b is refused by Scenario::add() (time beyond 1e150, or a
                     ///< slope across the joint beyond 1e150 per s: a gap too short for the jump)
};

//! A short English description of `error`.
[[nodiscard]] constexpr const char* to_string(ConcatError error) noexcept {
  switch (error) {
    case ConcatError::kNone: return "joined";
    case ConcatError::kEmpty: return "a scenario has no keyframe";
    case ConcatError::kGapInvalid: return "the gap must be finite and >= 0";
    case ConcatError::kDiscontinuous: return "gap 0 but the second scenario does not start where the first ends";
    case ConcatError::kKeyframeRefused: return "a shifted keyframe breaks a keyframe bound (time or slope beyond 1e150)";
  }
  return "unknown error";
}

//! `b` appended to `a` in time: b's keyframes shifted to start `gap` s after a's last keyframe.
//! gap > 0: the interpolation moves from a's last to b's first keyframe in `gap` s (a hold when they are equal,
//! which also makes the velocity zero at both; generators end and start at rest in the same posture).
//! gap == 0: b's first keyframe must equal a's last (each channel within `tolerance`, m / rad / rad/s) and
//! is merged into it.
//! @param out receives the result (may alias neither a nor b)
[[nodiscard]] inline ConcatError concatenate(const Scenario& a, const Scenario& b, double gap, Scenario& out,
                                             double tolerance = 1e-12) {
  if (a.empty() || b.empty()) return ConcatError::kEmpty;
  if (!std::isfinite(gap) || gap < 0.0) return ConcatError::kGapInvalid;
  const bool merge = arms::detail::exactly_equal(gap, 0.0);  // the documented exact case
  if (merge) {
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      if (!(std::fabs(a.back().value[c] - b.front().value[c]) <= tolerance)) return ConcatError::kDiscontinuous;
    }
  }
  Scenario joined = a;
  const double shift = a.end_time() + gap - b.start_time();
  for (std::size_t i = merge ? 1 : 0; i < b.size(); ++i) {
    Keyframe k = b.keyframes()[i];
    k.t += shift;
    KeyframeError e = joined.add(k);
    if (e == KeyframeError::kTimeNotIncreasing) {
      // A shift that rounds two times together (absurdly long scenarios): keep strict increase.
      k.t = std::nextafter(joined.end_time(), std::numeric_limits<double>::infinity());
      e = joined.add(k);
    }
    if (e != KeyframeError::kNone) return ConcatError::kKeyframeRefused;
  }
  out = std::move(joined);
  return ConcatError::kNone;
}

}  // namespace arms::motion
