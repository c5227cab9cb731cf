// SPDX-License-Identifier: MIT
//! @file
//! Per-sample cost of the step-1 QP, `arms::qp::solve` (qp/rate_qp.hpp), in
//! float and double, on joint theta32 (T = 0.5 ms, w1 = w2 = 1):
//!
//!  * `bm_qp_realistic`: the QP instances that the closed loop (the full
//!    JointTrajectoryModifier) produces on a realistic command stream, recorded
//!    once and replayed. Most of them take the e = 0 fast path.
//!  * `bm_qp_worst`: the longest path of the N = 3 solver, u_0 inside the
//!    interval I(p) that the last step allows (two or three evaluations of
//!    G_0', rate_qp.hpp): the instances of the closed loop on the limit stream
//!    (bench_support.hpp) where it is taken, in turn.
//!  * `bm_qp_bound`: instances built so that the fast path fails and the
//!    backward pass keeps every piece (no m_h clamped, so G_0' has the maximum
//!    2N - 1 = 5 pieces), from a moving state, with the acceleration rows
//!    binding with alternating signs along the horizon: the longest path of
//!    the backward reading, and for the N = 3 solver u_0 at a bound of I(p).
//!  * `..._latency`: the same instances, each call timed on its own with
//!    steady_clock ("worst sample seen", after ruckig's worst-case statistics).
//!
//! One benchmark iteration is one solve, so the Time column is the cost per
//! sample. The instances are independent, so consecutive solves may overlap
//! in the CPU (throughput); the latency benchmarks time each call in isolation.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/qp.hpp"
#include "arms/trajectory.hpp"
#include "bench_support.hpp"

using namespace arms_bench;

namespace {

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

//! Fills in the per-sample fields of `problem` from `instance`.
template <typename Scalar>
void load(arms::qp::RateQpProblem<Scalar, 3>& problem, const QpInstance<Scalar>& instance) noexcept {
  problem.command = instance.command;
  problem.ref1 = instance.ref1;
  problem.ref2 = instance.ref2;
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
    load(problem, instance);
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
      load(problem, instance);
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

//! Every-row-bound instances, randomised (seeded) so that the solver's branches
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
const QpSet<Scalar>& bound_qp() {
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

//! The instances of the closed loop on the limit stream whose optimal u_0 lies
//! strictly inside I(p) = [max(Vl, p + Al), min(Vh, p + Ah)] (read off the
//! answer: u_0 = phi_0 - r1), cycled to kStreamLength. About 80 % of the
//! stream's modified samples; a quarter of them need the evaluation between
//! the bounds too.
template <typename Scalar>
const QpSet<Scalar>& worst_qp() {
  static const QpSet<Scalar> set = [] {
    QpSet<Scalar> out;
    const std::vector<Scalar> stream = limit_stream<Scalar>();
    const Scalar start = limit_initial<Scalar>();
    arms::JointTrajectoryModifier<Scalar> joint(theta32_limits<Scalar>(), bench_settings<Scalar>(), start);
    arms::qp::RateQpProblem<Scalar, 3> problem = theta32_problem<Scalar>();
    Scalar c2 = start;
    Scalar c1 = start;
    Scalar ref1 = start;
    Scalar ref2 = start;
    std::vector<QpInstance<Scalar>> inside;
    for (const Scalar command : stream) {
      const QpInstance<Scalar> instance{{c2, c1, command}, ref1, ref2};
      load(problem, instance);
      const arms::qp::RateQpSolution<Scalar, 3> solution = arms::qp::solve(problem);
      const Scalar p = ref1 - ref2;
      const Scalar lo0 = std::max(problem.step_min, p + problem.curvature_min);
      const Scalar hi0 = std::min(problem.step_max, p + problem.curvature_max);
      const Scalar u0 = solution.phi[0] - ref1;
      if (solution.status == arms::qp::RateQpStatus::kModified && lo0 < u0 && u0 < hi0) inside.push_back(instance);
      const arms::TrajectorySample<Scalar> sample = joint.step(command);
      out.consistent = out.consistent && (solution.phi[0] == sample.phi_ref);
      c2 = c1;
      c1 = command;
      ref2 = ref1;
      ref1 = sample.theta_ref;
    }
    out.consistent = out.consistent && !inside.empty();
    out.instances.reserve(kStreamLength);
    for (std::size_t i = 0; i < kStreamLength && !inside.empty(); ++i) out.instances.push_back(inside[i % inside.size()]);
    summarise(out);
    return out;
  }();
  return set;
}

constexpr const char* kInconsistent = "recorded QP instances do not reproduce the modifier's phi_ref";

//! Solves every instance of `set` in turn, one per iteration.
template <typename Scalar>
void run_qp(benchmark::State& state, const QpSet<Scalar>& set) {
  if (!inputs_consistent(state, set.consistent, kInconsistent)) return;
  arms::qp::RateQpProblem<Scalar, 3> problem = theta32_problem<Scalar>();
  run_throughput(state, kStreamLength, [&](std::size_t i) {  // every set holds kStreamLength instances
    load(problem, set.instances[i]);
    return arms::qp::solve(problem);
  });
  state.counters["qp_active"] = set.modified;
  state.counters["rows_active"] = set.rows;
}

template <typename Scalar>
void run_qp_latency(benchmark::State& state, const QpSet<Scalar>& set) {
  if (!inputs_consistent(state, set.consistent, kInconsistent)) return;
  arms::qp::RateQpProblem<Scalar, 3> problem = theta32_problem<Scalar>();
  benchmark::DoNotOptimize(&problem);  // lives in memory, as in the modifier
  run_latency(state, set.instances.size(), [&](std::size_t i) {
    load(problem, set.instances[i]);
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
void bm_qp_bound(benchmark::State& state) {
  run_qp(state, bound_qp<Scalar>());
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
BENCHMARK_TEMPLATE(bm_qp_bound, float);
BENCHMARK_TEMPLATE(bm_qp_bound, double);
BENCHMARK_TEMPLATE(bm_qp_realistic_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_qp_realistic_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_qp_worst_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_qp_worst_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
