// SPDX-License-Identifier: MIT
// Tests of JointLimits / TrajectorySettings validation, to_string and cast.
#include "arms/trajectory/joint_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <ostream>
#include <set>
#include <string>
#include <string_view>

#include "support/test_config.hpp"

namespace arms {
// Readable failure messages.
void PrintTo(ConfigError e, std::ostream* os) { *os << static_cast<int>(e) << " (" << to_string(e) << ")"; }
}  // namespace arms

namespace {

using arms::ConfigError;

// Every enumerator; ToStringIsNonEmptyAndDistinct checks that the value after the last is unknown.
constexpr ConfigError kAllErrors[] = {
    ConfigError::kNone,
    ConfigError::kNotANumber,
    ConfigError::kInfiniteRate,
    ConfigError::kAngleRangeEmpty,
    ConfigError::kVelocityMinNotNegative,
    ConfigError::kVelocityMaxNotPositive,
    ConfigError::kAccelerationMinNotNegative,
    ConfigError::kAccelerationMaxNotPositive,
    ConfigError::kTorqueMaxNotPositive,
    ConfigError::kSamplePeriodNotPositive,
    ConfigError::kSamplePeriodTooSmall,
    ConfigError::kWeightNotPositive,
    ConfigError::kBrakingHorizonTooLong,
    ConfigError::kBelowResolution,
    ConfigError::kUnknownMode,
    ConfigError::kNotConfigured,
    ConfigError::kWeightOutOfRange,
    ConfigError::kMagnitudeTooLarge,
};

template <typename S>
class JointLimitsTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(JointLimitsTyped, Scalars);

template <typename S>
arms::JointLimits<S> valid_limits() {
  // angle, velocity, acceleration, torque: distinct magnitudes so that a swapped field shows.
  return {S(-1.5), S(2.25), S(-3.5), S(4.75), S(-100), S(150), S(20.5)};
}

template <typename S>
constexpr S nan_v() {
  return std::numeric_limits<S>::quiet_NaN();
}
template <typename S>
constexpr S inf_v() {
  return std::numeric_limits<S>::infinity();
}

//! Each of the seven fields, by index.
template <typename S>
S& field(arms::JointLimits<S>& l, int i) {
  switch (i) {
    case 0: return l.angle_min;
    case 1: return l.angle_max;
    case 2: return l.velocity_min;
    case 3: return l.velocity_max;
    case 4: return l.acceleration_min;
    case 5: return l.acceleration_max;
    default: return l.torque_max;
  }
}

TYPED_TEST(JointLimitsTyped, ValidLimitsAreAccepted) {
  using S = TypeParam;
  EXPECT_EQ(valid_limits<S>().validate(), ConfigError::kNone);
  EXPECT_EQ(arms::JointLimits<S>{}.validate(), ConfigError::kNone);  // the defaults: a wheel with unit rates
  // Infinite angle limits (the wheel) and an infinite torque limit are valid.
  arms::JointLimits<S> wheel = valid_limits<S>();
  wheel.angle_min = -inf_v<S>();
  wheel.angle_max = inf_v<S>();
  wheel.torque_max = inf_v<S>();
  EXPECT_EQ(wheel.validate(), ConfigError::kNone);
  EXPECT_FALSE(wheel.has_angle_limits());
  // One-sided angle limits are valid and count as angle limits.
  arms::JointLimits<S> one_sided = wheel;
  one_sided.angle_max = S(1);
  EXPECT_EQ(one_sided.validate(), ConfigError::kNone);
  EXPECT_TRUE(one_sided.has_angle_limits());
  one_sided = wheel;
  one_sided.angle_min = S(-1);
  EXPECT_TRUE(one_sided.has_angle_limits());
  EXPECT_TRUE(valid_limits<S>().has_angle_limits());
  EXPECT_FALSE(arms::JointLimits<S>{}.has_angle_limits());
  // Tiny but positive rates, tiny but non-empty angle range.
  arms::JointLimits<S> tiny = valid_limits<S>();
  tiny.angle_max = std::nextafter(tiny.angle_min, inf_v<S>());
  tiny.velocity_min = -std::numeric_limits<S>::denorm_min();
  tiny.velocity_max = std::numeric_limits<S>::denorm_min();
  tiny.acceleration_min = -std::numeric_limits<S>::min();
  tiny.acceleration_max = std::numeric_limits<S>::min();
  tiny.torque_max = std::numeric_limits<S>::denorm_min();
  EXPECT_EQ(tiny.validate(), ConfigError::kNone);
}

TYPED_TEST(JointLimitsTyped, NaNInEachFieldIsNotANumber) {
  using S = TypeParam;
  for (int i = 0; i < 7; ++i) {
    arms::JointLimits<S> l = valid_limits<S>();
    field(l, i) = nan_v<S>();
    EXPECT_EQ(l.validate(), ConfigError::kNotANumber) << "field " << i;
    field(l, i) = -nan_v<S>();
    EXPECT_EQ(l.validate(), ConfigError::kNotANumber) << "field " << i << " (negative NaN)";
  }
}

TYPED_TEST(JointLimitsTyped, InfiniteVelocityOrAccelerationIsInfiniteRate) {
  using S = TypeParam;
  for (int i = 2; i < 6; ++i) {
    for (const S x : {inf_v<S>(), -inf_v<S>()}) {
      arms::JointLimits<S> l = valid_limits<S>();
      field(l, i) = x;
      EXPECT_EQ(l.validate(), ConfigError::kInfiniteRate) << "field " << i << " = " << x;
    }
  }
}

TYPED_TEST(JointLimitsTyped, EachSignOrRangeErrorIsReported) {
  using S = TypeParam;
  const auto with = [](int i, S x) {
    arms::JointLimits<S> l = valid_limits<S>();
    field(l, i) = x;
    return l.validate();
  };
  // angle_min >= angle_max, including equal, swapped and both infinite on one side.
  EXPECT_EQ(with(0, S(2.25)), ConfigError::kAngleRangeEmpty);
  EXPECT_EQ(with(0, S(3)), ConfigError::kAngleRangeEmpty);
  EXPECT_EQ(with(1, S(-1.5)), ConfigError::kAngleRangeEmpty);
  EXPECT_EQ(with(0, inf_v<S>()), ConfigError::kAngleRangeEmpty);
  EXPECT_EQ(with(1, -inf_v<S>()), ConfigError::kAngleRangeEmpty);
  {
    arms::JointLimits<S> l = valid_limits<S>();
    l.angle_min = inf_v<S>();
    l.angle_max = inf_v<S>();
    EXPECT_EQ(l.validate(), ConfigError::kAngleRangeEmpty);
  }
  // vmin >= 0 (zero of either sign counts as not negative).
  for (const S x : {S(0), -S(0), S(0.5), S(10)}) EXPECT_EQ(with(2, x), ConfigError::kVelocityMinNotNegative) << x;
  // vmax <= 0.
  for (const S x : {S(0), -S(0), S(-0.5)}) EXPECT_EQ(with(3, x), ConfigError::kVelocityMaxNotPositive) << x;
  // amin >= 0.
  for (const S x : {S(0), -S(0), S(1)}) EXPECT_EQ(with(4, x), ConfigError::kAccelerationMinNotNegative) << x;
  // amax <= 0.
  for (const S x : {S(0), -S(0), S(-1)}) EXPECT_EQ(with(5, x), ConfigError::kAccelerationMaxNotPositive) << x;
  // torque_max <= 0, including -inf.
  for (const S x : {S(0), -S(0), S(-1), -inf_v<S>()}) {
    EXPECT_EQ(with(6, x), ConfigError::kTorqueMaxNotPositive) << x;
  }
}

template <typename S>
arms::TrajectorySettings<S> settings(S period, S w1 = S(1), S w2 = S(1)) {
  arms::TrajectorySettings<S> s;
  s.period = period;
  s.w1 = w1;
  s.w2 = w2;
  return s;
}

TYPED_TEST(JointLimitsTyped, SettingsValidation) {
  using S = TypeParam;
  const arms::JointLimits<S> l = valid_limits<S>();
  EXPECT_EQ(arms::TrajectorySettings<S>{}.validate(l), ConfigError::kNone);
  EXPECT_EQ(arms::TrajectorySettings<S>{}.period, S(0.0005));  // the ARMS 0.5 ms
  EXPECT_EQ(settings(S(0.01), S(0.1), S(10)).validate(l), ConfigError::kNone);
  // The limits are checked first.
  arms::JointLimits<S> bad = l;
  bad.velocity_max = S(-1);
  EXPECT_EQ(arms::TrajectorySettings<S>{}.validate(bad), ConfigError::kVelocityMaxNotPositive);
  // T <= 0, NaN, inf.
  for (const S t : {S(0), -S(0), S(-0.001), -std::numeric_limits<S>::denorm_min()}) {
    EXPECT_EQ(settings(t).validate(l), ConfigError::kSamplePeriodNotPositive) << t;
  }
  EXPECT_EQ(settings(nan_v<S>()).validate(l), ConfigError::kNotANumber);
  EXPECT_EQ(settings(inf_v<S>()).validate(l), ConfigError::kInfiniteRate);
  EXPECT_EQ(settings(-inf_v<S>()).validate(l), ConfigError::kInfiniteRate);
  // Weights.
  for (const S w : {S(0), -S(0), S(-1)}) {
    EXPECT_EQ(settings(S(0.001), w, S(1)).validate(l), ConfigError::kWeightNotPositive) << "w1 = " << w;
    EXPECT_EQ(settings(S(0.001), S(1), w).validate(l), ConfigError::kWeightNotPositive) << "w2 = " << w;
  }
  EXPECT_EQ(settings(S(0.001), nan_v<S>(), S(1)).validate(l), ConfigError::kNotANumber);
  EXPECT_EQ(settings(S(0.001), S(1), nan_v<S>()).validate(l), ConfigError::kNotANumber);
  EXPECT_EQ(settings(S(0.001), inf_v<S>(), S(1)).validate(l), ConfigError::kInfiniteRate);
  EXPECT_EQ(settings(S(0.001), S(1), inf_v<S>()).validate(l), ConfigError::kInfiniteRate);
  // Infinite angle limits with valid settings: the wheel.
  arms::JointLimits<S> wheel = l;
  wheel.angle_min = -inf_v<S>();
  wheel.angle_max = inf_v<S>();
  EXPECT_EQ(arms::TrajectorySettings<S>{}.validate(wheel), ConfigError::kNone);
}

// T^2 * min(|amin|, amax) must be a normal number. Boundaries built from powers of two
// (exact in both types): T = 2^-e with 2 e = -min_exponent + 1 gives T^2 = the smallest normal.
TYPED_TEST(JointLimitsTyped, TinySamplePeriodUnderflows) {
  using S = TypeParam;
  const int e = (1 - std::numeric_limits<S>::min_exponent) / 2;  // double: 511, float: 63
  const S t_ok = std::ldexp(S(1), -e);
  ASSERT_EQ(t_ok * t_ok, std::numeric_limits<S>::min());
  // Keep the braking horizon short: |v| / (T |a|) far below 10^6. No angle limits (the wheel), so
  // the angle-resolution rule (kBelowResolution) does not apply and only the underflow is tested.
  arms::JointLimits<S> l{-inf_v<S>(), inf_v<S>(), -t_ok, t_ok, S(-1), S(1), S(1)};
  EXPECT_EQ(settings(t_ok).validate(l), ConfigError::kNone);
  const S t_small = t_ok / S(2);
  l.velocity_min = -t_small;
  l.velocity_max = t_small;
  EXPECT_EQ(settings(t_small).validate(l), ConfigError::kSamplePeriodTooSmall);
  EXPECT_EQ(settings(std::numeric_limits<S>::denorm_min()).validate(l), ConfigError::kSamplePeriodTooSmall);
  // The smaller of the two acceleration bounds decides, whichever sign it has.
  l.velocity_min = -t_ok;
  l.velocity_max = t_ok;
  l.acceleration_min = S(-0.5);
  EXPECT_EQ(settings(t_ok).validate(l), ConfigError::kSamplePeriodTooSmall);
  l.acceleration_min = S(-1);
  l.acceleration_max = S(0.5);
  EXPECT_EQ(settings(t_ok).validate(l), ConfigError::kSamplePeriodTooSmall);
  l.acceleration_max = S(4);
  l.acceleration_min = S(-4);
  EXPECT_EQ(settings(t_small).validate(l), ConfigError::kNone);  // T^2 a = 2^-2 * 4 * min = min
}

// A full-speed stop takes about vmax / (T |amin|) samples (deceleration from vmax uses amin),
// and |vmin| / (T amax); either above 10^6 is rejected.
// (No angle limits here, so that the angle-resolution rule does not interfere in float.)
TYPED_TEST(JointLimitsTyped, BrakingHorizonTooLong) {
  using S = TypeParam;
  ASSERT_EQ(arms::kMaxBrakingSamples, 1.0e6);
  arms::JointLimits<S> l{-inf_v<S>(), inf_v<S>(), S(-100), S(100), S(-1000), S(1), S(1)};
  const arms::TrajectorySettings<S> s = settings(S(0.001));
  // vmax / (T |amin|) = 100, |vmin| / (T amax) = 10^5: fine.
  EXPECT_EQ(s.validate(l), ConfigError::kNone);
  // |vmin| / (T amax) = 2 * 10^6.
  l.velocity_min = S(-2000);
  EXPECT_EQ(s.validate(l), ConfigError::kBrakingHorizonTooLong);
  // vmax = 10^5 against |amin| = 1000: 10^5 samples, fine (pairing vmax with amax would be 10^8).
  l.velocity_min = S(-100);
  l.velocity_max = S(1e5);
  EXPECT_EQ(s.validate(l), ConfigError::kNone);
  // vmax / (T |amin|) = 2 * 10^6.
  l.velocity_max = S(2e6);
  EXPECT_EQ(s.validate(l), ConfigError::kBrakingHorizonTooLong);
  // Just inside / outside the bound (10 % either side).
  l = {-inf_v<S>(), inf_v<S>(), S(-0.9), S(0.9), S(-1), S(1), S(1)};
  const arms::TrajectorySettings<S> micro = settings(S(1e-6));
  EXPECT_EQ(micro.validate(l), ConfigError::kNone);  // 0.9 / (1e-6 * 1) = 9 * 10^5
  l.velocity_max = S(1.1);
  EXPECT_EQ(micro.validate(l), ConfigError::kBrakingHorizonTooLong);  // 1.1 * 10^6
  // ARMS at its defaults: 62.83 rad/s at 200 rad/s^2 and 0.5 ms is 628 samples.
  const arms::JointLimits<S> wheel{-inf_v<S>(), inf_v<S>(), S(-62.83), S(62.83), S(-200), S(200), S(20.1)};
  EXPECT_EQ(arms::TrajectorySettings<S>{}.validate(wheel), ConfigError::kNone);
}

// With angle limits, one sample's velocity change T^2 min(|amin|, amax) must span at least
// kMinResolutionUlps (16) ulps of the angle scale max(1, |angle_min|, |angle_max|) (finite sides).
// Probed at 0.4x and 1.2x of 16 eps scale, so that the test holds whether "ulp" means eps * scale
// or the spacing of the floating-point numbers at scale (between eps scale / 2 and eps scale).
TYPED_TEST(JointLimitsTyped, BelowAngleResolution) {
  using S = TypeParam;
  ASSERT_EQ(arms::kMinResolutionUlps, 16.0);
  const S t = S(1e-4);
  const auto limits_for = [&](S angle_min, S angle_max, S scale, double factor) {
    const S resolution = S(16) * std::numeric_limits<S>::epsilon() * scale;
    const S a = static_cast<S>(factor) * resolution / (t * t);
    // vmax small enough for the braking-horizon rule: vmax / (T a) = 10 samples.
    return arms::JointLimits<S>{angle_min, angle_max, -S(10) * t * a, S(10) * t * a, -a, S(2) * a, S(1)};
  };
  const arms::TrajectorySettings<S> s = settings(t);
  const S pi = S(3.14159265358979323846);
  EXPECT_EQ(s.validate(limits_for(-pi, pi, pi, 0.4)), ConfigError::kBelowResolution);
  EXPECT_EQ(s.validate(limits_for(-pi, pi, pi, 1.2)), ConfigError::kNone);
  // The scale is at least 1: a small range does not make a smaller acceleration resolvable.
  EXPECT_EQ(s.validate(limits_for(S(-0.1), S(0.1), S(1), 0.4)), ConfigError::kBelowResolution);
  EXPECT_EQ(s.validate(limits_for(S(-0.1), S(0.1), S(1), 1.2)), ConfigError::kNone);
  // Asymmetric range: the larger magnitude decides.
  EXPECT_EQ(s.validate(limits_for(S(-0.5), S(40), S(40), 0.4)), ConfigError::kBelowResolution);
  EXPECT_EQ(s.validate(limits_for(S(-0.5), S(40), S(40), 1.2)), ConfigError::kNone);
  // One-sided limits: only the finite side counts.
  EXPECT_EQ(s.validate(limits_for(-inf_v<S>(), S(1000), S(1000), 0.4)), ConfigError::kBelowResolution);
  EXPECT_EQ(s.validate(limits_for(-inf_v<S>(), S(1000), S(1000), 1.2)), ConfigError::kNone);
  // The smaller acceleration bound decides (amax = 2 |amin| in limits_for; here amax is the small one).
  arms::JointLimits<S> l = limits_for(-pi, pi, pi, 1.2);
  l.acceleration_max = -l.acceleration_min / S(3);  // 0.4x
  EXPECT_EQ(s.validate(l), ConfigError::kBelowResolution);
  // No angle limits (the wheel): the rule does not apply.
  EXPECT_EQ(s.validate(limits_for(-inf_v<S>(), inf_v<S>(), pi, 0.4)), ConfigError::kNone);
  EXPECT_EQ(s.validate(limits_for(-inf_v<S>(), inf_v<S>(), pi, 0.01)), ConfigError::kNone);
  // The ARMS setting (0.5 ms, 200 rad/s^2, +-pi) is far above it in both types.
  const arms::JointLimits<S> arms_like{-pi, pi, S(-14.97), S(14.97), S(-200), S(200), S(10.6)};
  EXPECT_EQ(arms::TrajectorySettings<S>{}.validate(arms_like), ConfigError::kNone);
}

TEST(JointLimits, UnknownTrajectoryModeIsRejected) {
  const arms::JointLimits<double> limits = valid_limits<double>();
  arms::TrajectorySettings<double> settings;
  EXPECT_EQ(settings.validate(limits), ConfigError::kNone);
  settings.mode = arms::TrajectoryMode::kNoOvershoot;
  EXPECT_EQ(settings.validate(limits), ConfigError::kNone);
  settings.mode = static_cast<arms::TrajectoryMode>(7);
  EXPECT_EQ(settings.validate(limits), ConfigError::kUnknownMode);
}

TEST(JointLimits, ToStringIsNonEmptyAndDistinct) {
  std::set<std::string> texts;
  for (const ConfigError e : kAllErrors) {
    const char* text = arms::to_string(e);
    ASSERT_NE(text, nullptr);
    const std::string s(text);
    EXPECT_FALSE(s.empty()) << static_cast<int>(e);
    EXPECT_NE(s, "unknown error") << static_cast<int>(e);
    texts.insert(s);
  }
  EXPECT_EQ(texts.size(), std::size(kAllErrors));
  // The enumerators are 0 .. N-1 in this order, and N is not one (a new enumerator must be added above).
  for (std::size_t i = 0; i < std::size(kAllErrors); ++i) EXPECT_EQ(static_cast<std::size_t>(kAllErrors[i]), i);
  EXPECT_EQ(std::string_view(arms::to_string(static_cast<ConfigError>(std::size(kAllErrors)))), "unknown error");
  // A value outside the enumerators still gives a text, distinct from all of them.
  const std::string other = arms::to_string(static_cast<ConfigError>(200));
  EXPECT_FALSE(other.empty());
  EXPECT_EQ(texts.count(other), 0U);
  static_assert(arms::to_string(ConfigError::kNone)[0] != '\0', "to_string is usable in constant expressions");
}

TEST(JointLimits, CastRoundTrips) {
  // float -> double -> float is exact for every value, including infinities; random fields.
  std::mt19937_64 rng(arms::test::kSeed + 401);
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  const long count = arms::test::scaled(10000);
  for (long i = 0; i < count; ++i) {
    arms::JointLimits<float> f{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    if (i % 7 == 0) {
      f.angle_min = -std::numeric_limits<float>::infinity();
      f.angle_max = std::numeric_limits<float>::infinity();
      f.torque_max = std::numeric_limits<float>::infinity();
    }
    const arms::JointLimits<double> d = f.cast<double>();
    EXPECT_EQ(d.angle_min, static_cast<double>(f.angle_min));
    EXPECT_EQ(d.angle_max, static_cast<double>(f.angle_max));
    EXPECT_EQ(d.velocity_min, static_cast<double>(f.velocity_min));
    EXPECT_EQ(d.velocity_max, static_cast<double>(f.velocity_max));
    EXPECT_EQ(d.acceleration_min, static_cast<double>(f.acceleration_min));
    EXPECT_EQ(d.acceleration_max, static_cast<double>(f.acceleration_max));
    EXPECT_EQ(d.torque_max, static_cast<double>(f.torque_max));
    const arms::JointLimits<float> back = d.cast<float>();
    EXPECT_EQ(std::memcmp(&back, &f, sizeof f), 0) << i;
    if (::testing::Test::HasFailure()) return;
  }
  // double -> float: each field lands in its own place, rounded to nearest.
  const arms::JointLimitsd d{-1.9198621771937625, 1.6580627893946132, -14.97, 14.97, -200.0, 250.0, 20.8};
  const arms::JointLimitsf f = d.cast<float>();
  EXPECT_EQ(f.angle_min, static_cast<float>(-1.9198621771937625));
  EXPECT_EQ(f.angle_max, static_cast<float>(1.6580627893946132));
  EXPECT_EQ(f.velocity_min, static_cast<float>(-14.97));
  EXPECT_EQ(f.velocity_max, static_cast<float>(14.97));
  EXPECT_EQ(f.acceleration_min, -200.0f);
  EXPECT_EQ(f.acceleration_max, 250.0f);
  EXPECT_EQ(f.torque_max, static_cast<float>(20.8));
  EXPECT_EQ(f.validate(), ConfigError::kNone);
  // Values exactly representable in float survive double -> float -> double.
  const arms::JointLimitsd exact{-1.5, 2.25, -3.5, 4.75, -100.0, 150.0, 20.5};
  const arms::JointLimitsd again = exact.cast<float>().cast<double>();
  EXPECT_EQ(std::memcmp(&again, &exact, sizeof exact), 0);
  // constexpr
  constexpr arms::JointLimitsf cf = arms::JointLimitsd{-1.0, 1.0, -2.0, 2.0, -3.0, 3.0, 4.0}.cast<float>();
  static_assert(cf.torque_max == 4.0f && cf.acceleration_min == -3.0f, "cast is constexpr");
}

}  // namespace
