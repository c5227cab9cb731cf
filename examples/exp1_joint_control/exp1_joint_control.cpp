// SPDX-License-Identifier: MIT
//! @file
//! Exp. 1 of the paper (Section IV, Fig. 4) on the mock plant: joint theta32
//! driven through the whole pipeline of Fig. 3, i.e. the trajectory
//! modification (steps 1-2, eq. (1)-(3)) at T = 0.5 ms, a linear hold, and
//! PSMC (eq. (4)) at Tc = 0.25 ms (arms::JointController), against
//! arms::sim::JointPlant.
//!
//!   exp1_joint_control [--output-dir DIR] [--no-plot]
//!
//! Writes exp1_joint_control.csv, exp1_pid_comparison.csv and, through
//! plot_exp1.py (run with /usr/bin/python3 when it has matplotlib), the
//! figures exp1_joint_control.png and exp1_pid_comparison.png; prints the
//! numbers a reader checks (docs/exp1.md). Three experiments in one program:
//!
//!  1. The scenario (the paper's Exp. 1), with PSMC:
//!     0-1 s rest; 1-5.2 s a non-smooth command that exceeds the angle,
//!     velocity and acceleration limits (steps, a 30 rad/s and a 20 rad/s
//!     ramp, -2.2 and -2.0 rad below the -1.75 rad limit), then a smooth
//!     return to rest at 0 rad by 5.8 s; 6-10 s the command steps to -1.2 rad,
//!     below the ground at -0.6 rad (the plant's wall is on): the joint is
//!     blocked while the torque saturates; 10 s the ground is removed (wall
//!     off) and the joint returns to the reference; 13-15 s a smooth move to
//!     0.6 rad; 15-25 s a sine 0.6 cos(2 pi 1 Hz (t - 15)) inside all limits.
//!  2. The same run with two independent PIDs (written below, not library
//!     code): one saturated without anti-windup and one with conditional
//!     integration (plus back-calculation), same B, K, L and M r''
//!     feed-forward, same Tc, same hold, same plant. Compared around the release.
//!  3. The same run with ReferenceHold::kZeroOrder instead of kLinear: the
//!     sine's tracking error and the torque's RMS, peak and chatter.
//!
//! The plant deliberately differs from the controller's model: inertia
//! 0.03 kg m^2 (the gains assume M = 0.025), viscous 0.05 Nm s/rad, Coulomb
//! 0.3 Nm with stiction, the weight of the leg (1 Nm, -cos(theta): horizontal
//! at 0 rad, pulling towards the ground), integrated at 10 substeps per Tc.

#include <unistd.h>  // access(): is /usr/bin/python3 there?

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "arms/control/joint_controller.hpp"
#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/sim/joint_plant.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------
// The scenario

constexpr double kPeriod = 0.0005;                            //!< T, s (ARMS: 0.5 ms)
constexpr int kDecimation = 2;                                //!< N = T / Tc (ARMS: Tc = 0.25 ms)
constexpr double kControlPeriod = kPeriod / kDecimation;      //!< Tc, s
constexpr long kSamples = 50000;                              //!< 25 s at T
constexpr double kAngleMin = -1.75;                           //!< rad, the paper's changed minimum angle
constexpr double kTorqueFraction = 0.6;                       //!< the paper's torque saturation: 60 % of Table I
constexpr double kGroundAngle = -0.6;                         //!< rad, where the leg meets the ground
constexpr double kContactCommand = -1.2;                      //!< rad, the command while pressing on the ground
constexpr long kWallOn = 12000, kWallOff = 20000;             //!< samples: the ground is there from 6 s to 10 s
constexpr double kRelease = 10.0, kReleaseWindowEnd = 13.0;   //!< s: the return is judged until the command moves
constexpr double kSineStart = 15.0, kSineJudged = 16.0;       //!< s: the sine, judged after a settling second
constexpr double kSineAmplitude = 0.6, kSineFrequency = 1.0;  //!< rad, Hz (3.8 rad/s, 24 rad/s^2 peak)

//! 0 -> 1 with zero slope at both ends.
double smoothstep(double x) {
  const double s = std::clamp(x, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

//! theta_cmd(t), rad.
double command(double t) {
  if (t < 1.0) return 0.0;
  if (t < 1.5) return 0.8;                                       // step: infinite velocity
  if (t < 2.0) return -0.6;                                      // step down
  if (t < 2.6) return std::min(1.2, -0.6 + 30.0 * (t - 2.0));    // ramp at 30 rad/s (limit 14.97)
  if (t < 3.6) return -2.2;                                      // below the angle limit -1.75
  if (t < 4.2) return 0.4;                                       // step up
  if (t < 5.2) return std::max(-2.0, 0.4 - 20.0 * (t - 4.2));    // fast ramp below the limit
  if (t < 5.8) return -2.0 + 2.0 * smoothstep((t - 5.2) / 0.6);  // smoothly back (5 rad/s, 33 rad/s^2)
  if (t < 6.0) return 0.0;                                       // at rest above the ground
  if (t < 13.0) return kContactCommand;                          // below the ground (6-10 s), then free
  if (t < 14.0) return kContactCommand + (kSineAmplitude - kContactCommand) * smoothstep(t - 13.0);
  if (t < kSineStart) return kSineAmplitude;
  return kSineAmplitude * std::cos(2.0 * kPi * kSineFrequency * (t - kSineStart));  // starts at rest
}

//! The contact part alone, for the PID comparison: at rest at 0 rad until 6 s, then command(t).
double contact_command(double t) { return t < 6.0 ? 0.0 : command(t); }

using Command = double (*)(double);

//! Everything the runs share.
struct Setup {
  arms::JointControllerConfig<double> joint;  //!< limits, T, gains (F = 60 % of Table I), N
  arms::sim::JointPlantParams<double> plant;
};

Setup make_setup(arms::TrajectoryMode mode) {
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  Setup s;
  s.joint.limits = spec.limits;
  s.joint.limits.angle_min = kAngleMin;
  s.joint.limits.torque_max = kTorqueFraction * spec.limits.torque_max;  // 6.36 Nm
  s.joint.trajectory.period = kPeriod;
  s.joint.trajectory.mode = mode;                                 // kPaper: eq. (1)-(3) as in the paper
  s.joint.gains = arms::robot::arms_default_gains<double>(spec);  // M = 0.025, w = 50 rad/s, H = 3/w
  s.joint.gains.F = s.joint.limits.torque_max;
  s.joint.decimation = kDecimation;
  arms::sim::JointPlantParams<double>& p = s.plant;
  p.inertia = 0.03;  // the controller assumes 0.025: a deliberate mismatch
  p.viscous = 0.05;
  p.coulomb = 0.3;
  p.gravity = 1.0;               // m g l of the leg, Nm
  p.gravity_offset = kPi / 2.0;  // -m g l cos(theta): horizontal at 0, pulled towards negative angles
  p.wall_angle = kGroundAngle;   // stiff ground (2e4 Nm/rad, 20 Nm s/rad) below -0.6 rad
  p.wall_side = arms::sim::WallSide::kBelow;
  p.dt = kControlPeriod;
  p.substeps = 10;  // h = 25 us: h sqrt(k/J) = 0.02 << 1
  return s;
}

// ---------------------------------------------------------------------------
// The controllers: one interface, update(cmd) every T, control(theta) N times

//! What one controller sample returns.
struct ControlOutput {
  double tau = 0;    //!< Nm
  double proxy = 0;  //!< rad (the PIDs report the reference)
  bool saturated = false;
};

//! The library's joint: steps 1-2, the hold, PSMC.
class PsmcJoint {
 public:
  PsmcJoint(const Setup& setup, arms::ReferenceHold hold) : joint_(with_hold(setup.joint, hold), 0.0) {}
  [[nodiscard]] bool valid() const { return joint_.config_error() == arms::JointConfigError::kNone; }
  arms::TrajectorySample<double> update(double cmd) { return joint_.update_reference(cmd); }
  [[nodiscard]] double held_reference() const { return joint_.held_reference(); }
  ControlOutput control(double theta) {
    const arms::PsmcSample<double> s = joint_.control(theta);
    return {s.tau, s.proxy, s.saturated};
  }

 private:
  static arms::JointControllerConfig<double> with_hold(arms::JointControllerConfig<double> c, arms::ReferenceHold h) {
    c.hold = h;
    return c;
  }
  arms::JointController<double> joint_;
};

//! How the comparison PIDs treat their integral while the torque is clamped.
enum class AntiWindup { kNone, kConditional, kBackCalculation };

//! A textbook discrete PID with the same law as PSMC when unsaturated
//! (PSMC is this PID while unsaturated, with p = r; docs/design.md), at Tc, backward differences:
//!   e = r - theta,   tau* = M r'' + B e' + K e + I,   I = L Tc sum(e),   tau = sat_F(tau*).
//! Anti-windup variants (Astrom & Hagglund, "Advanced PID control", 3.5):
//!  * kNone: I integrates always (the PID winds up while the joint is blocked);
//!  * kConditional (clamping): I is frozen while tau is clamped and e pushes
//!    further into the clamp (sign(e) == sign(tau*));
//!  * kBackCalculation: I += Tc (L e + (tau - tau*) / Tt), with the usual
//!    Tt = sqrt(Ti Td) = sqrt(B / L) (Ti = K/L, Td = B/K).
class Pid {
 public:
  Pid(const arms::PsmcGains<double>& g, double tc, AntiWindup aw, double theta0)
      : g_(g), tc_(tc), aw_(aw), tt_(std::sqrt(g.B / g.L)), r1_(theta0), r2_(theta0) {}

  ControlOutput step(double theta, double r) {
    const double e = r - theta;
    const double feed_forward = g_.M * (r - 2.0 * r1_ + r2_) / (tc_ * tc_);
    const double pd = g_.B * (e - e1_) / tc_ + g_.K * e;
    const double increment = tc_ * g_.L * e;
    double unclamped = feed_forward + pd + integral_ + increment;
    const double tau = std::clamp(unclamped, -g_.F, g_.F);
    const bool saturated = tau != unclamped;
    switch (aw_) {
      case AntiWindup::kNone:
        integral_ += increment;
        break;
      case AntiWindup::kConditional:
        if (!saturated || (e > 0.0) != (unclamped > 0.0)) integral_ += increment;
        break;
      case AntiWindup::kBackCalculation:
        integral_ += increment + tc_ * (tau - unclamped) / tt_;
        break;
    }
    r2_ = r1_;
    r1_ = r;
    e1_ = e;
    return {tau, r, saturated};
  }

 private:
  arms::PsmcGains<double> g_;
  double tc_;
  AntiWindup aw_;
  double tt_;              // back-calculation tracking time, s
  double r1_, r2_;         // r[k-1], r[k-2], rad
  double e1_ = 0.0;        // e[k-1], rad
  double integral_ = 0.0;  // I, Nm
};

//! Steps 1-2 from the library, the same linear hold as JointController, then a Pid.
class PidJoint {
 public:
  PidJoint(const Setup& setup, AntiWindup aw)
      : trajectory_(setup.joint.limits, setup.joint.trajectory, 0.0),
        pid_(setup.joint.gains, setup.joint.controller_period(), aw, 0.0),
        n_(setup.joint.decimation) {}
  [[nodiscard]] bool valid() const { return trajectory_.config_error() == arms::ConfigError::kNone; }
  arms::TrajectorySample<double> update(double cmd) {
    const arms::TrajectorySample<double> s = trajectory_.step(cmd);
    ref_prev_ = ref_;
    ref_ = s.theta_ref;
    sub_ = 0;
    return s;
  }
  [[nodiscard]] double held_reference() const {  // r_i = ref[k-1] + (i/N) (ref[k] - ref[k-1])
    const int i = std::min(sub_ + 1, n_);
    return ref_prev_ + static_cast<double>(i) / static_cast<double>(n_) * (ref_ - ref_prev_);
  }
  ControlOutput control(double theta) {
    const double r = held_reference();
    ++sub_;
    return pid_.step(theta, r);
  }

 private:
  arms::JointTrajectoryModifier<double> trajectory_;
  Pid pid_;
  int n_;
  double ref_prev_ = 0.0, ref_ = 0.0;
  int sub_ = 0;
};

// ---------------------------------------------------------------------------
// The closed loop

//! One trajectory period k (a CSV row).
struct Row {
  double t = 0;  //!< k T, s
  double cmd = 0, phi_ref = 0, theta_ref = 0;
  double theta = 0;        //!< measured at the last controller sample of the period, rad
  double tau = 0;          //!< torque of that sample, Nm
  double proxy = 0;        //!< proxy of that sample, rad
  bool saturated = false;  //!< any controller sample of the period saturated
  bool braking = false;
  bool wall = false;
};

//! One controller sample.
struct ControlSample {
  double t = 0, theta = 0, r = 0, tau = 0;
  bool saturated = false;
};

struct Run {
  std::vector<Row> rows;
  std::vector<ControlSample> samples;
};

//! The scenario against a fresh plant, at rest at 0 rad.
template <typename Joint>
Run simulate(const Setup& setup, Joint& joint, Command command_at) {
  arms::sim::JointPlant<double> plant(setup.plant, 0.0);
  Run run;
  run.rows.reserve(static_cast<std::size_t>(kSamples));
  run.samples.reserve(static_cast<std::size_t>(kSamples * kDecimation));
  for (long k = 0; k < kSamples; ++k) {
    Row row;
    row.t = static_cast<double>(k) * kPeriod;
    row.wall = k >= kWallOn && k < kWallOff;
    plant.set_wall(row.wall);
    row.cmd = command_at(row.t);
    const arms::TrajectorySample<double> s = joint.update(row.cmd);
    row.phi_ref = s.phi_ref;
    row.theta_ref = s.theta_ref;
    row.braking = s.braking;
    for (int i = 0; i < kDecimation; ++i) {
      ControlSample c;
      c.t = row.t + i * kControlPeriod;
      c.theta = plant.angle();  // the encoder
      c.r = joint.held_reference();
      const ControlOutput out = joint.control(c.theta);
      plant.step(out.tau);  // held over Tc, 10 substeps
      c.tau = out.tau;
      c.saturated = out.saturated;
      run.samples.push_back(c);
      row.theta = c.theta;
      row.tau = out.tau;
      row.proxy = out.proxy;
      row.saturated = row.saturated || out.saturated;
    }
    run.rows.push_back(row);
  }
  return run;
}

// ---------------------------------------------------------------------------
// Numbers

//! Backward-difference velocity and acceleration of a per-T column.
struct Rates {
  std::vector<double> velocity, acceleration;
};

template <typename Get>
Rates rates(const std::vector<Row>& rows, Get get) {
  Rates r;
  r.velocity.assign(rows.size(), 0.0);
  r.acceleration.assign(rows.size(), 0.0);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    r.velocity[k] = (get(rows[k]) - get(rows[k - 1])) / kPeriod;
    if (k >= 2) r.acceleration[k] = (r.velocity[k] - r.velocity[k - 1]) / kPeriod;
  }
  return r;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

//! The return after the release (10 s), judged on the controller samples until 13 s.
struct Recovery {
  double gap = 0;        //!< theta - reference at the release, rad
  double overshoot = 0;  //!< the furthest the joint went past the reference, rad (0: none)
  double settle_percent =
      -1;                   //!< s after the release until |error| stays within 1 % of the gap (-1: not in the window)
  double settle_mrad = -1;  //!< s until |error| stays within 1 mrad (-1: not in the window)
  double extreme = 0;       //!< the angle furthest past the reference (or the closest to it), rad
};

Recovery recovery(const Run& run) {
  Recovery out;
  const ControlSample* first = nullptr;
  for (const ControlSample& c : run.samples) {
    if (c.t >= kRelease) {
      first = &c;
      break;
    }
  }
  if (first == nullptr) return out;
  out.gap = first->theta - first->r;
  const double side = out.gap >= 0 ? 1.0 : -1.0;  // the joint approaches the reference from this side
  double last_percent = kRelease, last_mrad = kRelease;
  bool in_window_end_percent = true, in_window_end_mrad = true;
  out.extreme = first->theta;
  for (const ControlSample& c : run.samples) {
    if (c.t < kRelease || c.t >= kReleaseWindowEnd) continue;
    const double error = c.theta - c.r;
    const double past = -side * error;  // > 0: beyond the reference
    if (past > out.overshoot) out.overshoot = past;
    if (side * c.theta < side * out.extreme) out.extreme = c.theta;
    in_window_end_percent = std::abs(error) <= 0.01 * std::abs(out.gap);
    in_window_end_mrad = std::abs(error) <= 0.001;
    if (!in_window_end_percent) last_percent = c.t;
    if (!in_window_end_mrad) last_mrad = c.t;
  }
  out.settle_percent = in_window_end_percent ? last_percent + kControlPeriod - kRelease : -1.0;
  out.settle_mrad = in_window_end_mrad ? last_mrad + kControlPeriod - kRelease : -1.0;
  return out;
}

//! The sine part (16-25 s): tracking on the T rows (last controller sample,
//! where both holds use theta_ref[k]), torque on every controller sample.
struct SineStats {
  double max_error = 0, rms_error = 0;  //!< |theta - theta_ref|, rad
  double max_tau = 0, rms_tau = 0;      //!< Nm
  double rms_dtau = 0;                  //!< RMS of the torque change per Tc, Nm (chatter)
  double saturated = 0;                 //!< fraction of controller samples saturated
};

SineStats sine_stats(const Run& run) {
  SineStats s;
  double e2 = 0;
  long n = 0;
  for (const Row& row : run.rows) {
    if (row.t < kSineJudged) continue;
    const double e = row.theta - row.theta_ref;
    s.max_error = std::max(s.max_error, std::abs(e));
    e2 += e * e;
    ++n;
  }
  s.rms_error = std::sqrt(e2 / static_cast<double>(n));
  double t2 = 0, d2 = 0, prev = 0;
  long m = 0, saturated = 0;
  for (const ControlSample& c : run.samples) {
    if (c.t < kSineJudged) {
      prev = c.tau;
      continue;
    }
    s.max_tau = std::max(s.max_tau, std::abs(c.tau));
    t2 += c.tau * c.tau;
    d2 += (c.tau - prev) * (c.tau - prev);
    prev = c.tau;
    saturated += c.saturated ? 1 : 0;
    ++m;
  }
  s.rms_tau = std::sqrt(t2 / static_cast<double>(m));
  s.rms_dtau = std::sqrt(d2 / static_cast<double>(m));
  s.saturated = static_cast<double>(saturated) / static_cast<double>(m);
  return s;
}

// ---------------------------------------------------------------------------
// Output

//! The shortest text that reads back as `value`.
std::string text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

class CsvFile {
 public:
  explicit CsvFile(const std::filesystem::path& path) : file_(std::fopen(path.string().c_str(), "wb")) {}
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  ~CsvFile() {
    if (file_ != nullptr) std::fclose(file_);
  }
  [[nodiscard]] bool ok() const { return file_ != nullptr && !failed_; }
  void header(const char* names) { failed_ = failed_ || std::fputs(names, file_) < 0; }
  void row(std::initializer_list<double> values) {
    line_.clear();
    for (const double v : values) {
      if (!line_.empty()) line_ += ',';
      line_ += text(v);
    }
    line_ += '\n';
    failed_ = failed_ || std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size();
  }
  bool close() {
    const bool good = ok() && std::fclose(file_) == 0;
    file_ = nullptr;
    return good;
  }

 private:
  std::FILE* file_;
  bool failed_ = false;
  std::string line_;
};

//! exp1_joint_control.csv: one row per T of the PSMC run. t = k T (s); cmd,
//! phi_ref, theta_ref (rad); theta, tau, proxy from the last controller sample
//! of the period (rad, Nm, rad); *_vel, *_acc backward differences over T of
//! cmd, theta_ref and theta (rad/s, rad/s^2); saturated (any controller sample
//! of the period), braking (step 2), wall (the ground is there), 0 or 1.
bool write_main_csv(const std::filesystem::path& path, const Run& run) {
  CsvFile f(path);
  if (!f.ok()) return false;
  const Rates cmd = rates(run.rows, [](const Row& r) { return r.cmd; });
  const Rates ref = rates(run.rows, [](const Row& r) { return r.theta_ref; });
  const Rates theta = rates(run.rows, [](const Row& r) { return r.theta; });
  f.header(
      "t,cmd,phi_ref,theta_ref,theta,tau,proxy,cmd_vel,cmd_acc,ref_vel,ref_acc,theta_vel,theta_acc,saturated,braking,"
      "wall\n");
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    const Row& r = run.rows[k];
    f.row({r.t, r.cmd, r.phi_ref, r.theta_ref, r.theta, r.tau, r.proxy, cmd.velocity[k], cmd.acceleration[k],
           ref.velocity[k], ref.acceleration[k], theta.velocity[k], theta.acceleration[k], r.saturated ? 1.0 : 0.0,
           r.braking ? 1.0 : 0.0, r.wall ? 1.0 : 0.0});
  }
  return f.close();
}

//! exp1_pid_comparison.csv: 5.5-15 s of the four contact runs, one row per T.
bool write_comparison_csv(const std::filesystem::path& path, const Run& psmc, const Run& pid, const Run& conditional,
                          const Run& back) {
  CsvFile f(path);
  if (!f.ok()) return false;
  f.header(
      "t,theta_ref,theta_psmc,tau_psmc,theta_pid,tau_pid,theta_pid_conditional,tau_pid_conditional,"
      "theta_pid_backcalc,tau_pid_backcalc,wall\n");
  for (std::size_t k = 0; k < psmc.rows.size(); ++k) {
    const Row& r = psmc.rows[k];
    if (r.t < 5.5 || r.t >= 15.0) continue;
    f.row({r.t, r.theta_ref, r.theta, r.tau, pid.rows[k].theta, pid.rows[k].tau, conditional.rows[k].theta,
           conditional.rows[k].tau, back.rows[k].theta, back.rows[k].tau, r.wall ? 1.0 : 0.0});
  }
  return f.close();
}

//! exp1_controller_samples.csv (--controller-samples): every Tc sample of the PSMC run.
bool write_samples_csv(const std::filesystem::path& path, const Run& run) {
  CsvFile f(path);
  if (!f.ok()) return false;
  f.header("t,theta,r,tau,saturated\n");
  for (const ControlSample& c : run.samples) f.row({c.t, c.theta, c.r, c.tau, c.saturated ? 1.0 : 0.0});
  return f.close();
}

//! A path in single quotes for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void print_help() {
  std::printf(
      "Usage: exp1_joint_control [--output-dir DIR] [--no-plot] [options]\n"
      "\n"
      "The paper's Exp. 1 on the mock plant (joint theta32, angle limit -1.75 rad, torque\n"
      "saturation 60 %% of 10.6 Nm): steps/ramps beyond the limits, ground contact 6-10 s,\n"
      "release, a sine 15-25 s. Also the same contact with a saturated PID and with\n"
      "anti-windup PIDs, and the sine with the zero-order instead of the linear hold.\n"
      "\n"
      "  --output-dir DIR    where the CSV files (and figures) go (default: .; created)\n"
      "  --figure-dir DIR    where the figures go (default: the output directory)\n"
      "  --no-plot           write the CSV files only\n"
      "  --plot-script FILE  the figure script (default: %s)\n"
      "  --trajectory-mode paper|no-overshoot\n"
      "                      steps 1-2 as in the paper (default), or with the library's\n"
      "                      target lookahead (arms::TrajectoryMode::kNoOvershoot)\n"
      "  --controller-samples  also write exp1_controller_samples.csv (every Tc sample)\n"
      "  --help              this text\n"
      "\n"
      "Writes exp1_joint_control.csv, exp1_pid_comparison.csv, exp1_joint_control.png,\n"
      "exp1_pid_comparison.png (figures by /usr/bin/python3 with matplotlib).\n"
      "Exit status 0, 1 if a result is outside the paper's claims, 2 on a usage error.\n",
      ARMS_EXP1_PLOT_SCRIPT);
}

double ms(double seconds) { return 1e3 * seconds; }

//! A settling time as text: "123.5 ms" or "> 3 s" (not within the window).
std::string settle_text(double seconds) {
  if (seconds < 0) return "> " + text(kReleaseWindowEnd - kRelease) + " s";
  std::array<char, 32> b{};
  std::snprintf(b.data(), b.size(), "%.1f ms", ms(seconds));
  return b.data();
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out_dir = ".";
  std::filesystem::path figure_dir;  // empty: out_dir
  std::string plot_script = ARMS_EXP1_PLOT_SCRIPT;
  bool plot = true;
  bool write_samples = false;
  arms::TrajectoryMode mode = arms::TrajectoryMode::kPaper;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      print_help();
      return 0;
    }
    if (arg == "--no-plot") {
      plot = false;
    } else if (arg == "--controller-samples") {
      write_samples = true;
    } else if (arg == "--output-dir" && has_value) {
      out_dir = argv[++i];
    } else if (arg == "--figure-dir" && has_value) {
      figure_dir = argv[++i];
    } else if (arg == "--plot-script" && has_value) {
      plot_script = argv[++i];
    } else if (arg == "--trajectory-mode" && has_value &&
               (std::string_view(argv[i + 1]) == "paper" || std::string_view(argv[i + 1]) == "no-overshoot")) {
      mode = std::string_view(argv[++i]) == "paper" ? arms::TrajectoryMode::kPaper : arms::TrajectoryMode::kNoOvershoot;
    } else {
      std::fprintf(stderr, "exp1_joint_control: unknown or incomplete option \"%s\" (see --help)\n", argv[i]);
      return 2;
    }
  }
  if (figure_dir.empty()) figure_dir = out_dir;
  for (const std::filesystem::path& dir : {out_dir, figure_dir}) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      std::fprintf(stderr, "exp1_joint_control: cannot create \"%s\": %s\n", dir.string().c_str(),
                   ec.message().c_str());
      return 2;
    }
  }

  const Setup setup = make_setup(mode);
  const arms::JointLimits<double>& lim = setup.joint.limits;
  const arms::PsmcGains<double>& g = setup.joint.gains;

  // 1. The scenario with PSMC (linear hold); 3. the same with the zero-order hold.
  PsmcJoint psmc_joint(setup, arms::ReferenceHold::kLinear);
  if (!psmc_joint.valid()) {
    std::fprintf(stderr, "exp1_joint_control: invalid configuration\n");
    return 2;
  }
  const Run psmc = simulate(setup, psmc_joint, command);
  PsmcJoint zoh_joint(setup, arms::ReferenceHold::kZeroOrder);
  const Run zoh = simulate(setup, zoh_joint, command);

  // 2. The contact alone (at rest until 6 s), PSMC and the three PIDs; and
  //    the PIDs on the whole scenario, to see how they cope with its first part.
  const std::array<AntiWindup, 3> kinds = {AntiWindup::kNone, AntiWindup::kConditional, AntiWindup::kBackCalculation};
  const std::array<const char*, 3> pid_names = {"PID, saturated, no anti-windup", "PID, conditional integration",
                                                "PID, back-calculation (Tt = sqrt(B/L))"};
  PsmcJoint psmc_contact_joint(setup, arms::ReferenceHold::kLinear);
  const Run psmc_contact = simulate(setup, psmc_contact_joint, contact_command);
  std::array<Run, 3> pid_contact, pid_full;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    PidJoint contact_joint(setup, kinds[i]);
    pid_contact[i] = simulate(setup, contact_joint, contact_command);
    PidJoint full_joint(setup, kinds[i]);
    pid_full[i] = simulate(setup, full_joint, command);
  }

  // The reference against the limits; the command for contrast.
  const Rates cmd = rates(psmc.rows, [](const Row& r) { return r.cmd; });
  const Rates ref = rates(psmc.rows, [](const Row& r) { return r.theta_ref; });
  double cmd_min = 0, cmd_max = 0, ref_min = 0, ref_max = 0, tau_max = 0, step_peak = 0;
  for (const Row& r : psmc.rows) {
    cmd_min = std::min(cmd_min, r.cmd);
    cmd_max = std::max(cmd_max, r.cmd);
    ref_min = std::min(ref_min, r.theta_ref);
    ref_max = std::max(ref_max, r.theta_ref);
    if (r.t >= 1.0 && r.t < 1.5) step_peak = std::max(step_peak, r.theta_ref);  // the step 0 -> 0.8 rad
  }
  // The contact: from the time the reference has come to rest (the paper's
  // QP rings after the step at 6 s) until the release.
  double ref_rest = 6.0;
  for (std::size_t k = 1; k < psmc.rows.size(); ++k) {
    const Row& r = psmc.rows[k];
    if (r.t >= 6.0 && r.t < kRelease && r.theta_ref != psmc.rows[k - 1].theta_ref) ref_rest = r.t;
  }
  long saturated_contact = 0, contact_samples = 0;
  double contact_min = 0, contact_max = -1e300;
  for (const ControlSample& c : psmc.samples) {
    tau_max = std::max(tau_max, std::abs(c.tau));
    if (c.t >= ref_rest && c.t < kRelease) {
      ++contact_samples;
      saturated_contact += c.saturated ? 1 : 0;
      contact_min = std::min(contact_min, c.theta);
      contact_max = std::max(contact_max, c.theta);
    }
  }
  const double ref_v = max_abs(ref.velocity), ref_a = max_abs(ref.acceleration);
  const SineStats sine = sine_stats(psmc);
  const SineStats sine_zoh = sine_stats(zoh);
  const Recovery rec = recovery(psmc);

  std::printf(
      "Exp. 1 on the mock plant: joint theta32, T = %g ms, Tc = %g ms (decimation %d), linear hold, "
      "trajectory mode %s\n",
      ms(kPeriod), ms(kControlPeriod), kDecimation, arms::to_string(mode));
  std::printf("  limits: angle [%g, %.4f] rad, velocity +-%g rad/s, acceleration +-%g rad/s^2 (assumed), F = %g Nm\n",
              lim.angle_min, lim.angle_max, lim.velocity_max, lim.acceleration_max, g.F);
  std::printf(
      "  PSMC:   M = %g kg m^2, B = %g Nm s/rad, K = %g Nm/rad, L = %g Nm/(rad s), J = %g s^2, H = %g s "
      "(w = %g rad/s)\n",
      g.M, g.B, g.K, g.L, g.J, g.H, arms::robot::kDefaultBandwidth);
  std::printf(
      "  plant:  inertia %g kg m^2, viscous %g Nm s/rad, Coulomb %g Nm, gravity %g Nm (-cos theta), "
      "ground at %g rad (6-10 s), %d substeps per Tc\n",
      setup.plant.inertia, setup.plant.viscous, setup.plant.coulomb, setup.plant.gravity, kGroundAngle,
      setup.plant.substeps);
  std::printf("\nReference vs limits, whole run (the command for contrast):\n");
  std::printf("  angle:        theta_ref in [%.6f, %.6f] rad, limits [%g, %.6f] (cmd in [%g, %g])\n", ref_min, ref_max,
              lim.angle_min, lim.angle_max, cmd_min, cmd_max);
  std::printf("  velocity:     max |theta_ref'|  = %.6f rad/s, limit %g (cmd: %.0f)\n", ref_v, lim.velocity_max,
              max_abs(cmd.velocity));
  std::printf("  acceleration: max |theta_ref''| = %.6f rad/s^2, limit %g (cmd: %.3g)\n", ref_a, lim.acceleration_max,
              max_abs(cmd.acceleration));
  std::printf("  step 0 -> 0.8 rad at 1 s: theta_ref peaks at %.4f rad (overshoot %.4f rad)\n", step_peak,
              step_peak - 0.8);
  std::printf("  torque:       max |tau| = %.6f Nm, F = %g Nm\n", tau_max, g.F);
  std::printf(
      "\nContact, %.3f-10 s (reference at rest at %g rad): the joint stays in [%.5f, %.5f] rad (ground %g rad), "
      "torque saturated in %.1f %% of the controller samples\n",
      ref_rest, kContactCommand, contact_min, contact_max, kGroundAngle,
      100.0 * static_cast<double>(saturated_contact) / static_cast<double>(std::max(1L, contact_samples)));
  std::printf(
      "Release at 10 s (gap %.4f rad): overshoot %.3f mrad; within 1 %% (%.1f mrad) after %s, within 1 mrad "
      "after %s\n",
      rec.gap, 1e3 * rec.overshoot, 10.0 * std::abs(rec.gap), settle_text(rec.settle_percent).c_str(),
      settle_text(rec.settle_mrad).c_str());
  std::printf("Sine, 16-25 s: max |theta - theta_ref| = %.3f mrad, RMS %.3f mrad\n", 1e3 * sine.max_error,
              1e3 * sine.rms_error);

  std::printf(
      "\nRelease after 4 s of blocked contact (contact alone, at rest until 6 s; same B, K, L, M r'', Tc, "
      "hold, plant):\n");
  std::printf("  %-40s %14s %12s %14s %16s\n", "controller", "overshoot", "within 1 %", "within 1 mrad",
              "furthest angle");
  const auto print_recovery = [](const char* name, const Run& run) {
    const Recovery r = recovery(run);
    std::printf("  %-40s %9.2f mrad %12s %14s %12.4f rad\n", name, 1e3 * r.overshoot,
                settle_text(r.settle_percent).c_str(), settle_text(r.settle_mrad).c_str(), r.extreme);
  };
  print_recovery("PSMC (library)", psmc_contact);
  for (std::size_t i = 0; i < kinds.size(); ++i) print_recovery(pid_names[i], pid_contact[i]);

  std::printf("\nThe whole scenario, 1-6 s (non-smooth command, torque often saturated): max |theta - theta_ref|\n");
  const auto worst_error = [](const Run& run) {
    double worst = 0;
    for (const Row& r : run.rows) {
      if (r.t >= 1.0 && r.t < 6.0) worst = std::max(worst, std::abs(r.theta - r.theta_ref));
    }
    return worst;
  };
  std::printf("  %-40s %12.4f rad\n", "PSMC (library)", worst_error(psmc));
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    std::printf("  %-40s %12.4f rad\n", pid_names[i], worst_error(pid_full[i]));
  }

  std::printf("\nHold of the 0.5 ms reference for the 0.25 ms PSMC, sine 16-25 s (whole scenario):\n");
  std::printf("  %-12s %16s %16s %11s %11s %17s %10s\n", "hold", "max |error|", "RMS error", "RMS tau", "peak tau",
              "RMS dtau per Tc", "saturated");
  for (const auto& [name, st] :
       {std::pair<const char*, const SineStats*>{"linear", &sine}, {"zero-order", &sine_zoh}}) {
    std::printf("  %-12s %11.3f mrad %11.3f mrad %8.3f Nm %8.3f Nm %14.3f Nm %9.1f %%\n", name, 1e3 * st->max_error,
                1e3 * st->rms_error, st->rms_tau, st->max_tau, st->rms_dtau, 100.0 * st->saturated);
  }

  // Files.
  const std::filesystem::path main_csv = out_dir / "exp1_joint_control.csv";
  const std::filesystem::path comparison_csv = out_dir / "exp1_pid_comparison.csv";
  if (!write_main_csv(main_csv, psmc) ||
      !write_comparison_csv(comparison_csv, psmc_contact, pid_contact[0], pid_contact[1], pid_contact[2]) ||
      (write_samples && !write_samples_csv(out_dir / "exp1_controller_samples.csv", psmc))) {
    std::fprintf(stderr, "exp1_joint_control: cannot write the CSV files in \"%s\"\n", out_dir.string().c_str());
    return 2;
  }
  std::printf("\nWrote %s and %s\n", main_csv.string().c_str(), comparison_csv.string().c_str());
  const std::string how = "/usr/bin/python3 " + shell_quote(plot_script) + " " + shell_quote(out_dir.string()) + " " +
                          shell_quote(figure_dir.string()) + " --angle-min " + text(lim.angle_min) + " --angle-max " +
                          text(lim.angle_max) + " --velocity-max " + text(lim.velocity_max) + " --acceleration-max " +
                          text(lim.acceleration_max) + " --torque-limit " + text(g.F);
  if (plot) {
    const bool have_python = access("/usr/bin/python3", X_OK) == 0;
    const int rc = have_python ? std::system(how.c_str()) : -1;
    if (rc == 0) {
      std::printf("Wrote %s and %s\n", (figure_dir / "exp1_joint_control.png").string().c_str(),
                  (figure_dir / "exp1_pid_comparison.png").string().c_str());
    } else {
      std::printf(
          "Figures not drawn (%s). The CSV files are complete; to draw the figures: %s\n",
          have_python ? "the plot script failed, see above; it needs numpy and matplotlib" : "no /usr/bin/python3",
          how.c_str());
    }
  } else {
    std::printf("Figures skipped (--no-plot). To draw them: %s\n", how.c_str());
  }

  // The paper's claims as the exit status (the CTest checker judges the CSV on its own).
  const double tol = 1e-9;
  const bool ok = ref_min >= lim.angle_min - tol && ref_max <= lim.angle_max + tol && ref_v <= lim.velocity_max + tol &&
                  ref_a <= lim.acceleration_max + 1e-6 && tau_max <= g.F;
  return ok ? 0 : 1;
}
