// SPDX-License-Identifier: MIT
//! @file
//! What the benchmarks share (header-only, included once by each
//! benchmarks/bench_<area>.cpp): the joint theta32 and its trajectory
//! settings, the command streams (realistic, busy, worst, limit), the per-call
//! latency recorder and the benchmark bodies (throughput and per-call latency, with the check that
//! recorded inputs are consistent).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "arms/control.hpp"
#include "arms/robot.hpp"
#include "arms/trajectory.hpp"

namespace arms_bench {

// ---------------------------------------------------------------------------
// The joint and the stream length
// ---------------------------------------------------------------------------

inline constexpr std::size_t kStreamLength = std::size_t{1} << 16;  //!< samples, 32.8 s at T = 0.5 ms
inline constexpr double kPeriod = 0.0005;                           //!< T, s (ARMS trajectory rate)
inline constexpr double kPi = 3.14159265358979323846;

//! theta32 (Table I: +-110 deg, 14.97 rad/s; assumed +-200 rad/s^2).
template <typename Scalar>
arms::JointLimits<Scalar> theta32_limits() noexcept {
  return arms::robot::arms_joint(arms::robot::Joint::kTheta32).limits.cast<Scalar>();
}

//! T = 0.5 ms, w1 = w2 = 1, in `mode` (kPaper unless told).
template <typename Scalar>
arms::TrajectorySettings<Scalar> bench_settings(arms::TrajectoryMode mode = arms::TrajectoryMode::kPaper) noexcept {
  return {static_cast<Scalar>(kPeriod), Scalar(1), Scalar(1), mode};
}

//! Controller samples per trajectory period (Tc = 0.25 ms at T = 0.5 ms).
constexpr int kDecimation = 2;

//! theta32's joint controller with the ARMS defaults (arms_default_gains: M = 0.025, w = 50 rad/s,
//! H = 3/w, F = 10.6 Nm).
template <typename Scalar>
arms::JointControllerConfig<Scalar> joint_config() noexcept {
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  arms::JointControllerConfig<Scalar> c;
  c.limits = theta32_limits<Scalar>();
  c.trajectory = bench_settings<Scalar>();
  c.gains = arms::robot::arms_default_gains<Scalar>(spec);
  c.decimation = kDecimation;
  return c;
}

// ---------------------------------------------------------------------------
// The realistic command stream
// ---------------------------------------------------------------------------

//! 0 -> 1 with zero slope at both ends.
inline double smoothstep(double x) noexcept {
  const double s = std::min(std::max(x, 0.0), 1.0);
  return s * s * (3.0 - 2.0 * s);
}

//! theta_cmd[k] of the realistic stream, rad. Mostly inside theta32's limits,
//! with stretches that activate the QP (steps, an over-fast ripple) and one
//! that leaves through the upper angle limit (braking). Periodic over
//! kStreamLength samples, so that cycling through it is seamless.
inline double realistic_command(std::size_t k) noexcept {
  constexpr double kDuration = static_cast<double>(kStreamLength) * kPeriod;  // 32.768 s
  const double t = static_cast<double>(k) * kPeriod;
  // Slow motion, whole periods over the stream: at most 5.4 rad/s and
  // 50 rad/s^2, inside 14.97 rad/s and 200 rad/s^2. Passes the QP untouched.
  double c = 0.6 * std::sin(2.0 * kPi * 13.0 * t / kDuration) + 0.15 * std::sin(2.0 * kPi * 56.0 * t / kDuration);
  // 10-12 s: a windowed 7 Hz ripple reaching 232 rad/s^2: the QP clips its peaks.
  if (t >= 10.0 && t < 12.0) {
    const double window = std::sin(kPi * (t - 10.0) / 2.0);
    c += 0.12 * window * window * std::sin(2.0 * kPi * 7.0 * (t - 10.0));
  }
  // Steps of 0.05 rad (100 rad/s for one sample). The QP, which sees only two
  // samples ahead, reaches the step at the acceleration limit, overshoots and
  // settles after about 350 samples, modifying every one of them.
  if ((t >= 4.0 && t < 6.5) || (t >= 8.0 && t < 9.0)) c += 0.05;
  if ((t >= 17.0 && t < 19.5) || (t >= 21.0 && t < 22.0)) c -= 0.05;
  // 24-26 s: the command leaves through the upper angle limit (1.92 rad) to
  // 2.4 rad and comes back. The filter brakes the reference to rest at the
  // limit and holds it there while the QP keeps pulling towards the command.
  if (t >= 24.0 && t < 26.0) {
    const double s = t < 25.0 ? smoothstep((t - 24.0) / 0.5) : smoothstep((26.0 - t) / 0.5);
    c += s * (2.4 - c);
  }
  return c;
}

//! The realistic stream in Scalar.
template <typename Scalar>
std::vector<Scalar> realistic_stream() {
  std::vector<Scalar> stream(kStreamLength);
  for (std::size_t k = 0; k < kStreamLength; ++k) stream[k] = static_cast<Scalar>(realistic_command(k));
  return stream;
}

// ---------------------------------------------------------------------------
// The busy stream: the QP and the braking busy on most samples
// ---------------------------------------------------------------------------

//! A uniform number in [0, 1) that depends on `k` and `salt` only (splitmix64
//! of both, top 53 bits): the busy stream is a pure function of the sample.
inline double hash_unit(std::uint64_t k, std::uint64_t salt) noexcept {
  std::uint64_t z = k * 0x9e3779b97f4a7c15ULL + salt;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

//! theta_cmd[k] of the busy stream, rad: what a faulty command stream does to
//! theta32 (+-1.92 rad, 14.97 rad/s, 200 rad/s^2), in blocks of 2048 samples
//! (1.02 s) that cycle through three kinds:
//!  * steps: a new random level in [-2.3, 2.3] rad every 64-320 samples
//!    (random), so the reference is mid-step or settling, or braking at a
//!    limit, nearly all the time;
//!  * a noisy sine beyond the limits: 2.4 rad at 1.5 Hz plus uniform noise of
//!    +-0.01 rad per sample (40000 rad/s^2: every sample is over the
//!    acceleration limit);
//!  * ramps that wrap around: a sawtooth from -2.4 to 2.4 rad at 1.4 vmax that
//!    jumps back by 4.8 rad at the end of each tooth.
//! Periodic over kStreamLength samples, like the realistic stream.
inline double busy_command(std::size_t k) noexcept {
  constexpr std::size_t kBlock = 2048;
  const std::size_t block = k / kBlock;
  const std::size_t in_block = k % kBlock;
  const double t = static_cast<double>(in_block) * kPeriod;
  switch (block % 3) {
    case 0: {  // steps: the level of the step that sample k belongs to
      std::size_t start = block * kBlock;
      for (;;) {  // at most kBlock / 64 + 1 steps per block
        const auto length = static_cast<std::size_t>(64 + 256 * hash_unit(start, 0x57e9));
        if (k < start + length) break;
        start += length;
      }
      return -2.3 + 4.6 * hash_unit(start, 0x1e7e1);
    }
    case 1:  // noisy sine beyond the limits
      return 2.4 * std::sin(2.0 * kPi * 1.5 * t) + 0.02 * (hash_unit(k, 0x9015e) - 0.5);
    default: {  // sawtooth at 1.4 vmax (21 rad/s): a tooth of 4.8 rad lasts about 457 samples
      constexpr double kRate = 1.4 * 14.97 * kPeriod;  // rad per sample
      const double x = std::fmod(static_cast<double>(in_block) * kRate, 4.8);
      return -2.4 + x;
    }
  }
}

//! The busy stream in Scalar.
template <typename Scalar>
std::vector<Scalar> busy_stream() {
  std::vector<Scalar> stream(kStreamLength);
  for (std::size_t k = 0; k < kStreamLength; ++k) stream[k] = static_cast<Scalar>(busy_command(k));
  return stream;
}

// ---------------------------------------------------------------------------
// The worst stream of the composed step
// ---------------------------------------------------------------------------

//! The worst branch mix for the composed step: QP active and braking at every
//! sample. The reference rests at the upper angle limit (worst_initial()); the
//! command lies 0.2 rad beyond it and alternates around that at the sample
//! rate, c_k = angle_max + 0.2 rad -+ (0.2..0.45) T vmax (seeded random), so
//! |c_k - c_{k-1}| is 0.4..0.9 T vmax. Each sample the QP is modified with every
//! row bound (the backward reading's full pass, no m_h clamped, see
//! bench_qp.cpp; for the present solver u_0 at the upper bound of its
//! interval, one evaluation; checked with an instrumented solver), its
//! candidate accelerates towards the command, the lookahead rejects it and the
//! filter brakes (at rest: the reference stays at the limit).
template <typename Scalar>
std::vector<Scalar> worst_stream() {
  const arms::JointLimits<double> limits = theta32_limits<double>();
  const double vh = kPeriod * limits.velocity_max;
  std::mt19937_64 rng(0x5eed0002);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Scalar> stream(kStreamLength);
  for (std::size_t k = 0; k < kStreamLength; ++k) {
    const double sign = (k & 1U) != 0 ? 1.0 : -1.0;
    stream[k] = static_cast<Scalar>(limits.angle_max + 0.2 + sign * (0.2 + 0.25 * unit(rng)) * vh);
  }
  return stream;
}

//! Where the worst stream starts, at rest: the upper angle limit.
template <typename Scalar>
Scalar worst_initial() noexcept {
  return theta32_limits<Scalar>().angle_max;
}

// ---------------------------------------------------------------------------
// The limit stream: noise at an angle limit
// ---------------------------------------------------------------------------

//! A command that rests at the upper angle limit with uniform noise of
//! +-1e-4 rad per sample (seeded random): what a noisy set point at a joint's
//! limit does. The reference starts at rest 0.01 rad below the limit
//! (limit_initial()), closes in and then sits at it. The QP smooths the noise
//! (its acceleration, up to 3200 rad/s^2, is over the limit): u_0 lies inside
//! its bounds on most modified samples, the longest path of the present
//! solver (rate_qp.hpp), and the filter brakes on most samples, with small
//! gaps to the limit.
template <typename Scalar>
std::vector<Scalar> limit_stream() {
  const double top = theta32_limits<double>().angle_max;
  std::mt19937_64 rng(0x5eed0003);
  std::uniform_real_distribution<double> noise(-1e-4, 1e-4);
  std::vector<Scalar> stream(kStreamLength);
  for (std::size_t k = 0; k < kStreamLength; ++k) stream[k] = static_cast<Scalar>(top + noise(rng));
  return stream;
}

//! Where the limit stream starts, at rest: 0.01 rad below the upper angle limit.
template <typename Scalar>
Scalar limit_initial() noexcept {
  return static_cast<Scalar>(theta32_limits<double>().angle_max - 0.01);
}

// ---------------------------------------------------------------------------
// Benchmark bodies: throughput and per-call latency
// ---------------------------------------------------------------------------

//! Skips the benchmark with `message` unless its recorded inputs are
//! `consistent`; returns whether it may run.
inline bool inputs_consistent(benchmark::State& state, bool consistent, const char* message) {
  if (!consistent) state.SkipWithError(message);
  return consistent;
}

//! Throughput benchmark body: one `call(i)` per iteration, cycling through
//! i = 0 .. count - 1 (count a power of two); the result is forced to exist.
//! The Time column is the cost per call.
template <typename Call>
void run_throughput(benchmark::State& state, std::size_t count, Call call) {
  const std::size_t mask = count - 1;
  std::size_t i = 0;
  for (auto _ : state) {
    auto result = call(i);
    benchmark::DoNotOptimize(result);
    i = (i + 1) & mask;
  }
  state.SetItemsProcessed(state.iterations());
}

//! Times single calls with steady_clock and keeps a 1 ns histogram of
//! (elapsed - clock overhead). The overhead is the median of empty timed
//! regions measured when the recorder is built, i.e. in the same run.
class LatencyRecorder {
 public:
  using Clock = std::chrono::steady_clock;
  //! 1 ns bins; slower calls land in the last (max is exact).
  static constexpr std::size_t kBins = std::size_t{1} << 14;

  LatencyRecorder() : histogram_(kBins, 0), overhead_ns_(measure_overhead()) {}

  //! Times `call(index)` alone. `index` is made opaque after the first clock
  //! read and the result is forced to exist before the second, so the compiler
  //! cannot move the call out of the timed region.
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

  //! The corrected latency that a fraction q of the calls did not exceed, ns.
  [[nodiscard]] double percentile(double q) const noexcept {
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    std::uint64_t seen = 0;
    for (std::size_t bin = 0; bin < kBins; ++bin) {
      seen += histogram_[bin];
      if (seen >= rank && seen > 0) return static_cast<double>(bin);
    }
    return static_cast<double>(kBins - 1);
  }

  //! p50, p99, p99.9 and max of the corrected per-call latency, and the clock overhead, as counters (ns).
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

//! Latency benchmark body: every iteration times `count` calls one by one.
//! The Time column (manual time) is the mean corrected latency per call.
//! max_ns is the slowest call seen, including interrupts and preemption by
//! the OS; on a shared machine p99.9_ns is the robust "worst case".
template <typename Call>
void run_latency(benchmark::State& state, std::size_t count, Call call) {
  LatencyRecorder recorder;
  for (auto _ : state) {
    const std::int64_t before = recorder.total_ns();
    for (std::size_t i = 0; i < count; ++i) recorder.time(i, call);
    const auto mean_ns = static_cast<double>(recorder.total_ns() - before) / static_cast<double>(count);
    state.SetIterationTime(1e-9 * mean_ns);
  }
  state.SetItemsProcessed(state.iterations());
  recorder.report(state);
}

//! Passes over the instance set per repetition of a latency benchmark.
inline constexpr benchmark::IterationCount kLatencyPasses = 16;

}  // namespace arms_bench
