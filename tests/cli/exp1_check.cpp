// SPDX-License-Identifier: MIT
//! @file
//! Checks the CSV of examples/exp1_joint_control against the paper's claims
//! for Exp. 1 (Section IV), independently of the program's own printout:
//!
//!   exp1_check exp1_joint_control.csv
//!
//! It recomputes the reference's velocity and acceleration from theta_ref
//! (it does not trust the ref_vel/ref_acc columns) and judges
//!  1. (I1)-(I3): theta_ref inside the angle, velocity and acceleration limits;
//!  2. |tau| <= F at every row;
//!  3. the contact: the joint held at the ground with the torque saturated;
//!  4. the sine: tracking error below a bound derived from the gains;
//!  5. the release: no overshoot beyond a bound, back within 1 mrad in time.
//! Exit status 0 when all hold, 1 otherwise (each failure on stderr), 2 on unreadable input.

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "arms/robot/arms_joints.hpp"

namespace {

// The scenario of exp1_joint_control.cpp (the paper's settings for theta32).
constexpr double kPeriod = 0.0005;    // T, s
constexpr double kAngleMin = -1.75;   // rad, the paper's changed minimum angle
constexpr double kTorqueShare = 0.6;  // the paper: saturation at 60 % of Table I's torque
constexpr double kGround = -0.6;      // rad
constexpr double kRelease = 10.0;     // s, the ground is removed
constexpr double kJudgeEnd = 13.0;    // s, the command starts to move again
constexpr double kSineFrom = 16.0;    // s, the sine starts at 15 s; one settling second

// Bounds, each derived here and not taken from a run:
//
// Rounding (I1)-(I3): the library guarantees the limits "up to rounding";
// 16 ulp of the angle scale (max |angle| about 2 rad) in double, divided by
// T for a velocity and by T^2 for an acceleration.
constexpr double kAngleTolerance = 16 * DBL_EPSILON * 2.0;
//
// Sine tracking. Unsaturated, PSMC is the PID with the feed-forward M r''
// (control-spec.md), so e = r - theta obeys
//   (Jp s^3 + B s^2 + K s + L) e = s d,   d = (Jp - M) r'' + b r' + f_c sgn(theta') + gravity,
// with B = 3 M w, K = 3 M w^2, L = M w^3, M = 0.025, w = 50 rad/s (L = 3125).
// Sine 0.6 rad at 1 Hz (w0 = 6.3 rad/s << w): the smooth part of d is at
// most 0.005 * 23.7 + 0.05 * 3.8 + 1 = 1.3 Nm, giving |e| ~ w0 |d| / L = 2.6 mrad;
// each reversal steps Coulomb friction by 0.6 Nm, and the step response of
// s / (M (s + w)^3) peaks at 0.27 / (M w^2) = 4.3 mrad per Nm, i.e. 2.6 mrad.
// Sum 5.2 mrad; the plant's 20 % larger inertia moves the poles, so allow twice that.
constexpr double kSineErrorBound = 0.010;  // rad
//
// Release. The proxy returns along J beta'' + H beta' + beta = 0 with
// J = H^2/4 (critically damped): it never passes the reference, so the joint
// can pass it only by its PID tracking error, bounded like the sine's. A
// saturated PID with the same gains winds up and overshoots by 0.1 rad or
// more (or runs away), an order of magnitude beyond this bound.
constexpr double kOvershootBound = 0.010;  // rad
// From beta0 = 0.6 rad, the critically damped surface (double root -2/H,
// H = 60 ms) is within 1 mrad when (1 + x) e^-x = 1/600, x = 2t/H: x = 9.1,
// t = 0.27 s, plus at least 0.08 s of falling at full torque (sqrt(2 * 0.6 / 200)):
// about 0.35 s. Allow about three times that.
constexpr double kSettleBound = 1.0;  // s, to within 1 mrad
//
// Contact. The wall is a spring of 2e4 Nm/rad (the plant's default) pressed
// by at most F + m g l = 6.36 + 1 Nm: penetration 0.37 mrad. The joint sits
// on the ground within 1 mrad.
constexpr double kContactBound = 0.001;  // rad

struct Table {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] double at(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
};

bool read_table(const char* path, Table& table) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return false;
  std::stringstream header(line);
  std::string name;
  while (std::getline(header, name, ',')) table.column[name] = table.column.size();
  while (std::getline(in, line)) {
    std::vector<double> row;
    const char* p = line.c_str();
    for (;;) {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      if (end == p) return false;
      if (*end != ',') break;
      p = end + 1;
    }
    if (row.size() != table.column.size()) return false;
    table.rows.push_back(row);
  }
  return !table.rows.empty();
}

int failures = 0;

void expect(bool ok, const char* what, double value, double bound) {
  std::fprintf(ok ? stdout : stderr, "%s %s: %.9g (bound %.9g)\n", ok ? "ok  " : "FAIL", what, value, bound);
  if (!ok) ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: exp1_check exp1_joint_control.csv\n");
    return 2;
  }
  Table d;
  if (!read_table(argv[1], d)) {
    std::fprintf(stderr, "exp1_check: cannot read \"%s\" as a CSV table\n", argv[1]);
    return 2;
  }
  for (const char* name : {"t", "cmd", "theta_ref", "theta", "tau", "saturated"}) {
    if (d.column.count(name) == 0) {
      std::fprintf(stderr, "exp1_check: no column \"%s\"\n", name);
      return 2;
    }
  }
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  const double angle_max = spec.limits.angle_max;
  const double vmax = spec.limits.velocity_max, vmin = spec.limits.velocity_min;
  const double amax = spec.limits.acceleration_max, amin = spec.limits.acceleration_min;
  const double torque_limit = kTorqueShare * spec.limits.torque_max;
  const std::size_t n = d.rows.size();

  // The rows are the trajectory samples: t = k T, 25 s.
  double worst_t = 0;
  for (std::size_t k = 0; k < n; ++k)
    worst_t = std::max(worst_t, std::abs(d.at(k, "t") - static_cast<double>(k) * kPeriod));
  expect(worst_t < 1e-9, "rows are t = k T (max |t - k T|, s)", worst_t, 1e-9);
  expect(static_cast<double>(n) * kPeriod >= 25.0 - 1e-9, "duration (s)", static_cast<double>(n) * kPeriod, 25.0);

  // 1. (I1)-(I3) on theta_ref, by backward differences from its own column.
  double below = 0, above = 0, v_out = 0, a_out = 0, v_max = 0, a_max = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = d.at(k, "theta_ref");
    below = std::max(below, kAngleMin - r);
    above = std::max(above, r - angle_max);
    if (k >= 1) {
      const double v = (r - d.at(k - 1, "theta_ref")) / kPeriod;
      v_out = std::max({v_out, v - vmax, vmin - v});
      v_max = std::max(v_max, std::abs(v));
    }
    if (k >= 2) {
      const double a = (r - 2 * d.at(k - 1, "theta_ref") + d.at(k - 2, "theta_ref")) / (kPeriod * kPeriod);
      a_out = std::max({a_out, a - amax, amin - a});
      a_max = std::max(a_max, std::abs(a));
    }
  }
  expect(below <= kAngleTolerance, "theta_ref below angle_min = -1.75 rad by (rad)", below, kAngleTolerance);
  expect(above <= kAngleTolerance, "theta_ref above angle_max by (rad)", above, kAngleTolerance);
  expect(v_out <= kAngleTolerance / kPeriod, "theta_ref velocity beyond the limit by (rad/s)", v_out,
         kAngleTolerance / kPeriod);
  expect(a_out <= 2 * kAngleTolerance / (kPeriod * kPeriod), "theta_ref acceleration beyond the limit by (rad/s^2)",
         a_out, 2 * kAngleTolerance / (kPeriod * kPeriod));
  // The command really does exceed them (otherwise the test proves nothing).
  double cmd_min = 0, cmd_v = 0;
  for (std::size_t k = 1; k < n; ++k) {
    cmd_min = std::min(cmd_min, d.at(k, "cmd"));
    cmd_v = std::max(cmd_v, std::abs(d.at(k, "cmd") - d.at(k - 1, "cmd")) / kPeriod);
  }
  expect(cmd_min < kAngleMin, "the command goes below angle_min (min cmd, rad)", cmd_min, kAngleMin);
  expect(cmd_v > vmax, "the command exceeds the velocity limit (max |cmd'|, rad/s)", cmd_v, vmax);

  // 2. |tau| <= F, exactly (the CSV holds round-trip numbers).
  double tau_max = 0;
  for (std::size_t k = 0; k < n; ++k) tau_max = std::max(tau_max, std::abs(d.at(k, "tau")));
  expect(tau_max <= torque_limit, "max |tau| (Nm) vs F = 60 % of 10.6 Nm", tau_max, torque_limit);

  // 3. Contact, 9-10 s (the reference has long come to rest at the command):
  //    the joint on the ground, the torque saturated.
  double contact_off = 0, unsaturated = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = d.at(k, "t");
    if (t < 9.0 || t >= kRelease) continue;
    contact_off = std::max(contact_off, std::abs(d.at(k, "theta") - kGround));
    unsaturated += d.at(k, "saturated") == 1.0 ? 0.0 : 1.0;
  }
  expect(contact_off <= kContactBound, "contact 9-10 s: max |theta - ground| (rad)", contact_off, kContactBound);
  expect(unsaturated == 0, "contact 9-10 s: rows without saturation", unsaturated, 0);

  // 4. The sine, 16-25 s.
  double sine_error = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (d.at(k, "t") >= kSineFrom) sine_error = std::max(sine_error, std::abs(d.at(k, "theta") - d.at(k, "theta_ref")));
  }
  expect(sine_error <= kSineErrorBound, "sine 16-25 s: max |theta - theta_ref| (rad)", sine_error, kSineErrorBound);

  // 5. The release: the reference is at rest from 10 s to 13 s; the joint
  //    comes from above (the ground held it higher) and must not pass it by
  //    more than kOvershootBound, and must be within 1 mrad within kSettleBound.
  double ref_moves = 0, overshoot = 0, last_out = kRelease;
  double ref0 = 0, gap = 0;
  bool first = true;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = d.at(k, "t");
    if (t < kRelease || t >= kJudgeEnd) continue;
    const double r = d.at(k, "theta_ref"), theta = d.at(k, "theta");
    if (first) {
      ref0 = r;
      gap = theta - r;
      first = false;
    }
    ref_moves = std::max(ref_moves, std::abs(r - ref0));
    overshoot = std::max(overshoot, (gap > 0 ? 1.0 : -1.0) * (r - theta));
    if (std::abs(theta - r) > 0.001) last_out = t;
  }
  expect(ref_moves == 0, "release: theta_ref at rest 10-13 s (max change, rad)", ref_moves, 0);
  expect(std::abs(gap) > 0.5, "release: the joint starts away from the reference (gap, rad)", std::abs(gap), 0.5);
  expect(overshoot <= kOvershootBound, "release: overshoot past the reference (rad)", overshoot, kOvershootBound);
  expect(last_out - kRelease <= kSettleBound, "release: time to stay within 1 mrad (s)", last_out - kRelease,
         kSettleBound);

  if (failures != 0) std::fprintf(stderr, "exp1_check: %d check(s) failed\n", failures);
  return failures == 0 ? 0 : 1;
}
