// SPDX-License-Identifier: MIT
//! @file
//! The C++ side of the Python speed comparison (bindings/python/benchmarks/bench_run.py):
//! arms_replay's trajectory loop without its CSV parsing and printing, i.e. exactly what
//! JointTrajectoryModifier.run() does in C++, writing the same eight output arrays.
//! Usage: arms_python_replay_loop COMMANDS.f64 REPEATS
//!   COMMANDS.f64: raw little-endian float64 commands (rad), one per period T, for theta32.
//! Prints the median wall time of one pass over all commands, in seconds. Exit 2 on bad input.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: arms_python_replay_loop COMMANDS.f64 REPEATS\n");
    return 2;
  }
  std::FILE* f = std::fopen(argv[1], "rb");
  if (f == nullptr) {
    std::fprintf(stderr, "arms_python_replay_loop: cannot read %s\n", argv[1]);
    return 2;
  }
  std::vector<double> cmd;
  double x = 0.0;
  while (std::fread(&x, sizeof x, 1, f) == 1) cmd.push_back(x);
  std::fclose(f);
  const long repeats = std::strtol(argv[2], nullptr, 10);
  if (cmd.empty() || repeats < 1) {
    std::fprintf(stderr, "arms_python_replay_loop: no commands or REPEATS < 1\n");
    return 2;
  }
  const std::size_t n = cmd.size();
  std::vector<double> theta(n), phi(n), vel(n), acc(n);
  std::vector<std::uint32_t> rows(n);
  std::vector<unsigned char> modified(n), braking(n), status(n);
  const arms::JointLimits<double> limits = arms::robot::arms_joint(arms::robot::Joint::kTheta32).limits;
  std::vector<double> times;
  double checksum = 0.0;
  for (long r = 0; r < repeats; ++r) {
    arms::JointTrajectoryModifier<double> joint(limits, arms::TrajectorySettings<double>{},
                                                std::clamp(cmd[0], limits.angle_min, limits.angle_max));
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < n; ++k) {
      const arms::TrajectorySample<double> s = joint.step(cmd[k]);
      theta[k] = s.theta_ref;
      phi[k] = s.phi_ref;
      vel[k] = s.velocity;
      acc[k] = s.acceleration;
      rows[k] = s.active_rows;
      modified[k] = s.modified;
      braking[k] = s.braking;
      status[k] = static_cast<unsigned char>(s.status);
    }
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    checksum += theta[n - 1] + static_cast<double>(rows[n / 2] + modified[n / 3] + braking[n / 4] + status[n / 5]) +
                phi[n / 6] + vel[n / 7] + acc[n / 8];
  }
  std::sort(times.begin(), times.end());
  std::printf("%.6f\n", times[times.size() / 2]);
  std::fprintf(stderr, "checksum %.17g\n", checksum);  // keeps the loop's stores observable
  return 0;
}
