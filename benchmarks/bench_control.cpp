// SPDX-License-Identifier: MIT
//! @file
//! Per-sample cost of the control area in float and double, on joint theta32
//! (T = 0.5 ms, Tc = 0.25 ms, the ARMS default gains, F = Table I's 10.6 Nm):
//!
//!  * `bm_psmc`: one PSMC sample, `Psmc::step` (control/psmc.hpp);
//!  * `bm_joint`: one full joint sample per 0.5 ms period, i.e.
//!    `JointController::update_reference` (step 1 QP + step 2 filter + the
//!    hold) plus `decimation` = 2 `control()` calls (robot/joint_controller.hpp).
//!
//! Inputs: a realistic closed-loop stream. The realistic command stream of
//! bench_trajectory.cpp (mostly inside the limits, stretches that activate the
//! QP, one that brakes at the angle limit) drives a JointController<double>
//! against the mock plant (arms::sim::JointPlant: inertia 0.03 kg m^2 vs the
//! controller's 0.025, friction, a 1 Nm leg weight, 10 substeps per Tc) once,
//! outside the timing; the measured angles (and, for bm_psmc, the held
//! references) are recorded and replayed in the timed loop, so the plant's
//! cost is excluded. Replayed into a fresh controller they reproduce the
//! recorded torques bit for bit in double (checked; float runs its own
//! arithmetic on the same angles). `_latency`: each call (bm_psmc) or each
//! period (bm_joint) timed on its own with steady_clock: p50/p99/p99.9/max
//! counters in ns, clock overhead subtracted. Counters saturated / qp_active /
//! braking are the fractions of controller samples or periods that took those
//! branches in the recorded run.
//!
//! One benchmark iteration is one PSMC sample (bm_psmc) or one 0.5 ms period
//! (bm_joint), so the Time column is the cost per sample / per period.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <type_traits>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/control.hpp"
#include "arms/robot.hpp"
#include "arms/sim.hpp"
#include "arms/trajectory.hpp"

namespace {

// ---------------------------------------------------------------------------
// Copied from bench_trajectory.cpp and bench_qp.cpp (kept identical there):
// the joint, the realistic command stream and the per-call latency recorder.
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
// The recorded closed loop
// ---------------------------------------------------------------------------

constexpr int kDecimation = 2;  //!< controller samples per trajectory period (Tc = 0.25 ms)

//! theta32 with the ARMS defaults (arms_default_gains: M = 0.025, w = 50 rad/s, H = 3/w, F = 10.6 Nm).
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

//! One closed-loop run of the realistic stream, as the timed loops replay it.
template <typename Scalar>
struct ClosedLoop {
  std::vector<Scalar> command;    //!< theta_cmd[k], rad, one per period
  std::vector<Scalar> measured;   //!< theta at each controller sample, rad (kDecimation per period)
  std::vector<Scalar> reference;  //!< the held reference each controller sample used, rad
  std::vector<Scalar> torque;     //!< the torque recorded in the closed loop, Nm (double run)
  Scalar initial = Scalar(0);     //!< the measured angle at start, rad
  double saturated = 0;           //!< fraction of controller samples with a saturated torque
  double qp_active = 0;           //!< fraction of periods where step 1 modified the command
  double braking = 0;             //!< fraction of periods where step 2 braked
  bool consistent = true;         //!< replaying `measured` reproduced `torque` (double: bit for bit)
};

//! Runs the double controller against the mock plant once and records it;
//! the float set holds the same numbers rounded to float.
template <typename Scalar>
const ClosedLoop<Scalar>& closed_loop() {
  static const ClosedLoop<Scalar> data = [] {
    ClosedLoop<Scalar> out;
    const arms::JointControllerConfig<double> config = joint_config<double>();
    arms::sim::JointPlantParams<double> plant_params;
    plant_params.inertia = 0.03;  // the controller assumes 0.025: not its own model
    plant_params.gravity = 1.0;
    plant_params.gravity_offset = kPi / 2.0;
    plant_params.dt = config.controller_period();
    plant_params.substeps = 10;
    const double start = realistic_command(0);
    arms::sim::JointPlant<double> plant(plant_params, start);
    arms::JointController<double> joint(config, start);
    std::size_t saturated = 0, qp_active = 0, braking = 0;
    out.initial = static_cast<Scalar>(start);
    for (std::size_t k = 0; k < kStreamLength; ++k) {
      const double command = realistic_command(k);
      const arms::TrajectorySample<double> s = joint.update_reference(command);
      qp_active += s.modified ? 1U : 0U;
      braking += s.braking ? 1U : 0U;
      out.command.push_back(static_cast<Scalar>(command));
      for (int i = 0; i < kDecimation; ++i) {
        const double theta = plant.angle();
        out.reference.push_back(static_cast<Scalar>(joint.held_reference()));
        const arms::PsmcSample<double> c = joint.control(theta);
        plant.step(c.tau);
        saturated += c.saturated ? 1U : 0U;
        out.measured.push_back(static_cast<Scalar>(theta));
        out.torque.push_back(static_cast<Scalar>(c.tau));
      }
    }
    out.saturated = static_cast<double>(saturated) / static_cast<double>(out.measured.size());
    out.qp_active = static_cast<double>(qp_active) / static_cast<double>(kStreamLength);
    out.braking = static_cast<double>(braking) / static_cast<double>(kStreamLength);
    // The replay must reproduce the closed loop (double) and stay inside F (both).
    arms::JointController<Scalar> replay(joint_config<Scalar>(), out.initial);
    const Scalar limit = joint_config<Scalar>().gains.F;
    for (std::size_t k = 0; k < kStreamLength; ++k) {
      (void)replay.update_reference(out.command[k]);
      for (std::size_t i = 0; i < static_cast<std::size_t>(kDecimation); ++i) {
        const std::size_t j = kDecimation * k + i;
        const Scalar tau = replay.control(out.measured[j]).tau;
        out.consistent = out.consistent && std::abs(tau) <= limit;
        if (std::is_same_v<Scalar, double>) out.consistent = out.consistent && tau == out.torque[j];
      }
    }
    return out;
  }();
  return data;
}

// ---------------------------------------------------------------------------
// Benchmark bodies
// ---------------------------------------------------------------------------

template <typename Scalar>
arms::Psmc<Scalar> make_psmc(const ClosedLoop<Scalar>& loop) noexcept {
  const arms::JointControllerConfig<Scalar> c = joint_config<Scalar>();
  return arms::Psmc<Scalar>(c.gains, c.controller_period(), loop.initial);
}

//! One PSMC sample per iteration, cycling through the recorded (theta, reference) pairs.
template <typename Scalar>
void bm_psmc(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!loop.consistent) {
    state.SkipWithError("the replay does not reproduce the recorded closed loop");
    return;
  }
  arms::Psmc<Scalar> psmc = make_psmc(loop);
  benchmark::DoNotOptimize(&psmc);
  const std::size_t mask = loop.measured.size() - 1;  // 2^17 samples
  std::size_t j = 0;
  for (auto _ : state) {
    arms::PsmcSample<Scalar> out = psmc.step(loop.measured[j], loop.reference[j]);
    benchmark::DoNotOptimize(out);
    j = (j + 1) & mask;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["saturated"] = loop.saturated;
}

template <typename Scalar>
void bm_psmc_latency(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!loop.consistent) {
    state.SkipWithError("the replay does not reproduce the recorded closed loop");
    return;
  }
  arms::Psmc<Scalar> psmc = make_psmc(loop);
  benchmark::DoNotOptimize(&psmc);
  run_latency(state, loop.measured.size(),
              [&](std::size_t j) { return psmc.step(loop.measured[j], loop.reference[j]); });
  state.counters["saturated"] = loop.saturated;
}

//! The work of one 0.5 ms period: the trajectory modification and the hold,
//! then the `decimation` controller samples. Returns the last torque.
template <typename Scalar>
Scalar joint_period(arms::JointController<Scalar>& joint, const ClosedLoop<Scalar>& loop, std::size_t k) noexcept {
  arms::TrajectorySample<Scalar> s = joint.update_reference(loop.command[k]);
  benchmark::DoNotOptimize(s);
  Scalar tau = Scalar(0);
  const std::size_t n = static_cast<std::size_t>(joint.config().decimation);
  for (std::size_t i = 0; i < n; ++i) tau = joint.control(loop.measured[n * k + i]).tau;
  return tau;
}

//! One full joint period per iteration, cycling through the recorded stream.
template <typename Scalar>
void bm_joint(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!loop.consistent) {
    state.SkipWithError("the replay does not reproduce the recorded closed loop");
    return;
  }
  arms::JointController<Scalar> joint(joint_config<Scalar>(), loop.initial);
  benchmark::DoNotOptimize(&joint);
  std::size_t k = 0;
  for (auto _ : state) {
    Scalar tau = joint_period(joint, loop, k);
    benchmark::DoNotOptimize(tau);
    k = (k + 1) & kStreamMask;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["saturated"] = loop.saturated;
  state.counters["qp_active"] = loop.qp_active;
  state.counters["braking"] = loop.braking;
}

template <typename Scalar>
void bm_joint_latency(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!loop.consistent) {
    state.SkipWithError("the replay does not reproduce the recorded closed loop");
    return;
  }
  arms::JointController<Scalar> joint(joint_config<Scalar>(), loop.initial);
  benchmark::DoNotOptimize(&joint);
  run_latency(state, kStreamLength, [&](std::size_t k) { return joint_period(joint, loop, k); });
  state.counters["saturated"] = loop.saturated;
  state.counters["qp_active"] = loop.qp_active;
  state.counters["braking"] = loop.braking;
}

}  // namespace

BENCHMARK_TEMPLATE(bm_psmc, float);
BENCHMARK_TEMPLATE(bm_psmc, double);
BENCHMARK_TEMPLATE(bm_joint, float);
BENCHMARK_TEMPLATE(bm_joint, double);
BENCHMARK_TEMPLATE(bm_psmc_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_psmc_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_joint_latency, float)->Iterations(kLatencyPasses)->UseManualTime();
BENCHMARK_TEMPLATE(bm_joint_latency, double)->Iterations(kLatencyPasses)->UseManualTime();
