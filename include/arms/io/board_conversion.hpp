// SPDX-License-Identifier: MIT
//! @file
//! Unit conversions between the controller and the paper's PCI boards, per motor:
//! joint torque -> D/A code (Interface PCI-3340, GPG-3300 API) for a Yaskawa
//! amplifier in torque mode, and counter value (Interface PCI-6205C, GPG-6204
//! API) -> unwrapped encoder count -> joint angle. No board access here: the
//! driver that calls the GPG API lives in examples/; this header only holds the
//! arithmetic, so that it is tested.
//!
//! What is assumed about the hardware (check against the board manuals):
//!  * D/A: bipolar range (default +-10 V), 16 bits, one LSB = range / 2^bits,
//!    code 0 at the range's minimum. Whether the PCI-3340 wants offset binary
//!    (0 = -10 V, 32768 = 0 V, 65535 = +10 V - 1 LSB) or two's complement is
//!    not confirmed here: it is the parameter MotorChannel::dac_coding, default
//!    offset binary (the usual convention of Interface's bipolar D/A boards).
//!  * Amplifier: analog torque reference scaled by Yaskawa Pn400 (0.1 V per
//!    100 % rated torque, default 30 = 3.0 V/100 %). The amplifier's own torque
//!    limits (Pn402/Pn403) still apply; at 3.0 V/100 %, +-10 V asks for
//!    +-333 % of rated torque.
//!  * Counter: an up/down counter of `counter_bits` bits (default 32) that wraps
//!    modulo 2^bits, read as an unsigned value. counts_per_rev is what the
//!    counter sees per motor revolution: the amplifier's divided pulse output
//!    (Pn212 pulses per revolution) times the counter's quadrature
//!    multiplication (x4 gives 4 * Pn212 counts).
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace arms::io {

//! How a D/A code is laid out in the word written to the board.
enum class DacCoding : std::uint8_t {
  kOffsetBinary = 0,  ///< code 0 = minimum voltage, 2^(bits-1) = midpoint (0 V on a symmetric range)
  kTwosComplement,    ///< offset binary with its top bit inverted: 0 = midpoint, as a signed bits-wide integer
};

//! Why a MotorChannel was rejected. `kNone` means valid.
enum class ChannelError : std::uint8_t {
  kNone = 0,                  ///< valid
  kNotANumber,                ///< a floating-point field is NaN
  kNotFinite,                 ///< a floating-point field is infinite
  kRatedTorqueNotPositive,    ///< rated_torque <= 0
  kScalingNotPositive,        ///< volts_per_rated_torque <= 0
  kGearRatioNotPositive,      ///< gear_ratio <= 0
  kCountsPerRevZero,          ///< counts_per_rev == 0
  kCountsPerRevTooLarge,      ///< counts_per_rev > 2^40 (angles would not round-trip in double)
  kCounterBitsOutOfRange,     ///< counter_bits not in [2, 32]
  kTorqueSignInvalid,         ///< torque_sign is neither +1 nor -1
  kAngleSignInvalid,          ///< angle_sign is neither +1 nor -1
  kDacRangeNotBipolar,        ///< not dac_min_volts < 0 < dac_max_volts (torque mode needs both signs and 0 V)
  kDacBitsOutOfRange,         ///< dac_bits not in [2, 24]
  kUnknownCoding,             ///< dac_coding is not a DacCoding enumerator
};

//! A short English description of `error`, for logs and command-line tools.
[[nodiscard]] constexpr const char* to_string(ChannelError error) noexcept {
  switch (error) {
    case ChannelError::kNone: return "valid";
    case ChannelError::kNotANumber: return "a field is NaN";
    case ChannelError::kNotFinite: return "a field is infinite";
    case ChannelError::kRatedTorqueNotPositive: return "rated_torque must be positive";
    case ChannelError::kScalingNotPositive: return "volts_per_rated_torque must be positive";
    case ChannelError::kGearRatioNotPositive: return "gear_ratio must be positive";
    case ChannelError::kCountsPerRevZero: return "counts_per_rev must be positive";
    case ChannelError::kCountsPerRevTooLarge: return "counts_per_rev must be at most 2^40";
    case ChannelError::kCounterBitsOutOfRange: return "counter_bits must be in [2, 32]";
    case ChannelError::kTorqueSignInvalid: return "torque_sign must be +1 or -1";
    case ChannelError::kAngleSignInvalid: return "angle_sign must be +1 or -1";
    case ChannelError::kDacRangeNotBipolar: return "the D/A range must satisfy dac_min_volts < 0 < dac_max_volts";
    case ChannelError::kDacBitsOutOfRange: return "dac_bits must be in [2, 24]";
    case ChannelError::kUnknownCoding: return "unknown D/A coding";
  }
  return "unknown error";
}

//! The spelling of `coding` in logs: "offset-binary" or "twos-complement".
[[nodiscard]] constexpr const char* to_string(DacCoding coding) noexcept {
  switch (coding) {
    case DacCoding::kOffsetBinary: return "offset-binary";
    case DacCoding::kTwosComplement: return "twos-complement";
  }
  return "unknown";
}

//! The wiring and scaling of one motor: amplifier, D/A channel and counter channel.
//! An aggregate; every default except the D/A and counter formats is a placeholder to override.
//! @note Gear efficiency is ignored: tau_motor = tau_joint / gear_ratio, and the joint angle
//!       is the motor angle / gear_ratio (no backlash or compliance).
template <typename Scalar = double>
struct MotorChannel {
  Scalar rated_torque = Scalar(1);                 ///< Nm, the motor's rated torque (100 % in Yaskawa's scaling), > 0
  Scalar volts_per_rated_torque = Scalar(3);       ///< V per 100 % rated torque: Yaskawa Pn400 / 10 (default Pn400 = 30)
  Scalar gear_ratio = Scalar(1);                   ///< motor revolutions per joint revolution, > 0
  std::uint64_t counts_per_rev = std::uint64_t{1} << 20;  ///< counter counts per motor revolution, in [1, 2^40]
  std::uint8_t counter_bits = 32;                  ///< width of the board's counter, wraps modulo 2^bits, [2, 32]
  std::int8_t torque_sign = 1;                     ///< +1 or -1: sign of the voltage for a positive joint torque
  std::int8_t angle_sign = 1;                      ///< +1 or -1: sign of the joint angle for increasing counts
  Scalar angle_offset = Scalar(0);                 ///< rad, the joint angle at (unwrapped) count 0
  Scalar dac_min_volts = Scalar(-10);              ///< V, voltage of offset-binary code 0, < 0
  Scalar dac_max_volts = Scalar(10);               ///< V, the range's top (the top code is one LSB below it), > 0
  std::uint8_t dac_bits = 16;                      ///< D/A resolution, bits, [2, 24]
  DacCoding dac_coding = DacCoding::kOffsetBinary;  ///< word layout the board expects (see the file comment)

  //! Checks the fields; the conversion functions assume a valid channel.
  [[nodiscard]] ChannelError validate() const noexcept {
    using std::isfinite;
    using std::isnan;
    if (isnan(rated_torque) || isnan(volts_per_rated_torque) || isnan(gear_ratio) || isnan(angle_offset) ||
        isnan(dac_min_volts) || isnan(dac_max_volts)) {
      return ChannelError::kNotANumber;
    }
    if (!isfinite(rated_torque) || !isfinite(volts_per_rated_torque) || !isfinite(gear_ratio) ||
        !isfinite(angle_offset) || !isfinite(dac_min_volts) || !isfinite(dac_max_volts)) {
      return ChannelError::kNotFinite;
    }
    if (!(rated_torque > Scalar(0))) return ChannelError::kRatedTorqueNotPositive;
    if (!(volts_per_rated_torque > Scalar(0))) return ChannelError::kScalingNotPositive;
    if (!(gear_ratio > Scalar(0))) return ChannelError::kGearRatioNotPositive;
    if (counts_per_rev == 0) return ChannelError::kCountsPerRevZero;
    if (counts_per_rev > (std::uint64_t{1} << 40)) return ChannelError::kCountsPerRevTooLarge;
    if (counter_bits < 2 || counter_bits > 32) return ChannelError::kCounterBitsOutOfRange;
    if (torque_sign != 1 && torque_sign != -1) return ChannelError::kTorqueSignInvalid;
    if (angle_sign != 1 && angle_sign != -1) return ChannelError::kAngleSignInvalid;
    if (!(dac_min_volts < Scalar(0)) || !(dac_max_volts > Scalar(0))) return ChannelError::kDacRangeNotBipolar;
    if (dac_bits < 2 || dac_bits > 24) return ChannelError::kDacBitsOutOfRange;
    if (dac_coding != DacCoding::kOffsetBinary && dac_coding != DacCoding::kTwosComplement) {
      return ChannelError::kUnknownCoding;
    }
    return ChannelError::kNone;
  }

  //! The same channel in another scalar type.
  template <typename Other>
  [[nodiscard]] constexpr MotorChannel<Other> cast() const noexcept {
    return {static_cast<Other>(rated_torque), static_cast<Other>(volts_per_rated_torque),
            static_cast<Other>(gear_ratio),   counts_per_rev,
            counter_bits,                     torque_sign,
            angle_sign,                       static_cast<Other>(angle_offset),
            static_cast<Other>(dac_min_volts), static_cast<Other>(dac_max_volts),
            dac_bits,                         dac_coding};
  }
};

//! What happened to a torque command on its way to the D/A.
enum class DacStatus : std::uint8_t {
  kOk = 0,      ///< in range, only quantised
  kClamped,     ///< the requested voltage was outside [dac_min_volts, dac_max_volts] (or infinite) and was clamped
  kNotANumber,  ///< the torque was NaN: the code nearest 0 V is output
};

//! The spelling of `status` in logs.
[[nodiscard]] constexpr const char* to_string(DacStatus status) noexcept {
  switch (status) {
    case DacStatus::kOk: return "ok";
    case DacStatus::kClamped: return "clamped";
    case DacStatus::kNotANumber: return "torque is NaN, 0 V output";
  }
  return "unknown";
}

//! One D/A command: the word to write and what it means.
template <typename Scalar = double>
struct DacCommand {
  std::uint32_t code = 0;             ///< the word for the board, dac_bits wide, in the channel's coding
  Scalar volts = Scalar(0);           ///< V, the voltage that code produces (quantised and clamped)
  Scalar requested_volts = Scalar(0);  ///< V, before clamping and quantisation (NaN for a NaN torque)
  DacStatus status = DacStatus::kOk;  ///< kOk, kClamped or kNotANumber
};

namespace detail {
//! The type the conversions compute in: at least double, so that float channels
//! get codes and counts as exact as double ones and only the results are rounded.
template <typename Scalar>
using Wide = std::conditional_t<(sizeof(Scalar) > sizeof(double)), Scalar, double>;

template <typename Scalar>
inline constexpr Wide<Scalar> kTwoPi = Wide<Scalar>(6.283185307179586476925286766559005768L);
}  // namespace detail

//! One D/A LSB, V: (dac_max_volts - dac_min_volts) / 2^dac_bits.
template <typename Scalar>
[[nodiscard]] Scalar dac_lsb_volts(const MotorChannel<Scalar>& channel) noexcept {
  using W = detail::Wide<Scalar>;
  const W range = static_cast<W>(channel.dac_max_volts) - static_cast<W>(channel.dac_min_volts);
  return static_cast<Scalar>(std::ldexp(range, -static_cast<int>(channel.dac_bits)));
}

//! The voltage the board outputs for `code` (a word in the channel's coding; bits above dac_bits are ignored).
template <typename Scalar>
[[nodiscard]] Scalar dac_code_to_volts(const MotorChannel<Scalar>& channel, std::uint32_t code) noexcept {
  using W = detail::Wide<Scalar>;
  const std::uint32_t mask = (std::uint32_t{1} << channel.dac_bits) - 1U;
  std::uint32_t offset_code = code & mask;
  if (channel.dac_coding == DacCoding::kTwosComplement) offset_code ^= std::uint32_t{1} << (channel.dac_bits - 1U);
  const W range = static_cast<W>(channel.dac_max_volts) - static_cast<W>(channel.dac_min_volts);
  const W lsb = std::ldexp(range, -static_cast<int>(channel.dac_bits));
  return static_cast<Scalar>(static_cast<W>(channel.dac_min_volts) + static_cast<W>(offset_code) * lsb);
}

//! Joint torque -> amplifier torque-reference voltage (before clamping), V.
//! V = torque_sign * (tau_joint / gear_ratio) / rated_torque * volts_per_rated_torque.
//! @param tau_joint Nm at the joint (gear efficiency ignored).
template <typename Scalar>
[[nodiscard]] Scalar torque_to_volts(const MotorChannel<Scalar>& channel, Scalar tau_joint) noexcept {
  using W = detail::Wide<Scalar>;
  const W tau_motor = static_cast<W>(tau_joint) / static_cast<W>(channel.gear_ratio);
  return static_cast<Scalar>(static_cast<W>(channel.torque_sign) * tau_motor / static_cast<W>(channel.rated_torque) *
                             static_cast<W>(channel.volts_per_rated_torque));
}

//! Amplifier torque-reference voltage -> joint torque, Nm (the inverse of torque_to_volts()).
template <typename Scalar>
[[nodiscard]] Scalar volts_to_torque(const MotorChannel<Scalar>& channel, Scalar volts) noexcept {
  using W = detail::Wide<Scalar>;
  const W tau_motor = static_cast<W>(channel.torque_sign) * static_cast<W>(volts) /
                      static_cast<W>(channel.volts_per_rated_torque) * static_cast<W>(channel.rated_torque);
  return static_cast<Scalar>(tau_motor * static_cast<W>(channel.gear_ratio));
}

//! Joint torque -> D/A word, per sample: scaled (torque_to_volts()), clamped to the
//! D/A range, rounded to the nearest code (the top code, one LSB below dac_max_volts,
//! also takes the last half LSB). A NaN torque outputs the code nearest 0 V.
//! @param tau_joint Nm at the joint.
template <typename Scalar>
[[nodiscard]] DacCommand<Scalar> torque_to_dac(const MotorChannel<Scalar>& channel, Scalar tau_joint) noexcept {
  using W = detail::Wide<Scalar>;
  DacCommand<Scalar> out;
  const W vmin = static_cast<W>(channel.dac_min_volts);
  const W vmax = static_cast<W>(channel.dac_max_volts);
  const W lsb = std::ldexp(vmax - vmin, -static_cast<int>(channel.dac_bits));
  const std::uint32_t top = (std::uint32_t{1} << channel.dac_bits) - 1U;
  W volts;
  if (std::isnan(tau_joint)) {
    out.status = DacStatus::kNotANumber;
    out.requested_volts = std::numeric_limits<Scalar>::quiet_NaN();
    volts = W(0);
  } else {
    const W tau_motor = static_cast<W>(tau_joint) / static_cast<W>(channel.gear_ratio);
    volts = static_cast<W>(channel.torque_sign) * tau_motor / static_cast<W>(channel.rated_torque) *
            static_cast<W>(channel.volts_per_rated_torque);
    out.requested_volts = static_cast<Scalar>(volts);
    if (std::isnan(volts)) volts = W(0);  // only for an invalid channel (0 * inf); keeps the code defined
    if (volts < vmin) {
      volts = vmin;
      out.status = DacStatus::kClamped;
    } else if (volts > vmax) {
      volts = vmax;
      out.status = DacStatus::kClamped;
    }
  }
  // (volts - vmin) / lsb is in [0, 2^bits] <= 2^24: exact enough in W and castable.
  const W steps = std::nearbyint((volts - vmin) / lsb);
  std::uint32_t offset_code = static_cast<std::uint32_t>(steps);
  if (offset_code > top) offset_code = top;
  out.volts = static_cast<Scalar>(vmin + static_cast<W>(offset_code) * lsb);
  out.code = channel.dac_coding == DacCoding::kTwosComplement
                 ? offset_code ^ (std::uint32_t{1} << (channel.dac_bits - 1U))
                 : offset_code;
  return out;
}

//! What EncoderUnwrapper::update() saw.
enum class EncoderStatus : std::uint8_t {
  kOk = 0,          ///< a normal read
  kFirstRead,       ///< no baseline yet: the raw value, sign-extended, became the count
  kRawOutOfRange,   ///< the raw value had bits above counter_bits set; they were ignored
};

//! The spelling of `status` in logs.
[[nodiscard]] constexpr const char* to_string(EncoderStatus status) noexcept {
  switch (status) {
    case EncoderStatus::kOk: return "ok";
    case EncoderStatus::kFirstRead: return "first read";
    case EncoderStatus::kRawOutOfRange: return "raw counter value wider than the counter";
  }
  return "unknown";
}

//! One unwrapped read.
struct EncoderReading {
  std::int64_t count = 0;                    ///< unwrapped count since the baseline, counts
  EncoderStatus status = EncoderStatus::kOk;  ///< kOk, kFirstRead or kRawOutOfRange
};

//! Unwraps an N-bit up/down counter into a 64-bit count, read by read.
//! Between two reads the counter must move by less than half its range
//! (2^(N-1) counts): a difference of at least half the range is taken as a
//! wrap, i.e. the step is the difference modulo 2^N in [-2^(N-1), 2^(N-1)).
//! At 2^20 counts/rev a 24-bit counter allows 8 motor revolutions per read;
//! a 32-bit one 2048.
class EncoderUnwrapper {
 public:
  //! @param counter_bits the counter's width, [2, 32] (MotorChannel::counter_bits); clamped into that range.
  explicit constexpr EncoderUnwrapper(std::uint8_t counter_bits = 32) noexcept
      : bits_(counter_bits < 2 ? std::uint8_t{2} : (counter_bits > 32 ? std::uint8_t{32} : counter_bits)),
        mask_((std::uint64_t{1} << bits_) - 1U) {}

  //! Sets the baseline: `raw` (the counter now) corresponds to the unwrapped `count` (homing).
  constexpr void reset(std::uint32_t raw, std::int64_t count = 0) noexcept {
    last_raw_ = raw & mask_;
    count_ = count;
    initialized_ = true;
  }

  //! Forgets the baseline: the next update() is a first read.
  constexpr void clear() noexcept {
    initialized_ = false;
    count_ = 0;
    last_raw_ = 0;
  }

  //! Takes one counter read and returns the unwrapped count. Without a baseline
  //! (no reset()), the first read's raw value sign-extended from N bits is the count,
  //! so a counter cleared to 0 at power-up that moved backwards gives a negative count.
  [[nodiscard]] constexpr EncoderReading update(std::uint32_t raw) noexcept {
    EncoderReading reading;
    if ((static_cast<std::uint64_t>(raw) & ~mask_) != 0) reading.status = EncoderStatus::kRawOutOfRange;
    const std::uint64_t value = static_cast<std::uint64_t>(raw) & mask_;
    if (!initialized_) {
      initialized_ = true;
      last_raw_ = 0;
      count_ = 0;
      if (reading.status == EncoderStatus::kOk) reading.status = EncoderStatus::kFirstRead;
    }
    count_ += wrapped_difference(value, last_raw_);
    last_raw_ = value;
    reading.count = count_;
    return reading;
  }

  [[nodiscard]] constexpr std::int64_t count() const noexcept { return count_; }      ///< the last unwrapped count
  [[nodiscard]] constexpr bool initialized() const noexcept { return initialized_; }  ///< a baseline exists
  [[nodiscard]] constexpr std::uint8_t counter_bits() const noexcept { return bits_; }  ///< N

 private:
  //! (a - b) mod 2^N as a signed value in [-2^(N-1), 2^(N-1)).
  [[nodiscard]] constexpr std::int64_t wrapped_difference(std::uint64_t a, std::uint64_t b) const noexcept {
    const std::uint64_t d = (a - b) & mask_;
    const std::uint64_t half = std::uint64_t{1} << (bits_ - 1U);
    return d >= half ? static_cast<std::int64_t>(d) - static_cast<std::int64_t>(mask_ + 1U)
                     : static_cast<std::int64_t>(d);
  }

  std::uint8_t bits_;
  std::uint64_t mask_;
  std::uint64_t last_raw_ = 0;
  std::int64_t count_ = 0;
  bool initialized_ = false;
};

//! The raw counter value an unwrapped `count` shows on the channel's counter: count mod 2^counter_bits.
template <typename Scalar>
[[nodiscard]] constexpr std::uint32_t count_to_raw(const MotorChannel<Scalar>& channel, std::int64_t count) noexcept {
  const std::uint64_t mask = (std::uint64_t{1} << channel.counter_bits) - 1U;
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(count) & mask);
}

//! Unwrapped count -> joint angle, rad: angle_sign * 2 pi * count / (counts_per_rev * gear_ratio) + angle_offset.
//! @note Computed in at least double; a float result keeps about 24 bits, so in float the
//!       angle resolves single counts only while |angle| * counts_per_rev * gear / (2 pi) < ~2^23.
template <typename Scalar>
[[nodiscard]] Scalar count_to_angle(const MotorChannel<Scalar>& channel, std::int64_t count) noexcept {
  using W = detail::Wide<Scalar>;
  const W counts_per_joint_rev = static_cast<W>(channel.counts_per_rev) * static_cast<W>(channel.gear_ratio);
  return static_cast<Scalar>(static_cast<W>(channel.angle_sign) * detail::kTwoPi<Scalar> * static_cast<W>(count) /
                                 counts_per_joint_rev +
                             static_cast<W>(channel.angle_offset));
}

//! Unwrapped count -> joint angle in a moving frame, rad: count_to_angle(channel, count) - offset,
//! formed in at least double and rounded once to Scalar (so exactly rounded up to the double
//! evaluation's own ~1e-16 relative error). For an unlimited joint re-based by the robot
//! controller (robot::RobotController::wheel_offset(): the float wheel). The counter words and
//! EncoderUnwrapper's 64-bit count never shift: a frame shift changes `offset` only, so wraps
//! of the counter and shifts of the frame cannot interfere, and the re-based angle has the
//! float resolution of the small re-based value instead of that of the total angle.
template <typename Scalar>
[[nodiscard]] Scalar count_to_angle(const MotorChannel<Scalar>& channel, std::int64_t count,
                                    detail::Wide<Scalar> offset) noexcept {
  using W = detail::Wide<Scalar>;
  const W counts_per_joint_rev = static_cast<W>(channel.counts_per_rev) * static_cast<W>(channel.gear_ratio);
  return static_cast<Scalar>((static_cast<W>(channel.angle_sign) * detail::kTwoPi<Scalar> * static_cast<W>(count) /
                                  counts_per_joint_rev +
                              static_cast<W>(channel.angle_offset)) -
                             offset);
}

//! Joint angle -> the nearest unwrapped count (the inverse of count_to_angle(); for homing and tests).
//! NaN gives 0; results saturate at +-2^62.
template <typename Scalar>
[[nodiscard]] std::int64_t angle_to_count(const MotorChannel<Scalar>& channel, Scalar angle) noexcept {
  using W = detail::Wide<Scalar>;
  if (std::isnan(angle)) return 0;
  const W counts_per_joint_rev = static_cast<W>(channel.counts_per_rev) * static_cast<W>(channel.gear_ratio);
  W count = std::nearbyint(static_cast<W>(channel.angle_sign) *
                           (static_cast<W>(angle) - static_cast<W>(channel.angle_offset)) * counts_per_joint_rev /
                           detail::kTwoPi<Scalar>);
  const W limit = std::ldexp(W(1), 62);
  if (!(count < limit)) count = limit;
  if (!(count > -limit)) count = -limit;
  return static_cast<std::int64_t>(count);
}

//! A re-based joint angle (the angle minus `offset`, rad) -> the nearest unwrapped count: the
//! inverse of count_to_angle(channel, count, offset), evaluated as angle_to_count() of
//! angle + offset in at least double.
template <typename Scalar>
[[nodiscard]] std::int64_t angle_to_count(const MotorChannel<Scalar>& channel, Scalar angle,
                                          detail::Wide<Scalar> offset) noexcept {
  using W = detail::Wide<Scalar>;
  if (std::isnan(angle)) return 0;
  const W counts_per_joint_rev = static_cast<W>(channel.counts_per_rev) * static_cast<W>(channel.gear_ratio);
  W count = std::nearbyint(static_cast<W>(channel.angle_sign) *
                           ((static_cast<W>(angle) + offset) - static_cast<W>(channel.angle_offset)) *
                           counts_per_joint_rev / detail::kTwoPi<Scalar>);
  const W limit = std::ldexp(W(1), 62);
  if (!(count < limit)) count = limit;
  if (!(count > -limit)) count = -limit;
  return static_cast<std::int64_t>(count);
}

using MotorChanneld = MotorChannel<double>;
using MotorChannelf = MotorChannel<float>;
using DacCommandd = DacCommand<double>;
using DacCommandf = DacCommand<float>;

}  // namespace arms::io
