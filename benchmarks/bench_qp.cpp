// SPDX-License-Identifier: MIT
//! @file
//! Per-sample cost of the step-1 QP, `arms::qp::solve` (qp/rate_qp.hpp), in
//! float and double, on joint theta32 (T = 0.5 ms, w1 = w2 = 1):
//!
//!  * `bm_qp_realistic`: the QP instances that the closed loop (the full
//!    JointTrajectoryModifier) produces on a realistic command stream, recorded
//!    once and replayed. Most of them take the e = 0 fast path.
//!  * `bm_qp_worst`: instances built so that the fast path fails and the
//!    backward pass keeps every piece (no m_h clamped, so G_0' has the maximum
//!    2N - 1 = 5 pieces), from a moving state, with the acceleration rows
//!    binding with alternating signs along the horizon.
//!  * `..._latency`: the same instances, each call timed on its own with
//!    steady_clock ("worst sample seen", after ruckig's worst-case statistics).
//!
//! One benchmark iteration is one solve, so the Time column is the cost per
//! sample. The instances are independent, so consecutive solves may overlap
//! in the CPU (throughput); the latency benchmarks time each call in isolation.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/qp.hpp"
#include "arms/robot.hpp"
#include "arms/trajectory.hpp"

namespace {

// ---------------------------------------------------------------------------
// Shared with bench_trajectory.cpp (kept identical there): the joint, the
// realistic command stream and the per-call latency recorder.
// ---------------------------------------------------------------------------

constexpr std::size_t kStreamLength = std::size_t{1} << 16;  //!< samples, 32.8 s at T = 0.5 ms
constexpr std::size_t kStreamMask = kStreamLength - 1;
constexpr double kPeriod = 0.0005;                           //!< T, s (ARMS trajectory rate)
constexpr double kPi = 3.14159265358979323846;

//! theta32 (Table I: +-110 deg, 14.97 rad/s; assumed +-200 rad/s^2).
template <typename Scalar>
arms::JointLimits<Scalar> theta32_limits() noexcept {
  return arms::robot::arms_joint(arms::robot::Joint::kTheta32).limits.cast<Scalar>();
}

template <typename Scalar>
arms::TrajectorySettings<Scalar> bench_settings() noexcept {
  return {static_cast<Scalar>(kPeriod), Scalar(1), Scalar(1)};
}

//! 0 -> 1 with zero slope at both ends.
double smoothstep(double x) noexcept {
  const double s = std::min(std::max(x, 0.0), 1.0);
  return s * s * (3.0 - 2.0 * s);
}

//! theta_cmd[k] of the realistic stream, rad. Mostly inside theta32's limits,
//! with stretches that activate the QP (steps, an over-fast ripple) and one
//! that leaves through the upper angle limit (braking). Periodic over
//! kStreamLength samples, so that cycling through it is seamless.
double realistic_command(std::size_t k) noexcept {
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

//! Times single calls with steady_clock and keeps a 1 ns histogram of
//! (elapsed - clock overhead). The overhead is the median of empty timed
//! regions measured when the recorder is built, i.e. in the same run.
class LatencyRecorder {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kBins = std::size_t{1} << 14;  //!< 1 ns bins; slower calls land in the last (max is exact)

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
constexpr benchmark::IterationCount kLatencyPasses = 16;

// ---------------------------------------------------------------------------
// QP instances
// ---------------------------------------------------------------------------

//! The data of one QP instance that changes from sample to sample.
template <typename Scalar>
struct QpInstance {
  std::array<Scalar, 3> command;  //!< theta_cmd[k-2], theta_cmd[k-1], theta_cmd[k], rad
  Scalar ref1;                    //!< theta_ref[k-1], rad
  Scalar ref2;                    //!< theta_ref[k-2], rad
};

//! theta32's problem with the per-sample fields left to fill in, built as
//! VelocityAccelerationModifier builds it.
template <typename Scalar>
arms::qp::RateQpProblem<Scalar, 3> theta32_problem() noexcept {
  const arms::JointLimits<Scalar> limits = theta32_limits<Scalar>();
  const arms::TrajectorySettings<Scalar> settings = bench_settings<Scalar>();
  const Scalar t = settings.period;
  arms::qp::RateQpProblem<Scalar, 3> problem;
  problem.weight = {Scalar(1), settings.w1, settings.w2};
  problem.step_min = t * limits.velocity_min;
  problem.step_max = t * limits.velocity_max;
  problem.curvature_min = t * t * limits.acceleration_min;
  problem.curvature_max = t * t * limits.acceleration_max;
  return problem;
}

//! A set of instances and what the solver does with them.
template <typename Scalar>
struct QpSet {
  std::vector<QpInstance<Scalar>> instances;
  double modified = 0;  //!< fraction where the fast path fails (status != kUnmodified)
  double rows = 0;      //!< mean number of active rows
  bool consistent = true;
};

template <typename Scalar>
void summarise(QpSet<Scalar>& set) {
  arms::qp::RateQpProblem<Scalar, 3> problem = theta32_problem<Scalar>();
  std::size_t modified = 0;
  std::size_t rows = 0;
  for (const QpInstance<Scalar>& instance : set.instances) {
    problem.command = instance.command;
    problem.ref1 = instance.ref1;
    problem.ref2 = instance.ref2;
    const arms::qp::RateQpSolution<Scalar, 3> solution = arms::qp::solve(problem);
    if (solution.status != arms::qp::RateQpStatus::kUnmodified) ++modified;
    for (std::uint32_t bits = solution.active_rows; bits != 0; bits &= bits - 1) ++rows;
  }
  const auto n = static_cast<double>(set.instances.size());
  set.modified = static_cast<double>(modified) / n;
  set.rows = static_cast<double>(rows) / n;
}

//! The instances the closed loop produces on the realistic stream: the
//! modifier runs once over the stream and each sample's window and previous
//! final references are recorded. Checked: solving a recorded instance
//! reproduces the modifier's phi_ref bit for bit.
template <typename Scalar>
const QpSet<Scalar>& realistic_qp() {
  static const QpSet<Scalar> set = [] {
    QpSet<Scalar> out;
    const std::vector<Scalar> stream = realistic_stream<Scalar>();
    arms::JointTrajectoryModifier<Scalar> joint(theta32_limits<Scalar>(), bench_settings<Scalar>(), stream[0]);
    arms::qp::RateQpProblem<Scalar, 3> problem = theta32_problem<Scalar>();
    // The modifier starts at rest: both previous commands and references equal the initial angle.
    Scalar c2 = stream[0];
    Scalar c1 = stream[0];
    Scalar ref1 = stream[0];
    Scalar ref2 = stream[0];
    out.instances.reserve(kStreamLength);
    for (const Scalar command : stream) {
      const QpInstance<Scalar> instance{{c2, c1, command}, ref1, ref2};
      out.instances.push_back(instance);
      const arms::TrajectorySample<Scalar> sample = joint.step(command);
      problem.command = instance.command;
      problem.ref1 = instance.ref1;
      problem.ref2 = instance.ref2;
      out.consistent = out.consistent && (arms::qp::solve(problem).phi[0] == sample.phi_ref);
      c2 = c1;
      c1 = command;
      ref2 = ref1;
      ref1 = sample.theta_ref;
    }
    summarise(out);
    return out;
  }();
  return set;
}

//! Worst-case instances, randomised (seeded) so that the solver's branches
//! cannot be learnt by the predictor. With Vh = T vmax and the targets
//! d_0 = c_0 - r1, d_h = c_h - c_{h-1} (the unconstrained first differences):
//!  * a moving state, p = r1 - r2 = +-(0.05..0.2) Vh;
//!  * a command alternating at the sample rate around p: d_0 = p - s a_0,
//!    d_1 = p + s a_1, d_2 = p - s a_2 with a_1 in 0.5..0.7 Vh, a_2 in
//!    0.2..0.35 Vh, a_0 = a_1 - a_2 + (0.1..0.25) Vh, s = +-1. Every |d_h| < Vh,
//!    every curvature d_h - d_{h-1} (d_{-1} = p) at least 35 T^2 amax.
//! So e = 0 is infeasible (the fast path fails), and since |d_h| < Vh and the
//! flat bottoms of V_h' are only T^2 (amax - amin) << Vh wide, no m_h is
//! clamped to [Vl, Vh]: the backward pass builds 1, 3 and 5 pieces. The
//! minimisers m_0 < p < m_1, m_2 < u_1 (for s = +1) make the forward pass bind
//! the three acceleration rows with alternating sides (lower, upper, lower).
//! Both properties were checked on every instance with an instrumented copy
//! of the solver while writing this benchmark; rows_active reports 3.
template <typename Scalar>
const QpSet<Scalar>& worst_qp() {
  static const QpSet<Scalar> set = [] {
    QpSet<Scalar> out;
    const double vh = kPeriod * theta32_limits<double>().velocity_max;
    std::mt19937_64 rng(0x5eed0001);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto sign = [&rng] { return (rng() & 1U) != 0 ? 1.0 : -1.0; };
    out.instances.reserve(kStreamLength);
    for (std::size_t i = 0; i < kStreamLength; ++i) {
      const double p = sign() * (0.05 + 0.15 * unit(rng)) * vh;
      const double s = sign();
      const double a1 = (0.5 + 0.2 * unit(rng)) * vh;
      const double a2 = (0.2 + 0.15 * unit(rng)) * vh;
      const double a0 = a1 - a2 + (0.1 + 0.15 * unit(rng)) * vh;
      const double ref2 = 1.5 * (2.0 * unit(rng) - 1.0);  // anywhere in theta32's range
      const double ref1 = ref2 + p;
      const double c0 = ref1 + p - s * a0;
      const double c1 = c0 + p + s * a1;
      const double c2 = c1 + p - s * a2;
      out.instances.push_back({{static_cast<Scalar>(c0), static_cast<Scalar>(c1), static_cast<Scalar>(c2)},
                               static_cast<Scalar>(ref1), static_cast<Scalar>(ref2)});
    }
    summarise(out);
    return out;
  }();
  return set;
}

//! Solves every instance of `set` in turn, one per iteration.
template <typename Scalar>
void run_qp(benchmark::State& state, const QpSet<Scalar>& set) {
  if (!set.consistent) {
    state.SkipWithError("recorded QP instances do not reproduce the modifier's phi_ref");
    return;
  }
  arms::qp::RateQpProblem<Scalar, 3> problem = theta32_problem<Scalar>();
  std::size_t i = 0;
  for (auto _ : state) {
    const QpInstance<Scalar>& instance = set.instances[i];
    problem.command = instance.command;
    problem.ref1 = instance.ref1;
    problem.ref2 = instance.ref2;
    arms::qp::RateQpSolution<Scalar, 3> solution = arms::qp::solve(problem);
    benchmark::DoNotOptimize(solution);
    i = (i + 1) & kStreamMask;  // every set holds kStreamLength instances
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["qp_active"] = set.modified;
  state.counters["rows_active"] = set.rows;
}

template <typename Scalar>
void run_qp_latency(benchmark::State& state, const QpSet<Scalar>& set) {
  if (!set.consistent) {
    state.SkipWithError("recorded QP instances do not reproduce the modifier's phi_ref");
    return;
  }
  arms::qp::RateQpProblem<Scalar, 3> problem = theta32_problem<Scalar>();
  benchmark::DoNotOptimize(&problem);  // lives in memory, as in the modifier
  run_latency(state, set.instances.size(), [&](std::size_t i) {
    const QpInstance<Scalar>& instance = set.instances[i];
    problem.command = instance.command;
    problem.ref1 = instance.ref1;
    problem.ref2 = instance.ref2;
    return arms::qp::solve(problem);
  });
  state.counters["qp_active"] = set.modified;
}

}  // namespace

template <typename Scalar>
void bm_qp_realistic(benchmark::State& state) {
  run_qp(state, realistic_qp<Scalar>());
}

template <typename Scalar>
void bm_qp_worst(benchmark::State& state) {
  run_qp(state, worst_qp<Scalar>());
}

template <typename Scalar>
void bm_qp_realistic_latency(benchmark::State& state) {
  run_qp_latency(state, realistic_qp<Scalar>());
}

template <typename Scalar>
void bm_qp_worst_latency(benchmark::State& state) {
  run_qp_latency(state, worst_qp<Scalar>());
}

BENCHMARK_TEMPLATE(bm_qp_realistic, float);
BENCHMARK_TEMPLATE(bm_qp_realistic, double);
BENCHMARK_TEMPLATE(bm_qp_worst, float);
BENCHMARK_TEMPLATE(bm_qp_worst, double);
BENCHMARK_TEMPLATE(bm_qp_realistic_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_qp_realistic_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_qp_worst_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_qp_worst_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
