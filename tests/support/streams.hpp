// SPDX-License-Identifier: MIT
//! @file
//! Seeded random limits and adversarial command streams for the trajectory tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "arms/trajectory/joint_limits.hpp"

namespace arms::test {

//! log-uniform in [lo, hi] (lo, hi > 0).
inline double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

//! A random joint: asymmetric and sometimes very tight limits, random T and weights.
struct RandomJoint {
  JointLimits<double> limits;
  TrajectorySettings<double> settings;
};

inline RandomJoint random_joint(std::mt19937_64& rng) {
  RandomJoint j;
  const bool realistic = uniform(rng, 0, 1) < 0.3;
  if (realistic) {  // ARMS-like: T = 0.5 ms, +-14.97 rad/s, +-200 rad/s^2
    j.settings.period = 0.0005;
    j.limits.velocity_min = -14.97;
    j.limits.velocity_max = 14.97;
    j.limits.acceleration_min = -200;
    j.limits.acceleration_max = 200;
  } else {
    j.settings.period = log_uniform(rng, 1e-4, 1e-2);
    j.limits.velocity_min = -log_uniform(rng, 0.05, 30);
    j.limits.velocity_max = log_uniform(rng, 0.05, 30);
    j.limits.acceleration_min = -log_uniform(rng, 1, 3000);
    j.limits.acceleration_max = log_uniform(rng, 1, 3000);
  }
  const double width = uniform(rng, 0, 1) < 0.2 ? log_uniform(rng, 1e-3, 0.05) : uniform(rng, 0.1, 4);
  j.limits.angle_min = uniform(rng, -3, 1);
  j.limits.angle_max = j.limits.angle_min + width;
  j.settings.w1 = uniform(rng, 0, 1) < 0.5 ? 1.0 : log_uniform(rng, 0.01, 100);
  j.settings.w2 = uniform(rng, 0, 1) < 0.5 ? 1.0 : log_uniform(rng, 0.01, 100);
  return j;
}

//! The kinds of adversarial command stream.
enum class StreamKind : int { kSteps, kNoise, kChirp, kBeyondLimit, kAlternating, kRandomWalk, kMixed, kCount };

//! A command stream of `length` samples for joint `j`, of kind `kind`.
//! With `non_finite`, NaN and +-inf are injected at random samples.
inline std::vector<double> random_stream(std::mt19937_64& rng, const RandomJoint& j, StreamKind kind,
                                         std::size_t length, bool non_finite) {
  const double lo = j.limits.angle_min;
  const double hi = j.limits.angle_max;
  const double mid = 0.5 * (lo + hi);
  const double range = std::max(hi - lo, 0.05);
  const double t = j.settings.period;
  std::vector<double> c(length);
  switch (kind) {
    case StreamKind::kSteps: {
      double level = mid;
      for (std::size_t k = 0; k < length; ++k) {
        if (uniform(rng, 0, 1) < 0.01) level = mid + uniform(rng, -3, 3) * range + uniform(rng, -2, 2);
        c[k] = level;
      }
      break;
    }
    case StreamKind::kNoise: {
      const double amp = uniform(rng, 0.01, 3) * range;
      for (std::size_t k = 0; k < length; ++k) c[k] = mid + uniform(rng, -amp, amp);
      break;
    }
    case StreamKind::kChirp: {
      const double amp = uniform(rng, 0.2, 3) * range;
      const double f0 = log_uniform(rng, 0.1, 5);
      const double f1 = log_uniform(rng, 1, 200);
      const double duration = static_cast<double>(length) * t;
      for (std::size_t k = 0; k < length; ++k) {
        const double s = static_cast<double>(k) * t;
        const double phase = 2 * M_PI * (f0 * s + 0.5 * (f1 - f0) * s * s / duration);
        c[k] = mid + amp * std::sin(phase);
      }
      break;
    }
    case StreamKind::kBeyondLimit: {  // long stretches far beyond one limit, then the other
      std::size_t k = 0;
      while (k < length) {
        const std::size_t run = static_cast<std::size_t>(uniform(rng, 50, 2000));
        const double target = uniform(rng, 0, 1) < 0.5 ? hi + uniform(rng, 0, 5) : lo - uniform(rng, 0, 5);
        for (std::size_t i = 0; i < run && k < length; ++i, ++k) c[k] = target;
      }
      break;
    }
    case StreamKind::kAlternating: {  // +-A at the sample rate
      const double amp = uniform(rng, 0.001, 5);
      const double centre = uniform(rng, lo - range, hi + range);
      for (std::size_t k = 0; k < length; ++k) c[k] = centre + ((k % 2) ? amp : -amp);
      break;
    }
    case StreamKind::kRandomWalk: {
      double x = mid;
      double v = 0;
      const double kick = uniform(rng, 0.1, 3) * std::max(j.limits.velocity_max, -j.limits.velocity_min) * t;
      for (std::size_t k = 0; k < length; ++k) {
        v += uniform(rng, -kick, kick);
        x += v;
        if (std::abs(x - mid) > 3 * range) v = -v;
        c[k] = x;
      }
      break;
    }
    case StreamKind::kMixed:
    case StreamKind::kCount: {
      for (std::size_t k = 0; k < length;) {
        const auto sub = static_cast<StreamKind>(std::uniform_int_distribution<int>(0, 5)(rng));
        const std::size_t run = std::min(length - k, static_cast<std::size_t>(uniform(rng, 20, 600)));
        const std::vector<double> part = random_stream(rng, j, sub, run, false);
        std::copy(part.begin(), part.end(), c.begin() + static_cast<std::ptrdiff_t>(k));
        k += run;
      }
      break;
    }
  }
  if (non_finite) {
    const double kBad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
    for (std::size_t k = 0; k < length; ++k) {
      if (uniform(rng, 0, 1) < 0.01) {
        const std::size_t run = static_cast<std::size_t>(uniform(rng, 1, 30));
        const double bad = kBad[std::uniform_int_distribution<int>(0, 2)(rng)];
        for (std::size_t i = 0; i < run && k < length; ++i, ++k) c[k] = bad;
      }
    }
  }
  return c;
}

}  // namespace arms::test

namespace arms::test {

//! Which angle limits a joint has.
enum class LimitKind : int { kTwoSided, kLowerOnly, kUpperOnly, kUnlimited, kCount };

//! The name of `kind`, for test output.
inline const char* limit_kind_name(LimitKind kind) {
  switch (kind) {
    case LimitKind::kTwoSided: return "two-sided";
    case LimitKind::kLowerOnly: return "[min, inf)";
    case LimitKind::kUpperOnly: return "(-inf, max]";
    case LimitKind::kUnlimited: return "unlimited";
    case LimitKind::kCount: break;
  }
  return "?";
}

//! A random joint with angle limits of `kind`. With `extreme`, a third of
//! the joints get extreme T (1e-6..1 s), rates (1e-3..1e8) and limit
//! magnitudes (up to 1e6 rad); such joints may fail validate(), which the
//! caller counts and skips.
inline RandomJoint random_joint_of_kind(std::mt19937_64& rng, LimitKind kind, bool extreme) {
  RandomJoint j = random_joint(rng);
  if (extreme && uniform(rng, 0, 1) < 1.0 / 3.0) {
    j.settings.period = log_uniform(rng, 1e-6, 1.0);
    j.limits.acceleration_min = -log_uniform(rng, 1e-3, 1e8);
    j.limits.acceleration_max = log_uniform(rng, 1e-3, 1e8);
    const double a = std::min(-j.limits.acceleration_min, j.limits.acceleration_max);
    // velocities up to what the braking horizon allows, down to far below one sample's change
    j.limits.velocity_min = -a * j.settings.period * log_uniform(rng, 1e-3, 1e4);
    j.limits.velocity_max = a * j.settings.period * log_uniform(rng, 1e-3, 1e4);
    const double centre = uniform(rng, -1, 1) * log_uniform(rng, 1e-3, 1e6);
    const double width = log_uniform(rng, 1e-4, 1e6);
    j.limits.angle_min = centre - 0.5 * width;
    j.limits.angle_max = centre + 0.5 * width;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (kind == LimitKind::kLowerOnly || kind == LimitKind::kUnlimited) j.limits.angle_max = kInf;
  if (kind == LimitKind::kUpperOnly || kind == LimitKind::kUnlimited) j.limits.angle_min = -kInf;
  return j;
}

//! A random start angle for joint `j`: inside its finite limits, near them for
//! one-sided joints, anywhere within +-`span` for unlimited ones.
inline double random_start(std::mt19937_64& rng, const RandomJoint& j, double span) {
  const double lo = std::isfinite(j.limits.angle_min) ? j.limits.angle_min : j.limits.angle_max - span;
  const double hi = std::isfinite(j.limits.angle_max) ? j.limits.angle_max : lo + span;
  if (!std::isfinite(lo)) return uniform(rng, -span, span);
  return uniform(rng, lo, hi);
}

//! A command stream with magnitudes far beyond any limit: random values
//! +-10^x with x uniform in [-300, `max_exponent`] (every scale at once),
//! held runs of such values, +-max_value of the scalar type, sign flips at
//! the sample rate, and NaN/inf if `non_finite`; mixed with the ordinary
//! kinds of random_stream. `max_value` is the scalar type's largest finite.
inline std::vector<double> wild_stream(std::mt19937_64& rng, const RandomJoint& j, std::size_t length,
                                       double max_exponent, double max_value, bool non_finite) {
  RandomJoint g = j;  // the ordinary kinds need finite limits: a window of 4 rad stands in for a missing one
  if (!std::isfinite(g.limits.angle_min)) {
    g.limits.angle_min = std::isfinite(g.limits.angle_max) ? g.limits.angle_max - 4 : uniform(rng, -3, 1);
  }
  if (!std::isfinite(g.limits.angle_max)) g.limits.angle_max = g.limits.angle_min + 4;
  std::vector<double> c = random_stream(rng, g, static_cast<StreamKind>(std::uniform_int_distribution<int>(0, 6)(rng)),
                                        length, non_finite);
  const auto huge = [&]() {
    const double sign = uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0;
    const double x = uniform(rng, 0, 1) < 0.1 ? max_value : std::pow(10.0, uniform(rng, -300, max_exponent));
    return sign * std::min(x, max_value);
  };
  for (std::size_t k = 0; k < length;) {
    const double u = uniform(rng, 0, 1);
    const std::size_t run = std::min(length - k, static_cast<std::size_t>(uniform(rng, 1, 400)));
    if (u < 0.3) {
      const double v = huge();
      for (std::size_t i = 0; i < run; ++i) c[k + i] = v;  // held far command
    } else if (u < 0.45) {
      for (std::size_t i = 0; i < run; ++i) c[k + i] = huge();  // every magnitude, every sample
    } else if (u < 0.55) {
      const double v = huge();
      for (std::size_t i = 0; i < run; ++i) c[k + i] = (i % 2) ? v : -v;  // sign flips at the sample rate
    }
    k += run;
  }
  return c;
}

}  // namespace arms::test
