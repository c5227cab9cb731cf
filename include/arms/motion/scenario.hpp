// SPDX-License-Identifier: MIT
//! @file
//! Scenarios as data (issue 5, section 2): keyframes of the four arms'
//! position commands alpha_i^cmd (torso frame) and of the wheel rate in time,
//! a small CSV format for them (parser and writer), and a real-time sampler
//! that interpolates them smoothly into robot::RobotCommand. The paper's motion
//! generator "is designed prior to experiments according to experimental
//! scenarios" (Sec. III): this is that design, stored as a file.
//!
//! ## The CSV format (docs/motion.md has examples)
//! @code
//!   # any comment line (first non-blank character '#'), blank lines allowed anywhere
//!   t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z,wheel_rate
//!   0,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,0
//! @endcode
//! * t: keyframe time, s, strictly increasing (the first need not be 0);
//! * a1x, a1y, a1z: Arm 1's wheel centre, m, torso frame; a1h: the wheel heading,
//!   rad, kinematics::WheelTarget::heading (rolling direction in Arm 1's mount x-y plane);
//! * a2*, a3*: the feet of Arms 2 and 3, m; a4*: Arm 4's end-effector point, m (torso frame);
//! * wheel_rate: theta_w dot, rad/s.
//! The header line must list exactly these 15 columns in this order. Fields may
//! carry spaces or tabs around them; numbers are C-locale decimals (from_chars:
//! "1e-3", "-0.5"; a leading '+' is accepted); NaN and infinities are rejected.
//! Errors are reported by status with the 1-based line and the column of the
//! first bad input, never by exception.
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
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <iterator>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <Eigen/Core>

#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/robot_command.hpp"

namespace arms::motion {

//! Interpolated channels of a keyframe (every column but t).
inline constexpr std::size_t kChannelCount = 14;
//! Columns of a scenario CSV line (t and the channels).
inline constexpr std::size_t kColumnCount = kChannelCount + 1;

//! Column names of the CSV header, in order (kColumns[0] = "t", kColumns[1 + c] = channel c).
inline constexpr std::array<std::string_view, kColumnCount> kColumns = {
    {"t", "a1x", "a1y", "a1z", "a1h", "a2x", "a2y", "a2z", "a3x", "a3y", "a3z", "a4x", "a4y", "a4z", "wheel_rate"}};

//! Channel indices into Keyframe::value.
namespace channel {
inline constexpr std::size_t kArm1 = 0;        ///< a1x, a1y, a1z: Arm 1's wheel centre, m
inline constexpr std::size_t kHeading = 3;     ///< a1h: the wheel heading, rad
inline constexpr std::size_t kArm2 = 4;        ///< a2x, a2y, a2z, m
inline constexpr std::size_t kArm3 = 7;        ///< a3x, a3y, a3z, m
inline constexpr std::size_t kArm4 = 10;       ///< a4x, a4y, a4z, m
inline constexpr std::size_t kWheelRate = 13;  ///< wheel_rate, rad/s
}  // namespace channel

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

  [[nodiscard]] bool operator==(const Keyframe& other) const noexcept { return t == other.t && value == other.value; }
  [[nodiscard]] bool operator!=(const Keyframe& other) const noexcept { return !(*this == other); }
};

//! Why a keyframe could not be added to a Scenario.
enum class KeyframeError : std::uint8_t {
  kNone = 0,            ///< added
  kNotFinite,           ///< t or a value is NaN or infinite
  kTimeNotIncreasing,   ///< t <= the last keyframe's time
};

//! A validated, time-ordered list of keyframes (at least one for a Sampler).
class Scenario {
 public:
  //! Appends `keyframe` if it is finite and later than the last one.
  [[nodiscard]] KeyframeError add(const Keyframe& keyframe) {
    if (!keyframe.finite()) return KeyframeError::kNotFinite;
    if (!keyframes_.empty() && !(keyframe.t > keyframes_.back().t)) return KeyframeError::kTimeNotIncreasing;
    keyframes_.push_back(keyframe);
    return KeyframeError::kNone;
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
  std::vector<Keyframe> keyframes_;
};

//! What went wrong while parsing a scenario CSV.
enum class ParseStatus : std::uint8_t {
  kOk = 0,             ///< parsed
  kMissingHeader,      ///< no header line before the first data line or the end of the input
  kUnknownColumn,      ///< a header field is not a column name (field: the column expected there)
  kBadHeader,          ///< header columns missing, repeated, extra or out of order (field: the first expected one)
  kFieldCount,         ///< a data line has the wrong number of fields (field: the first missing column, or "" if too many)
  kNotNumeric,         ///< a field is empty or not a number
  kNotFinite,          ///< a field is NaN, infinite or out of the double range
  kTimeNotIncreasing,  ///< t is not greater than the previous keyframe's t
  kNoKeyframes,        ///< the header is not followed by any keyframe
  kStreamError,        ///< the input stream failed while reading
};

//! A short English description of `status`.
[[nodiscard]] constexpr const char* to_string(ParseStatus status) noexcept {
  switch (status) {
    case ParseStatus::kOk: return "ok";
    case ParseStatus::kMissingHeader: return "missing header line";
    case ParseStatus::kUnknownColumn: return "unknown column name in the header";
    case ParseStatus::kBadHeader: return "header columns missing, repeated or out of order";
    case ParseStatus::kFieldCount: return "wrong number of fields";
    case ParseStatus::kNotNumeric: return "not a number";
    case ParseStatus::kNotFinite: return "not finite (NaN, infinite or out of range)";
    case ParseStatus::kTimeNotIncreasing: return "time not increasing";
    case ParseStatus::kNoKeyframes: return "no keyframes";
    case ParseStatus::kStreamError: return "input stream error";
  }
  return "unknown";
}

//! The outcome of parsing: where the first bad input is.
struct ParseResult {
  ParseStatus status = ParseStatus::kOk;
  std::size_t line = 0;     ///< 1-based line of the error (0 when kOk)
  std::size_t column = 0;   ///< 1-based field of the error (0: the whole line)
  std::string_view field;   ///< the column's name ("t", "a2z", ...), "" when none applies (a static string)

  [[nodiscard]] bool ok() const noexcept { return status == ParseStatus::kOk; }
  //! "line 7, field a2z: not a number" (or "ok").
  [[nodiscard]] std::string message() const {
    if (ok()) return "ok";
    std::string out = "line " + std::to_string(line);
    if (!field.empty()) {
      out += ", field ";
      out += field;
    } else if (column > 0) {
      out += ", field " + std::to_string(column);
    }
    out += ": ";
    out += to_string(status);
    return out;
  }
};

namespace detail {

[[nodiscard]] inline std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

//! Splits `line` at commas into at most `max` fields; returns the field count (may exceed max).
[[nodiscard]] inline std::size_t split_fields(std::string_view line, std::array<std::string_view, kColumnCount + 1>& out) noexcept {
  std::size_t count = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view f = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (count < out.size()) out[count] = trim(f);
    ++count;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return count;
}

//! Parses a whole field as a double: 0 ok, 1 not numeric, 2 not finite.
[[nodiscard]] inline int parse_number(std::string_view f, double& value) noexcept {
  if (!f.empty() && f.front() == '+') f.remove_prefix(1);
  if (f.empty()) return 1;
  const char* first = f.data();
  const char* last = f.data() + f.size();
  const std::from_chars_result r = std::from_chars(first, last, value, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range && r.ptr == last) return 2;
  if (r.ec != std::errc() || r.ptr != last) return 1;
  return std::isfinite(value) ? 0 : 2;
}

//! Formats `value` as the shortest decimal that reads back bit for bit (std::to_chars round trip).
inline void append_number(std::string& out, double value) {
  std::array<char, 32> buffer{};
  const std::to_chars_result r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), static_cast<std::size_t>(r.ptr - buffer.data()));
}

}  // namespace detail

//! Parses a scenario CSV (file comment). On error `out` is left empty and the result says where.
[[nodiscard]] inline ParseResult parse_scenario(std::string_view text, Scenario& out) {
  out.clear();
  ParseResult result;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
  std::array<std::string_view, kColumnCount + 1> fields{};
  bool have_header = false;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  const auto fail = [&](ParseStatus status, std::size_t column) {
    out.clear();
    result.status = status;
    result.line = line_number;
    result.column = column;
    result.field = column >= 1 && column <= kColumnCount ? kColumns[column - 1] : std::string_view{};
    return result;
  };
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    pos = eol == std::string_view::npos ? text.size() : eol + 1;
    ++line_number;
    const std::string_view line = detail::trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::size_t count = detail::split_fields(line, fields);
    if (!have_header) {
      double dummy = 0.0;
      if (detail::parse_number(fields[0], dummy) != 1) return fail(ParseStatus::kMissingHeader, 0);
      for (std::size_t c = 0; c < kColumnCount; ++c) {
        if (c >= count) return fail(ParseStatus::kBadHeader, c + 1);
        if (fields[c] == kColumns[c]) continue;
        const bool known = std::find(kColumns.begin(), kColumns.end(), fields[c]) != kColumns.end();
        return fail(known ? ParseStatus::kBadHeader : ParseStatus::kUnknownColumn, c + 1);
      }
      if (count > kColumnCount) {
        const bool known = std::find(kColumns.begin(), kColumns.end(), fields[kColumnCount]) != kColumns.end();
        ParseResult r = fail(known ? ParseStatus::kBadHeader : ParseStatus::kUnknownColumn, kColumnCount + 1);
        return r;
      }
      have_header = true;
      continue;
    }
    if (count != kColumnCount) return fail(ParseStatus::kFieldCount, count < kColumnCount ? count + 1 : kColumnCount + 1);
    Keyframe k;
    for (std::size_t c = 0; c < kColumnCount; ++c) {
      double v = 0.0;
      const int e = detail::parse_number(fields[c], v);
      if (e == 1) return fail(ParseStatus::kNotNumeric, c + 1);
      if (e == 2) return fail(ParseStatus::kNotFinite, c + 1);
      if (c == 0) {
        k.t = v;
      } else {
        k.value[c - 1] = v;
      }
    }
    if (out.add(k) == KeyframeError::kTimeNotIncreasing) return fail(ParseStatus::kTimeNotIncreasing, 1);
  }
  ++line_number;  // errors at the end of the input point at the line after the last one
  if (!have_header) return fail(ParseStatus::kMissingHeader, 0);
  if (out.empty()) return fail(ParseStatus::kNoKeyframes, 0);
  result.line = 0;
  return result;
}

//! Parses a scenario CSV from a stream (read to its end first).
[[nodiscard]] inline ParseResult parse_scenario(std::istream& in, Scenario& out) {
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) {
    out.clear();
    ParseResult r;
    r.status = ParseStatus::kStreamError;
    r.line = 1;
    return r;
  }
  return parse_scenario(std::string_view(text), out);
}

//! The CSV text of `scenario`: each line of `comment` as a "# " line, the header, one line per keyframe.
//! Numbers are written as the shortest decimal that reads back bit for bit (std::to_chars), so
//! parse_scenario(to_csv(s)) == s exactly.
[[nodiscard]] inline std::string to_csv(const Scenario& scenario, std::string_view comment = {}) {
  std::string out;
  std::size_t pos = 0;
  while (pos < comment.size()) {
    const std::size_t eol = comment.find('\n', pos);
    const std::string_view line = comment.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    pos = eol == std::string_view::npos ? comment.size() : eol + 1;
    out += line.empty() ? "#" : "# ";
    out += line;
    out += '\n';
  }
  for (std::size_t c = 0; c < kColumnCount; ++c) {
    if (c > 0) out += ',';
    out += kColumns[c];
  }
  out += '\n';
  for (const Keyframe& k : scenario.keyframes()) {
    detail::append_number(out, k.t);
    for (const double v : k.value) {
      out += ',';
      detail::append_number(out, v);
    }
    out += '\n';
  }
  return out;
}

//! Writes to_csv(scenario, comment) to `out`.
inline void write_scenario(std::ostream& out, const Scenario& scenario, std::string_view comment = {}) {
  const std::string text = to_csv(scenario, comment);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

//! Why two scenarios could not be concatenated.
enum class ConcatError : std::uint8_t {
  kNone = 0,         ///< joined
  kEmpty,            ///< one of the scenarios has no keyframe
  kGapInvalid,       ///< gap NaN, infinite or negative
  kDiscontinuous,    ///< gap 0 but b does not start where a ends (some channel differs by more than the tolerance)
};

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
  if (gap == 0.0) {
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      if (!(std::fabs(a.back().value[c] - b.front().value[c]) <= tolerance)) return ConcatError::kDiscontinuous;
    }
  }
  Scenario joined = a;
  const double shift = a.end_time() + gap - b.start_time();
  for (std::size_t i = gap == 0.0 ? 1 : 0; i < b.size(); ++i) {
    Keyframe k = b.keyframes()[i];
    k.t += shift;
    if (joined.add(k) != KeyframeError::kNone) {
      // A shift that rounds two times together (absurdly long scenarios): keep strict increase.
      k.t = std::nextafter(joined.end_time(), std::numeric_limits<double>::infinity());
      if (joined.add(k) != KeyframeError::kNone) return ConcatError::kGapInvalid;
    }
  }
  out = std::move(joined);
  return ConcatError::kNone;
}

//! Options of a Sampler.
struct SamplerOptions {
  double initial_wheel_angle = 0.0;  ///< theta_w^cmd at the first keyframe, rad
  //! Project a4 radially onto Arm 4's reachable sphere (file comment). The centre and radius default to
  //! the ARMS Arm 4 (robot::arms_arm4()): its pitch-axis point and link length.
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
    // Fritsch-Carlson / Brodlie tangents; zero at both ends (file comment).
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double h0 = times_[k] - times_[k - 1];
      const double h1 = times_[k + 1] - times_[k];
      const double w1 = 2.0 * h1 + h0;
      const double w2 = h1 + 2.0 * h0;
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        const double d0 = (keys_[k].value[c] - keys_[k - 1].value[c]) / h0;
        const double d1 = (keys_[k + 1].value[c] - keys_[k].value[c]) / h1;
        double m = 0.0;
        if (d0 * d1 > 0.0) {
          m = (w1 + w2) / (w1 / d0 + w2 / d1);
          if (d0 == d1) m = d0;  // exactly linear stretches stay exactly linear
        }
        slopes_[k][c] = m;
      }
    }
    angle_.assign(n, options_.initial_wheel_angle);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      angle_[k + 1] = angle_[k] + segment_integral(k, 1.0);
    }
    const bool radius_ok = std::isfinite(options_.arm4_radius) && options_.arm4_radius > 0.0 &&
                           options_.arm4_centre.allFinite();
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
      angle = angle_.front() + value[channel::kWheelRate] * (t - times_.front());
      out.before_start = t < times_.front();
      out.after_end = !out.before_start;
    } else if (t >= times_.back()) {
      value = keys_.back().value;
      angle = angle_.back() + value[channel::kWheelRate] * (t - times_.back());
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
      // d/dt of the basis (divided by h where it multiplies a value).
      const double g00 = (6.0 * s2 - 6.0 * s) / h;
      const double g10 = 3.0 * s2 - 4.0 * s + 1.0;
      const double g01 = -g00;
      const double g11 = 3.0 * s2 - 2.0 * s;
      const auto& y0 = keys_[k].value;
      const auto& y1 = keys_[k + 1].value;
      const auto& m0 = slopes_[k];
      const auto& m1 = slopes_[k + 1];
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        value[c] = h00 * y0[c] + h10 * h * m0[c] + h01 * y1[c] + h11 * h * m1[c];
        rate[c] = g00 * y0[c] + g10 * m0[c] + g01 * y1[c] + g11 * m1[c];
      }
      angle = angle_[k] + segment_integral(k, s);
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
      out.command.arm1.position[i] = static_cast<Scalar>(value[channel::kArm1 + u]);
      out.command.arm2[i] = static_cast<Scalar>(value[channel::kArm2 + u]);
      out.command.arm3[i] = static_cast<Scalar>(value[channel::kArm3 + u]);
      out.command.arm4[i] = static_cast<Scalar>(p4[i]);
      out.velocity[0][i] = static_cast<Scalar>(rate[channel::kArm1 + u]);
      out.velocity[1][i] = static_cast<Scalar>(rate[channel::kArm2 + u]);
      out.velocity[2][i] = static_cast<Scalar>(rate[channel::kArm3 + u]);
      out.velocity[3][i] = static_cast<Scalar>(v4[i]);
    }
    out.command.arm1.heading = static_cast<Scalar>(value[channel::kHeading]);
    out.heading_rate = static_cast<Scalar>(rate[channel::kHeading]);
    out.command.wheel_angle = static_cast<Scalar>(angle);
    out.wheel_rate = static_cast<Scalar>(value[channel::kWheelRate]);
    return out;
  }

  SamplerOptions options_;
  std::vector<Keyframe> keys_;
  std::vector<double> times_;
  std::vector<std::array<double, kChannelCount>> slopes_;
  std::vector<double> angle_;  ///< theta_w^cmd at each keyframe, rad
  std::size_t cursor_ = 0;
  bool project_ = false;
};

using Samplerd = Sampler<double>;
using Samplerf = Sampler<float>;

}  // namespace arms::motion
