// SPDX-License-Identifier: MIT
// Tests of scenarios as data (arms/motion/scenario.hpp): what add() accepts and refuses, and
// concatenation. Oracles: keyframes built to break exactly one rule (the field known by
// construction); long-double slopes for the bound; shifted copies for concatenation.
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/motion/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/random_scenario.hpp"
#include "support/test_config.hpp"

namespace {

using arms::motion::kChannelCount;
using arms::motion::Keyframe;
using arms::motion::KeyframeError;
using arms::motion::Scenario;
using arms::test::random_scenario;

TEST(ScenarioParser, AddRejectsBadKeyframes) {
  Scenario s;
  Keyframe k;
  EXPECT_EQ(s.add(k), KeyframeError::kNone);
  EXPECT_EQ(s.add(k), KeyframeError::kTimeNotIncreasing);
  k.t = 1.0;
  k.value[5] = std::nan("");
  EXPECT_EQ(s.add(k), KeyframeError::kNotFinite);
  EXPECT_EQ(s.size(), 1u);
}

TEST(Scenario, ConcatenateJoinsInTime) {
  std::mt19937_64 rng(arms::test::kSeed + 9);
  const Scenario a = random_scenario(rng, 4, false);
  Scenario b = random_scenario(rng, 3, false);
  Scenario out;
  EXPECT_EQ(arms::motion::concatenate(a, b, 0.0, out), arms::motion::ConcatError::kDiscontinuous);
  EXPECT_EQ(arms::motion::concatenate(a, b, -1.0, out), arms::motion::ConcatError::kGapInvalid);
  EXPECT_EQ(arms::motion::concatenate(a, Scenario{}, 1.0, out), arms::motion::ConcatError::kEmpty);
  ASSERT_EQ(arms::motion::concatenate(a, b, 0.5, out), arms::motion::ConcatError::kNone);
  ASSERT_EQ(out.size(), 7u);
  EXPECT_DOUBLE_EQ(out.keyframes()[4].t, a.end_time() + 0.5);
  EXPECT_EQ(out.keyframes()[5].value, b.keyframes()[1].value);
  // Gap 0 with a matching start: the joint keyframe is merged.
  Scenario c;
  Keyframe k0 = a.back();
  for (int i = 0; i < 3; ++i) {
    k0.t = 10.0 + i;
    ASSERT_EQ(c.add(k0), arms::motion::KeyframeError::kNone);
  }
  ASSERT_EQ(arms::motion::concatenate(a, c, 0.0, out), arms::motion::ConcatError::kNone);
  EXPECT_EQ(out.size(), 6u);
  EXPECT_DOUBLE_EQ(out.end_time(), a.end_time() + 2.0);
}

TEST(Scenario, BoundsAreCheckedWithTheOffendingField) {
  Scenario s;
  Keyframe k;
  std::size_t field = 99;
  k.t = 2e150;
  EXPECT_EQ(s.check(k, &field), KeyframeError::kOutOfRange);
  EXPECT_EQ(field, 0u);
  k.t = -1e150;  // the bound itself is allowed
  k.value[5] = -1e151;
  EXPECT_EQ(s.check(k, &field), KeyframeError::kOutOfRange);
  EXPECT_EQ(field, 6u);
  EXPECT_EQ(s.add(k), KeyframeError::kOutOfRange);
  EXPECT_TRUE(s.empty());
  k.value[5] = 1e150;
  EXPECT_EQ(s.add(k), KeyframeError::kNone);
  // From -1e150 s to 0 s is 1e150 s: a value change of 2e150 is a slope of 2: fine.
  k.t = 0.0;
  k.value[5] = -1e150;
  EXPECT_EQ(s.add(k), KeyframeError::kNone);
  // 1 in 1e-151 s on channel 3: a slope of 1e151 per s.
  k.t = 1e-151;
  k.value[3] = 1.0;
  EXPECT_EQ(s.check(k, &field), KeyframeError::kSlopeTooLarge);
  EXPECT_EQ(field, 4u);
  EXPECT_EQ(s.add(k), KeyframeError::kSlopeTooLarge);
  EXPECT_EQ(s.size(), 2u);
  k.t = 1e-150;  // slope 1e150: the bound itself
  EXPECT_EQ(s.check(k, &field), KeyframeError::kNone);
  EXPECT_EQ(field, 0u);
  // The order of the rules: not finite before not increasing before out of range.
  k.t = -1.0;
  k.value[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.check(k, &field), KeyframeError::kNotFinite);
  EXPECT_EQ(field, 1u);
  k.value[0] = 1e200;
  EXPECT_EQ(s.check(k), KeyframeError::kTimeNotIncreasing);
}

// Seeded extreme keyframes (magnitudes 1e-300 .. 1e308, steps 1e-300 .. 1e300 s): add() accepts
// exactly those an 80-bit long double evaluation of the rules accepts (no overflow in long double;
// cases within 1e-9 of a bound are skipped, where the double rounding of the slope decides).
TEST(Scenario, ExtremeKeyframesRefusedExactlyWhenBeyondTheBounds) {
  std::mt19937_64 rng(arms::test::kSeed + 701);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto extreme = [&](double lo_exp, double hi_exp) {
    const double sign = u(rng) < 0.5 ? -1.0 : 1.0;
    return sign * std::pow(10.0, lo_exp + (hi_exp - lo_exp) * u(rng));
  };
  long accepted = 0, refused = 0;
  for (long trial = 0; trial < arms::test::scaled(3000); ++trial) {
    Scenario s;
    Keyframe last;
    bool have_last = false;
    double t = extreme(-300.0, 200.0);
    for (int i = 0; i < 8; ++i) {
      Keyframe k;
      k.t = t;
      for (double& v : k.value) v = u(rng) < 0.3 ? 0.0 : extreme(-300.0, u(rng) < 0.5 ? 160.0 : 308.0);
      // Oracle in long double.
      const long double bound = 1e150L;
      bool in_range = std::fabs(static_cast<long double>(k.t)) <= bound;
      bool borderline = false;
      for (const double v : k.value) in_range = in_range && std::fabs(static_cast<long double>(v)) <= bound;
      bool slope_ok = true;
      if (have_last && in_range && k.t > last.t) {
        const long double h = static_cast<long double>(k.t) - static_cast<long double>(last.t);
        for (std::size_t c = 0; c < kChannelCount; ++c) {
          const long double slope =
              std::fabs((static_cast<long double>(k.value[c]) - static_cast<long double>(last.value[c])) / h);
          slope_ok = slope_ok && slope <= bound;
          borderline = borderline || std::fabs(slope / bound - 1.0L) < 1e-9L;
        }
      }
      const KeyframeError e = s.add(k);
      if (have_last && !(k.t > last.t)) {  // a step absorbed by rounding
        ASSERT_EQ(e, KeyframeError::kTimeNotIncreasing);
      } else if (!borderline) {
        if (!in_range) {
          ASSERT_EQ(e, KeyframeError::kOutOfRange) << trial << " " << i;
        } else if (!slope_ok) {
          ASSERT_EQ(e, KeyframeError::kSlopeTooLarge) << trial << " " << i;
        } else {
          ASSERT_EQ(e, KeyframeError::kNone) << trial << " " << i;
        }
      }
      if (e == KeyframeError::kNone) {
        last = k;
        have_last = true;
        ++accepted;
      } else {
        ++refused;
      }
      t += std::fabs(extreme(-300.0, 300.0));
    }
  }
  std::printf("extreme keyframes: %ld accepted, %ld refused\n", accepted, refused);
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0);
}

TEST(Scenario, EveryErrorHasADistinctName) {
  std::set<std::string> names;
  for (const KeyframeError e : {KeyframeError::kNone, KeyframeError::kNotFinite, KeyframeError::kTimeNotIncreasing,
                                KeyframeError::kOutOfRange, KeyframeError::kSlopeTooLarge}) {
    names.insert(arms::motion::to_string(e));
  }
  EXPECT_EQ(names.size(), 5u);
  using C = arms::motion::ConcatError;
  std::set<std::string> concat;
  for (const C e : {C::kNone, C::kEmpty, C::kGapInvalid, C::kDiscontinuous, C::kKeyframeRefused}) {
    concat.insert(arms::motion::to_string(e));
  }
  EXPECT_EQ(concat.size(), 5u);
  EXPECT_STREQ(arms::motion::to_string(static_cast<KeyframeError>(200)), "unknown error");
  EXPECT_STREQ(arms::motion::to_string(static_cast<C>(200)), "unknown error");
}

TEST(Scenario, ConcatenationTooSteepAcrossTheJointIsRefused) {
  Scenario a, b, out;
  Keyframe k;
  ASSERT_EQ(a.add(k), KeyframeError::kNone);
  k.value[2] = 1e140;  // b starts 1e140 away: in 1e-10 s a slope of 1e150 ... times 10
  ASSERT_EQ(b.add(k), KeyframeError::kNone);
  EXPECT_EQ(arms::motion::concatenate(a, b, 1e-11, out), arms::motion::ConcatError::kKeyframeRefused);
  EXPECT_TRUE(out.empty());
  ASSERT_EQ(arms::motion::concatenate(a, b, 1.0, out), arms::motion::ConcatError::kNone);
  EXPECT_EQ(out.size(), 2u);
}
}  // namespace
