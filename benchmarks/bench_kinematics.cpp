// SPDX-License-Identifier: MIT
//! @file
//! Per-call cost of the kinematics area, float and double, ARMS default
//! geometry: closed-form IK, FK and Jacobian of Arm 1 (wheel), Arm 2 (leg;
//! Arm 3 is its mirror and costs the same) and Arm 4 (pan-tilt). Targets:
//! 4096 FK images of seeded random angles inside Table I's limits, IK started
//! from other random angles (all branches evaluated every call).
//! With orocos-kdl found: KDL's numerical ChainIkSolverPos_LMA (position-only
//! weights, eps 1e-10, max 500 iterations) on the same targets and start
//! angles, double only, for the ratio reported in the README.
#include <cstddef>
#include <cstdint>
#include <random>
#include <tuple>
#include <type_traits>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/kinematics.hpp"

#ifdef ARMS_BENCH_WITH_KDL
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/jntarray.hpp>

#include "support/kdl_chains.hpp"
#endif

namespace {

namespace kin = arms::kinematics;
constexpr std::size_t kCount = 4096;
constexpr std::size_t kMask = kCount - 1;

template <typename Params>
std::vector<Eigen::Matrix<double, static_cast<int>(std::tuple_size_v<decltype(Params::angle_min)>), 1>> random_qs(
    const Params& p, std::uint64_t seed) {
  constexpr int n = static_cast<int>(std::tuple_size_v<decltype(Params::angle_min)>);
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Matrix<double, n, 1>> out(kCount);
  for (auto& q : out) {
    for (int j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(j);
      q[j] = std::uniform_real_distribution<double>(p.angle_min[k], p.angle_max[k])(rng);
    }
  }
  return out;
}

// ---- Arm 2 / 3 (leg arm) ----
template <typename S>
void bm_leg_ik(benchmark::State& state) {
  const auto p = kin::arms_arm2();
  const kin::LegArm<S> arm(p.cast<S>());
  const kin::LegArmd armd(p);
  std::vector<Eigen::Matrix<S, 3, 1>> targets, starts;
  for (const auto& q : random_qs(p, 1)) targets.push_back(armd.fk(q).cast<S>());
  for (const auto& q : random_qs(p, 2)) starts.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.ik(targets[i & kMask], starts[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
template <typename S>
void bm_leg_fk(benchmark::State& state) {
  const auto p = kin::arms_arm2();
  const kin::LegArm<S> arm(p.cast<S>());
  std::vector<Eigen::Matrix<S, 3, 1>> qs;
  for (const auto& q : random_qs(p, 3)) qs.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.fk(qs[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
template <typename S>
void bm_leg_jacobian(benchmark::State& state) {
  const auto p = kin::arms_arm2();
  const kin::LegArm<S> arm(p.cast<S>());
  std::vector<Eigen::Matrix<S, 3, 1>> qs;
  for (const auto& q : random_qs(p, 4)) qs.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.jacobian(qs[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}

// ---- Arm 1 (wheel arm) ----
template <typename S>
void bm_wheel_ik(benchmark::State& state) {
  const auto p = kin::arms_arm1();
  const kin::WheelArm<S> arm(p.cast<S>());
  const kin::WheelArmd armd(p);
  std::vector<kin::WheelTarget<S>> targets;
  std::vector<Eigen::Matrix<S, 3, 1>> starts;
  for (const auto& q : random_qs(p, 5)) {
    const auto t = armd.fk(q);
    targets.push_back({t.position.cast<S>(), static_cast<S>(t.heading)});
  }
  for (const auto& q : random_qs(p, 6)) starts.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.ik(targets[i & kMask], starts[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
template <typename S>
void bm_wheel_fk(benchmark::State& state) {
  const auto p = kin::arms_arm1();
  const kin::WheelArm<S> arm(p.cast<S>());
  std::vector<Eigen::Matrix<S, 3, 1>> qs;
  for (const auto& q : random_qs(p, 7)) qs.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.fk(qs[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
template <typename S>
void bm_wheel_jacobian(benchmark::State& state) {
  const auto p = kin::arms_arm1();
  const kin::WheelArm<S> arm(p.cast<S>());
  std::vector<Eigen::Matrix<S, 3, 1>> qs;
  for (const auto& q : random_qs(p, 8)) qs.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.jacobian(qs[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}

// ---- Arm 4 (pan-tilt arm) ----
template <typename S>
void bm_pan_tilt_ik(benchmark::State& state) {
  const auto p = kin::arms_arm4();
  const kin::PanTiltArm<S> arm(p.cast<S>());
  const kin::PanTiltArmd armd(p);
  std::vector<Eigen::Matrix<S, 3, 1>> targets;
  std::vector<Eigen::Matrix<S, 2, 1>> starts;
  for (const auto& q : random_qs(p, 9)) targets.push_back(armd.fk(q).cast<S>());
  for (const auto& q : random_qs(p, 10)) starts.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.ik(targets[i & kMask], starts[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
template <typename S>
void bm_pan_tilt_fk(benchmark::State& state) {
  const auto p = kin::arms_arm4();
  const kin::PanTiltArm<S> arm(p.cast<S>());
  std::vector<Eigen::Matrix<S, 2, 1>> qs;
  for (const auto& q : random_qs(p, 11)) qs.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.fk_pose(qs[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
template <typename S>
void bm_pan_tilt_jacobian(benchmark::State& state) {
  const auto p = kin::arms_arm4();
  const kin::PanTiltArm<S> arm(p.cast<S>());
  std::vector<Eigen::Matrix<S, 2, 1>> qs;
  for (const auto& q : random_qs(p, 12)) qs.push_back(q.cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = arm.jacobian(qs[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}

#define ARMS_BENCH_BOTH(fn)          \
  BENCHMARK_TEMPLATE(fn, double);    \
  BENCHMARK_TEMPLATE(fn, float)
ARMS_BENCH_BOTH(bm_wheel_ik);
ARMS_BENCH_BOTH(bm_wheel_fk);
ARMS_BENCH_BOTH(bm_wheel_jacobian);
ARMS_BENCH_BOTH(bm_leg_ik);
ARMS_BENCH_BOTH(bm_leg_fk);
ARMS_BENCH_BOTH(bm_leg_jacobian);
ARMS_BENCH_BOTH(bm_pan_tilt_ik);
ARMS_BENCH_BOTH(bm_pan_tilt_fk);
ARMS_BENCH_BOTH(bm_pan_tilt_jacobian);

#ifdef ARMS_BENCH_WITH_KDL
// KDL's numerical IK (Levenberg-Marquardt) on the same targets, position only.
template <typename Params, typename Arm>
void kdl_lma(benchmark::State& state, const Params& p, std::uint64_t seed) {
  const Arm arm(p);
  const KDL::Chain chain = arms::test::kdl_chain(p);
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, 0, 0, 0;
  KDL::ChainIkSolverPos_LMA solver(chain, weights, 1e-10, 500);
  const auto qs = random_qs(p, seed);
  const auto starts = random_qs(p, seed + 1);
  const unsigned n = chain.getNrOfJoints();
  KDL::JntArray start(n), out(n);
  std::size_t i = 0, failed = 0;
  for (auto _ : state) {
    const auto& q = qs[i & kMask];
    Eigen::Vector3d target;
    if constexpr (std::is_same_v<Arm, kin::WheelArmd>) {
      target = arm.fk(q).position;
    } else {
      target = arm.fk(q);
    }
    for (unsigned j = 0; j < n; ++j) start(j) = starts[i & kMask][static_cast<int>(j)];
    const KDL::Frame goal(KDL::Vector(target[0], target[1], target[2]));
    if (solver.CartToJnt(start, goal, out) < 0) ++failed;
    benchmark::DoNotOptimize(out);
    ++i;
  }
  state.counters["failed_fraction"] = static_cast<double>(failed) / static_cast<double>(i ? i : 1);
}
void bm_kdl_lma_wheel(benchmark::State& s) { kdl_lma<kin::WheelArmParametersd, kin::WheelArmd>(s, kin::arms_arm1(), 5); }
void bm_kdl_lma_leg(benchmark::State& s) { kdl_lma<kin::LegArmParametersd, kin::LegArmd>(s, kin::arms_arm2(), 1); }
void bm_kdl_lma_pan_tilt(benchmark::State& s) {
  kdl_lma<kin::PanTiltArmParametersd, kin::PanTiltArmd>(s, kin::arms_arm4(), 9);
}
BENCHMARK(bm_kdl_lma_wheel);
BENCHMARK(bm_kdl_lma_leg);
BENCHMARK(bm_kdl_lma_pan_tilt);
#endif

}  // namespace
