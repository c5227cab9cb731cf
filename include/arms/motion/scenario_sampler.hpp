// SPDX-License-Identifier: MIT
//! @file
//! The real-time sampler of a Scenario (scenario.hpp): smooth interpolation of the keyframes into
//! robot::RobotCommand, noexcept and allocation-free per sample.
//!
//! ## Interpolation (why this one)
//! Each of the 14 channels is a piecewise cubic Hermite curve through its keyframe
//! values, so position and velocity are continuous everywhere (C1). The tangents are
//! the monotone PCHIP ones of Fritsch and Carlson in the Brodlie weighted-harmonic-
//! mean form: at an interior keyframe k with secants d_{k-1}, d_k and intervals h_{k-1}, h_k,
//! @code
//!   m_k = 0                                          if d_{k-1} d_k <= 0
//!   m_k = (w1 + w2) / (w1 / d_{k-1} + w2 / d_k),     w1 = 2 h_k + h_{k-1},  w2 = h_k + 2 h_{k-1}
//! @endcode
//! and m = 0 at the first and last keyframe (the scenario starts and ends at rest).
//! Guarantees (proof sketch): with d_{k-1}, d_k of one sign, m_k lies between 0 and
//! (1 + w2/w1) d_{k-1} <= 3 d_{k-1} and likewise <= 3 d_k, so every segment meets
//! Fritsch-Carlson's sufficient condition 0 <= m/d <= 3 and is monotone; a segment
//! with d = 0 has zero end tangents and is constant. Hence no channel overshoots its
//! two neighbouring keyframes: each sample lies in the box spanned by the two keyframes
//! around it, which keeps the commands near the reachable keyframes (a plain cubic
//! spline or Catmull-Rom can swing a foot below the ground or out of the workspace).
//! Three equally sloped keyframes give m = d, so constant-velocity stretches (a stance
//! foot moving backwards at the body speed) are reproduced exactly, not just approximately.
//! Keyframe values are reproduced bit for bit (the basis is exactly 1, 0, 0, 0 there).
//! Before the first keyframe the first is held, after the last the last is held.
//!
//! ## Wheel angle
//! theta_w^cmd(t) = initial_wheel_angle + the exact integral from the first keyframe of
//! the interpolated wheel rate: closed form per cubic segment (the integrated Hermite
//! basis), accumulated at the keyframes in double at construction. Outside the keyframes
//! the held rate keeps integrating (a scenario should start and end with wheel_rate 0,
//! as every generator does), so the angle's derivative is always the reported rate.
//!
//! ## Arm 4 on its sphere
//! Arm 4 (yaw + pitch) reaches only the sphere of radius link_length around its pitch
//! axis point; a straight interpolation between two points of it cuts inside. The
//! sampler therefore projects a4 radially onto that sphere (SamplerOptions, on by
//! default with the ARMS geometry). The projection is smooth away from the centre, so
//! the command stays C1, keyframes on the sphere are kept (to rounding), and the chord
//! between two keyframes that move together (all generators) maps onto the great circle
//! arc between them.
//!
//! ## Real-time use
//! Sampler::sample() is noexcept, allocation-free and O(1) amortised for monotone time
//! (a cursor; a jump is an O(log n) binary search), for float and double outputs (the
//! keyframes and arithmetic stay in double, the command is cast).
//! ## Finite for every scenario (proof sketch)
//! A Scenario holds |t|, |y| <= B = 1e150 and secants |d| = |y1 - y0| / h <= B (scenario.hpp). Then
//! h <= 2B and |y1 - y0| <= 2B are finite; the tangents are capped at 3 min(|d0|, |d1|) (exact arithmetic
//! never reaches the cap, rounding or an underflowed denominator could), so |h m| <= 3 h |d| <= 6B;
//! the value is a convex-weighted sum of four terms below 6B; the rate is (6 s - 6 s^2) d + g10 m0 +
//! g11 m1 with |coefficients| <= 1.5, 1, 1 (the value terms are written through the secant: the raw
//! y / h could overflow); the wheel angle's segment integral is h times a sum below 2B (|i00|, |i01|
//! <= 1/2, |i10|, |i11| <= 1/12), and the segments add up to at most 2B x 2B = 4e300. The angle held
//! beyond the keyframes, theta + rate (t - t_end) for any finite t, may overflow: it and every angle
//! sum are saturated to +-DBL_MAX (a finite angle is never NaN: finite + finite-or-inf). Outputs are
//! converted to Scalar clamped into its finite range (float: values beyond 3.4e38). At a keyframe
//! time the basis is exactly (1, 0, 0, 0) and the other terms finite, so keyframe values come back
//! exactly.
//!
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "arms/detail/exact_compare.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/motion/scenario.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/robot_command.hpp"

namespace arms::motion {

//! Options of a Sampler.
struct SamplerOptions {
  double initial_wheel_angle = 0.0;  ///< theta_w^cmd at the first keyframe, rad (a non-finite one is taken as 0)
  //! Project a4 radially onto Arm 4's reachable sphere (file comment). The centre and radius default to
  //! the ARMS Arm 4 (robot::arms_arm4()): its pitch-axis point and link length. The projection is
  //! off unless the radius is in (0, 1e300] and the centre finite within +-1e300.
  bool project_arm4 = true;
  Eigen::Vector3d arm4_centre = kinematics::PanTiltArm<double>(robot::arms_arm4<double>()).shoulder();  ///< m, torso frame
  double arm4_radius = robot::arms_arm4<double>().link_length;  ///< m (> 0)

  //! The sphere of an Arm 4 with parameters `arm4`.
  void set_arm4(const kinematics::PanTiltArmParameters<double>& arm4) noexcept {
    arm4_centre = kinematics::PanTiltArm<double>(arm4).shoulder();
    arm4_radius = arm4.link_length;
  }
};

//! One sample of a scenario.
template <typename Scalar = double>
struct ScenarioSample {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  robot::RobotCommand<Scalar> command{};  ///< alpha_i^cmd (torso frame) and theta_w^cmd
  Scalar wheel_rate = Scalar(0);           ///< theta_w dot, rad/s (the derivative of command.wheel_angle)
  Scalar heading_rate = Scalar(0);         ///< d(a1h)/dt, rad/s
  std::array<Vector3, 4> velocity{{Vector3::Zero(), Vector3::Zero(), Vector3::Zero(), Vector3::Zero()}};  ///< d(alpha_i)/dt, m/s, arms 1..4
  std::uint32_t segment = 0;  ///< index of the keyframe starting the segment used
  bool before_start = false;  ///< t < the first keyframe: the first is held
  bool after_end = false;     ///< t >= the last keyframe: the last is held
};

//! Real-time interpolation of a Scenario (file comment). Construction copies the keyframes and
//! precomputes the tangents (allocates); sample() does not.
template <typename Scalar = double>
class Sampler {
 public:
  using Sample = ScenarioSample<Scalar>;

  //! @param scenario at least one keyframe (an empty one samples as all zeros)
  explicit Sampler(const Scenario& scenario, const SamplerOptions& options = {})
      : options_(options), keys_(scenario.keyframes()) {
    const std::size_t n = keys_.size();
    times_.resize(n);
    for (std::size_t i = 0; i < n; ++i) times_[i] = keys_[i].t;
    slopes_.assign(n, std::array<double, kChannelCount>{});
    // Secants d_k = (y_{k+1} - y_k) / h_k: the values Scenario::add() bounded (same expression).
    secants_.assign(n > 0 ? n - 1 : 0, std::array<double, kChannelCount>{});
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double h = times_[k + 1] - times_[k];
      for (std::size_t c = 0; c < kChannelCount; ++c) secants_[k][c] = (keys_[k + 1].value[c] - keys_[k].value[c]) / h;
    }
    // Fritsch-Carlson / Brodlie tangents; zero at both ends (file comment).
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double h0 = times_[k] - times_[k - 1];
      const double h1 = times_[k + 1] - times_[k];
      const double w1 = 2.0 * h1 + h0;
      const double w2 = h1 + 2.0 * h0;
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        const double d0 = secants_[k - 1][c];
        const double d1 = secants_[k][c];
        double m = 0.0;
        if (d0 * d1 > 0.0) {
          m = (w1 + w2) / (w1 / d0 + w2 / d1);
          // |m| < 3 min(|d0|, |d1|) in exact arithmetic (file comment); kept so when w / d under- or
          // overflows (a denominator rounded to 0 would give inf): the bound keeps h m finite.
          const double cap = 3.0 * std::fmin(std::fabs(d0), std::fabs(d1));
          m = d0 > 0.0 ? std::fmin(m, cap) : std::fmax(m, -cap);
          if (arms::detail::exactly_equal(d0, d1)) m = d0;  // exactly linear stretches stay exactly linear
        }
        slopes_[k][c] = m;
      }
    }
    if (!std::isfinite(options_.initial_wheel_angle)) options_.initial_wheel_angle = 0.0;
    angle_.assign(n, options_.initial_wheel_angle);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      angle_[k + 1] = saturate(angle_[k] + segment_integral(k, 1.0));
    }
    const bool radius_ok = options_.arm4_radius > 0.0 && options_.arm4_radius <= 1e300 &&
                           options_.arm4_centre.allFinite() && options_.arm4_centre.cwiseAbs().maxCoeff() <= 1e300;
    project_ = options_.project_arm4 && radius_ok;
  }

  [[nodiscard]] double start_time() const noexcept { return times_.empty() ? 0.0 : times_.front(); }
  [[nodiscard]] double end_time() const noexcept { return times_.empty() ? 0.0 : times_.back(); }
  [[nodiscard]] std::size_t size() const noexcept { return times_.size(); }
  [[nodiscard]] const SamplerOptions& options() const noexcept { return options_; }

  //! The command at time `t` (s, same clock as the keyframes). O(1) amortised for non-decreasing t.
  //! A non-finite t holds the first keyframe at rest (before_start).
  [[nodiscard]] Sample sample(Scalar t) noexcept { return sample_at(static_cast<double>(t), &cursor_); }
  //! Same as sample() without the cursor (O(log n), const: several readers may share one Sampler).
  [[nodiscard]] Sample sample_const(Scalar t) const noexcept { return sample_at(static_cast<double>(t), nullptr); }

  //! Forgets the cursor (the next sample() searches).
  void reset() noexcept { cursor_ = 0; }

 private:
  //! x clamped into the finite doubles: an overflow to +-inf becomes +-DBL_MAX (x is never NaN here).
  [[nodiscard]] static double saturate(double x) noexcept {
    constexpr double max = std::numeric_limits<double>::max();
    return x > max ? max : (x < -max ? -max : x);
  }

  //! x converted to Scalar, clamped into its finite range (float: +-FLT_MAX for a double beyond it).
  [[nodiscard]] static Scalar to_scalar(double x) noexcept {
    constexpr auto max = static_cast<double>(std::numeric_limits<Scalar>::max());
    return static_cast<Scalar>(x > max ? max : (x < -max ? -max : x));
  }

  //! Integral over segment k from its start to the fraction s, of the wheel-rate channel, rad.
  [[nodiscard]] double segment_integral(std::size_t k, double s) const noexcept {
    const double h = times_[k + 1] - times_[k];
    const double y0 = keys_[k].value[channel::kWheelRate];
    const double y1 = keys_[k + 1].value[channel::kWheelRate];
    const double m0 = slopes_[k][channel::kWheelRate];
    const double m1 = slopes_[k + 1][channel::kWheelRate];
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s;
    // Integrals of the Hermite basis h00, h10, h01, h11 from 0 to s.
    const double i00 = s - s3 + 0.5 * s4;
    const double i10 = 0.5 * s2 - (2.0 / 3.0) * s3 + 0.25 * s4;
    const double i01 = s3 - 0.5 * s4;
    const double i11 = -(1.0 / 3.0) * s3 + 0.25 * s4;
    return h * (i00 * y0 + i10 * h * m0 + i01 * y1 + i11 * h * m1);
  }

  //! The segment k with times_[k] <= t < times_[k + 1]: the cursor's, its successor's, else a binary search.
  //! Precondition: times_.size() >= 2 and times_[0] <= t < times_.back().
  [[nodiscard]] std::size_t find_segment(double t, std::size_t* cursor) const noexcept {
    if (cursor != nullptr) {
      const std::size_t k = *cursor;
      if (k + 1 < times_.size() && times_[k] <= t) {
        if (t < times_[k + 1]) return k;
        if (k + 2 < times_.size() && t < times_[k + 2]) {
          *cursor = k + 1;
          return k + 1;
        }
      }
    }
    // upper_bound: the first time > t (exists: t < times_.back()); the segment starts one before it.
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const std::size_t k = static_cast<std::size_t>(it - times_.begin()) - 1;
    if (cursor != nullptr) *cursor = k;
    return k;
  }

  [[nodiscard]] Sample sample_at(double t, std::size_t* cursor) const noexcept {
    std::array<double, kChannelCount> value{};
    std::array<double, kChannelCount> rate{};
    double angle = options_.initial_wheel_angle;
    Sample out;
    const std::size_t n = times_.size();
    if (n == 0 || !std::isfinite(t)) {
      if (n > 0) {
        value = keys_.front().value;
        angle = angle_.front();
        value[channel::kWheelRate] = 0.0;  // no usable time: hold the first keyframe at rest
      }
      out.before_start = true;
    } else if (t < times_.front() || n == 1) {
      value = keys_.front().value;
      angle = saturate(angle_.front() + value[channel::kWheelRate] * (t - times_.front()));
      out.before_start = t < times_.front();
      out.after_end = !out.before_start;
    } else if (t >= times_.back()) {
      value = keys_.back().value;
      angle = saturate(angle_.back() + value[channel::kWheelRate] * (t - times_.back()));
      out.after_end = true;
      out.segment = static_cast<std::uint32_t>(n - 1);
    } else {
      const std::size_t k = find_segment(t, cursor);
      const double h = times_[k + 1] - times_[k];
      const double s = (t - times_[k]) / h;
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
      const double h10 = s3 - 2.0 * s2 + s;
      const double h01 = -2.0 * s3 + 3.0 * s2;
      const double h11 = s3 - s2;
      // d/dt of the basis; the value terms g00 y0 + g01 y1 = (6 s - 6 s^2) d with the secant
      // d = (y1 - y0) / h (bounded by kKeyframeSlopeMax: no y / h that could overflow).
      const double g01 = 6.0 * s - 6.0 * s2;
      const double g10 = 3.0 * s2 - 4.0 * s + 1.0;
      const double g11 = 3.0 * s2 - 2.0 * s;
      const auto& y0 = keys_[k].value;
      const auto& y1 = keys_[k + 1].value;
      const auto& m0 = slopes_[k];
      const auto& m1 = slopes_[k + 1];
      const auto& d = secants_[k];
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        value[c] = h00 * y0[c] + h10 * h * m0[c] + h01 * y1[c] + h11 * h * m1[c];
        rate[c] = g01 * d[c] + g10 * m0[c] + g11 * m1[c];
      }
      angle = saturate(angle_[k] + segment_integral(k, s));
      out.segment = static_cast<std::uint32_t>(k);
    }
    Eigen::Vector3d p4(value[channel::kArm4], value[channel::kArm4 + 1], value[channel::kArm4 + 2]);
    Eigen::Vector3d v4(rate[channel::kArm4], rate[channel::kArm4 + 1], rate[channel::kArm4 + 2]);
    if (project_) {
      const Eigen::Vector3d d = p4 - options_.arm4_centre;
      const double rho = d.norm();
      if (rho > 1e-9 * options_.arm4_radius) {
        const Eigen::Vector3d u = d / rho;
        p4 = options_.arm4_centre + options_.arm4_radius * u;
        // d/dt (c + R d/|d|) = (R/|d|) (I - u u^T) d_dot.
        v4 = (options_.arm4_radius / rho) * (v4 - u * u.dot(v4));
      }
      // At the centre itself every direction is as near: the point is kept (not reachable; documented).
    }
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<std::size_t>(i);
      out.command.arm1.position[i] = to_scalar(value[channel::kArm1 + u]);
      out.command.arm2[i] = to_scalar(value[channel::kArm2 + u]);
      out.command.arm3[i] = to_scalar(value[channel::kArm3 + u]);
      out.command.arm4[i] = to_scalar(p4[i]);
      out.velocity[0][i] = to_scalar(rate[channel::kArm1 + u]);
      out.velocity[1][i] = to_scalar(rate[channel::kArm2 + u]);
      out.velocity[2][i] = to_scalar(rate[channel::kArm3 + u]);
      out.velocity[3][i] = to_scalar(v4[i]);
    }
    out.command.arm1.heading = to_scalar(value[channel::kHeading]);
    out.heading_rate = to_scalar(rate[channel::kHeading]);
    out.command.wheel_angle = to_scalar(angle);
    out.wheel_rate = to_scalar(value[channel::kWheelRate]);
    return out;
  }

  SamplerOptions options_;
  std::vector<Keyframe> keys_;
  std::vector<double> times_;
  std::vector<std::array<double, kChannelCount>> slopes_;
  std::vector<std::array<double, kChannelCount>> secants_;  ///< (y_{k+1} - y_k) / h_k per segment
  std::vector<double> angle_;  ///< theta_w^cmd at each keyframe, rad
  std::size_t cursor_ = 0;
  bool project_ = false;
};

using Samplerd = Sampler<double>;
using Samplerf = Sampler<float>;

}  // namespace arms::motion
