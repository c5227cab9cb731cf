// SPDX-License-Identifier: MIT
//! @file
//! One whole-robot 0.5 ms period of the ARMS controller (issue 5, section 5):
//! RobotController::update (closed-form IK of the four arms + the trajectory
//! modification of 12 motors) plus decimation = 2 RobotController::control
//! calls (PSMC of 12 motors with the encoder checks), in double and float,
//! with the ARMS defaults (arms_robot(): no-overshoot mode) and with the
//! paper's mode.
//!
//! Inputs: a recorded closed loop. Smooth commands (the FK of joint angles
//! moving on sines of 0.3-0.5 Hz and 0.1-0.4 rad around a standing posture, the
//! wheel on a 3 rad, 0.5 Hz sine: a float controller's wheel range is 26 rad,
//! RobotParameters::continuous_range()) drive a RobotController<double> against 12 mock joints
//! (sim::JointPlant with the assumed inertias) once, outside the timing; the
//! commands and measured angles are replayed in the timed loop, so the plant's
//! cost is excluded. One iteration is one 0.5 ms period.
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/kinematics.hpp"
#include "arms/robot.hpp"
#include "arms/sim.hpp"

namespace {

using arms::robot::kJointCount;
constexpr std::size_t kPeriods = 8192;  // 4.1 s
constexpr int kDecimation = 2;

struct Recording {
  std::vector<arms::robot::RobotCommand<double>> commands;
  std::vector<std::array<double, kJointCount>> measured;  // kDecimation per period
};

arms::robot::RobotParameters<double> parameters(arms::TrajectoryMode mode) {
  auto p = arms::robot::arms_robot<double>();
  for (auto& j : p.joints) j.mode = mode;
  return p;
}

Recording record(arms::TrajectoryMode mode) {
  const std::array<double, kJointCount> stand = {0.3, -0.9, 0.0, -0.2, 0.6, -1.2, 0.2, 0.6, -1.2, 0.0, 0.3, 0.0};
  const auto k = arms::robot::arms_whole_body<double>();
  const arms::kinematics::WheelArm<double> arm1(k.arm1);
  const arms::kinematics::LegArm<double> arm2(k.arm2), arm3(k.arm3);
  const arms::kinematics::PanTiltArm<double> arm4(k.arm4);
  arms::robot::RobotController<double> robot(parameters(mode), stand);
  std::array<arms::sim::JointPlant<double>, kJointCount> plants;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    arms::sim::JointPlantParams<double> pp;
    pp.inertia = arms::robot::kArmsJoints[j].inertia;
    plants[j] = arms::sim::JointPlant<double>(pp, stand[j]);
  }
  Recording r;
  arms::robot::ServoOutput<double> out;
  for (std::size_t n = 0; n < kPeriods; ++n) {
    const double t = 0.0005 * static_cast<double>(n);
    std::array<double, kJointCount> q = stand;
    for (std::size_t j = 0; j < 11; ++j) {
      const double jd = static_cast<double>(j);
      q[j] += (0.1 + 0.03 * jd) * std::sin(2.0 * 3.14159265358979 * (0.3 + 0.02 * jd) * t);
    }
    q[11] = 3.0 * std::sin(2.0 * 3.14159265358979 * 0.5 * t);  // within float's wheel range (26 rad)
    arms::robot::RobotCommand<double> c;
    c.arm1 = arm1.fk({q[0], q[1], q[2]});
    c.arm2 = arm2.fk({q[3], q[4], q[5]});
    c.arm3 = arm3.fk({q[6], q[7], q[8]});
    c.arm4 = arm4.fk({q[9], q[10]});
    c.wheel_angle = q[11];
    r.commands.push_back(c);
    (void)robot.update(c);
    for (int i = 0; i < kDecimation; ++i) {
      std::array<double, kJointCount> m{};
      for (std::size_t j = 0; j < kJointCount; ++j) m[j] = plants[j].angle();
      r.measured.push_back(m);
      robot.control(m, out);
      for (std::size_t j = 0; j < kJointCount; ++j) plants[j].step(out.tau[j]);
    }
  }
  return r;
}

template <typename Scalar>
void bm_robot_period(benchmark::State& state, arms::TrajectoryMode mode) {
  static const Recording recording = record(mode);
  std::vector<arms::robot::RobotCommand<Scalar>> commands;
  std::vector<std::array<Scalar, kJointCount>> measured;
  for (const auto& c : recording.commands) commands.push_back(c.template cast<Scalar>());
  for (const auto& m : recording.measured) {
    std::array<Scalar, kJointCount> a{};
    for (std::size_t j = 0; j < kJointCount; ++j) a[j] = static_cast<Scalar>(m[j]);
    measured.push_back(a);
  }
  const auto p = arms::robot::arms_robot<Scalar>();
  auto params = p;
  for (auto& j : params.joints) j.mode = mode;
  arms::robot::RobotController<Scalar> robot(params, measured[0]);
  if (!robot.config().ok()) state.SkipWithError("invalid parameters");
  arms::robot::ServoOutput<Scalar> out;
  std::size_t n = 0;
  std::uint64_t faults = 0;
  for (auto _ : state) {
    (void)robot.update(commands[n]);
    for (int i = 0; i < kDecimation; ++i) {
      robot.control(measured[kDecimation * n + static_cast<std::size_t>(i)], out);
      faults |= out.any & arms::robot::fault::kFaultBits;
    }
    benchmark::DoNotOptimize(out.tau.data());
    benchmark::ClobberMemory();
    if (++n == commands.size()) {
      n = 0;
      state.PauseTiming();
      robot = arms::robot::RobotController<Scalar>(params, measured[0]);
      state.ResumeTiming();
    }
  }
  if (faults != 0) state.SkipWithError("the recorded run raised fault bits");
}

void bm_robot_period_double(benchmark::State& s) { bm_robot_period<double>(s, arms::TrajectoryMode::kNoOvershoot); }
void bm_robot_period_float(benchmark::State& s) { bm_robot_period<float>(s, arms::TrajectoryMode::kNoOvershoot); }
void bm_robot_period_paper_double(benchmark::State& s) { bm_robot_period<double>(s, arms::TrajectoryMode::kPaper); }
void bm_robot_period_paper_float(benchmark::State& s) { bm_robot_period<float>(s, arms::TrajectoryMode::kPaper); }

}  // namespace

BENCHMARK(bm_robot_period_double);
BENCHMARK(bm_robot_period_float);
BENCHMARK(bm_robot_period_paper_double);
BENCHMARK(bm_robot_period_paper_float);
