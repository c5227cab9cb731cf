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
#include "arms/robot/arms_geometry.hpp"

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

// Times call(arm, q) for an arm of type ArmT<S> over kCount seeded random in-limit angles: the FK and
// Jacobian benchmarks of all three arm types.
template <typename S, template <typename> class ArmT, typename Params, typename Call>
void time_per_q(benchmark::State& state, const Params& p, std::uint64_t seed, Call call) {
  constexpr int n = static_cast<int>(std::tuple_size_v<decltype(Params::angle_min)>);
  const ArmT<S> arm(p.template cast<S>());
  std::vector<Eigen::Matrix<S, n, 1>> qs;
  for (const auto& q : random_qs(p, seed)) qs.push_back(q.template cast<S>());
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = call(arm, qs[i & kMask]);
    benchmark::DoNotOptimize(r);
    ++i;
  }
}

// ---- Arm 2 / 3 (leg arm) ----
template <typename S>
void bm_leg_ik(benchmark::State& state) {
  const auto p = arms::robot::arms_arm2();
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
  time_per_q<S, kin::LegArm>(state, arms::robot::arms_arm2(), 3,
                    [](const auto& arm, const auto& q) { return arm.fk(q); });
}
template <typename S>
void bm_leg_jacobian(benchmark::State& state) {
  time_per_q<S, kin::LegArm>(state, arms::robot::arms_arm2(), 4,
                    [](const auto& arm, const auto& q) { return arm.jacobian(q); });
}

// ---- Arm 1 (wheel arm) ----
template <typename S>
void bm_wheel_ik(benchmark::State& state) {
  const auto p = arms::robot::arms_arm1();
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
  time_per_q<S, kin::WheelArm>(state, arms::robot::arms_arm1(), 7,
                    [](const auto& arm, const auto& q) { return arm.fk(q); });
}
template <typename S>
void bm_wheel_jacobian(benchmark::State& state) {
  time_per_q<S, kin::WheelArm>(state, arms::robot::arms_arm1(), 8,
                    [](const auto& arm, const auto& q) { return arm.jacobian(q); });
}

// ---- Arm 4 (pan-tilt arm) ----
template <typename S>
void bm_pan_tilt_ik(benchmark::State& state) {
  const auto p = arms::robot::arms_arm4();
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
  time_per_q<S, kin::PanTiltArm>(state, arms::robot::arms_arm4(), 11,
                    [](const auto& arm, const auto& q) { return arm.fk_pose(q); });
}
template <typename S>
void bm_pan_tilt_jacobian(benchmark::State& state) {
  time_per_q<S, kin::PanTiltArm>(state, arms::robot::arms_arm4(), 12,
                    [](const auto& arm, const auto& q) { return arm.jacobian(q); });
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
void bm_kdl_lma_wheel(benchmark::State& s) { kdl_lma<kin::WheelArmParametersd, kin::WheelArmd>(s, arms::robot::arms_arm1(), 5); }
void bm_kdl_lma_leg(benchmark::State& s) { kdl_lma<kin::LegArmParametersd, kin::LegArmd>(s, arms::robot::arms_arm2(), 1); }
void bm_kdl_lma_pan_tilt(benchmark::State& s) {
  kdl_lma<kin::PanTiltArmParametersd, kin::PanTiltArmd>(s, arms::robot::arms_arm4(), 9);
}
BENCHMARK(bm_kdl_lma_wheel);
BENCHMARK(bm_kdl_lma_leg);
BENCHMARK(bm_kdl_lma_pan_tilt);
#endif

}  // namespace

// ---- Whole-body coordination (whole_body.hpp) ----
// Cases built from seeded random in-limit angles as in tests/kinematics/test_whole_body.cpp: the
// ground is the plane through both feet a wheel radius below the wheel centre, the torso pose maps it
// to z = 0. Direct: torso pose -> all joints. Inverse: Arm 4's FK pose as the target, warm-started
// `spread` x (2 cm / 0.05 rad torso, 0.3 rad Arm 4) away in the set the contacts allow (range(0) =
// spread in percent); counters: the fraction reached and the mean Gauss-Newton iterations.
#include <cmath>

#include <Eigen/Geometry>

namespace {
namespace wb {

struct Case {
  kin::TorsoPosed pose, start;
  kin::GroundContactsd contacts;
  Eigen::Matrix<double, kin::kArmJointCount, 1> q, start_q;
  kin::EndEffectorTargetd target;
};

kin::TorsoPosed to_pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  kin::TorsoPosed p;
  p.x = t.x();
  p.y = t.y();
  p.height = t.z();
  p.pitch = -std::asin(r(2, 0));
  p.yaw = std::atan2(r(1, 0), r(0, 0));
  p.roll = std::atan2(r(2, 1), r(2, 2));
  return p;
}

std::vector<Case> cases(double spread) {
  const kin::WholeBodyd body(arms::robot::arms_whole_body());
  const auto& p = body.parameters();
  std::mt19937_64 rng(77);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<Case> out;
  while (out.size() < 1024) {
    Case c;
    for (std::size_t j = 0; j < 3; ++j) {
      const int i = static_cast<int>(j);
      c.q[i] = u(p.arm1.angle_min[j], p.arm1.angle_max[j]);
      c.q[3 + i] = u(p.arm2.angle_min[j], p.arm2.angle_max[j]);
      c.q[6 + i] = u(p.arm3.angle_min[j], p.arm3.angle_max[j]);
    }
    c.q[9] = u(p.arm4.angle_min[0], p.arm4.angle_max[0]);
    c.q[10] = u(p.arm4.angle_min[1], p.arm4.angle_max[1]);
    const double r = p.arm1.wheel_radius;
    const Eigen::Vector3d centre = body.arm1().fk(c.q.segment<3>(0)).position;
    const Eigen::Vector3d f2 = body.arm2().fk(c.q.segment<3>(3)), f3 = body.arm3().fk(c.q.segment<3>(6));
    if ((f3 - f2).norm() < 0.05) continue;
    const Eigen::Vector3d e = (f3 - f2).normalized(), d = centre - f2, v = d - d.dot(e) * e;
    if (v.norm() < 1.5 * r) continue;
    const Eigen::Vector3d a = v.normalized(), b = e.cross(a);
    const double ca = r / v.norm(), sa = std::sqrt(1 - ca * ca);
    const Eigen::Vector3d n1 = ca * a + sa * b, n2 = ca * a - sa * b;
    const Eigen::Vector3d n = n1.z() > n2.z() ? n1 : n2;
    if (n.z() < 0.5) continue;
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(u(-3, 3), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                                Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Vector3d t(u(-2, 2), u(-2, 2), 0);
    t.z() = -(rot * f2).z();
    c.pose = to_pose(rot, t);
    c.contacts.foot2 = rot * f2 + t;
    c.contacts.foot3 = rot * f3 + t;
    c.contacts.wheel = rot * centre + t - r * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d f = rot * body.arm1().fk_pose(c.q.segment<3>(0)).rolling;
    if (std::hypot(f.x(), f.y()) < 0.1) continue;
    c.contacts.wheel_heading = std::atan2(f.y(), f.x());
    const auto ee = body.end_effector(c.pose, c.q.segment<2>(9));
    c.target = {ee.position, ee.pointing};
    const Eigen::Matrix3d rs = rot * Eigen::AngleAxisd(u(-0.05, 0.05) * spread, Eigen::Vector3d::UnitY()).toRotationMatrix();
    c.start = to_pose(rs, t + rot * Eigen::Vector3d(u(-0.02, 0.02) * spread, 0, u(-0.02, 0.02) * spread));
    c.start_q = c.q;
    c.start_q[9] += u(-0.3, 0.3) * spread;
    c.start_q[10] += u(-0.3, 0.3) * spread;
    if (body.torso_ik(c.start, c.contacts, c.start_q).status != kin::IkStatus::kOk) continue;
    out.push_back(c);
  }
  return out;
}

template <typename S>
kin::TorsoPose<S> cast(const kin::TorsoPosed& p) {
  return {static_cast<S>(p.x), static_cast<S>(p.y), static_cast<S>(p.height),
          static_cast<S>(p.yaw), static_cast<S>(p.pitch), static_cast<S>(p.roll)};
}
template <typename S>
kin::GroundContacts<S> cast(const kin::GroundContactsd& c) {
  return {c.wheel.cast<S>(), static_cast<S>(c.wheel_heading), c.foot2.cast<S>(), c.foot3.cast<S>()};
}

}  // namespace wb

template <typename S>
void bm_whole_body_torso_ik(benchmark::State& state) {
  const kin::WholeBody<S> body(arms::robot::arms_whole_body<S>());
  const auto cs = wb::cases(1.0);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& c = cs[i % cs.size()];
    auto r = body.torso_ik(wb::cast<S>(c.pose), wb::cast<S>(c.contacts), c.start_q.template cast<S>());
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
template <typename S>
void bm_whole_body_solve(benchmark::State& state) {
  const kin::WholeBody<S> body(arms::robot::arms_whole_body<S>());
  const auto cs = wb::cases(static_cast<double>(state.range(0)) / 100.0);
  struct Input {
    kin::TorsoPose<S> start;
    kin::GroundContacts<S> contacts;
    Eigen::Matrix<S, kin::kArmJointCount, 1> start_q;
    kin::EndEffectorTarget<S> target;
  };
  std::vector<Input> in;
  for (const auto& c : cs) {
    in.push_back({wb::cast<S>(c.start), wb::cast<S>(c.contacts), c.start_q.template cast<S>(),
                  {c.target.position.template cast<S>(), c.target.pointing.template cast<S>()}});
  }
  std::size_t i = 0, reached = 0, iterations = 0;
  for (auto _ : state) {
    const auto& c = in[i % in.size()];
    auto r = body.solve(c.contacts, c.target, c.start, c.start_q);
    benchmark::DoNotOptimize(r);
    reached += r.status == kin::WholeBodyStatus::kOk ? 1 : 0;
    iterations += r.iterations;
    ++i;
  }
  state.counters["reached"] = static_cast<double>(reached) / static_cast<double>(i ? i : 1);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(i ? i : 1);
}
ARMS_BENCH_BOTH(bm_whole_body_torso_ik);
BENCHMARK_TEMPLATE(bm_whole_body_solve, double)->Arg(10)->Arg(100);
BENCHMARK_TEMPLATE(bm_whole_body_solve, float)->Arg(10)->Arg(100);

}  // namespace
