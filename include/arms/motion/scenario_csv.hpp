// SPDX-License-Identifier: MIT
//! @file
//! The CSV form of a Scenario (scenario.hpp): parser and writer. The only part of the motion area that
//! needs <istream>, <ostream> and <string>.
//!
//! ## The format (docs/motion.md has examples)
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
//! "1e-3", "-0.5"; a leading '+' is accepted); NaN and infinities are rejected, and so
//! are keyframes a Scenario refuses (times or values beyond 1e150, slopes beyond 1e150
//! per s: scenario.hpp). Errors are reported by status with the 1-based line and the
//! column of the first bad input, never by exception (a read error included).
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include "arms/motion/scenario.hpp"

namespace arms::motion {

//! Columns of a scenario CSV line (t and the channels).
inline constexpr std::size_t kColumnCount = kChannelCount + 1;

//! Column names of the CSV header, in order (kColumns[0] = "t", kColumns[1 + c] = channel c).
inline constexpr std::array<std::string_view, kColumnCount> kColumns = {
    {"t", "a1x", "a1y", "a1z", "a1h", "a2x", "a2y", "a2z", "a3x", "a3y", "a3z", "a4x", "a4y", "a4z", "wheel_rate"}};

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
  kStreamError,        ///< read error: the input stream failed (e.g. a directory opened as a file)
  kOutOfRange,         ///< a time or value is beyond kKeyframeMagnitudeMax (1e150)
  kSlopeTooLarge,      ///< a value changes faster than kKeyframeSlopeMax (1e150) per s from the previous keyframe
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
    case ParseStatus::kStreamError: return "read error (the input stream failed)";
    case ParseStatus::kOutOfRange: return "time or value beyond 1e150";
    case ParseStatus::kSlopeTooLarge: return "value changes faster than 1e150 per second from the previous keyframe";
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
    std::size_t bad_field = 0;
    const KeyframeError e = out.check(k, &bad_field);
    if (e == KeyframeError::kTimeNotIncreasing) return fail(ParseStatus::kTimeNotIncreasing, 1);
    if (e == KeyframeError::kOutOfRange) return fail(ParseStatus::kOutOfRange, bad_field + 1);
    if (e == KeyframeError::kSlopeTooLarge) return fail(ParseStatus::kSlopeTooLarge, bad_field + 1);
    if (e != KeyframeError::kNone) return fail(ParseStatus::kNotFinite, bad_field + 1);  // parse_number refused these
    static_cast<void>(out.add(k));  // accepted: check() just said so
  }
  ++line_number;  // errors at the end of the input point at the line after the last one
  if (!have_header) return fail(ParseStatus::kMissingHeader, 0);
  if (out.empty()) return fail(ParseStatus::kNoKeyframes, 0);
  result.line = 0;
  return result;
}

//! Parses a scenario CSV from a stream (read to its end first). Never throws on a read error, also
//! not for a stream whose exceptions() mask is set: the stream is copied into a string buffer with
//! the mask cleared (the copy catches its buffer's exceptions, e.g. libstdc++'s file buffer throwing
//! on a directory, and sets failbit), and a failed read is kStreamError on the line after the last
//! complete line delivered. The caller's mask is restored when the stream's state allows it without
//! throwing (else it stays cleared).
[[nodiscard]] inline ParseResult parse_scenario(std::istream& in, Scenario& out) {
  const std::ios_base::iostate mask = in.exceptions();
  in.exceptions(std::ios_base::goodbit);  // cannot throw: nothing is in the mask
  std::stringbuf sink;
  // To the end of the input; keeps what was delivered before a failure. Without skipws: libstdc++'s
  // extraction into a streambuf skips leading white space (a leading \v or \f would then be read
  // differently from the text overload, which keeps it).
  const std::ios_base::fmtflags flags = in.flags();
  in >> std::noskipws >> &sink;
  in.flags(flags);
  // The end of the input sets eofbit (and failbit when it was empty); failbit without eofbit is a read
  // error (the copy caught an exception, or the stream had failed before: a file that did not open).
  const bool read_error = in.bad() || (in.fail() && !in.eof());
  if ((in.rdstate() & mask) == 0) in.exceptions(mask);
  const std::string text = sink.str();
  if (read_error) {
    out.clear();
    ParseResult r;
    r.status = ParseStatus::kStreamError;
    r.line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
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

}  // namespace arms::motion
