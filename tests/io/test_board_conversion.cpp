// SPDX-License-Identifier: MIT
// Tests of the D/A and counter conversions (io/board_conversion.hpp) against
// independent oracles: integer arithmetic, long double, brute-force nearest
// codes and a plain 64-bit accumulation of random walks.
#include "arms/io/board_conversion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <type_traits>

#include "support/test_config.hpp"

namespace arms::io {
// Readable failure messages.
void PrintTo(ChannelError e, std::ostream* os) { *os << static_cast<int>(e) << " (" << to_string(e) << ")"; }
void PrintTo(DacStatus s, std::ostream* os) { *os << static_cast<int>(s) << " (" << to_string(s) << ")"; }
void PrintTo(EncoderStatus s, std::ostream* os) { *os << static_cast<int>(s) << " (" << to_string(s) << ")"; }
}  // namespace arms::io

namespace {

using arms::io::ChannelError;
using arms::io::DacCoding;
using arms::io::DacStatus;
using arms::io::EncoderStatus;
using arms::io::EncoderUnwrapper;
using arms::io::MotorChannel;

template <typename Scalar>
class BoardConversion : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BoardConversion, Scalars);

// An SGM7A-01-like channel: 0.318 Nm rated, Pn400 = 3.0 V/100 %, gear 100, 2^20 counts/rev.
template <typename Scalar>
MotorChannel<Scalar> example_channel() {
  MotorChannel<Scalar> c;
  c.rated_torque = Scalar(0.318);
  c.gear_ratio = Scalar(100);
  return c;
}

// ---------------------------------------------------------------- validate()

TEST(BoardConversionValidate, DefaultsAndExampleAreValid) {
  EXPECT_EQ(MotorChannel<double>{}.validate(), ChannelError::kNone);
  EXPECT_EQ(MotorChannel<float>{}.validate(), ChannelError::kNone);
  EXPECT_EQ(example_channel<double>().validate(), ChannelError::kNone);
  EXPECT_EQ(example_channel<double>().cast<float>().validate(), ChannelError::kNone);
  EXPECT_DOUBLE_EQ(MotorChannel<double>{}.volts_per_rated_torque, 3.0);  // Yaskawa Pn400 default 30 (x 0.1 V)
}

TEST(BoardConversionValidate, EachError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto with = [](auto edit) {
    MotorChannel<double> c = example_channel<double>();
    edit(c);
    return c.validate();
  };
  EXPECT_EQ(with([&](auto& c) { c.rated_torque = nan; }), ChannelError::kNotANumber);
  EXPECT_EQ(with([&](auto& c) { c.angle_offset = nan; }), ChannelError::kNotANumber);
  EXPECT_EQ(with([&](auto& c) { c.dac_max_volts = nan; }), ChannelError::kNotANumber);
  EXPECT_EQ(with([&](auto& c) { c.gear_ratio = inf; }), ChannelError::kNotFinite);
  EXPECT_EQ(with([&](auto& c) { c.dac_min_volts = -inf; }), ChannelError::kNotFinite);
  EXPECT_EQ(with([&](auto& c) { c.rated_torque = 0; }), ChannelError::kRatedTorqueNotPositive);
  EXPECT_EQ(with([&](auto& c) { c.volts_per_rated_torque = -3; }), ChannelError::kScalingNotPositive);
  EXPECT_EQ(with([&](auto& c) { c.gear_ratio = 0; }), ChannelError::kGearRatioNotPositive);
  EXPECT_EQ(with([&](auto& c) { c.counts_per_rev = 0; }), ChannelError::kCountsPerRevZero);
  EXPECT_EQ(with([&](auto& c) { c.counts_per_rev = (std::uint64_t{1} << 40) + 1; }),
            ChannelError::kCountsPerRevTooLarge);
  EXPECT_EQ(with([&](auto& c) { c.counts_per_rev = std::uint64_t{1} << 40; }), ChannelError::kNone);
  EXPECT_EQ(with([&](auto& c) { c.counter_bits = 1; }), ChannelError::kCounterBitsOutOfRange);
  EXPECT_EQ(with([&](auto& c) { c.counter_bits = 33; }), ChannelError::kCounterBitsOutOfRange);
  EXPECT_EQ(with([&](auto& c) { c.counter_bits = 24; }), ChannelError::kNone);
  EXPECT_EQ(with([&](auto& c) { c.torque_sign = 0; }), ChannelError::kTorqueSignInvalid);
  EXPECT_EQ(with([&](auto& c) { c.torque_sign = 2; }), ChannelError::kTorqueSignInvalid);
  EXPECT_EQ(with([&](auto& c) { c.angle_sign = 0; }), ChannelError::kAngleSignInvalid);
  EXPECT_EQ(with([&](auto& c) { c.dac_min_volts = 0; }), ChannelError::kDacRangeNotBipolar);
  EXPECT_EQ(with([&](auto& c) { c.dac_max_volts = -1; }), ChannelError::kDacRangeNotBipolar);
  EXPECT_EQ(with([&](auto& c) { c.dac_bits = 1; }), ChannelError::kDacBitsOutOfRange);
  EXPECT_EQ(with([&](auto& c) { c.dac_bits = 25; }), ChannelError::kDacBitsOutOfRange);
  EXPECT_EQ(with([&](auto& c) { c.dac_coding = static_cast<DacCoding>(7); }), ChannelError::kUnknownCoding);
}

TEST(BoardConversionValidate, ToStringIsNonEmptyAndDistinct) {
  std::set<std::string> seen;
  const int last = static_cast<int>(ChannelError::kUnknownCoding);
  for (int i = 0; i <= last; ++i) {
    const char* text = to_string(static_cast<ChannelError>(i));
    EXPECT_GT(std::strlen(text), 0U);
    EXPECT_TRUE(seen.insert(text).second) << text;
  }
  EXPECT_STREQ(to_string(static_cast<ChannelError>(last + 1)), "unknown error");
  EXPECT_STRNE(to_string(DacStatus::kOk), to_string(DacStatus::kClamped));
  EXPECT_STRNE(to_string(EncoderStatus::kOk), to_string(EncoderStatus::kFirstRead));
  EXPECT_STRNE(to_string(DacCoding::kOffsetBinary), to_string(DacCoding::kTwosComplement));
}

// ---------------------------------------------------------------- D/A

// Independent oracle for the default +-10 V, 16-bit offset-binary D/A: the code
// in integer arithmetic from a voltage given in microvolts, rounding half to even:
// code = (V + 10 V) * 65536 / 20 V = (uV + 10^7) * 65536 / (2 * 10^7).
std::int64_t oracle_code_16bit_pm10(std::int64_t microvolts) {
  const std::int64_t num = (microvolts + 10'000'000) * 65536;
  const std::int64_t den = 20'000'000;
  std::int64_t q = num / den;
  const std::int64_t r = num % den;
  if (2 * r > den || (2 * r == den && (q % 2) != 0)) ++q;
  if (q > 65535) q = 65535;
  if (q < 0) q = 0;
  return q;
}

TEST(BoardConversionDac, KnownCodesMatchIntegerOracle) {
  MotorChannel<double> c = example_channel<double>();
  c.gear_ratio = 1;
  // 100 % rated torque is 3.0 V: code (3 + 10) / 20 * 65536 = 42598.4 -> 42598.
  auto cmd = arms::io::torque_to_dac(c, 0.318);
  EXPECT_EQ(cmd.status, DacStatus::kOk);
  EXPECT_EQ(cmd.code, 42598U);
  EXPECT_NEAR(cmd.requested_volts, 3.0, 1e-12);
  EXPECT_EQ(arms::io::torque_to_dac(c, 0.0).code, 32768U);
  EXPECT_EQ(arms::io::torque_to_dac(c, -0.318).code, static_cast<std::uint32_t>(oracle_code_16bit_pm10(-3'000'000)));
  // Random whole-microvolt voltages: the library's code equals the integer oracle's.
  std::mt19937_64 rng(arms::test::kSeed + 101);
  std::uniform_int_distribution<std::int64_t> uv(-10'500'000, 10'500'000);
  const long n = arms::test::scaled(20000);
  for (long i = 0; i < n; ++i) {
    const std::int64_t microvolts = uv(rng);
    const double volts = static_cast<double>(microvolts) * 1e-6;
    // torque that produces `volts`: rated / 3 V per volt (gear 1)
    const double tau = volts / 3.0 * 0.318;
    const auto got = arms::io::torque_to_dac(c, tau);
    const std::int64_t want = oracle_code_16bit_pm10(microvolts);
    // The torque -> volts scaling rounds; a voltage within 1e-9 V of a code boundary may go either way.
    const long double exact = (static_cast<long double>(microvolts) + 1e7L) * 65536.0L / 2e7L;
    const long double frac = exact - std::floor(exact);
    if (std::fabs(frac - 0.5L) < 1e-6L || microvolts == 10'000'000 || microvolts == -10'000'000) continue;
    ASSERT_EQ(static_cast<std::int64_t>(got.code), want) << microvolts << " uV";
    ASSERT_EQ(got.status, (microvolts < -10'000'000 || microvolts > 10'000'000) ? DacStatus::kClamped : DacStatus::kOk);
  }
}

TYPED_TEST(BoardConversion, DacRoundTripWithinOneLsbAndNearestCode) {
  using S = TypeParam;
  constexpr bool kFloat = std::is_same_v<S, float>;
  std::mt19937_64 rng(arms::test::kSeed + 102);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const long n = arms::test::scaled(2000);
  for (long i = 0; i < n; ++i) {
    MotorChannel<S> c;
    c.rated_torque = static_cast<S>(0.1 + 2.0 * unit(rng));
    c.volts_per_rated_torque = static_cast<S>(1.0 + 9.0 * unit(rng));
    c.gear_ratio = static_cast<S>(1.0 + 150.0 * unit(rng));
    c.torque_sign = unit(rng) < 0.5 ? std::int8_t{1} : std::int8_t{-1};
    c.dac_bits = static_cast<std::uint8_t>(8 + static_cast<int>(unit(rng) * 13.0));  // 8..20
    c.dac_min_volts = static_cast<S>(-(5.0 + 5.0 * unit(rng)));
    c.dac_max_volts = static_cast<S>(5.0 + 5.0 * unit(rng));
    c.dac_coding = unit(rng) < 0.5 ? DacCoding::kOffsetBinary : DacCoding::kTwosComplement;
    ASSERT_EQ(c.validate(), ChannelError::kNone);
    const long double vmin = static_cast<long double>(c.dac_min_volts);
    const long double vmax = static_cast<long double>(c.dac_max_volts);
    const long double lsb = (vmax - vmin) / std::ldexp(1.0L, c.dac_bits);
    // Joint torque that maps to a voltage in [vmin - 1, vmax + 1] (long double oracle of the scaling).
    const long double v_target = vmin - 1.0L + (vmax - vmin + 2.0L) * static_cast<long double>(unit(rng));
    const S tau = static_cast<S>(v_target * static_cast<long double>(c.torque_sign) /
                                 static_cast<long double>(c.volts_per_rated_torque) *
                                 static_cast<long double>(c.rated_torque) * static_cast<long double>(c.gear_ratio));
    const long double v_req = static_cast<long double>(c.torque_sign) * static_cast<long double>(tau) /
                              static_cast<long double>(c.gear_ratio) / static_cast<long double>(c.rated_torque) *
                              static_cast<long double>(c.volts_per_rated_torque);
    const auto cmd = arms::io::torque_to_dac(c, tau);
    const long double eps = 1e-9L * (vmax - vmin);
    if (v_req < vmin - eps || v_req > vmax + eps) {
      ASSERT_EQ(cmd.status, DacStatus::kClamped);
    } else if (v_req > vmin + eps && v_req < vmax - eps) {
      ASSERT_EQ(cmd.status, DacStatus::kOk);
    }
    ASSERT_LT(cmd.code, std::uint32_t{1} << c.dac_bits);
    // The code decodes to the reported voltage, and the two codings differ only in the top bit.
    ASSERT_EQ(arms::io::dac_code_to_volts(c, cmd.code), cmd.volts);
    MotorChannel<S> other = c;
    other.dac_coding = c.dac_coding == DacCoding::kOffsetBinary ? DacCoding::kTwosComplement : DacCoding::kOffsetBinary;
    ASSERT_EQ(arms::io::torque_to_dac(other, tau).code ^ cmd.code, std::uint32_t{1} << (c.dac_bits - 1U));
    // Offset code: brute force the nearest code to the clamped voltage in long double.
    const std::uint32_t offset_code = c.dac_coding == DacCoding::kOffsetBinary
                                          ? cmd.code
                                          : cmd.code ^ (std::uint32_t{1} << (c.dac_bits - 1U));
    const long double v_clamped = std::fmin(std::fmax(v_req, vmin), vmax);
    const long double err = std::fabs(vmin + static_cast<long double>(offset_code) * lsb - v_clamped);
    if (offset_code > 0) {
      ASSERT_LE(err, std::fabs(vmin + static_cast<long double>(offset_code - 1) * lsb - v_clamped) + eps);
    }
    if (offset_code + 1 < (std::uint32_t{1} << c.dac_bits)) {
      ASSERT_LE(err, std::fabs(vmin + static_cast<long double>(offset_code + 1) * lsb - v_clamped) + eps);
    }
    // Round trip torque -> code -> torque within one D/A LSB (in torque) when not clamped.
    if (cmd.status == DacStatus::kOk) {
      const long double lsb_torque = lsb / static_cast<long double>(c.volts_per_rated_torque) *
                                     static_cast<long double>(c.rated_torque) * static_cast<long double>(c.gear_ratio);
      const S back = arms::io::volts_to_torque(c, arms::io::dac_code_to_volts(c, cmd.code));
      const long double slack = kFloat ? 1e-6L * std::fabs(static_cast<long double>(tau)) : 0.0L;
      ASSERT_LE(std::fabs(static_cast<long double>(back) - static_cast<long double>(tau)), lsb_torque + slack);
      // torque_to_volts() agrees with the long double oracle.
      ASSERT_NEAR(static_cast<double>(arms::io::torque_to_volts(c, tau)), static_cast<double>(v_req),
                  kFloat ? 1e-5 : 1e-12);
    }
  }
}

TYPED_TEST(BoardConversion, DacClampingNaNAndInfinity) {
  using S = TypeParam;
  for (DacCoding coding : {DacCoding::kOffsetBinary, DacCoding::kTwosComplement}) {
    MotorChannel<S> c = example_channel<S>();
    c.dac_coding = coding;
    const std::uint32_t zero = coding == DacCoding::kOffsetBinary ? 32768U : 0U;
    const std::uint32_t lowest = coding == DacCoding::kOffsetBinary ? 0U : 32768U;
    const std::uint32_t highest = coding == DacCoding::kOffsetBinary ? 65535U : 32767U;
    // 10 V is 333 % of rated torque at the motor, times gear 100 at the joint.
    const S tau_10v = S(0.318) * S(100) * S(10) / S(3);
    auto big = arms::io::torque_to_dac(c, S(1.5) * tau_10v);
    EXPECT_EQ(big.status, DacStatus::kClamped);
    EXPECT_EQ(big.code, highest);
    EXPECT_NEAR(static_cast<double>(big.volts), 10.0 - 20.0 / 65536.0, 1e-6);
    EXPECT_NEAR(static_cast<double>(big.requested_volts), 15.0, 1e-4);
    auto small = arms::io::torque_to_dac(c, S(-1.5) * tau_10v);
    EXPECT_EQ(small.status, DacStatus::kClamped);
    EXPECT_EQ(small.code, lowest);
    EXPECT_EQ(small.volts, S(-10));
    EXPECT_EQ(arms::io::torque_to_dac(c, std::numeric_limits<S>::infinity()).code, highest);
    EXPECT_EQ(arms::io::torque_to_dac(c, std::numeric_limits<S>::infinity()).status, DacStatus::kClamped);
    EXPECT_EQ(arms::io::torque_to_dac(c, -std::numeric_limits<S>::infinity()).code, lowest);
    auto nan = arms::io::torque_to_dac(c, std::numeric_limits<S>::quiet_NaN());
    EXPECT_EQ(nan.status, DacStatus::kNotANumber);
    EXPECT_EQ(nan.code, zero);
    EXPECT_EQ(nan.volts, S(0));
    EXPECT_TRUE(std::isnan(nan.requested_volts));
    // Just inside the range is not clamped; the top code absorbs the last LSB.
    EXPECT_EQ(arms::io::torque_to_dac(c, S(0.999) * tau_10v).status, DacStatus::kOk);
    EXPECT_EQ(arms::io::torque_to_dac(c, S(-0.999) * tau_10v).status, DacStatus::kOk);
    EXPECT_EQ(arms::io::torque_to_dac(c, S(0)).code, zero);
  }
}

TYPED_TEST(BoardConversion, TorqueSignFlipsVoltage) {
  using S = TypeParam;
  std::mt19937_64 rng(arms::test::kSeed + 103);
  std::uniform_real_distribution<double> tau_dist(-150.0, 150.0);
  MotorChannel<S> pos = example_channel<S>();
  MotorChannel<S> neg = pos;
  neg.torque_sign = -1;
  const long n = arms::test::scaled(5000);
  for (long i = 0; i < n; ++i) {
    const S tau = static_cast<S>(tau_dist(rng));
    const auto a = arms::io::torque_to_dac(pos, tau);
    const auto b = arms::io::torque_to_dac(neg, -tau);
    ASSERT_EQ(a.code, b.code);
    ASSERT_EQ(arms::io::torque_to_volts(pos, tau), -arms::io::torque_to_volts(neg, tau));
    // Positive joint torque gives a positive voltage with torque_sign = +1.
    if (tau > S(0.01)) {
      ASSERT_GT(a.volts, S(0));
    }
    if (tau < S(-0.01)) {
      ASSERT_LT(a.volts, S(0));
    }
    ASSERT_EQ(arms::io::volts_to_torque(neg, a.volts), -arms::io::volts_to_torque(pos, a.volts));
  }
}

// ---------------------------------------------------------------- encoder

// Independent reference: the raw value an ideal N-bit counter shows for a
// 64-bit count, by signed remainder (not masking).
std::uint32_t oracle_raw(std::int64_t count, unsigned bits) {
  const std::int64_t modulus = std::int64_t{1} << bits;
  std::int64_t r = count % modulus;
  if (r < 0) r += modulus;
  return static_cast<std::uint32_t>(r);
}

void random_walk(unsigned bits, std::uint64_t seed, std::int64_t start, long steps, bool use_reset) {
  std::mt19937_64 rng(seed);
  const std::int64_t half = std::int64_t{1} << (bits - 1U);
  std::uniform_int_distribution<std::int64_t> big(-(half - 1), half - 1);  // wraps often
  std::uniform_int_distribution<std::int64_t> small(-5000, 5000);         // typical servo steps
  std::uniform_int_distribution<int> drift_choice(0, 3);
  EncoderUnwrapper unwrapper(static_cast<std::uint8_t>(bits));
  std::int64_t truth = start;
  if (use_reset) {
    unwrapper.reset(oracle_raw(truth, bits), truth);
  } else {
    truth = 0;  // counter cleared at power-up
  }
  std::int64_t wraps_up = 0;
  std::int64_t wraps_down = 0;
  // A biased walk, so that the count leaves the counter's range in one direction, then the other.
  const std::int64_t bias = half / 3;
  for (long i = 0; i < steps; ++i) {
    std::int64_t step = drift_choice(rng) == 0 ? big(rng) : small(rng);
    step += i < steps / 2 ? bias : -bias;
    step = std::min(std::max(step, -half), half - 1);  // the unwrapper's contract: |step| below half the range
    const std::uint32_t before = oracle_raw(truth, bits);
    truth += step;
    const std::uint32_t raw = oracle_raw(truth, bits);
    if (step > 0 && raw < before) ++wraps_up;
    if (step < 0 && raw > before) ++wraps_down;
    const auto reading = unwrapper.update(raw);
    ASSERT_EQ(reading.count, truth) << "bits " << bits << " step " << i;
    ASSERT_EQ(reading.status, (i == 0 && !use_reset) ? EncoderStatus::kFirstRead : EncoderStatus::kOk);
  }
  EXPECT_EQ(unwrapper.count(), truth);
  if (steps >= 1000) {
    EXPECT_GT(wraps_up, 10) << bits;
    EXPECT_GT(wraps_down, 10) << bits;
  }
}

TEST(BoardConversionEncoder, RandomWalks24And32Bit) {
  const long steps = arms::test::scaled(20000);
  for (unsigned bits : {24U, 32U, 16U, 2U}) {
    random_walk(bits, arms::test::kSeed + 200 + bits, 0, steps, false);
    random_walk(bits, arms::test::kSeed + 300 + bits, -(std::int64_t{1} << 40) + 12345, steps, true);
    random_walk(bits, arms::test::kSeed + 400 + bits, (std::int64_t{1} << 45) - 7, steps, true);
  }
}

TEST(BoardConversionEncoder, FirstReadSignExtendsAndHalfRangeIsAWrapBackwards) {
  EncoderUnwrapper u24(24);
  auto r = u24.update(0xFFFFFEU);  // a counter cleared to 0 that moved back by 2
  EXPECT_EQ(r.status, EncoderStatus::kFirstRead);
  EXPECT_EQ(r.count, -2);
  EXPECT_EQ(u24.update(0x000003U).count, 3);  // forward across the wrap
  // A step of exactly half the range is taken as backwards; half - 1 as forwards.
  EncoderUnwrapper u(32);
  u.reset(0, 0);
  EXPECT_EQ(u.update(0x7FFFFFFFU).count, 0x7FFFFFFFLL);
  u.reset(0, 0);
  EXPECT_EQ(u.update(0x80000000U).count, -0x80000000LL);
  // Bits above the width are reported and ignored.
  EncoderUnwrapper u16(16);
  u16.reset(10, 100);
  r = u16.update(0x10000U | 12U);
  EXPECT_EQ(r.status, EncoderStatus::kRawOutOfRange);
  EXPECT_EQ(r.count, 102);
  EXPECT_EQ(u16.counter_bits(), 16);
  u16.clear();
  EXPECT_FALSE(u16.initialized());
  EXPECT_EQ(u16.update(5).status, EncoderStatus::kFirstRead);
}

TYPED_TEST(BoardConversion, CountAngleRoundTripAndSigns) {
  using S = TypeParam;
  constexpr bool kFloat = std::is_same_v<S, float>;
  std::mt19937_64 rng(arms::test::kSeed + 500);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double gears[] = {1.0, 50.0, 100.0, 121.5, 3.7};
  const long n = arms::test::scaled(20000);
  for (long i = 0; i < n; ++i) {
    MotorChannel<S> c;
    c.gear_ratio = static_cast<S>(gears[i % 5]);
    c.angle_sign = unit(rng) < 0.5 ? std::int8_t{1} : std::int8_t{-1};
    c.angle_offset = static_cast<S>(6.0 * unit(rng) - 3.0);
    std::int64_t count;
    if (kFloat) {
      // float resolves single counts only while angle * counts per joint rev / 2pi < ~2^22.
      c.counts_per_rev = std::uint64_t{1} << (8 + (i % 4));  // 256..2048
      count = static_cast<std::int64_t>(unit(rng) * 20000.0) - 10000;
    } else {
      c.counts_per_rev = (i % 2) == 0 ? (std::uint64_t{1} << 20) : (std::uint64_t{1} << 24);
      count = static_cast<std::int64_t>((unit(rng) * 2.0 - 1.0) * std::ldexp(1.0, 40));
    }
    ASSERT_EQ(c.validate(), ChannelError::kNone);
    const S angle = arms::io::count_to_angle(c, count);
    ASSERT_EQ(arms::io::angle_to_count(c, angle), count) << i;
    // long double oracle of the angle.
    const long double pi = 3.141592653589793238462643383279502884L;
    const long double want = static_cast<long double>(c.angle_sign) * 2.0L * pi * static_cast<long double>(count) /
                                 (static_cast<long double>(c.counts_per_rev) * static_cast<long double>(c.gear_ratio)) +
                             static_cast<long double>(c.angle_offset);
    const long double tol = (kFloat ? 2e-7L : 1e-15L) * (std::fabs(want) + 1.0L);
    ASSERT_LE(std::fabs(static_cast<long double>(angle) - want), tol) << i;
    // Sign convention: more counts -> larger angle iff angle_sign = +1.
    const S next = arms::io::count_to_angle(c, count + (kFloat ? 1 : 1000));
    if (c.angle_sign > 0) {
      ASSERT_GT(next, angle);
    } else {
      ASSERT_LT(next, angle);
    }
  }
  // Count 0 is the offset; a full joint revolution is 2 pi.
  MotorChannel<S> c;
  c.gear_ratio = S(100);
  c.angle_offset = S(0.25);
  EXPECT_EQ(arms::io::count_to_angle(c, 0), S(0.25));
  const auto per_rev = static_cast<std::int64_t>(c.counts_per_rev) * 100;
  EXPECT_NEAR(static_cast<double>(arms::io::count_to_angle(c, per_rev)), 0.25 + 2.0 * 3.141592653589793, 1e-6);
  EXPECT_EQ(arms::io::angle_to_count(c, std::numeric_limits<S>::quiet_NaN()), 0);
  EXPECT_EQ(arms::io::angle_to_count(c, std::numeric_limits<S>::infinity()), std::int64_t{1} << 62);
  EXPECT_EQ(arms::io::angle_to_count(c, -std::numeric_limits<S>::infinity()), -(std::int64_t{1} << 62));
}

TEST(BoardConversionEncoder, HomingThroughRawCountsAndAngles) {
  // Pipeline: raw counter -> unwrapper -> angle -> expected count -> expected raw.
  std::mt19937_64 rng(arms::test::kSeed + 600);
  for (std::uint8_t bits : {std::uint8_t{24}, std::uint8_t{32}}) {
    MotorChannel<double> c = example_channel<double>();
    c.counter_bits = bits;
    c.angle_sign = -1;
    c.angle_offset = -1.2;
    std::uniform_int_distribution<std::int64_t> start(-(std::int64_t{1} << 36), std::int64_t{1} << 36);
    std::uniform_int_distribution<std::int64_t> step(-(std::int64_t{1} << (bits - 2)), std::int64_t{1} << (bits - 2));
    std::int64_t truth = start(rng);
    EncoderUnwrapper u(bits);
    // Home: the joint is known to be at the angle of `truth`.
    const std::int64_t homed = arms::io::angle_to_count(c, arms::io::count_to_angle(c, truth));
    ASSERT_EQ(homed, truth);
    u.reset(arms::io::count_to_raw(c, truth), homed);
    const long n = arms::test::scaled(5000);
    for (long i = 0; i < n; ++i) {
      truth += step(rng);
      ASSERT_EQ(arms::io::count_to_raw(c, truth), oracle_raw(truth, bits));
      const auto reading = u.update(arms::io::count_to_raw(c, truth));
      ASSERT_EQ(reading.count, truth);
      ASSERT_EQ(arms::io::angle_to_count(c, arms::io::count_to_angle(c, reading.count)), truth);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------- the moving frame (the wheel)

// A wheel driving back and forth at up to 60 rad/s (100 s of 4 kHz reads) through a 16-bit counter that wraps every 2^16
// counts, read by the unwrapper, converted with the frame's offset n Q (Q = 4 rad, re-based as
// the robot controller does when |angle - offset| passes Q): the unwrapped count is the true
// count across every wrap and every shift (the counter arithmetic never sees the frame), and the
// re-based float angle is the true re-based angle (long double oracle) correctly rounded, to
// half an ulp of the re-based value plus 1e-9 rad (the double evaluation), so it keeps the float
// resolution of a value below 4 rad instead of that of the total angle. angle_to_count with the offset inverts it to the
// counts a float ulp spans.
TEST(BoardConversionFrame, ReBasedAnglesStayExactAcrossCounterWrapsAndShifts) {
  MotorChannel<float> ch = example_channel<double>().cast<float>();
  ch.counter_bits = 16;
  ch.gear_ratio = 1.0f;        // a direct-drive wheel: 2^20 counts per wheel turn
  ch.angle_offset = 0.125f;
  std::mt19937_64 rng(arms::test::kSeed + 91);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const long double counts_per_rad = static_cast<long double>(ch.counts_per_rev) / (2.0L * 3.14159265358979323846264338327950288L);
  EncoderUnwrapper unwrapper(ch.counter_bits);
  std::int64_t count = 0;
  unwrapper.reset(arms::io::count_to_raw(ch, count), count);
  std::int64_t shifts = 0;
  const double q = 4.0;
  double worst_ulps = 0;
  long wraps = 0;
  double speed = 0;
  for (long k = 0; k < arms::test::scaled(400000); ++k) {
    speed = std::min(std::max(speed + 0.5 * u(rng), -60.0), 60.0);  // rad/s, a random walk
    const std::int64_t step = static_cast<std::int64_t>(std::llround(static_cast<long double>(speed) * 0.00025L * counts_per_rad));
    ASSERT_LT(std::llabs(step), std::int64_t{1} << 15);  // less than half the counter per read
    const std::uint32_t before = arms::io::count_to_raw(ch, count);
    count += step;
    const std::uint32_t raw = arms::io::count_to_raw(ch, count);
    wraps += (step > 0 && raw < before) || (step < 0 && raw > before);
    const arms::io::EncoderReading reading = unwrapper.update(raw);
    ASSERT_EQ(reading.count, count) << "k=" << k;
    const double offset = static_cast<double>(shifts) * q;
    const float rebased = arms::io::count_to_angle(ch, reading.count, offset);
    const long double exact = static_cast<long double>(count) / counts_per_rad + 0.125L - offset;
    const long double ulp = static_cast<long double>(std::numeric_limits<float>::epsilon()) *
                            std::max(std::fabs(exact), 1e-30L);
    const long double error = std::fabs(static_cast<long double>(rebased) - exact);
    worst_ulps = std::max(worst_ulps, static_cast<double>(error / ulp));
    ASSERT_LE(error, ulp / 2 + 1e-9L) << "k=" << k;
    // The inverse, to the counts one float ulp spans (plus the rounding to a count).
    const long double spanned = ulp * counts_per_rad;
    ASSERT_LE(std::fabs(static_cast<long double>(arms::io::angle_to_count(ch, rebased, offset) - count)),
              spanned + 1.0L);
    if (std::fabs(rebased) >= 4.0f) shifts += rebased > 0 ? 1 : -1;  // the frame moves on
  }
  std::printf("[ frame ] %ld counter wraps, %lld net shifts: re-based angle within %.3f ulps (of itself)\n", wraps,
              static_cast<long long>(shifts), worst_ulps);
  EXPECT_GT(wraps, 100);
}
