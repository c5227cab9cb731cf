// SPDX-License-Identifier: MIT
//! @file
//! Instructions per call, not time: a driver for valgrind's callgrind, whose
//! counts do not depend on what else the machine runs.
//!
//!     bench_instructions WHAT STREAM SCALAR
//!       WHAT   step (JointTrajectoryModifier::step, the paper's mode, theta32),
//!              psmc (Psmc::step, theta32, the ARMS default gains),
//!              robot (one whole-robot 0.5 ms period: RobotController::update
//!              + 2 RobotController::control, the ARMS defaults)
//!       STREAM realistic | busy | worst | limit (bench_support.hpp)
//!       SCALAR float | double
//!
//! Run under `valgrind --tool=callgrind --collect-atstart=no
//! --instr-atstart=no`: the inputs are prepared uninstrumented, then every
//! timed call is bracketed by CALLGRIND_TOGGLE_COLLECT and followed by
//! CALLGRIND_DUMP_STATS, so dump n + kCalibration holds exactly call n's
//! instructions (plus the fixed cost of the bracket, measured by the first
//! kCalibration dumps, which bracket nothing). scripts/count_instructions.sh
//! runs it and prints the median and the maximum. Without valgrind the client
//! requests are no-ops and the driver only checks its inputs (exit 0).
//!
//! Inputs (recorded natively before the counted calls, like the timed
//! benchmarks): step: the command stream; psmc: the (measured angle, held
//! reference) pairs of one closed loop of JointController<double> on the
//! stream against the mock plant of bench_control.cpp; robot: one closed loop
//! of RobotController<double> against 12 mock joints, each joint commanded
//! through the FK with the theta32 stream mapped linearly onto its own angle
//! range (the wheel: the stream itself), kRobotPeriods periods; realistic for
//! the robot is bench_robot.cpp's smooth motion instead.
#include <valgrind/callgrind.h>

#include <array>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <vector>

#include <benchmark/benchmark.h>

#include "arms/control.hpp"
#include "arms/kinematics.hpp"
#include "arms/robot.hpp"
#include "arms/sim.hpp"
#include "arms/trajectory.hpp"
#include "bench_support.hpp"

using namespace arms_bench;

namespace {

constexpr int kCalibration = 16;           // empty brackets dumped first
constexpr std::size_t kRobotPeriods = 4096;  // 2.05 s
using arms::robot::kJointCount;

//! Counts `count` calls of `call(i)`, each bracketed and dumped on its own.
template <typename Call>
void count_calls(std::size_t count, Call call) {
  CALLGRIND_START_INSTRUMENTATION;
  for (int i = 0; i < kCalibration; ++i) {
    std::size_t index = 0;
    CALLGRIND_TOGGLE_COLLECT;
    benchmark::DoNotOptimize(index);
    benchmark::DoNotOptimize(index);
    CALLGRIND_TOGGLE_COLLECT;
    CALLGRIND_DUMP_STATS;
  }
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t index = i;
    CALLGRIND_TOGGLE_COLLECT;
    benchmark::DoNotOptimize(index);
    auto result = call(index);
    benchmark::DoNotOptimize(result);
    CALLGRIND_TOGGLE_COLLECT;
    CALLGRIND_DUMP_STATS;
  }
  CALLGRIND_STOP_INSTRUMENTATION;
}

//! Whether `stream` is one of the recorded ones (worst, limit), whose samples come from a vector.
bool recorded(const char* stream) { return std::strcmp(stream, "worst") == 0 || std::strcmp(stream, "limit") == 0; }

//! The recorded stream `stream` in double (empty for the others).
std::vector<double> recording_of(const char* stream) {
  if (std::strcmp(stream, "worst") == 0) return worst_stream<double>();
  if (std::strcmp(stream, "limit") == 0) return limit_stream<double>();
  return {};
}

//! Where `stream` starts at rest.
double initial_of(const char* stream, const std::vector<double>& recording) {
  if (std::strcmp(stream, "worst") == 0) return worst_initial<double>();
  if (std::strcmp(stream, "limit") == 0) return limit_initial<double>();
  (void)recording;
  return std::strcmp(stream, "busy") == 0 ? busy_command(0) : realistic_command(0);
}

double command_of(const char* stream, std::size_t k, const std::vector<double>& recording) {
  if (recorded(stream)) return recording[k];
  if (std::strcmp(stream, "busy") == 0) return busy_command(k);
  return realistic_command(k);
}

template <typename Scalar>
int run_step(const char* stream) {
  std::vector<Scalar> command;
  Scalar initial{};
  if (std::strcmp(stream, "worst") == 0) {
    command = worst_stream<Scalar>();
    initial = worst_initial<Scalar>();
  } else if (std::strcmp(stream, "limit") == 0) {
    command = limit_stream<Scalar>();
    initial = limit_initial<Scalar>();
  } else {
    command = std::strcmp(stream, "busy") == 0 ? busy_stream<Scalar>() : realistic_stream<Scalar>();
    initial = command[0];
  }
  arms::JointTrajectoryModifier<Scalar> joint(theta32_limits<Scalar>(), bench_settings<Scalar>(), initial);
  benchmark::DoNotOptimize(&joint);
  count_calls(command.size(), [&](std::size_t k) { return joint.step(command[k]); });
  return 0;
}


template <typename Scalar>
int run_psmc(const char* stream) {
  const std::vector<double> worst = recording_of(stream);
  const arms::JointControllerConfig<double> config = joint_config<double>();
  arms::sim::JointPlantParams<double> plant_params;
  plant_params.inertia = 0.03;
  plant_params.gravity = 1.0;
  plant_params.gravity_offset = kPi / 2.0;
  plant_params.dt = config.controller_period();
  plant_params.substeps = 10;
  const double start = initial_of(stream, worst);
  arms::sim::JointPlant<double> plant(plant_params, start);
  arms::JointController<double> joint(config, start);
  std::vector<Scalar> measured, reference;
  for (std::size_t k = 0; k < kStreamLength; ++k) {
    (void)joint.update_reference(command_of(stream, k, worst));
    for (int i = 0; i < kDecimation; ++i) {
      const double theta = plant.angle();
      reference.push_back(static_cast<Scalar>(joint.held_reference()));
      measured.push_back(static_cast<Scalar>(theta));
      plant.step(joint.control(theta).tau);
    }
  }
  const arms::JointControllerConfig<Scalar> c = joint_config<Scalar>();
  arms::Psmc<Scalar> psmc(c.gains, c.controller_period(), static_cast<Scalar>(start));
  benchmark::DoNotOptimize(&psmc);
  count_calls(measured.size(), [&](std::size_t j) { return psmc.step(measured[j], reference[j]); });
  return 0;
}

//! The joint angles of period n: bench_robot.cpp's smooth motion (realistic)
//! or the stream mapped onto each joint's range.
std::array<double, kJointCount> robot_angles(const char* stream, std::size_t n, const std::vector<double>& worst) {
  const std::array<double, kJointCount> stand = {0.3, -0.9, 0.0, -0.2, 0.6, -1.2, 0.2, 0.6, -1.2, 0.0, 0.3, 0.0};
  std::array<double, kJointCount> q = stand;
  if (std::strcmp(stream, "realistic") == 0) {
    const double t = kPeriod * static_cast<double>(n);
    for (std::size_t j = 0; j < 11; ++j) {
      const double jd = static_cast<double>(j);
      q[j] += (0.1 + 0.03 * jd) * std::sin(2.0 * kPi * (0.3 + 0.02 * jd) * t);
    }
    q[11] = 3.0 * std::sin(2.0 * kPi * 0.5 * t);
    return q;
  }
  const arms::JointLimits<double> l32 = theta32_limits<double>();
  const double s = (command_of(stream, n, worst) - l32.angle_min) / (l32.angle_max - l32.angle_min);  // 0..1 inside
  for (std::size_t j = 0; j < 11; ++j) {
    const arms::JointLimits<double>& l = arms::robot::kArmsJoints[j].limits;
    q[j] = l.angle_min + s * (l.angle_max - l.angle_min);
  }
  q[11] = command_of(stream, n, worst);
  return q;
}

template <typename Scalar>
int run_robot(const char* stream) {
  const std::vector<double> worst = recording_of(stream);
  const auto k = arms::robot::arms_whole_body<double>();
  const arms::kinematics::WheelArm<double> arm1(k.arm1);
  const arms::kinematics::LegArm<double> arm2(k.arm2), arm3(k.arm3);
  const arms::kinematics::PanTiltArm<double> arm4(k.arm4);
  const std::array<double, kJointCount> start = robot_angles(stream, 0, worst);
  arms::robot::RobotController<double> recorder(arms::robot::arms_robot<double>(), start);
  std::array<arms::sim::JointPlant<double>, kJointCount> plants;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    arms::sim::JointPlantParams<double> pp;
    pp.inertia = arms::robot::kArmsJoints[j].inertia;
    plants[j] = arms::sim::JointPlant<double>(pp, start[j]);
  }
  std::vector<arms::robot::RobotCommand<Scalar>> commands;
  std::vector<std::array<Scalar, kJointCount>> measured;
  arms::robot::ServoOutput<double> out;
  for (std::size_t n = 0; n < kRobotPeriods; ++n) {
    const std::array<double, kJointCount> q = robot_angles(stream, n, worst);
    arms::robot::RobotCommand<double> c;
    c.arm1 = arm1.fk({q[0], q[1], q[2]});
    c.arm2 = arm2.fk({q[3], q[4], q[5]});
    c.arm3 = arm3.fk({q[6], q[7], q[8]});
    c.arm4 = arm4.fk({q[9], q[10]});
    c.wheel_angle = q[11];
    commands.push_back(c.template cast<Scalar>());
    (void)recorder.update(c);
    for (int i = 0; i < kDecimation; ++i) {
      std::array<double, kJointCount> m{};
      std::array<Scalar, kJointCount> ms{};
      for (std::size_t j = 0; j < kJointCount; ++j) {
        m[j] = plants[j].angle();
        ms[j] = static_cast<Scalar>(m[j]);
      }
      measured.push_back(ms);
      recorder.control(m, out);
      for (std::size_t j = 0; j < kJointCount; ++j) plants[j].step(out.tau[j]);
    }
  }
  arms::robot::RobotController<Scalar> robot(arms::robot::arms_robot<Scalar>(), measured[0]);
  if (!robot.config().ok()) {
    std::fprintf(stderr, "bench_instructions: invalid robot parameters\n");
    return 1;
  }
  arms::robot::ServoOutput<Scalar> servo;
  count_calls(commands.size(), [&](std::size_t n) {
    (void)robot.update(commands[n]);
    for (std::size_t i = 0; i < static_cast<std::size_t>(kDecimation); ++i) robot.control(measured[kDecimation * n + i], servo);
    return servo.tau[0];
  });
  return 0;
}

template <typename Scalar>
int run(const char* what, const char* stream) {
  if (std::strcmp(what, "step") == 0) return run_step<Scalar>(stream);
  if (std::strcmp(what, "psmc") == 0) return run_psmc<Scalar>(stream);
  return run_robot<Scalar>(stream);
}

bool one_of(const char* s, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (std::strcmp(s, n) == 0) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 || !one_of(argv[1], {"step", "psmc", "robot"}) || !one_of(argv[2], {"realistic", "busy", "worst", "limit"}) ||
      !one_of(argv[3], {"float", "double"})) {
    std::fprintf(stderr, "usage: bench_instructions step|psmc|robot realistic|busy|worst|limit float|double\n");
    return 2;
  }
  return std::strcmp(argv[3], "float") == 0 ? run<float>(argv[1], argv[2]) : run<double>(argv[1], argv[2]);
}
