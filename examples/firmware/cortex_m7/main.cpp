// SPDX-License-Identifier: MIT
// The per-joint pipeline of the ARMS robot on a Cortex-M7, in float: for each of the 12 motors
// of Table I, the trajectory modification (steps 1 + 2) every T = 0.5 ms (2 kHz), the linear
// hold and PSMC every Tc = 0.25 ms (4 kHz), in closed loop with a mock joint (arms/sim), fed
// command streams that a faulty motion generator could produce: steps beyond the angle limits,
// noisy sines beyond them, ramps at ten times the velocity limit, random steps, NaN, +-inf and
// 1e30 commands, NaN encoder readings. Every sample is checked against (I1)-(I3) at T, (I1) and
// (I2) at Tc, |tau| <= F and a finite torque, recomputed here in double from the references
// themselves (not the library's diagnostics), with the library's float tolerance: 16 ulps of
// the per-sample scale S_k (arms/trajectory/joint_trajectory_modifier.hpp). Prints the
// per-motor results and one verdict line; exits through semihosting (status 0 on PASS).
//
// On a real board, trajectory_tick() would run in a 2 kHz timer interrupt and servo_tick() in a
// 4 kHz one; here one loop calls them in that order (deterministic, so the run is repeatable).
#include <arms/control/joint_controller.hpp>
#include <arms/robot/arms_gains.hpp>
#include <arms/robot/arms_joints.hpp>
#include <arms/sim/joint_plant.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "semihosting.hpp"

namespace {

using arms::robot::kJointCount;
constexpr float kT = 0.0005f;         // trajectory period, s (2 kHz)
constexpr int kDecimation = 2;        // PSMC samples per trajectory sample (Tc = 0.25 ms, 4 kHz)
constexpr long kSegment = 1000;       // periods per stream segment (0.5 s)
constexpr int kKinds = 6;             // stream kinds, each motor runs every kind once
constexpr long kPeriods = kSegment * kKinds;
constexpr double kTolUlps = 16;       // the library's stated tolerance, in ulps of S_k
constexpr double kPi = 3.14159265358979323846;

// xorshift64*: a small deterministic generator (the streams are the same on every run).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) noexcept : s_(seed) {}
  double uniform() noexcept {  // [0, 1)
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return static_cast<double>((s_ * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t s_;
};

enum class Kind : int { kStepsBeyond = 0, kNoisySineBeyond, kNonFinite, kFeasibleSine, kRampBeyond, kRandomSteps };
const char* const kKindNames[kKinds] = {"steps beyond the limits", "noisy sine beyond the limits", "NaN/inf/1e30 commands",
                                        "sine inside the limits", "ramp at 10 vmax", "random steps"};

// (I1)-(I3) of a reference sequence, recomputed from the references (an oracle independent of
// the library): the excess over each limit in ulps of the per-sample scale
// S_k = max(1, |finite angle limits|, |start|, |r[k]|, |r[k-1]|, |r[k-2]|, T max|v|, T^2 max|a|).
class LimitCheck {
 public:
  LimitCheck() noexcept = default;
  LimitCheck(const arms::JointLimits<float>& lim, double period, double start) noexcept
      : amin_(d(lim.angle_min)), amax_(d(lim.angle_max)), vmin_(period * d(lim.velocity_min)),
        vmax_(period * d(lim.velocity_max)), cmin_(period * period * d(lim.acceleration_min)),
        cmax_(period * period * d(lim.acceleration_max)), r1_(start), r2_(start) {
    base_ = max(1.0, max(finite_abs(amin_), finite_abs(amax_)));
    base_ = max(base_, max(std::fabs(start), max(max(-vmin_, vmax_), max(-cmin_, cmax_))));
  }
  //! One reference; `second_difference`: check (I3) too (at T; at Tc only (I1) and (I2) hold).
  void feed(double r, bool second_difference) noexcept {
    if (!std::isfinite(r)) {
      worst_ = std::numeric_limits<double>::infinity();
      return;
    }
    const double ulp = static_cast<double>(std::numeric_limits<float>::epsilon()) *
                       max(base_, max(std::fabs(r), max(std::fabs(r1_), std::fabs(r2_))));
    const double step = r - r1_;
    const double curvature = (r - r1_) - (r1_ - r2_);
    double out = max(amin_ - r, r - amax_);
    out = max(out, max(vmin_ - step, step - vmax_));
    if (second_difference) out = max(out, max(cmin_ - curvature, curvature - cmax_));
    worst_ = max(worst_, out / ulp);
    r2_ = r1_;
    r1_ = r;
  }
  //! The worst excess seen, in ulps of S_k (<= 0: strictly inside every limit).
  [[nodiscard]] double worst() const noexcept { return worst_; }
  [[nodiscard]] bool ok() const noexcept { return worst_ <= kTolUlps; }

 private:
  static double d(float x) noexcept { return static_cast<double>(x); }
  static double max(double a, double b) noexcept { return a > b ? a : b; }
  static double finite_abs(double x) noexcept { return std::isfinite(x) ? std::fabs(x) : 0.0; }
  double amin_ = 0, amax_ = 0, vmin_ = 0, vmax_ = 0, cmin_ = 0, cmax_ = 0;
  double base_ = 1, r1_ = 0, r2_ = 0;
  double worst_ = -std::numeric_limits<double>::infinity();
};

// What one motor saw.
struct Tally {
  long modified = 0, braking = 0, non_finite_commands = 0, out_of_range = 0, infeasible = 0;
  long saturated = 0, non_finite_measurements = 0, torque_violations = 0;
  double peak_torque_ratio = 0;  // max |tau| / F
  double tracking = 0;           // max |theta - theta_ref| on the feasible sine, rad
};

struct Motor {
  arms::JointController<float> joint;
  arms::sim::JointPlant<float> plant;
  arms::JointLimits<float> limits;
  float torque_limit = 0;  // F as PSMC applies it
  float mid = 0, half = 1; // centre and half-width of the range the streams are built on
  LimitCheck at_t, at_tc;
  Tally tally;
  Rng rng{1};
  float step_target = 0;
  long next_step = 0;
};

Motor g_motors[kJointCount];
long g_modified_by_kind[kKinds] = {};  // static storage: no heap, nothing on the stack of the ticks

// The command of motor `m` at period k: stream kind (segment + m) mod kKinds.
float command(Motor& motor, std::size_t m, long k) noexcept {
  const auto kind = static_cast<Kind>((k / kSegment + static_cast<long>(m)) % kKinds);
  const double t = static_cast<double>(k % kSegment) * static_cast<double>(kT);
  const double mid = static_cast<double>(motor.mid);
  const double half = static_cast<double>(motor.half);
  const double lo = mid - half;
  const double hi = mid + half;
  switch (kind) {
    case Kind::kStepsBeyond: return static_cast<float>(((k / 250) % 2 != 0) ? hi + 0.5 * half : lo - 0.5 * half);
    case Kind::kNoisySineBeyond:
      return static_cast<float>(mid + 1.3 * half * std::sin(2 * kPi * 3 * t) + motor.rng.uniform(-0.05, 0.05));
    case Kind::kNonFinite: {
      const double u = motor.rng.uniform();
      if (u < 0.03) return std::numeric_limits<float>::quiet_NaN();
      if (u < 0.04) return std::numeric_limits<float>::infinity();
      if (u < 0.05) return -std::numeric_limits<float>::infinity();
      if (u < 0.06) return 1e30f;
      return static_cast<float>(mid + 0.5 * half * std::sin(2 * kPi * t));
    }
    case Kind::kFeasibleSine: return static_cast<float>(mid + 0.3 * half * std::sin(2 * kPi * 0.5 * t));
    case Kind::kRampBeyond: {
      const double ramp = mid + 10 * static_cast<double>(motor.limits.velocity_max) * t;
      return static_cast<float>(ramp < hi + 0.5 * half ? ramp : hi + 0.5 * half);
    }
    case Kind::kRandomSteps:
      if (k >= motor.next_step) {
        motor.step_target = static_cast<float>(motor.rng.uniform(lo - 0.2 * half, hi + 0.2 * half));
        motor.next_step = k + 20 + static_cast<long>(motor.rng.uniform() * 180);
      }
      return static_cast<float>(static_cast<double>(motor.step_target) + motor.rng.uniform(-0.01, 0.01));
  }
  return 0.0f;
}

// Every T: the trajectory modification of the 12 motors.
void trajectory_tick(long k) noexcept {
  for (std::size_t m = 0; m < kJointCount; ++m) {
    Motor& motor = g_motors[m];
    const arms::TrajectorySample<float> s = motor.joint.update_reference(command(motor, m, k));
    motor.at_t.feed(static_cast<double>(s.theta_ref), true);
    Tally& t = motor.tally;
    t.modified += s.modified;
    g_modified_by_kind[(k / kSegment + static_cast<long>(m)) % kKinds] += s.modified;
    t.braking += s.braking;
    t.non_finite_commands += s.status == arms::TrajectoryStatus::kNonFiniteCommand;
    t.out_of_range += s.status == arms::TrajectoryStatus::kCommandOutOfRange;
    t.infeasible += s.status == arms::TrajectoryStatus::kInfeasibleState ||
                    s.status == arms::TrajectoryStatus::kOutsideAngleLimits;
  }
}

// Every Tc: the held reference and PSMC of the 12 motors, one step of each mock joint.
void servo_tick(long k) noexcept {
  for (std::size_t m = 0; m < kJointCount; ++m) {
    Motor& motor = g_motors[m];
    const auto kind = static_cast<Kind>((k / kSegment + static_cast<long>(m)) % kKinds);
    float measured = motor.plant.angle();
    if (kind == Kind::kNonFinite && motor.rng.uniform() < 0.01) measured = std::numeric_limits<float>::quiet_NaN();
    const float r = motor.joint.held_reference();
    motor.at_tc.feed(static_cast<double>(r), false);
    const arms::PsmcSample<float> out = motor.joint.control(measured);
    Tally& t = motor.tally;
    if (!std::isfinite(out.tau) || !(std::fabs(out.tau) <= motor.torque_limit)) ++t.torque_violations;
    const double ratio = static_cast<double>(std::fabs(out.tau)) / static_cast<double>(motor.torque_limit);
    if (ratio > t.peak_torque_ratio) t.peak_torque_ratio = ratio;
    t.saturated += out.saturated;
    t.non_finite_measurements += out.status == arms::PsmcStatus::kNonFiniteMeasurement;
    if (kind == Kind::kFeasibleSine && k % kSegment >= 400) {  // settled after the previous segment
      const double e = std::fabs(static_cast<double>(motor.plant.angle()) - static_cast<double>(r));
      if (e > t.tracking) t.tracking = e;
    }
    motor.plant.step(out.tau);
  }
}

// The checker must catch what it is meant to catch: a reference that jumps by one acceleration
// step too many, and one beyond the angle limit, are flagged; a reference at rest is not.
bool checker_self_test() noexcept {
  const arms::JointLimits<float> lim = arms::robot::arms_joint(arms::robot::Joint::kTheta32).limits.cast<float>();
  const double t = static_cast<double>(kT);
  LimitCheck rest(lim, t, 0.0), jerk(lim, t, 0.0), beyond(lim, t, 0.0);
  for (int k = 0; k < 3; ++k) rest.feed(0.0, true);
  jerk.feed(0.0, true);
  jerk.feed(2.0 * t * t * static_cast<double>(lim.acceleration_max), true);  // twice the acceleration limit
  beyond.feed(static_cast<double>(lim.angle_max) * (1 + 1e-5), false);
  return rest.ok() && !jerk.ok() && !beyond.ok();
}

void configure() noexcept {
  for (std::size_t m = 0; m < kJointCount; ++m) {
    const arms::robot::JointSpec& spec = arms::robot::kArmsJoints[m];
    Motor& motor = g_motors[m];
    motor.limits = spec.limits.cast<float>();
    const bool wheel = !std::isfinite(motor.limits.angle_min);
    // The wheel has no angle limits: its streams stay within +-15 rad, where float still resolves
    // T^2 a next to the angle.
    motor.mid = wheel ? 0.0f : 0.5f * (motor.limits.angle_min + motor.limits.angle_max);
    motor.half = wheel ? 10.0f : 0.5f * (motor.limits.angle_max - motor.limits.angle_min);
    arms::JointControllerConfig<float> cfg;
    cfg.limits = motor.limits;
    cfg.trajectory = {kT, 1.0f, 1.0f, m % 2 == 0 ? arms::TrajectoryMode::kPaper : arms::TrajectoryMode::kNoOvershoot};
    cfg.gains = arms::robot::arms_default_gains<float>(spec);
    cfg.decimation = kDecimation;
    cfg.hold = arms::ReferenceHold::kLinear;
    motor.joint = arms::JointController<float>(cfg, motor.mid);
    motor.torque_limit = cfg.applied_gains().F;
    // The plant is not the controller's model: 25 % heavier, friction, gravity on every third joint.
    arms::sim::JointPlantParams<float> plant;
    plant.inertia = 1.25f * static_cast<float>(spec.inertia);
    plant.viscous = 0.05f;
    plant.coulomb = 0.02f * motor.torque_limit;
    plant.gravity = m % 3 == 1 ? 0.2f * motor.torque_limit : 0.0f;
    plant.dt = cfg.controller_period();
    plant.substeps = 4;
    motor.plant = arms::sim::JointPlant<float>(plant, motor.mid);
    motor.at_t = LimitCheck(motor.limits, static_cast<double>(kT), static_cast<double>(motor.mid));
    motor.at_tc = LimitCheck(motor.limits, static_cast<double>(kT) / kDecimation, static_cast<double>(motor.mid));
    motor.rng = Rng(0x9E3779B97F4A7C15ULL * (m + 1));
  }
}

}  // namespace

extern "C" int firmware_main() {
  firmware::Line line;
  line << "arms_control on a Cortex-M7 (float): 12 ARMS motors, trajectory at 2 kHz, linear hold + PSMC at 4 kHz";
  line.flush();
  configure();
  bool configured = true;
  for (const Motor& motor : g_motors) configured = configured && motor.joint.config_error() == arms::JointConfigError::kNone &&
                                                   motor.plant.config_error() == arms::sim::PlantError::kNone;
  line << "streams, 0.5 s each, every motor runs each:";
  for (int i = 0; i < kKinds; ++i) line << (i == 0 ? " " : ", ") << kKindNames[i];
  line.flush();

  for (long k = 0; k < kPeriods; ++k) {
    trajectory_tick(k);
    for (int i = 0; i < kDecimation; ++i) servo_tick(k * kDecimation + i);
  }

  bool pass = configured && checker_self_test();
  Tally all;
  double worst_t = -1e300, worst_tc = -1e300;
  line << "motor    (I1)-(I3) worst [ulps of S]  at Tc  max|tau|/F  modified braking nonfinite saturated  max|theta-r| on the sine [mrad]";
  line.flush();
  for (std::size_t m = 0; m < kJointCount; ++m) {
    const Motor& motor = g_motors[m];
    const Tally& t = motor.tally;
    pass = pass && motor.at_t.ok() && motor.at_tc.ok() && t.torque_violations == 0 && t.infeasible == 0;
    line << arms::robot::kArmsJoints[m].name.data() << "  ";
    line.fixed(motor.at_t.worst() > 0 ? motor.at_t.worst() : 0.0, 3) << "  ";
    line.fixed(motor.at_tc.worst() > 0 ? motor.at_tc.worst() : 0.0, 3) << "  ";
    line.fixed(t.peak_torque_ratio, 4) << "  " << t.modified << ' ' << t.braking << ' '
                                       << t.non_finite_commands + t.out_of_range << ' ' << t.saturated << "  ";
    line.fixed(1e3 * t.tracking, 2);
    line.flush();
    all.modified += t.modified;
    all.braking += t.braking;
    all.non_finite_commands += t.non_finite_commands;
    all.out_of_range += t.out_of_range;
    all.saturated += t.saturated;
    all.non_finite_measurements += t.non_finite_measurements;
    all.torque_violations += t.torque_violations;
    if (motor.at_t.worst() > worst_t) worst_t = motor.at_t.worst();
    if (motor.at_tc.worst() > worst_tc) worst_tc = motor.at_tc.worst();
  }
  // The streams must have exercised what they are meant to: the QP, braking, NaN commands,
  // commands beyond the range, NaN measurements and saturation, on every run.
  const bool exercised = all.modified > 0 && all.braking > 0 && all.non_finite_commands > 0 && all.out_of_range > 0 &&
                         all.saturated > 0 && all.non_finite_measurements > 0;
  pass = pass && exercised;
  line << "samples: " << static_cast<long>(kJointCount) * kPeriods << " trajectory, "
       << static_cast<long>(kJointCount) * kPeriods * kDecimation << " PSMC; modified " << all.modified << ", braking "
       << all.braking << ", NaN/inf commands " << all.non_finite_commands << ", beyond range " << all.out_of_range
       << ", NaN measurements " << all.non_finite_measurements << ", saturated " << all.saturated;
  line.flush();
  line << "RAM: the 12 joint controllers " << static_cast<long>(kJointCount * sizeof(arms::JointController<float>))
       << " bytes (" << static_cast<long>(sizeof(arms::JointController<float>)) << " each), stack used "
       << static_cast<long>(firmware::stack_used()) << " bytes";
  line.flush();
  line << "samples modified by step 1, per stream kind:";
  for (int i = 0; i < kKinds; ++i) line << ' ' << g_modified_by_kind[i];
  line.flush();
  line << "verdict: " << (pass ? "PASS" : "FAIL") << " (I1)-(I3) within 16 ulps of S_k (worst ";
  line.fixed(worst_t > 0 ? worst_t : 0.0, 3) << ", at Tc ";
  line.fixed(worst_tc > 0 ? worst_tc : 0.0, 3) << "), |tau| <= F on every sample ("
                                                 << all.torque_violations << " violations)";
  line.flush();
  return pass ? 0 : 1;
}
