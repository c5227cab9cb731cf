// SPDX-License-Identifier: MIT
//! @file
//! Per-sample cost of the two trajectory modes (issue 6), float and double,
//! on joint theta32 (T = 0.5 ms, w1 = w2 = 1): `JointTrajectoryModifier::step`
//! with TrajectoryMode::kPaper (step 1 QP + step 2 filter) and
//! TrajectoryMode::kNoOvershoot (the same plus the target lookahead of
//! trajectory/target_lookahead.hpp whenever the QP modifies the sample).
//!
//! Streams (2^16 samples each, precomputed, cycled):
//!  * `Realistic`: bench_support.hpp's realistic stream (mostly inside the
//!    limits, QP ripples and steps, one stretch braking at the angle limit);
//!  * `Steps`: +-0.5 rad steps every 0.25 s (the target lookahead runs on
//!    nearly every sample of each approach);
//!  * `SineBeyond`: 1.5 rad at 2 Hz (18.8 rad/s, 237 rad/s^2: beyond both limits);
//!  * `Noise`: +-0.1 rad uniform noise around 0 (seeded);
//!  * `Worst`: bench_trajectory.cpp's worst branch mix (QP active with its full
//!    backward pass and braking at every sample; in kNoOvershoot also the stop
//!    target with its square root on every sample).
//! `_Latency` variants time each call alone with steady_clock (clock overhead
//! subtracted) and report p50/p99/p99.9/max in ns, the worst sample seen.
//! One benchmark iteration is one sample: the Time column is ns per sample.
//! Counters: qp_active, target_limited, braking = fractions of the samples
//! (computed once, outside the timed loop).
//!
//! Run: bench_trajectory_modes --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
//! and compare the medians of the two modes on the same stream.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "arms/trajectory.hpp"
#include "bench_support.hpp"

using namespace arms_bench;

namespace {

// ---------------------------------------------------------------------------
// Streams
// ---------------------------------------------------------------------------

enum class Stream : int { kRealistic, kSteps, kSineBeyond, kNoise, kWorst };

//! The commands of `stream` and the angle the joint starts at rest at.
struct Commands {
  std::vector<double> command;
  double initial = 0;
};

Commands make_commands(Stream stream) {
  Commands out;
  out.command.resize(kStreamLength);
  std::mt19937_64 rng(0x5eed0006);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const arms::JointLimits<double> limits = theta32_limits<double>();
  for (std::size_t k = 0; k < kStreamLength; ++k) {
    const double t = static_cast<double>(k) * kPeriod;
    switch (stream) {
      case Stream::kRealistic:
        out.command[k] = realistic_command(k);
        break;
      case Stream::kSteps:
        out.command[k] = (k / 500) % 2 != 0 ? 0.5 : -0.5;
        break;
      case Stream::kSineBeyond:
        out.command[k] = 1.5 * std::sin(2.0 * kPi * 2.0 * t);
        break;
      case Stream::kNoise:
        out.command[k] = 0.2 * (unit(rng) - 0.5);
        break;
      case Stream::kWorst: {
        // At rest at the upper angle limit, the command 0.2 rad beyond it,
        // alternating by 2 (0.2..0.45) T vmax at the sample rate.
        const double sign = (k & 1U) != 0 ? 1.0 : -1.0;
        out.command[k] = limits.angle_max + 0.2 + sign * (0.2 + 0.25 * unit(rng)) * kPeriod * limits.velocity_max;
        break;
      }
    }
  }
  out.initial = stream == Stream::kWorst ? limits.angle_max : out.command[0];
  return out;
}

//! The stream in Scalar and what the modifier in `mode` does with it.
template <typename Scalar>
struct Prepared {
  std::vector<Scalar> command;
  Scalar initial = Scalar(0);
  double qp_active = 0;
  double target_limited = 0;
  double braking = 0;
};

template <typename Scalar>
arms::JointTrajectoryModifier<Scalar> make_joint(arms::TrajectoryMode mode, Scalar initial) noexcept {
  return arms::JointTrajectoryModifier<Scalar>(theta32_limits<Scalar>(), bench_settings<Scalar>(mode), initial);
}

template <typename Scalar>
Prepared<Scalar> prepare(Stream stream, arms::TrajectoryMode mode) {
  const Commands commands = make_commands(stream);
  Prepared<Scalar> out;
  out.command.reserve(kStreamLength);
  for (const double c : commands.command) out.command.push_back(static_cast<Scalar>(c));
  out.initial = static_cast<Scalar>(commands.initial);
  arms::JointTrajectoryModifier<Scalar> joint = make_joint<Scalar>(mode, out.initial);
  std::size_t qp = 0;
  std::size_t limited = 0;
  std::size_t braking = 0;
  for (const Scalar c : out.command) {
    const arms::TrajectorySample<Scalar> s = joint.step(c);
    qp += s.modified ? 1U : 0U;
    limited += s.target_limited ? 1U : 0U;
    braking += s.braking ? 1U : 0U;
  }
  const auto n = static_cast<double>(kStreamLength);
  out.qp_active = static_cast<double>(qp) / n;
  out.target_limited = static_cast<double>(limited) / n;
  out.braking = static_cast<double>(braking) / n;
  return out;
}

template <typename Scalar, Stream S, arms::TrajectoryMode M>
const Prepared<Scalar>& prepared() {
  static const Prepared<Scalar> data = prepare<Scalar>(S, M);
  return data;
}

// ---------------------------------------------------------------------------
// Benchmark bodies
// ---------------------------------------------------------------------------

template <typename Scalar>
void set_counters(benchmark::State& state, const Prepared<Scalar>& data) {
  state.counters["qp_active"] = data.qp_active;
  state.counters["target_limited"] = data.target_limited;
  state.counters["braking"] = data.braking;
}

template <typename Scalar, Stream S, arms::TrajectoryMode M>
void BM_Step(benchmark::State& state) {
  const Prepared<Scalar>& data = prepared<Scalar, S, M>();
  arms::JointTrajectoryModifier<Scalar> joint = make_joint<Scalar>(M, data.initial);
  benchmark::DoNotOptimize(&joint);
  run_throughput(state, kStreamLength, [&](std::size_t k) { return joint.step(data.command[k]); });
  set_counters(state, data);
}

template <typename Scalar, Stream S, arms::TrajectoryMode M>
void BM_StepLatency(benchmark::State& state) {
  const Prepared<Scalar>& data = prepared<Scalar, S, M>();
  arms::JointTrajectoryModifier<Scalar> joint = make_joint<Scalar>(M, data.initial);
  benchmark::DoNotOptimize(&joint);
  run_latency(state, kStreamLength, [&](std::size_t k) { return joint.step(data.command[k]); });
  set_counters(state, data);
}

constexpr arms::TrajectoryMode kPaper = arms::TrajectoryMode::kPaper;
constexpr arms::TrajectoryMode kNoOvershoot = arms::TrajectoryMode::kNoOvershoot;

}  // namespace

// Names: <Mode>_<Stream><Scalar>, e.g. NoOvershoot_Steps<double>.
#define ARMS_MODES_BENCHMARK(stream, label)                                                               \
  BENCHMARK_TEMPLATE(BM_Step, float, Stream::stream, kPaper)->Name("Paper_" label "<float>");             \
  BENCHMARK_TEMPLATE(BM_Step, float, Stream::stream, kNoOvershoot)->Name("NoOvershoot_" label "<float>"); \
  BENCHMARK_TEMPLATE(BM_Step, double, Stream::stream, kPaper)->Name("Paper_" label "<double>");           \
  BENCHMARK_TEMPLATE(BM_Step, double, Stream::stream, kNoOvershoot)->Name("NoOvershoot_" label "<double>")

ARMS_MODES_BENCHMARK(kRealistic, "Realistic");
ARMS_MODES_BENCHMARK(kSteps, "Steps");
ARMS_MODES_BENCHMARK(kSineBeyond, "SineBeyond");
ARMS_MODES_BENCHMARK(kNoise, "Noise");
ARMS_MODES_BENCHMARK(kWorst, "Worst");

#define ARMS_MODES_LATENCY(stream, label)                                  \
  BENCHMARK_TEMPLATE(BM_StepLatency, double, Stream::stream, kPaper)       \
      ->Name("Paper_" label "Latency<double>")                             \
      ->Iterations(kLatencyPasses)                                         \
      ->UseManualTime();                                                   \
  BENCHMARK_TEMPLATE(BM_StepLatency, double, Stream::stream, kNoOvershoot) \
      ->Name("NoOvershoot_" label "Latency<double>")                       \
      ->Iterations(kLatencyPasses)                                         \
      ->UseManualTime()

ARMS_MODES_LATENCY(kRealistic, "Realistic");
ARMS_MODES_LATENCY(kSteps, "Steps");
ARMS_MODES_LATENCY(kWorst, "Worst");
