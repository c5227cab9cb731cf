// SPDX-License-Identifier: MIT
// arms_property_run: the guarantees of the per-joint trajectory modifier at scale.
//
// Runs N random valid streams per scalar type (float, double) and mode (paper, no-overshoot)
// over every kind of limits (two-sided, [min, inf), (-inf, max], unlimited; ordinary, tiny,
// huge, asymmetric, extreme T and rates: tests/support/streams.hpp random_joint_of_kind) with
// command streams of every kind (steps, noise, chirps, beyond the limits, alternation, random
// walks, held and sample-rate commands of every magnitude up to the type's max, NaN/inf:
// wild_stream), and prints the worst excess of each invariant in units of its tolerance,
// 16 eps S_k with S_k = max(1, |finite limits|, |start|, |theta_ref[k..k-2]|, T max|v|,
// T^2 max|a|) (joint_trajectory_modifier.hpp). A value <= 1 means the guarantee held (0: no
// sample passed its limit at all).
//
// Usage: arms_property_run [--streams N (default 100000)] [--seed S] [--length L (default 400)]
// Exit status: 0 when every invariant held (worst <= 1, every reference finite), 1 otherwise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "arms/trajectory.hpp"
#include "support/streams.hpp"

namespace {

struct Tally {
  long streams = 0;
  long refused = 0;  // joints validate() refused (not run)
  long samples = 0;
  long clamped = 0;        // samples whose command was beyond the range
  long non_finite = 0;     // references that were not finite (must stay 0)
  long bad_status = 0;     // kInfeasibleState or kOutsideAngleLimits from a start inside (must stay 0)
  double angle = 0;        // worst (I1) excess / tolerance
  double velocity = 0;     // worst (I2)
  double acceleration = 0; // worst (I3)
};

template <typename Scalar>
void run(long count, std::uint64_t seed, std::size_t length, arms::TrajectoryMode mode,
         Tally (&by_kind)[static_cast<int>(arms::test::LimitKind::kCount)]) {
  std::mt19937_64 rng(seed);
  constexpr double kMax = static_cast<double>(std::numeric_limits<Scalar>::max());
  const double max_exponent = std::log10(kMax);
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const auto finite_abs = [](Scalar x) { return std::isfinite(x) ? std::fabs(static_cast<double>(x)) : 0.0; };
  for (long n = 0; n < count; ++n) {
    const auto kind = static_cast<arms::test::LimitKind>(n % static_cast<long>(arms::test::LimitKind::kCount));
    Tally& t = by_kind[static_cast<int>(kind)];
    ++t.streams;
    const arms::test::RandomJoint j = arms::test::random_joint_of_kind(rng, kind, true);
    const arms::JointLimits<Scalar> lim = j.limits.cast<Scalar>();
    const arms::TrajectorySettings<Scalar> settings{static_cast<Scalar>(j.settings.period),
                                                    static_cast<Scalar>(j.settings.w1),
                                                    static_cast<Scalar>(j.settings.w2), mode};
    if (settings.validate(lim) != arms::ConfigError::kNone) {
      ++t.refused;
      continue;
    }
    const Scalar range = settings.range(lim);
    const double span = std::min(10.0, 0.5 * static_cast<double>(range));
    const Scalar start = std::clamp(static_cast<Scalar>(arms::test::random_start(rng, j, span)), -range, range);
    const std::size_t len = length / 2 + static_cast<std::size_t>(rng() % (length + 1));
    const std::vector<double> cmd = arms::test::wild_stream(rng, j, len, max_exponent, kMax, n % 3 == 0);
    arms::JointTrajectoryModifier<Scalar> m(lim, settings, start);
    const double td = static_cast<double>(settings.period);
    const double vmin = td * static_cast<double>(lim.velocity_min);
    const double vmax = td * static_cast<double>(lim.velocity_max);
    const double amin = td * td * static_cast<double>(lim.acceleration_min);
    const double amax = td * td * static_cast<double>(lim.acceleration_max);
    const double base = std::max({1.0, finite_abs(lim.angle_min), finite_abs(lim.angle_max), finite_abs(start), -vmin,
                                  vmax, -amin, amax});
    double r1 = static_cast<double>(start);
    double r2 = r1;
    for (const double c : cmd) {
      const auto command = static_cast<Scalar>(c);
      const arms::TrajectorySample<Scalar> s = m.step(command);
      t.clamped += std::isfinite(command) && std::fabs(command) > range;
      t.bad_status += s.status == arms::TrajectoryStatus::kInfeasibleState ||
                      s.status == arms::TrajectoryStatus::kOutsideAngleLimits;
      const double r = static_cast<double>(s.theta_ref);
      if (!std::isfinite(r)) {
        ++t.non_finite;
        break;
      }
      const double tol = 16 * eps * std::max({base, std::fabs(r), std::fabs(r1), std::fabs(r2)});
      const double step = r - r1;
      const double curv = step - (r1 - r2);
      t.angle = std::max(t.angle, std::max(static_cast<double>(lim.angle_min) - r, r - static_cast<double>(lim.angle_max)) / tol);
      t.velocity = std::max(t.velocity, std::max(vmin - step, step - vmax) / tol);
      t.acceleration = std::max(t.acceleration, std::max(amin - curv, curv - amax) / tol);
      r2 = r1;
      r1 = r;
    }
    t.samples += static_cast<long>(cmd.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  long streams = 100000;
  std::uint64_t seed = 20261218;
  std::size_t length = 400;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "arms_property_run: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    char* end = nullptr;
    if (a == "--streams") {
      streams = std::strtol(value("--streams"), &end, 10);
    } else if (a == "--seed") {
      seed = std::strtoull(value("--seed"), &end, 10);
    } else if (a == "--length") {
      length = static_cast<std::size_t>(std::strtoul(value("--length"), &end, 10));
    } else if (a == "--help" || a == "-h") {
      std::printf("usage: arms_property_run [--streams N] [--seed S] [--length L]\n");
      return 0;
    } else {
      std::fprintf(stderr, "arms_property_run: unknown option %s\n", a.c_str());
      return 2;
    }
    if (end == nullptr || *end != '\0' || streams <= 0 || length == 0) {
      std::fprintf(stderr, "arms_property_run: bad value for %s\n", a.c_str());
      return 2;
    }
  }
  constexpr int kKinds = static_cast<int>(arms::test::LimitKind::kCount);
  bool ok = true;
  std::printf("%-6s %-12s %-12s %9s %8s %11s %10s | worst excess / tolerance: %6s %6s %6s\n", "type", "mode", "limits",
              "streams", "refused", "samples", "clamped", "(I1)", "(I2)", "(I3)");
  const auto begin = std::chrono::steady_clock::now();
  for (const bool is_float : {false, true}) {
    for (const arms::TrajectoryMode mode : {arms::TrajectoryMode::kPaper, arms::TrajectoryMode::kNoOvershoot}) {
      Tally by_kind[kKinds];
      const std::uint64_t s = seed + (is_float ? 2 : 0) + (mode == arms::TrajectoryMode::kNoOvershoot ? 1 : 0);
      if (is_float) {
        run<float>(streams, s, length, mode, by_kind);
      } else {
        run<double>(streams, s, length, mode, by_kind);
      }
      for (int k = 0; k < kKinds; ++k) {
        const Tally& t = by_kind[k];
        std::printf("%-6s %-12s %-12s %9ld %8ld %11ld %10ld |                           %6.3f %6.3f %6.3f%s\n",
                    is_float ? "float" : "double", arms::to_string(mode),
                    arms::test::limit_kind_name(static_cast<arms::test::LimitKind>(k)), t.streams, t.refused,
                    t.samples, t.clamped, t.angle, t.velocity, t.acceleration,
                    t.non_finite || t.bad_status ? "  NON-FINITE OR BAD STATUS" : "");
        ok = ok && t.non_finite == 0 && t.bad_status == 0 && t.angle <= 1 && t.velocity <= 1 && t.acceleration <= 1;
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf("%s in %.1f s\n", ok ? "every invariant held" : "AN INVARIANT WAS BROKEN", seconds);
  std::printf("%d passed, %d failed\n", ok ? 1 : 0, ok ? 0 : 1);
  return ok ? 0 : 1;
}
