// SPDX-License-Identifier: MIT
//! @file
//! Per-sample cost of the trajectory area in float and double, on joint
//! theta32 (T = 0.5 ms, w1 = w2 = 1):
//!
//!  * the angle-limit filter, `AngleLimitFilter::filter`
//!    (trajectory/angle_limit_filter.hpp);
//!  * the composed modifier, `JointTrajectoryModifier::step` (step 1 QP +
//!    step 2 filter, trajectory/joint_trajectory_modifier.hpp).
//!
//! `_realistic`: a 2^16-sample command stream, mostly inside the limits, with
//! stretches that activate the QP and one that brakes at the angle limit,
//! precomputed and cycled (the filter gets the inputs the closed loop
//! produced on it). `_worst`: the worst branch mix (filter: braking with the
//! acceleration saturated; step: QP active with its full backward pass and
//! braking at every sample). `_busy`: the busy stream of bench_support.hpp
//! (steps, a noisy sine beyond the limits, ramps that wrap around: the QP and
//! the braking busy on most samples). `_latency`: the same inputs, each call timed on
//! its own with steady_clock ("worst sample seen", after ruckig's worst-case
//! statistics): p50/p99/p99.9/max counters in ns, clock overhead subtracted.
//!
//! One benchmark iteration is one sample, so the Time column is the cost per
//! sample. Counters qp_active / braking / both are the fractions of samples
//! that took those branches (computed once, outside the timed loop).
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/trajectory.hpp"
#include "bench_support.hpp"

using namespace arms_bench;

namespace {

// ---------------------------------------------------------------------------
// Streams and recorded inputs
// ---------------------------------------------------------------------------

//! A command stream for the composed step and what the modifier does with it.
template <typename Scalar>
struct StepStream {
  std::vector<Scalar> command;
  Scalar initial = Scalar(0);  //!< the angle the joint starts at rest at, rad
  double qp_active = 0;        //!< fraction of samples where step 1 modified the command
  double braking = 0;          //!< fraction where step 2 braked
  double both = 0;             //!< fraction with both
};

//! One input of the angle-limit filter, as the modifier passes it.
template <typename Scalar>
struct FilterInstance {
  Scalar phi_ref;  //!< phi_ref[k], rad
  Scalar ref1;     //!< theta_ref[k-1], rad
  Scalar ref2;     //!< theta_ref[k-2], rad
};

template <typename Scalar>
struct FilterSet {
  std::vector<FilterInstance<Scalar>> instances;
  double braking = 0;  //!< fraction of instances that brake
  bool consistent = true;
};

template <typename Scalar>
arms::JointTrajectoryModifier<Scalar> make_joint(Scalar initial) noexcept {
  return arms::JointTrajectoryModifier<Scalar>(theta32_limits<Scalar>(), bench_settings<Scalar>(), initial);
}

template <typename Scalar>
arms::AngleLimitFilter<Scalar> make_filter() noexcept {
  return arms::AngleLimitFilter<Scalar>(theta32_limits<Scalar>(), bench_settings<Scalar>().period);
}

//! Runs the modifier once over `stream` and fills in its branch fractions;
//! optionally records the filter's inputs (checked to reproduce theta_ref).
template <typename Scalar>
void analyse(StepStream<Scalar>& stream, FilterSet<Scalar>* filter_inputs = nullptr) {
  arms::JointTrajectoryModifier<Scalar> joint = make_joint<Scalar>(stream.initial);
  const arms::AngleLimitFilter<Scalar> filter = make_filter<Scalar>();
  std::size_t qp_active = 0;
  std::size_t braking = 0;
  std::size_t both = 0;
  Scalar ref1 = stream.initial;
  Scalar ref2 = stream.initial;
  for (const Scalar command : stream.command) {
    const arms::TrajectorySample<Scalar> sample = joint.step(command);
    qp_active += sample.modified ? 1U : 0U;
    braking += sample.braking ? 1U : 0U;
    both += (sample.modified && sample.braking) ? 1U : 0U;
    if (filter_inputs != nullptr) {
      const FilterInstance<Scalar> instance{sample.phi_ref, ref1, ref2};
      filter_inputs->instances.push_back(instance);
      filter_inputs->consistent = filter_inputs->consistent &&
                                  filter.filter(instance.phi_ref, instance.ref1, instance.ref2).theta_ref == sample.theta_ref;
    }
    ref2 = ref1;
    ref1 = sample.theta_ref;
  }
  const auto n = static_cast<double>(stream.command.size());
  stream.qp_active = static_cast<double>(qp_active) / n;
  stream.braking = static_cast<double>(braking) / n;
  stream.both = static_cast<double>(both) / n;
  if (filter_inputs != nullptr) filter_inputs->braking = static_cast<double>(braking) / n;
}

//! The realistic stream, starting at rest at its first sample, and the filter
//! inputs the closed loop produces on it.
template <typename Scalar>
struct Realistic {
  StepStream<Scalar> stream;
  FilterSet<Scalar> filter;
};

template <typename Scalar>
const Realistic<Scalar>& realistic() {
  static const Realistic<Scalar> data = [] {
    Realistic<Scalar> out;
    out.stream.command = realistic_stream<Scalar>();
    out.stream.initial = out.stream.command[0];
    out.filter.instances.reserve(kStreamLength);
    analyse(out.stream, &out.filter);
    return out;
  }();
  return data;
}

//! A recorded stream from rest at `initial`, analysed.
template <typename Scalar>
StepStream<Scalar> recorded_step(std::vector<Scalar> command, Scalar initial) {
  StepStream<Scalar> out;
  out.command = std::move(command);
  out.initial = initial;
  analyse(out);
  return out;
}

//! The worst stream (bench_support.hpp): QP active with every row bound and
//! braking at every sample. The counters report qp_active = braking =
//! both = 1.
template <typename Scalar>
const StepStream<Scalar>& worst_step() {
  static const StepStream<Scalar> stream = recorded_step(worst_stream<Scalar>(), worst_initial<Scalar>());
  return stream;
}

//! The limit stream (bench_support.hpp): noise at the upper angle limit.
template <typename Scalar>
const StepStream<Scalar>& limit_step() {
  static const StepStream<Scalar> stream = recorded_step(limit_stream<Scalar>(), limit_initial<Scalar>());
  return stream;
}

//! The busy stream (bench_support.hpp), starting at rest at its first sample.
template <typename Scalar>
const StepStream<Scalar>& busy_step() {
  static const StepStream<Scalar> stream = [] {
    StepStream<Scalar> out;
    out.command = busy_stream<Scalar>();
    out.initial = out.command[0];
    analyse(out);
    return out;
  }();
  return stream;
}

//! Worst-case filter inputs: every one brakes, with the acceleration
//! saturated. The reference moves towards an angle limit at 0.3..1 vmax
//! (either direction, seeded random), closer to it than half its stopping
//! distance, and phi_ref keeps the velocity.
template <typename Scalar>
const FilterSet<Scalar>& worst_filter() {
  static const FilterSet<Scalar> set = [] {
    FilterSet<Scalar> out;
    const arms::JointLimits<double> limits = theta32_limits<double>();
    std::mt19937_64 rng(0x5eed0003);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const arms::AngleLimitFilter<Scalar> filter = make_filter<Scalar>();
    std::size_t braking = 0;
    out.instances.reserve(kStreamLength);
    for (std::size_t i = 0; i < kStreamLength; ++i) {
      const bool up = (rng() & 1U) != 0;
      const double s = up ? 1.0 : -1.0;
      const double v = (0.3 + 0.7 * unit(rng)) * limits.velocity_max;
      const double stop_distance = v * v / (2.0 * limits.acceleration_max);
      const double ref1 = (up ? limits.angle_max : limits.angle_min) - s * 0.5 * unit(rng) * stop_distance;
      const FilterInstance<Scalar> instance{static_cast<Scalar>(ref1 + s * kPeriod * v), static_cast<Scalar>(ref1),
                                            static_cast<Scalar>(ref1 - s * kPeriod * v)};
      out.instances.push_back(instance);
      braking += filter.filter(instance.phi_ref, instance.ref1, instance.ref2).braking ? 1U : 0U;
    }
    out.braking = static_cast<double>(braking) / static_cast<double>(kStreamLength);
    return out;
  }();
  return set;
}

// ---------------------------------------------------------------------------
// Benchmark bodies
// ---------------------------------------------------------------------------

//! One composed step per iteration, cycling through the stream. The modifier
//! is kept in memory (escaped), as a member of a controller would be.
template <typename Scalar>
void run_step(benchmark::State& state, const StepStream<Scalar>& stream) {
  arms::JointTrajectoryModifier<Scalar> joint = make_joint<Scalar>(stream.initial);
  benchmark::DoNotOptimize(&joint);
  run_throughput(state, kStreamLength, [&](std::size_t k) { return joint.step(stream.command[k]); });
  state.counters["qp_active"] = stream.qp_active;
  state.counters["braking"] = stream.braking;
  state.counters["both"] = stream.both;
}

template <typename Scalar>
void run_step_latency(benchmark::State& state, const StepStream<Scalar>& stream) {
  arms::JointTrajectoryModifier<Scalar> joint = make_joint<Scalar>(stream.initial);
  benchmark::DoNotOptimize(&joint);
  run_latency(state, stream.command.size(), [&](std::size_t k) { return joint.step(stream.command[k]); });
  state.counters["qp_active"] = stream.qp_active;
  state.counters["braking"] = stream.braking;
}

constexpr const char* kInconsistent = "recorded filter inputs do not reproduce the modifier's theta_ref";

//! One filter call per iteration, cycling through recorded inputs.
template <typename Scalar>
void run_filter(benchmark::State& state, const FilterSet<Scalar>& set) {
  if (!inputs_consistent(state, set.consistent, kInconsistent)) return;
  arms::AngleLimitFilter<Scalar> filter = make_filter<Scalar>();
  benchmark::DoNotOptimize(&filter);
  run_throughput(state, kStreamLength, [&](std::size_t i) {  // every set holds kStreamLength instances
    const FilterInstance<Scalar>& instance = set.instances[i];
    return filter.filter(instance.phi_ref, instance.ref1, instance.ref2);
  });
  state.counters["braking"] = set.braking;
}

template <typename Scalar>
void run_filter_latency(benchmark::State& state, const FilterSet<Scalar>& set) {
  if (!inputs_consistent(state, set.consistent, kInconsistent)) return;
  arms::AngleLimitFilter<Scalar> filter = make_filter<Scalar>();
  benchmark::DoNotOptimize(&filter);
  run_latency(state, set.instances.size(), [&](std::size_t i) {
    const FilterInstance<Scalar>& instance = set.instances[i];
    return filter.filter(instance.phi_ref, instance.ref1, instance.ref2);
  });
  state.counters["braking"] = set.braking;
}

}  // namespace

template <typename Scalar>
void bm_filter_realistic(benchmark::State& state) {
  run_filter(state, realistic<Scalar>().filter);
}

template <typename Scalar>
void bm_filter_worst(benchmark::State& state) {
  run_filter(state, worst_filter<Scalar>());
}

template <typename Scalar>
void bm_step_realistic(benchmark::State& state) {
  run_step(state, realistic<Scalar>().stream);
}

template <typename Scalar>
void bm_step_worst(benchmark::State& state) {
  run_step(state, worst_step<Scalar>());
}

template <typename Scalar>
void bm_step_busy(benchmark::State& state) {
  run_step(state, busy_step<Scalar>());
}

template <typename Scalar>
void bm_step_limit(benchmark::State& state) {
  run_step(state, limit_step<Scalar>());
}

template <typename Scalar>
void bm_filter_realistic_latency(benchmark::State& state) {
  run_filter_latency(state, realistic<Scalar>().filter);
}

template <typename Scalar>
void bm_filter_worst_latency(benchmark::State& state) {
  run_filter_latency(state, worst_filter<Scalar>());
}

template <typename Scalar>
void bm_step_realistic_latency(benchmark::State& state) {
  run_step_latency(state, realistic<Scalar>().stream);
}

template <typename Scalar>
void bm_step_worst_latency(benchmark::State& state) {
  run_step_latency(state, worst_step<Scalar>());
}

template <typename Scalar>
void bm_step_busy_latency(benchmark::State& state) {
  run_step_latency(state, busy_step<Scalar>());
}

template <typename Scalar>
void bm_step_limit_latency(benchmark::State& state) {
  run_step_latency(state, limit_step<Scalar>());
}

BENCHMARK_TEMPLATE(bm_filter_realistic, float);
BENCHMARK_TEMPLATE(bm_filter_realistic, double);
BENCHMARK_TEMPLATE(bm_filter_worst, float);
BENCHMARK_TEMPLATE(bm_filter_worst, double);
BENCHMARK_TEMPLATE(bm_step_realistic, float);
BENCHMARK_TEMPLATE(bm_step_realistic, double);
BENCHMARK_TEMPLATE(bm_step_worst, float);
BENCHMARK_TEMPLATE(bm_step_worst, double);
BENCHMARK_TEMPLATE(bm_step_busy, float);
BENCHMARK_TEMPLATE(bm_step_busy, double);
BENCHMARK_TEMPLATE(bm_step_limit, float);
BENCHMARK_TEMPLATE(bm_step_limit, double);
BENCHMARK_TEMPLATE(bm_filter_realistic_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_filter_realistic_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_filter_worst_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_filter_worst_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_realistic_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_realistic_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_worst_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_worst_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_busy_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_busy_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_limit_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_step_limit_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
