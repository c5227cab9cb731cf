// SPDX-License-Identifier: MIT
//! @file
//! Per-sample cost of the two trajectory modes (issue 6), float and double,
//! on joint theta32 (T = 0.5 ms, w1 = w2 = 1): `JointTrajectoryModifier::step`
//! with TrajectoryMode::kPaper (step 1 QP + step 2 filter) and
//! TrajectoryMode::kNoOvershoot (the same plus the target lookahead of
//! trajectory/target_lookahead.hpp whenever the QP modifies the sample).
//!
//! Streams (2^16 samples each, precomputed, cycled):
//!  * `Realistic`: bench_trajectory.cpp's stream (mostly inside the limits,
//!    QP ripples and steps, one stretch braking at the angle limit);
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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "arms/robot.hpp"
#include "arms/trajectory.hpp"

namespace {

constexpr std::size_t kStreamLength = std::size_t{1} << 16;  //!< samples, 32.8 s at T = 0.5 ms
constexpr std::size_t kStreamMask = kStreamLength - 1;
constexpr double kPeriod = 0.0005;  //!< T, s
constexpr double kPi = 3.14159265358979323846;

template <typename Scalar>
arms::JointLimits<Scalar> theta32_limits() noexcept {
  return arms::robot::arms_joint(arms::robot::Joint::kTheta32).limits.cast<Scalar>();
}

template <typename Scalar>
arms::TrajectorySettings<Scalar> bench_settings(arms::TrajectoryMode mode) noexcept {
  return {static_cast<Scalar>(kPeriod), Scalar(1), Scalar(1), mode};
}

// ---------------------------------------------------------------------------
// Streams
// ---------------------------------------------------------------------------

enum class Stream : int { kRealistic, kSteps, kSineBeyond, kNoise, kWorst };

double smoothstep(double x) noexcept {
  const double s = std::min(std::max(x, 0.0), 1.0);
  return s * s * (3.0 - 2.0 * s);
}

//! bench_trajectory.cpp's realistic stream, sample k (kept identical there).
double realistic_command(std::size_t k) noexcept {
  constexpr double kDuration = static_cast<double>(kStreamLength) * kPeriod;
  const double t = static_cast<double>(k) * kPeriod;
  double c = 0.6 * std::sin(2.0 * kPi * 13.0 * t / kDuration) + 0.15 * std::sin(2.0 * kPi * 56.0 * t / kDuration);
  if (t >= 10.0 && t < 12.0) {
    const double window = std::sin(kPi * (t - 10.0) / 2.0);
    c += 0.12 * window * window * std::sin(2.0 * kPi * 7.0 * (t - 10.0));
  }
  if ((t >= 4.0 && t < 6.5) || (t >= 8.0 && t < 9.0)) c += 0.05;
  if ((t >= 17.0 && t < 19.5) || (t >= 21.0 && t < 22.0)) c -= 0.05;
  if (t >= 24.0 && t < 26.0) {
    const double s = t < 25.0 ? smoothstep((t - 24.0) / 0.5) : smoothstep((26.0 - t) / 0.5);
    c += s * (2.4 - c);
  }
  return c;
}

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
// Latency recorder (as in bench_trajectory.cpp)
// ---------------------------------------------------------------------------

class LatencyRecorder {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kBins = std::size_t{1}
                                       << 14;  //!< 1 ns bins; slower calls land in the last (max is exact)

  LatencyRecorder() : histogram_(kBins, 0), overhead_ns_(measure_overhead()) {}

  template <typename Call>
  void time(std::size_t index, Call& call) {
    const Clock::time_point start = Clock::now();
    benchmark::DoNotOptimize(index);
    auto result = call(index);
    benchmark::DoNotOptimize(result);
    const Clock::time_point stop = Clock::now();
    const std::int64_t raw = elapsed_ns(start, stop);
    add(raw > overhead_ns_ ? raw - overhead_ns_ : 0);
  }

  [[nodiscard]] std::int64_t total_ns() const noexcept { return total_ns_; }

  [[nodiscard]] double percentile(double q) const noexcept {
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    std::uint64_t seen = 0;
    for (std::size_t bin = 0; bin < kBins; ++bin) {
      seen += histogram_[bin];
      if (seen >= rank && seen > 0) return static_cast<double>(bin);
    }
    return static_cast<double>(kBins - 1);
  }

  void report(benchmark::State& state) const {
    state.counters["p50_ns"] = percentile(0.5);
    state.counters["p99_ns"] = percentile(0.99);
    state.counters["p99.9_ns"] = percentile(0.999);
    state.counters["max_ns"] = static_cast<double>(max_ns_);
    state.counters["clock_ns"] = static_cast<double>(overhead_ns_);
  }

 private:
  static std::int64_t elapsed_ns(Clock::time_point start, Clock::time_point stop) noexcept {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(stop - start).count();
  }

  static std::int64_t measure_overhead() {
    std::vector<std::int64_t> samples(std::size_t{1} << 16);
    std::size_t index = 0;
    for (std::int64_t& sample : samples) {
      const Clock::time_point start = Clock::now();
      benchmark::DoNotOptimize(index);
      benchmark::DoNotOptimize(index);
      const Clock::time_point stop = Clock::now();
      sample = elapsed_ns(start, stop);
    }
    const auto middle = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2);
    std::nth_element(samples.begin(), middle, samples.end());
    return *middle;
  }

  void add(std::int64_t ns) noexcept {
    const auto bin = static_cast<std::size_t>(std::min<std::int64_t>(ns, static_cast<std::int64_t>(kBins - 1)));
    ++histogram_[bin];
    ++count_;
    total_ns_ += ns;
    max_ns_ = std::max(max_ns_, ns);
  }

  std::vector<std::uint64_t> histogram_;
  std::int64_t overhead_ns_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t total_ns_ = 0;
  std::int64_t max_ns_ = 0;
};

constexpr benchmark::IterationCount kLatencyPasses = 16;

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
  std::size_t k = 0;
  for (auto _ : state) {
    arms::TrajectorySample<Scalar> sample = joint.step(data.command[k]);
    benchmark::DoNotOptimize(sample);
    k = (k + 1) & kStreamMask;
  }
  state.SetItemsProcessed(state.iterations());
  set_counters(state, data);
}

template <typename Scalar, Stream S, arms::TrajectoryMode M>
void BM_StepLatency(benchmark::State& state) {
  const Prepared<Scalar>& data = prepared<Scalar, S, M>();
  arms::JointTrajectoryModifier<Scalar> joint = make_joint<Scalar>(M, data.initial);
  benchmark::DoNotOptimize(&joint);
  LatencyRecorder recorder;
  auto call = [&](std::size_t k) { return joint.step(data.command[k]); };
  for (auto _ : state) {
    const std::int64_t before = recorder.total_ns();
    for (std::size_t k = 0; k < kStreamLength; ++k) recorder.time(k, call);
    state.SetIterationTime(1e-9 * static_cast<double>(recorder.total_ns() - before) /
                           static_cast<double>(kStreamLength));
  }
  state.SetItemsProcessed(state.iterations());
  recorder.report(state);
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
