// SPDX-License-Identifier: MIT
//! @file
//! Per-sample cost of the control area in float and double, on joint theta32
//! (T = 0.5 ms, Tc = 0.25 ms, the ARMS default gains, F = Table I's 10.6 Nm):
//!
//!  * `bm_psmc`: one PSMC sample, `Psmc::step` (control/psmc.hpp);
//!  * `bm_joint`: one full joint sample per 0.5 ms period, i.e.
//!    `JointController::update_reference` (step 1 QP + step 2 filter + the
//!    hold) plus `decimation` = 2 `control()` calls (control/joint_controller.hpp).
//!
//! Inputs: a realistic closed-loop stream. The realistic command stream of
//! bench_support.hpp (mostly inside the limits, stretches that activate the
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
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/control.hpp"
#include "arms/robot.hpp"
#include "arms/sim.hpp"
#include "arms/trajectory.hpp"
#include "bench_support.hpp"

using namespace arms_bench;

namespace {

// ---------------------------------------------------------------------------
// The recorded closed loop
// ---------------------------------------------------------------------------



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

constexpr const char* kInconsistent = "the replay does not reproduce the recorded closed loop";

template <typename Scalar>
arms::Psmc<Scalar> make_psmc(const ClosedLoop<Scalar>& loop) noexcept {
  const arms::JointControllerConfig<Scalar> c = joint_config<Scalar>();
  return arms::Psmc<Scalar>(c.gains, c.controller_period(), loop.initial);
}

//! One PSMC sample per iteration, cycling through the recorded (theta, reference) pairs.
template <typename Scalar>
void bm_psmc(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!inputs_consistent(state, loop.consistent, kInconsistent)) return;
  arms::Psmc<Scalar> psmc = make_psmc(loop);
  benchmark::DoNotOptimize(&psmc);
  run_throughput(state, loop.measured.size(),  // 2^17 samples
                 [&](std::size_t j) { return psmc.step(loop.measured[j], loop.reference[j]); });
  state.counters["saturated"] = loop.saturated;
}

template <typename Scalar>
void bm_psmc_latency(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!inputs_consistent(state, loop.consistent, kInconsistent)) return;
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

//! The branch fractions of the recorded run, as counters of a bm_joint benchmark.
template <typename Scalar>
void joint_counters(benchmark::State& state, const ClosedLoop<Scalar>& loop) {
  state.counters["saturated"] = loop.saturated;
  state.counters["qp_active"] = loop.qp_active;
  state.counters["braking"] = loop.braking;
}

//! One full joint period per iteration, cycling through the recorded stream.
template <typename Scalar>
void bm_joint(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!inputs_consistent(state, loop.consistent, kInconsistent)) return;
  arms::JointController<Scalar> joint(joint_config<Scalar>(), loop.initial);
  benchmark::DoNotOptimize(&joint);
  run_throughput(state, kStreamLength, [&](std::size_t k) { return joint_period(joint, loop, k); });
  joint_counters(state, loop);
}

template <typename Scalar>
void bm_joint_latency(benchmark::State& state) {
  const ClosedLoop<Scalar>& loop = closed_loop<Scalar>();
  if (!inputs_consistent(state, loop.consistent, kInconsistent)) return;
  arms::JointController<Scalar> joint(joint_config<Scalar>(), loop.initial);
  benchmark::DoNotOptimize(&joint);
  run_latency(state, kStreamLength, [&](std::size_t k) { return joint_period(joint, loop, k); });
  joint_counters(state, loop);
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
