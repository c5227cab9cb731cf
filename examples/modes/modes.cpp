// SPDX-License-Identifier: MIT
//! @file
//! arms_modes: the paper's trajectory mode against the no-overshoot mode
//! on the scenarios of docs/figures/modes.png, written as CSV.
//!
//!   arms_modes [output directory]        (default: the current directory)
//!
//! Writes
//!  * modes_traces.csv:  scenario,t,cmd,paper,no_overshoot (rad; t in s), every
//!    second sample, for the plots;
//!  * modes_metrics.csv: scenario,metric,unit,paper,no_overshoot, the figures
//!    beside the plots (overshoot, settling time to 1 %, exact landing, RMS).
//! Then: /usr/bin/python3 docs/make_modes_figure.py <that directory> docs/figures/modes.png
//!
//! The joint has theta32's rates (14.97 rad/s, 200 rad/s^2 unless stated) and
//! its angle limits moved far away (+-100 rad), T = 0.5 ms, w1 = w2 = 1, so
//! that only step 1 and the target lookahead act.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"

namespace {

constexpr double kT = 0.0005;  // s
constexpr double kPi = 3.14159265358979323846;

arms::JointLimits<double> joint(double acceleration) {
  arms::JointLimits<double> lim = arms::robot::arms_joint("theta32")->limits;
  lim.angle_min = -100;
  lim.angle_max = 100;
  lim.acceleration_min = -acceleration;
  lim.acceleration_max = acceleration;
  return lim;
}

//! The references of one mode for a command stream, starting at rest at cmd[0].
std::vector<double> run(const std::vector<double>& cmd, arms::TrajectoryMode mode, double acceleration, double w) {
  arms::JointTrajectoryModifier<double> m(joint(acceleration), {kT, w, w, mode}, cmd.front());
  std::vector<double> ref;
  ref.reserve(cmd.size());
  for (const double c : cmd) ref.push_back(m.step(c).theta_ref);
  return ref;
}

//! Move metrics for a command that comes to rest at cmd.back() after sample `start`.
struct Move {
  double overshoot = 0;  // rad past the final value
  double settle = 0;     // s after the move begins until |ref - final| <= 1 % of the move for good
  double landed = 0;     // s after the move begins until ref == final for good (bit for bit)
};

Move move_metrics(const std::vector<double>& cmd, const std::vector<double>& ref, std::size_t start) {
  const double final_value = cmd.back();
  const double from = cmd[start > 0 ? start - 1 : 0];
  const double direction = final_value >= from ? 1.0 : -1.0;
  const double size = std::abs(final_value - from);
  Move out;
  std::size_t settled = start;
  std::size_t landed = start;
  for (std::size_t k = start; k < ref.size(); ++k) {
    out.overshoot = std::max(out.overshoot, direction * (ref[k] - final_value));
    if (std::abs(ref[k] - final_value) > 0.01 * size) settled = k + 1;
    if (ref[k] != final_value) landed = k + 1;
  }
  out.settle = kT * static_cast<double>(settled - start);
  out.landed = kT * static_cast<double>(landed - start);
  return out;
}

double rms(const std::vector<double>& cmd, const std::vector<double>& ref, std::size_t from) {
  double sum = 0;
  for (std::size_t k = from; k < cmd.size(); ++k) sum += (ref[k] - cmd[k]) * (ref[k] - cmd[k]);
  return std::sqrt(sum / static_cast<double>(cmd.size() - from));
}

struct Output {
  std::FILE* traces;
  std::FILE* metrics;
};

//! Every second sample of the first `samples` (0: all) into modes_traces.csv.
void trace(const Output& out, const char* scenario, const std::vector<double>& cmd, const std::vector<double>& paper,
           const std::vector<double>& fresh, std::size_t samples) {
  const std::size_t n = samples == 0 ? cmd.size() : std::min(samples, cmd.size());
  for (std::size_t k = 0; k < n; k += 2) {
    std::fprintf(out.traces, "%s,%.4f,%.9g,%.9g,%.9g\n", scenario, kT * static_cast<double>(k), cmd[k], paper[k],
                 fresh[k]);
  }
}

void metric(const Output& out, const char* scenario, const char* name, const char* unit, double paper, double fresh) {
  std::fprintf(out.metrics, "%s,%s,%s,%.6g,%.6g\n", scenario, name, unit, paper, fresh);
}

//! A move scenario: overshoot/settling/landing of both modes over the whole
//! command, and the first `plot` samples traced (0: none).
void move(const Output& out, const char* scenario, const std::vector<double>& cmd, std::size_t start,
          double acceleration, double w, std::size_t plot) {
  const std::vector<double> paper = run(cmd, arms::TrajectoryMode::kPaper, acceleration, w);
  const std::vector<double> fresh = run(cmd, arms::TrajectoryMode::kNoOvershoot, acceleration, w);
  if (plot > 0) trace(out, scenario, cmd, paper, fresh, plot);
  const Move a = move_metrics(cmd, paper, start);
  const Move b = move_metrics(cmd, fresh, start);
  metric(out, scenario, "overshoot", "rad", a.overshoot, b.overshoot);
  metric(out, scenario, "settle 1%", "s", a.settle, b.settle);
  metric(out, scenario, "landed exactly", "s", a.landed, b.landed);
}

//! A tracking scenario: traces (optional) and the RMS error after `from`.
void track(const Output& out, const char* scenario, const std::vector<double>& cmd, std::size_t from, bool plot) {
  const std::vector<double> paper = run(cmd, arms::TrajectoryMode::kPaper, 200, 1);
  const std::vector<double> fresh = run(cmd, arms::TrajectoryMode::kNoOvershoot, 200, 1);
  if (plot) trace(out, scenario, cmd, paper, fresh, 0);
  metric(out, scenario, "RMS error", "rad", rms(cmd, paper, from), rms(cmd, fresh, from));
}

}  // namespace

constexpr const char* kUsage =
    "usage: arms_modes [DIRECTORY]   (default: the current directory)\n"
    "\n"
    "Runs the paper's trajectory mode and the no-overshoot mode on steps, ramps and sines\n"
    "(theta32's rates, angle limits +-100 rad, T = 0.5 ms) and writes into DIRECTORY:\n"
    "  modes_traces.csv   scenario,t,cmd,paper,no_overshoot (rad; t in s), every second sample\n"
    "  modes_metrics.csv  scenario,metric,unit,paper,no_overshoot (overshoot, settling, RMS)\n"
    "The figure: /usr/bin/python3 docs/make_modes_figure.py DIRECTORY docs/figures/modes.png\n"
    "Exit status: 0, or 2 for bad usage or a DIRECTORY that cannot be written.\n";

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
    std::fprintf(stderr, "arms_modes: unexpected argument \"%s\"\n%s", argv[argc > 2 ? 2 : 1], kUsage);
    return 2;
  }
  const std::string dir = argc > 1 ? argv[1] : ".";
  Output out{std::fopen((dir + "/modes_traces.csv").c_str(), "w"),
             std::fopen((dir + "/modes_metrics.csv").c_str(), "w")};
  if (out.traces == nullptr || out.metrics == nullptr) {
    std::fprintf(stderr, "arms_modes: cannot write into %s\n", dir.c_str());
    return 2;
  }
  std::fprintf(out.traces, "scenario,t,cmd,paper,no_overshoot\n");
  std::fprintf(out.metrics, "scenario,metric,unit,paper,no_overshoot\n");

  // 1 rad steps at t = 0.05 s (the README's table), over 12 s: the paper's mode
  // needs seconds to settle. The first 0.8 s are plotted.
  constexpr std::size_t kStart = 100;
  constexpr std::size_t kPlot = 1600;
  std::vector<double> step(24000, 1.0);
  std::fill(step.begin(), step.begin() + kStart, 0.0);
  for (const double a : {200.0, 2000.0}) {
    for (const double w : {1.0, 10.0, 0.1}) {
      char name[64];
      std::snprintf(name, sizeof name, "step 1 rad amax %.0f w %.1f", a, w);
      move(out, name, step, kStart, a, w, a == 200.0 && w == 1.0 ? kPlot : 0);
    }
  }
  const double vmax = joint(200).velocity_max;
  metric(out, "step 1 rad amax 200 w 1.0", "time-optimal", "s", 2 * std::sqrt(1.0 / 200), 2 * std::sqrt(1.0 / 200));
  metric(out, "step 1 rad amax 2000 w 1.0", "time-optimal", "s", 1.0 / vmax + vmax / 2000, 1.0 / vmax + vmax / 2000);

  // Ramps to 1 rad, then hold: steeper than vmax (no overshoot) and inside it (the bound).
  for (const double factor : {2.0, 0.5}) {
    std::vector<double> cmd(24000);
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      cmd[k] = k < kStart ? 0.0 : std::min(1.0, factor * vmax * kT * static_cast<double>(k + 1 - kStart));
    }
    char name[64];
    std::snprintf(name, sizeof name, "ramp %.1f vmax to 1 rad", factor);
    move(out, name, cmd, kStart, 200, 1, kPlot);
  }
  const double own = 0.5 * vmax * 0.5 * vmax / 400;  // the 0.5 vmax ramp's own braking distance, ~ v^2 / 2|a|
  metric(out, "ramp 0.5 vmax to 1 rad", "own braking distance", "rad", own, own);

  // Moving commands: RMS over 1..5 s.
  std::vector<double> beyond(10000);
  std::vector<double> feasible(10000);
  std::vector<double> noisy(10000);
  unsigned state = 12345U;
  for (std::size_t k = 0; k < beyond.size(); ++k) {
    const double t = kT * static_cast<double>(k);
    beyond[k] = 3 * std::sin(2 * kPi * t);    // 18.8 rad/s > 14.97
    feasible[k] = 1 - std::cos(2 * kPi * t);  // inside the limits, from rest
    state = state * 1664525U + 1013904223U;   // LCG: a reproducible +-0.01 rad noise
    noisy[k] = feasible[k] + 0.02 * (static_cast<double>(state >> 8) / 16777216.0 - 0.5);
  }
  track(out, "sine 3 rad 1 Hz (beyond vmax)", beyond, 2000, true);
  track(out, "sine 1 rad 1 Hz (feasible)", feasible, 2000, false);
  track(out, "sine 1 rad 1 Hz + noise 0.01", noisy, 2000, false);
  std::vector<double> held = feasible;
  for (std::size_t k = 0; k < held.size(); ++k) held[k] = feasible[k - k % 4];
  track(out, "sine 1 rad 1 Hz held 4 samples", held, 2000, false);

  std::fclose(out.traces);
  std::fclose(out.metrics);
  std::printf("wrote %s/modes_traces.csv and %s/modes_metrics.csv\n", dir.c_str(), dir.c_str());
  return 0;
}
