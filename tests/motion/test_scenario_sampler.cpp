// SPDX-License-Identifier: MIT
// Tests of the scenario sampler (arms/motion/scenario_sampler.hpp).
// Oracles: an independent evaluation of the interpolant (Bezier control points y0 + h m0 / 3,
// y1 - h m1 / 3 evaluated by de Casteljau, slopes from the Fritsch-Carlson condition written
// in its 3 (h0 + h1) form); one-sided finite differences on both sides of each keyframe;
// composite Simpson quadrature of the sampled wheel rate; for extreme keyframes, finiteness of
// every output and the keyframe values themselves at the keyframe times.
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/motion/scenario_sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/random_scenario.hpp"
#include "support/test_config.hpp"

namespace {

using arms::motion::channel::kWheelRate;
using arms::motion::kChannelCount;
using arms::motion::Keyframe;
using arms::motion::Sampler;
using arms::motion::SamplerOptions;
using arms::motion::Scenario;
using arms::test::random_scenario;

struct Oracle {
  const Scenario& s;
  std::vector<std::array<double, kChannelCount>> m;

  explicit Oracle(const Scenario& scenario) : s(scenario), m(scenario.size()) {
    const auto& k = s.keyframes();
    for (std::size_t i = 1; i + 1 < k.size(); ++i) {
      const double h0 = k[i].t - k[i - 1].t, h1 = k[i + 1].t - k[i].t;
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        const double d0 = (k[i].value[c] - k[i - 1].value[c]) / h0;
        const double d1 = (k[i + 1].value[c] - k[i].value[c]) / h1;
        // Weighted harmonic mean written as 3 (h0 + h1) / (...): w1 + w2 = 3 (h0 + h1).
        m[i][c] = (d0 > 0.0 && d1 > 0.0) || (d0 < 0.0 && d1 < 0.0)
                      ? 3.0 * (h0 + h1) / ((2.0 * h1 + h0) / d0 + (h1 + 2.0 * h0) / d1)
                      : 0.0;
      }
    }
  }

  // De Casteljau on the Bezier control points of the Hermite segment.
  [[nodiscard]] double value(double t, std::size_t c) const {
    const auto& k = s.keyframes();
    if (t <= k.front().t) return k.front().value[c];
    if (t >= k.back().t) return k.back().value[c];
    std::size_t i = 0;
    while (k[i + 1].t <= t) ++i;
    const double h = k[i + 1].t - k[i].t, u = (t - k[i].t) / h;
    double p[4] = {k[i].value[c], k[i].value[c] + h * m[i][c] / 3.0, k[i + 1].value[c] - h * m[i + 1][c] / 3.0,
                   k[i + 1].value[c]};
    for (int level = 3; level > 0; --level) {
      for (int j = 0; j < level; ++j) p[j] = (1.0 - u) * p[j] + u * p[j + 1];
    }
    return p[0];
  }
};

std::array<double, kChannelCount> channels(const arms::motion::ScenarioSample<double>& smp) {
  std::array<double, kChannelCount> out{};
  for (int i = 0; i < 3; ++i) {
    const auto u = static_cast<std::size_t>(i);
    out[0 + u] = smp.command.arm1.position[i];
    out[4 + u] = smp.command.arm2[i];
    out[7 + u] = smp.command.arm3[i];
    out[10 + u] = smp.command.arm4[i];
  }
  out[3] = smp.command.arm1.heading;
  out[13] = smp.wheel_rate;
  return out;
}

std::array<double, kChannelCount> rates(const arms::motion::ScenarioSample<double>& smp) {
  std::array<double, kChannelCount> out{};
  for (int i = 0; i < 3; ++i) {
    const auto u = static_cast<std::size_t>(i);
    out[0 + u] = smp.velocity[0][i];
    out[4 + u] = smp.velocity[1][i];
    out[7 + u] = smp.velocity[2][i];
    out[10 + u] = smp.velocity[3][i];
  }
  out[3] = smp.heading_rate;
  out[13] = std::nan("");  // the wheel rate's derivative is not reported
  return out;
}

SamplerOptions plain() {
  SamplerOptions o;
  o.project_arm4 = false;
  return o;
}

TEST(ScenarioSampler, MatchesIndependentEvaluationAndReproducesKeyframes) {
  std::mt19937_64 rng(arms::test::kSeed + 2);
  const long n = arms::test::scaled(100);
  for (long trial = 0; trial < n; ++trial) {
    const Scenario s = random_scenario(rng, 2 + static_cast<std::size_t>(trial % 20), false);
    Sampler<double> sampler(s, plain());
    const Oracle oracle(s);
    // Keyframes exactly (the basis is 1, 0, 0, 0 there).
    for (const Keyframe& k : s.keyframes()) {
      const auto v = channels(sampler.sample_const(k.t));
      for (std::size_t c = 0; c < kChannelCount; ++c) ASSERT_EQ(v[c], k.value[c]);
    }
    std::uniform_real_distribution<double> ut(s.start_time() - 1.0, s.end_time() + 1.0);
    for (int i = 0; i < 200; ++i) {
      const double t = ut(rng);
      const auto v = channels(sampler.sample(t));  // random order: the cursor must fall back to the search
      for (std::size_t c = 0; c < kChannelCount; ++c) ASSERT_NEAR(v[c], oracle.value(t, c), 1e-12) << t;
    }
  }
}

TEST(ScenarioSampler, PositionAndVelocityContinuousAtKeyframes) {
  std::mt19937_64 rng(arms::test::kSeed + 3);
  const long n = arms::test::scaled(100);
  double worst = 0.0;
  for (long trial = 0; trial < n; ++trial) {
    const Scenario s = random_scenario(rng, 3 + static_cast<std::size_t>(trial % 20), false);
    Sampler<double> sampler(s, plain());
    const Oracle oracle(s);
    const double e = 1e-6;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double tk = s.keyframes()[i].t;
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        const double f0 = oracle.value(tk, c);
        // One-sided differences of the independent evaluation on each side (O(e) error, |f''| <~ 1e3 here).
        const double left = (f0 - oracle.value(tk - e, c)) / e;
        const double right = (oracle.value(tk + e, c) - f0) / e;
        // |f''| <= (6 |d| + 4 |m0| + 2 |m1|) / h <= 24 |d| / h on a segment (|m| <= 3 |d|): the bound of
        // the one-sided differences' truncation error e |f''| / 2 on either side.
        double curvature = 0.0;
        for (std::size_t j = (i == 0 ? 0 : i - 1); j < std::min(i + 1, s.size() - 1); ++j) {
          const auto& a = s.keyframes()[j];
          const auto& b = s.keyframes()[j + 1];
          curvature = std::max(curvature, 30.0 * std::fabs(b.value[c] - a.value[c]) / ((b.t - a.t) * (b.t - a.t)));
        }
        const double scale = e * curvature + 1e-8 * (1.0 + std::fabs(f0));
        worst = std::max(worst, std::fabs(left - right) / scale);
        ASSERT_NEAR(left, right, scale) << "keyframe " << i << " channel " << c;
        ASSERT_NEAR(oracle.value(tk - 1e-12, c), f0, 1e-9);
        ASSERT_NEAR(oracle.value(tk + 1e-12, c), f0, 1e-9);
        // The sampler's velocity agrees with both sides (and is 0 at the ends).
        if (c != kWheelRate) {
          const double v = rates(sampler.sample_const(tk))[c];
          ASSERT_NEAR(v, right, scale);
          if (i > 0) {
            ASSERT_NEAR(rates(sampler.sample_const(tk - 1e-9))[c], v, 1e-9 * curvature + 1e-9);
          }
          if (i == 0 || i + 1 == s.size()) {
            ASSERT_EQ(v, 0.0);
          }
        }
      }
    }
  }
  std::printf("worst left/right slope mismatch at keyframes, relative to its truncation bound: %.3g\n", worst);
}

TEST(ScenarioSampler, VelocityIsTheDerivative) {
  std::mt19937_64 rng(arms::test::kSeed + 4);
  for (long trial = 0; trial < arms::test::scaled(50); ++trial) {
    const Scenario s = random_scenario(rng, 2 + static_cast<std::size_t>(trial % 10), false);
    Sampler<double> sampler(s, plain());
    std::uniform_real_distribution<double> ut(s.start_time(), s.end_time());
    for (int i = 0; i < 100; ++i) {
      const double t = ut(rng), h = 1e-6;
      const auto a = channels(sampler.sample_const(t + h)), b = channels(sampler.sample_const(t - h));
      const auto v = rates(sampler.sample_const(t));
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        if (c == kWheelRate) continue;
        ASSERT_NEAR(v[c], (a[c] - b[c]) / (2.0 * h), 1e-4 * (1.0 + std::fabs(v[c])));
      }
    }
  }
}

TEST(ScenarioSampler, NoOvershootOfNeighbouringKeyframes) {
  // Fritsch-Carlson: every segment is monotone, so it stays between its two keyframe values.
  std::mt19937_64 rng(arms::test::kSeed + 5);
  for (long trial = 0; trial < arms::test::scaled(100); ++trial) {
    const Scenario s = random_scenario(rng, 2 + static_cast<std::size_t>(trial % 30), false);
    Sampler<double> sampler(s, plain());
    const auto& k = s.keyframes();
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
      for (int j = 0; j <= 50; ++j) {
        const double t = k[i].t + (k[i + 1].t - k[i].t) * j / 50.0;
        const auto v = channels(sampler.sample(t));
        for (std::size_t c = 0; c < kChannelCount; ++c) {
          const double lo = std::min(k[i].value[c], k[i + 1].value[c]), hi = std::max(k[i].value[c], k[i + 1].value[c]);
          ASSERT_GE(v[c], lo - 1e-15) << i << " " << c;
          ASSERT_LE(v[c], hi + 1e-15) << i << " " << c;
        }
      }
    }
  }
}

TEST(ScenarioSampler, EqualSlopesGiveExactlyLinearMotion) {
  // Three keyframes on a line (unequal spacing): the stance feet of walk() rely on this.
  Scenario s;
  Keyframe k;
  const double ts[4] = {0.0, 0.3, 1.0, 1.1};
  for (const double t : ts) {
    k.t = t;
    k.value[4] = 0.1 - 0.25 * t;
    ASSERT_EQ(s.add(k), arms::motion::KeyframeError::kNone);
  }
  Sampler<double> sampler(s, plain());
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.3 + 0.7 * i / 100.0;
    const auto smp = sampler.sample(t);
    EXPECT_NEAR(smp.command.arm2[0], 0.1 - 0.25 * t, 1e-15);
    EXPECT_NEAR(smp.velocity[1][0], -0.25, 1e-13);
  }
}

TEST(ScenarioSampler, WheelAngleIsTheIntegralOfTheRate) {
  std::mt19937_64 rng(arms::test::kSeed + 6);
  double worst = 0.0;
  for (long trial = 0; trial < arms::test::scaled(20); ++trial) {
    Scenario s = random_scenario(rng, 2 + static_cast<std::size_t>(trial % 10), false);
    SamplerOptions o = plain();
    o.initial_wheel_angle = 3.0 * static_cast<double>(trial % 3);
    Sampler<double> sampler(s, o);
    // Composite Simpson of the sampled rate from the start, 2000 panels per keyframe interval.
    const auto& k = s.keyframes();
    double integral = o.initial_wheel_angle;
    EXPECT_EQ(sampler.sample_const(k.front().t).command.wheel_angle, integral);
    for (std::size_t i = 0; i + 1 < k.size(); ++i) {
      const int panels = 2000;
      const double h = (k[i + 1].t - k[i].t) / panels;
      double sum = 0.0;
      for (int j = 0; j < panels; ++j) {
        const double a = k[i].t + j * h;
        sum += sampler.sample_const(a).wheel_rate + 4.0 * sampler.sample_const(a + 0.5 * h).wheel_rate +
               sampler.sample_const(a + h).wheel_rate;
      }
      integral += sum * h / 6.0;
      const double angle = sampler.sample_const(k[i + 1].t).command.wheel_angle;
      worst = std::max(worst, std::fabs(angle - integral));
      ASSERT_NEAR(angle, integral, 1e-9);
    }
    // Held rate after the end and before the start.
    const double w = k.back().value[kWheelRate];
    EXPECT_NEAR(sampler.sample_const(k.back().t + 2.0).command.wheel_angle, integral + 2.0 * w, 1e-9);
    EXPECT_NEAR(sampler.sample_const(k.front().t - 1.0).command.wheel_angle,
                o.initial_wheel_angle - k.front().value[kWheelRate], 1e-12);
  }
  std::printf("worst |theta_w - Simpson| at keyframes: %.3g rad\n", worst);
}

TEST(ScenarioSampler, HoldsOutsideAndHandlesBadTime) {
  std::mt19937_64 rng(arms::test::kSeed + 7);
  const Scenario s = random_scenario(rng, 5, false);
  Sampler<double> sampler(s, plain());
  const auto before = sampler.sample(s.start_time() - 10.0);
  const auto after = sampler.sample(s.end_time() + 10.0);
  EXPECT_TRUE(before.before_start);
  EXPECT_TRUE(after.after_end);
  const auto vb = channels(before), va = channels(after);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    EXPECT_EQ(vb[c], s.front().value[c]);
    EXPECT_EQ(va[c], s.back().value[c]);
  }
  const auto bad = sampler.sample(std::nan(""));
  EXPECT_TRUE(bad.command.finite());
  EXPECT_EQ(bad.wheel_rate, 0.0);
  EXPECT_TRUE(sampler.sample(std::numeric_limits<double>::infinity()).command.finite());
  // One keyframe: constant.
  Scenario one;
  ASSERT_EQ(one.add(s.front()), arms::motion::KeyframeError::kNone);
  Sampler<double> single(one, plain());
  EXPECT_EQ(channels(single.sample(123.0))[4], s.front().value[4]);
}

TEST(ScenarioSampler, FloatMatchesDoubleAndArm4IsOnItsSphere) {
  std::mt19937_64 rng(arms::test::kSeed + 8);
  const Scenario s = random_scenario(rng, 12, false);
  const SamplerOptions o;  // projection on, ARMS Arm 4
  Sampler<double> d(s, o);
  Sampler<float> f(s, o);
  std::uniform_real_distribution<double> ut(s.start_time(), s.end_time());
  for (int i = 0; i < 1000; ++i) {
    const double t = ut(rng);
    const auto a = d.sample_const(t);
    const auto b = f.sample_const(static_cast<float>(t));
    EXPECT_NEAR((a.command.arm4 - o.arm4_centre).norm(), o.arm4_radius, 1e-15);
    // Tangent velocity: orthogonal to the radius.
    EXPECT_NEAR((a.command.arm4 - o.arm4_centre).dot(a.velocity[3]), 0.0, 1e-12);
    // float: time rounded to float (~1e-7 s at t ~ 10 s) times |slope| (< ~1e3 here).
    const auto da = a.command.cast<float>();
    EXPECT_NEAR(double(b.command.arm2[1]), double(da.arm2[1]), 1e-3);
  }
}

template <typename Scalar>
void sampler_does_not_allocate() {
  std::mt19937_64 rng(arms::test::kSeed + 10);
  const Scenario s = random_scenario(rng, 200, false);
  Sampler<Scalar> sampler(s, SamplerOptions{});
  double sink = 0.0;
  const double t0 = s.start_time(), span = s.duration();
  const long n = arms::test::count_allocations([&] {
    for (int i = 0; i < 100000; ++i) {
      const auto smp = sampler.sample(static_cast<Scalar>(t0 + span * (i / 100000.0)));
      sink += static_cast<double>(smp.command.wheel_angle);
      sink += static_cast<double>(sampler.sample_const(static_cast<Scalar>(t0 + span * ((i * 7919) % 100000) / 1e5)).wheel_rate);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(ScenarioSampler, AllocationFreeDouble) { sampler_does_not_allocate<double>(); }
TEST(ScenarioSampler, AllocationFreeFloat) { sampler_does_not_allocate<float>(); }

TEST(ScenarioSampler, IsNoexcept) {
  Sampler<double> s{Scenario{}};
  static_assert(noexcept(s.sample(0.0)), "sample() must be noexcept");
  static_assert(noexcept(s.sample_const(0.0)), "sample_const() must be noexcept");
  EXPECT_TRUE(s.sample(1.0).command.finite());  // empty scenario: zeros
}

// Seeded extreme keyframes that a Scenario accepts (values up to the 1e150 bound, steps down to 1e-300 s,
// slopes up to the 1e150 bound): every output of every sample is finite, in double and float, with
// extreme initial wheel angles and sample times, projection on or off; at the keyframe times the
// keyframe values come back exactly (double; a float sample time is not the keyframe's time).
template <typename Scalar>
void extreme_keyframes_sample_finitely(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto extreme = [&](double lo_exp, double hi_exp) {
    const double sign = u(rng) < 0.5 ? -1.0 : 1.0;
    return sign * std::pow(10.0, lo_exp + (hi_exp - lo_exp) * u(rng));
  };
  long samples = 0;
  for (long trial = 0; trial < arms::test::scaled(300); ++trial) {
    Scenario s;
    double t = extreme(-300.0, 149.0);
    for (int tries = 0; tries < 200 && s.size() < 12; ++tries) {
      Keyframe k;
      k.t = t + std::fabs(extreme(-300.0, 149.0));
      if (!(k.t > t)) continue;
      const double scale = std::pow(10.0, -300.0 + 450.0 * u(rng));
      for (double& v : k.value) v = u(rng) < 0.2 ? (s.empty() ? 0.0 : s.back().value[0]) : scale * (2.0 * u(rng) - 1.0);
      if (s.add(k) == arms::motion::KeyframeError::kNone) t = k.t;
    }
    if (s.empty()) continue;
    SamplerOptions o;
    o.project_arm4 = trial % 2 == 0;
    o.initial_wheel_angle = trial % 3 == 0 ? extreme(-300.0, 308.25) : 0.0;
    Sampler<Scalar> sampler(s, o);
    const auto check = [&](const arms::motion::ScenarioSample<Scalar>& smp) {
      ++samples;
      ASSERT_TRUE(smp.command.finite());
      ASSERT_TRUE(std::isfinite(smp.wheel_rate) && std::isfinite(smp.heading_rate));
      for (const auto& v : smp.velocity) ASSERT_TRUE(v.allFinite());
    };
    for (const Keyframe& k : s.keyframes()) {
      const auto smp = sampler.sample_const(static_cast<Scalar>(k.t));
      check(smp);
      if constexpr (std::is_same<Scalar, double>::value) {  // float: k.t itself is not a float time
        const auto v = channels(smp);
        for (std::size_t c = 0; c < kChannelCount; ++c) {
          if (o.project_arm4 && c >= arms::motion::channel::kArm4 && c < arms::motion::channel::kArm4 + 3) continue;
          ASSERT_TRUE(std::equal_to<double>{}(v[c], k.value[c])) << trial << " channel " << c;
        }
      }
    }
    for (int i = 0; i < 50; ++i) {
      const double span = s.end_time() - s.start_time();
      const double when = i < 40 ? s.start_time() + span * u(rng) : extreme(-300.0, 308.25);
      check(sampler.sample(static_cast<Scalar>(when)));
    }
  }
  std::printf("extreme keyframes: %ld samples, all finite\n", samples);
}

TEST(ScenarioSampler, ExtremeKeyframesSampleFinitelyDouble) { extreme_keyframes_sample_finitely<double>(arms::test::kSeed + 801); }
TEST(ScenarioSampler, ExtremeKeyframesSampleFinitelyFloat) { extreme_keyframes_sample_finitely<float>(arms::test::kSeed + 802); }

TEST(ScenarioSampler, NonFiniteInitialWheelAngleIsZero) {
  std::mt19937_64 rng(arms::test::kSeed + 803);
  const Scenario s = random_scenario(rng, 4, false);
  SamplerOptions o = plain();
  o.initial_wheel_angle = std::numeric_limits<double>::quiet_NaN();
  Sampler<double> sampler(s, o);
  EXPECT_TRUE(std::equal_to<double>{}(sampler.options().initial_wheel_angle, 0.0));
  EXPECT_TRUE(std::equal_to<double>{}(sampler.sample(s.start_time()).command.wheel_angle, 0.0));
}
}  // namespace
