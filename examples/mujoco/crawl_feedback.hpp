// SPDX-License-Identifier: MIT
//! @file
//! exp5's feedback (exp5.hpp): the static crawl's contacts placed from a simulated pose estimate of the
//! torso instead of from the torso's plan, and the torso's lag behind its plan taken up while the legs
//! carry it. Called every trajectory period through Experiment::feedback on the sampled command.
//!
//! ## Why (docs/simulation.md, "exp5's feedback")
//! Open loop, every contact is commanded in the torso frame from the plan (c_B = T_plan^-1 p_plan), so it
//! lands where the real torso puts it: off its planned flat spot by the torso's error (it lags its plan
//! by 1-2.5 cm, measured), against margins of 0.8-1 cm from a block's edge.
//!
//! ## What it does (CrawlFeedback)
//! The blocks lie across the course, so only where a contact lands along x matters; y and the heights are
//! left to the plan's torso-frame commands.
//!  * A swinging contact (its SupportBits bit clear in the plan's keyframe table) is moved along the
//!    torso's x so that, through the torso's pose estimated at its lift-off (and held for the swing), its
//!    world x is that of its planned world point T_plan(t) c_plan(t): aimed(). Blended in with a
//!    smoothstep over the swing's first kLiftShare (the straight lift: unloaded before it moves along).
//!    The wheel's heading is turned by the torso's yaw error likewise. The estimate is frozen at lift-off
//!    because the torso rocks by +-1.5 cm on its free passive wheels while Arm 1 swings (measured): aimed
//!    with the live estimate, the wheel followed the rocking and landed with it.
//!  * At touch-down its offset from the plan's command is held through its stance (c = c_plan + o), so it
//!    is not dragged off its spot by later estimates; the legs hold the torso through it.
//!  * D, a correction of the stance contacts' commands: a shift d along the torso's x and a turn psi about
//!    the stance wheel (the feet turned about it, the wheel's heading by psi: Arm 1 cannot move its wheel
//!    sideways), integrated from the torso's error (the plan's x in the estimated torso frame and yaw) only
//!    while the passive wheels are off the ground (the lift, the push, the set-down: the wheel and the feet
//!    carry the torso, and moving their commands by -e moves the torso by +e over them): d' = -e / kTau,
//!    the speed bounded by kMaxSpeed, its change by kMaxAcceleration, |d| and |psi| by kMaxOffset. So the
//!    passive wheels, fixed on the torso, are set down where planned. With them down, D's speed ramps to 0
//!    (they roll freely along x but would resist a turn). At every change of the support D is folded into
//!    the stance offsets and restarts from 0, so it acts within one phase about a wheel that stays put.
//!  * The reach guard: each arm's corrected command is moved back towards the plan's (bisection) until the
//!    arm's IK is on the plan's branch, reachable, and kGuardSlack from every limit (or no closer than the
//!    plan's command). The plan keeps its keyframes 0.04 rad inside the limits; a correction of 1 cm at the
//!    end of a push took Arm 1's theta12 to its 95 deg limit and its IK over to the other steering branch.
//! The estimate: the torso's pose from the physics at 100 Hz with Gaussian noise (2 mm per axis, as
//! exp3's and exp4's SlipCompensation, and 5 mrad per axis of the orientation; from --seed, none at seed
//! 0), held between samples and low-passed (first order, 0.05 s); the plan's pose is passed through the
//! same filter before the two are compared, so the filter's lag in a push does not read as the torso's.
//!  * The total bound. D restarts every phase and is folded into the stance offsets, and the aim follows
//!    the torso's whole error, so without a bound a torso that has lost its plan (fallen, turned) drives
//!    the corrections on phase after phase: in the paper's trajectory mode, before the swings' commands
//!    were kept within the joints' rates (exp5.hpp, segment_time()), a run that had failed drove 22 m
//!    back. So every contact's command stays within kMaxTotal (6 cm) of the plan's, the wheel's heading
//!    within kMaxTotalTurn (0.1 rad) and its angle command within kMaxTotal / r of the plan's (the turn
//!    that rolls it by kMaxTotal), whatever the estimate. Why it holds: held() and the aim are moved
//!    onto the ball of radius kMaxTotal about the plan's command of the same sample (bounded()), so the
//!    folded offsets are within it too; a swinging contact's command is a convex blend of the two, so it
//!    stays in the ball; the reach guard only moves a command towards the plan's (plan + l (c - plan),
//!    0 <= l <= 1); the headings are clamped likewise (turn()), and the wheel's angle term is clamped.
//! Per sample: no allocation, no exception, bounded work (the keyframe index only moves forward; a swing's
//! end is searched once at its start; at most 3 x (2 + kGuardSteps) analytic IKs).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "arms/kinematics.hpp"
#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "mujoco/terrain.hpp"
#include "mujoco/world.hpp"

namespace arms::mujoco::detail {

//! The torso's pose estimate (file comment): sampled at rate_hz from the truth with noise, held, low-passed.
struct PoseEstimate {
  double rate_hz = 100.0;      ///< Hz
  double sigma = 0.002;        ///< m, per axis (1 sigma)
  double sigma_angle = 0.005;  ///< rad, per axis (1 sigma)
  double filter_tau = 0.05;    ///< s
  std::mt19937_64 rng;
  std::normal_distribution<double> noise{0.0, 1.0};
  bool noisy = false, started = false;
  double next_sample = 0.0, last_t = 0.0;
  Eigen::Vector3d measured_p = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond measured_q = Eigen::Quaterniond::Identity(), q = Eigen::Quaterniond::Identity();

  void seed(std::uint64_t s) {
    noisy = s != 0;
    rng.seed(s);
  }
  //! The filter's weight for a step of dt (s).
  [[nodiscard]] double weight(double dt) const noexcept { return std::clamp(dt / filter_tau, 0.0, 1.0); }
  //! One period at time t (s) with the true pose (p_true, q_true); p, q the estimate after it.
  void update(double t, const Eigen::Vector3d& p_true, const Eigen::Quaterniond& q_true) noexcept {
    if (t >= next_sample || !started) {
      next_sample = (started ? next_sample : t) + 1.0 / rate_hz;
      measured_p = p_true;
      measured_q = q_true.normalized();
      if (noisy) {
        for (int i = 0; i < 3; ++i) measured_p[i] += sigma * noise(rng);
        Eigen::Vector3d a;
        for (int i = 0; i < 3; ++i) a[i] = sigma_angle * noise(rng);
        measured_q = (measured_q * Eigen::Quaterniond(Eigen::AngleAxisd(
                                       a.norm(), a.norm() > 0.0 ? a.normalized() : Eigen::Vector3d::UnitZ())))
                         .normalized();
      }
    }
    if (!started) {
      p = measured_p;
      q = measured_q;
      started = true;
    } else {
      const double w = weight(t - last_t);
      p += w * (measured_p - p);
      q = q.slerp(w, measured_q).normalized();
    }
    last_t = t;
  }
};

//! The crawl's feedback (file comment).
class CrawlFeedback {
 public:
  //! A keyframe of the plan: time (s from the scenario's start), the torso's pose, the support up to it.
  struct Key {
    double t = 0.0;
    kinematics::TorsoPose<double> pose;
    std::uint8_t support = kAll;
  };

  static constexpr double kLiftShare = 0.2;        ///< of a swing's duration: the aim blended in over it
  static constexpr double kTau = 0.4;              ///< s, the torso correction's time constant
  static constexpr double kMaxSpeed = 0.03;        ///< m/s per axis, rad/s for the turn
  static constexpr double kMaxAcceleration = 0.2;  ///< m/s^2 per axis, rad/s^2 for the turn
  static constexpr double kMaxOffset = 0.04;       ///< m per axis, rad for the turn
  static constexpr double kMaxTotal = 0.06;        ///< m, each contact's command from the plan's, in all
  static constexpr double kMaxTotalTurn = 0.1;     ///< rad, the wheel's heading from the plan's, in all

  //! `keys` from the planner (BasicTerrainPlanner::keys(), at least one), `lead_in` the run's time (s) before
  //! the scenario's start.
  CrawlFeedback(std::vector<Key> keys, double lead_in) : keys_(std::move(keys)), lead_in_(lead_in) {
    if (keys_.empty()) keys_.push_back(Key{});
  }
  void seed(std::uint64_t s) { estimate_.seed(s); }
  //! The reach guard on (file comment; off only to test the correction's geometry on its own).
  bool guard_reach = true;

  //! update() on the torso's true pose in `w` (ground frame = course frame for exp5).
  void apply(World& w, double t, robot::RobotCommand<double>& c) noexcept {
    update(t, w.torso_position(), w.torso_orientation(), c);
  }

  //! One trajectory period at run time t (s): `c` the sampled command (the plan's), corrected in place.
  void update(double t, const Eigen::Vector3d& p_true, const Eigen::Quaterniond& q_true,
              robot::RobotCommand<double>& c) noexcept {
    estimate_.update(t, p_true, q_true);
    const double tp = t - lead_in_;  // plan time
    while (k_ < keys_.size() && keys_[k_].t < tp) ++k_;
    const std::size_t k1 = std::min(k_, keys_.size() - 1), k0 = k1 == 0 ? 0 : k1 - 1;
    const std::uint8_t support = tp <= keys_.front().t ? static_cast<std::uint8_t>(kAll) : keys_[k1].support;
    const kinematics::TorsoPose<double> plan = interpolate(k0, k1, tp);
    const Eigen::Matrix3d r_plan = plan.rotation();
    const Eigen::Vector3d t_plan = plan.translation();
    const double dt = started_ ? t - last_t_ : 0.0;
    if (!started_) {
      plan_p_ = t_plan;
      started_ = true;
    } else {
      plan_p_ += estimate_.weight(dt) * (t_plan - plan_p_);
    }
    last_t_ = t;
    const Eigen::Matrix3d r_est = estimate_.q.toRotationMatrix();
    std::array<Eigen::Vector3d*, 3> cmd{&c.arm1.position, &c.arm2, &c.arm3};
    const robot::RobotCommand<double> planned_command = c;
    // At every change of the support, D folded into the stance contacts' offsets and reset (so that D
    // acts within one phase, about a wheel that does not move).
    if (support != last_support_) {
      std::array<Eigen::Vector3d, 3> now;
      for (std::size_t i = 0; i < 3; ++i) now[i] = held(i, planned_command);
      for (std::size_t i = 0; i < 3; ++i) {
        if (!contacts_[i].swinging) contacts_[i].offset = now[i] - *cmd[i];
      }
      heading_offset_ = turn(heading_offset_ + psi_);
      d_ = 0.0;
      psi_ = 0.0;
      last_support_ = support;
    }
    const double d_before = d_, psi_before = psi_;
    update_correction(support, dt, r_est, plan.yaw);
    const double yaw_est = yaw_of(r_est);
    for (std::size_t i = 0; i < 3; ++i) {
      Contact& ct = contacts_[i];
      const bool stance = (support & kBits[i]) != 0;
      const Eigen::Vector3d planned = *cmd[i];
      const Eigen::Vector3d hold = held(i, planned_command);
      const double hold_heading = planned_command.arm1.heading + turn(heading_offset_ + psi_);
      if (!stance && !ct.swinging) {  // lift-off: the estimate frozen for the swing, its end searched once
        ct.swinging = true;
        ct.t0 = tp;
        ct.t1 = tp;
        ct.r_est = r_est;
        ct.p_est = estimate_.p;
        ct.yaw_est = yaw_est;
        for (std::size_t j = k1; j < keys_.size() && (keys_[j].support & kBits[i]) == 0; ++j) ct.t1 = keys_[j].t;
      }
      if (ct.swinging) {
        const Eigen::Vector3d aim = bounded(planned, aimed(r_plan, t_plan, ct.r_est, ct.p_est, planned));
        const double span = kLiftShare * std::max(ct.t1 - ct.t0, 1e-6);
        const double u = std::clamp((tp - ct.t0) / span, 0.0, 1.0), w = u * u * (3.0 - 2.0 * u);
        *cmd[i] = (1.0 - w) * hold + w * aim;
        if (i == 0) {
          const double aim_heading = planned_command.arm1.heading + turn(wrap(plan.yaw - ct.yaw_est));
          c.arm1.heading = (1.0 - w) * hold_heading + w * aim_heading;
        }
        if (stance) {  // touch-down (D is 0 here: the support changed): its offset held from here on
          ct.swinging = false;
          ct.offset = *cmd[i] - planned;
          if (i == 0) heading_offset_ = c.arm1.heading - planned_command.arm1.heading;
        }
      } else {
        *cmd[i] = hold;
        if (i == 0) c.arm1.heading = hold_heading;
      }
    }
    if (guard_reach && guard(planned_command, c, support)) {  // held back: D not to grow on (no wind-up)
      if (std::fabs(d_) > std::fabs(d_before)) d_ = d_before, v_ = 0.0;
      if (std::fabs(psi_) > std::fabs(psi_before)) psi_ = psi_before, w_ = 0.0;
    }
  }

  //! c_plan moved along the torso's x so that through the estimated pose its world x is the planned world
  //! point's, p = T_plan c_plan: c_plan + delta x_B, delta = (p - T_est c_plan)_x / R_est(0, 0) (file comment:
  //! only x matters on blocks across the course; the height is left to the plan's torso-frame path).
  [[nodiscard]] static Eigen::Vector3d aimed(const Eigen::Matrix3d& r_plan, const Eigen::Vector3d& t_plan,
                                             const Eigen::Matrix3d& r_est, const Eigen::Vector3d& p_est,
                                             const Eigen::Vector3d& c_plan) noexcept {
    const double miss = (t_plan + r_plan * c_plan - (p_est + r_est * c_plan)).x();
    Eigen::Vector3d c = c_plan;
    c.x() += miss / std::max(r_est(0, 0), 0.5);
    return c;
  }
  //! `x` moved towards `plan` onto the ball of radius kMaxTotal about it (file comment, the total bound).
  [[nodiscard]] static Eigen::Vector3d bounded(const Eigen::Vector3d& plan, const Eigen::Vector3d& x) noexcept {
    const Eigen::Vector3d e = x - plan;
    const double n = e.norm();
    return n <= kMaxTotal ? x : Eigen::Vector3d(plan + e * (kMaxTotal / n));
  }
  //! A heading offset clamped to +-kMaxTotalTurn, rad.
  [[nodiscard]] static double turn(double a) noexcept { return std::clamp(a, -kMaxTotalTurn, kMaxTotalTurn); }
  //! The torso's yaw of a rotation, rad.
  [[nodiscard]] static double yaw_of(const Eigen::Matrix3d& r) noexcept { return std::atan2(r(1, 0), r(0, 0)); }
  [[nodiscard]] static double wrap(double a) noexcept { return std::remainder(a, 2.0 * 3.14159265358979323846); }

  //! Periods in which the reach guard held a command back (file comment).
  [[nodiscard]] long guarded() const noexcept { return guarded_; }
  //! D: its shift along the torso's x (m) and its turn about the stance wheel (rad), and their speeds.
  [[nodiscard]] double correction() const noexcept { return d_; }
  [[nodiscard]] double correction_yaw() const noexcept { return psi_; }
  [[nodiscard]] double correction_speed() const noexcept { return v_; }
  [[nodiscard]] double correction_yaw_rate() const noexcept { return w_; }
  [[nodiscard]] const PoseEstimate& estimate() const noexcept { return estimate_; }
  //! Contact i's (0 the wheel, 1, 2 the feet) held offset, torso frame, m.
  [[nodiscard]] const Eigen::Vector3d& offset(std::size_t i) const noexcept { return contacts_[i].offset; }

 private:
  struct Contact {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    bool swinging = false;
    double t0 = 0.0, t1 = 0.0;
    Eigen::Matrix3d r_est = Eigen::Matrix3d::Identity();  ///< the estimate at lift-off
    Eigen::Vector3d p_est = Eigen::Vector3d::Zero();
    double yaw_est = 0.0;
  };
  static constexpr std::array<std::uint8_t, 3> kBits{{kWheel, kFoot2, kFoot3}};

  [[nodiscard]] kinematics::TorsoPose<double> interpolate(std::size_t k0, std::size_t k1, double tp) const noexcept {
    const Key& a = keys_[k0];
    const Key& b = keys_[k1];
    const double w = k1 == k0 || b.t <= a.t ? (tp >= b.t ? 1.0 : 0.0) : std::clamp((tp - a.t) / (b.t - a.t), 0.0, 1.0);
    kinematics::TorsoPose<double> p;
    p.x = a.pose.x + w * (b.pose.x - a.pose.x);
    p.y = a.pose.y + w * (b.pose.y - a.pose.y);
    p.height = a.pose.height + w * (b.pose.height - a.pose.height);
    p.yaw = a.pose.yaw + w * (b.pose.yaw - a.pose.yaw);
    p.pitch = a.pose.pitch + w * (b.pose.pitch - a.pose.pitch);
    p.roll = a.pose.roll + w * (b.pose.roll - a.pose.roll);
    return p;
  }

  //! Contact i's command with its held offset and D (file comment): turned by psi about the wheel's (the
  //! wheel itself only shifted; its heading turned by psi), shifted by d along x.
  [[nodiscard]] Eigen::Vector3d held(std::size_t i, const robot::RobotCommand<double>& plan) const noexcept {
    const Eigen::Vector3d wheel = plan.arm1.position + contacts_[0].offset;
    const Eigen::Vector3d base = (i == 0 ? plan.arm1.position : i == 1 ? plan.arm2 : plan.arm3) + contacts_[i].offset;
    Eigen::Vector3d out = base;
    if (i != 0) {
      const double c = std::cos(psi_), s = std::sin(psi_);
      const Eigen::Vector3d r = base - wheel;
      out.x() = wheel.x() + c * r.x() - s * r.y();
      out.y() = wheel.y() + s * r.x() + c * r.y();
    }
    out.x() += d_;
    return bounded(i == 0 ? plan.arm1.position : i == 1 ? plan.arm2 : plan.arm3, out);
  }

  //! D's integrator (file comment): the error of the (filtered) plan against the estimate along the
  //! estimated torso's x, and in yaw, while the passive wheels are off; else the speeds ramped to 0.
  void update_correction(std::uint8_t support, double dt, const Eigen::Matrix3d& r_est, double plan_yaw) noexcept {
    if (!(dt > 0.0)) return;
    double target_v = 0.0, target_w = 0.0;
    if ((support & kPassive) == 0) {
      const double e = (r_est.transpose() * (plan_p_ - estimate_.p)).x();
      const double e_yaw = wrap(plan_yaw - yaw_of(r_est));
      target_v = std::clamp(-e / kTau, -kMaxSpeed, kMaxSpeed);
      target_w = std::clamp(-e_yaw / kTau, -kMaxSpeed, kMaxSpeed);
    }
    const auto step = [dt](double& x, double& v, double target) {
      v += std::clamp(target - v, -kMaxAcceleration * dt, kMaxAcceleration * dt);
      const double next = std::clamp(x + v * dt, -kMaxOffset, kMaxOffset);
      v = (next - x) / dt;  // the speed as the bound left it
      x = next;
    };
    step(d_, v_, target_v);
    step(psi_, w_, target_w);
  }

  //! Limit slack of arm a's angles q: the smallest distance to a limit, rad.
  template <class Params>
  [[nodiscard]] static double slack(const Params& p, const Eigen::Vector3d& q) noexcept {
    double s = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < 3; ++j) {
      const double v = q[static_cast<Eigen::Index>(j)];
      s = std::min({s, v - p.angle_min[j], p.angle_max[j] - v});
    }
    return s;
  }
  //! Arm i's IK of command c from q_[i]: ok (the same branch as `branch` when >= 0, kGuardSlack from every
  //! limit or no closer than `plan_slack`), its angles in q.
  [[nodiscard]] bool fits(std::size_t i, const robot::RobotCommand<double>& c, int branch, double plan_slack,
                          Eigen::Vector3d& q, int& branch_out, double& slack_out) const noexcept {
    kinematics::IkResult<double, 3> r;
    if (i == 0) {
      r = arm1_.ik(c.arm1, q_[0]);
      slack_out = slack(body_.arm1, r.q);
    } else {
      r = (i == 1 ? arm2_ : arm3_).ik(i == 1 ? c.arm2 : c.arm3, q_[i]);
      slack_out = slack(i == 1 ? body_.arm2 : body_.arm3, r.q);
    }
    q = r.q;
    branch_out = r.branch;
    return r.status == kinematics::IkStatus::kOk && (branch < 0 || r.branch == branch) &&
           slack_out >= std::min(kGuardSlack, plan_slack);
  }
  //! The reach guard (file comment): each arm's corrected command moved back towards the plan's (bisection,
  //! kGuardSteps halvings) until its IK is on the plan's branch and as far from its limits as kGuardSlack
  //! or the plan's own command.
  //! Returns true when it held the stance contacts back (they share one fraction of their correction, so
  //! that the arms do not fight: the largest that every stance arm fits; a swinging arm has its own). Then
  //! the wheel's angle command is turned by the change of Arm 1's fork angle (theta11, theta12) the
  //! correction makes, as the planner's "Rolling" does for the plan's own postures, so that the stance wheel
  //! rolls with the correction instead of being dragged.
  bool guard(const robot::RobotCommand<double>& plan, robot::RobotCommand<double>& c, std::uint8_t support) noexcept {
    const std::array<const Eigen::Vector3d*, 3> pp{&plan.arm1.position, &plan.arm2, &plan.arm3};
    std::array<Eigen::Vector3d*, 3> cc{&c.arm1.position, &c.arm2, &c.arm3};
    std::array<double, 3> lambda{{1.0, 1.0, 1.0}};
    std::array<int, 3> branch{{-1, -1, -1}};
    std::array<double, 3> s_plan{{0.0, 0.0, 0.0}};
    std::array<bool, 3> plan_ok{{false, false, false}};
    Eigen::Vector3d q_plan1 = q_[0], q, qp;
    const double full_heading = c.arm1.heading;
    const auto command = [&](std::size_t i, double l) {
      robot::RobotCommand<double> t = c;
      Eigen::Vector3d& tp = i == 0 ? t.arm1.position : i == 1 ? t.arm2 : t.arm3;
      tp = *pp[i] + l * (*cc[i] - *pp[i]);
      if (i == 0) t.arm1.heading = plan.arm1.heading + l * (full_heading - plan.arm1.heading);
      return t;
    };
    for (std::size_t i = 0; i < 3; ++i) {
      int b = -1;
      double sl = 0.0;
      plan_ok[i] = fits(i, plan, -1, -1e9, qp, branch[i], s_plan[i]);
      if (i == 0) q_plan1 = qp;
      if (!plan_ok[i] || fits(i, c, branch[i], s_plan[i], q, b, sl)) continue;  // nothing to keep to, or fits
      double lo = 0.0, hi = 1.0;
      for (int k = 0; k < kGuardSteps; ++k) {
        const double mid = 0.5 * (lo + hi);
        (fits(i, command(i, mid), branch[i], s_plan[i], q, b, sl) ? lo : hi) = mid;
      }
      lambda[i] = lo;
    }
    double stance = 1.0;
    for (std::size_t i = 0; i < 3; ++i) {
      if ((support & kBits[i]) != 0 && !contacts_[i].swinging) stance = std::min(stance, lambda[i]);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const bool in_stance = (support & kBits[i]) != 0 && !contacts_[i].swinging;
      const double l = in_stance ? stance : lambda[i];
      const robot::RobotCommand<double> t = command(i, l);
      if (l < 1.0) {
        *cc[i] = i == 0 ? t.arm1.position : i == 1 ? t.arm2 : t.arm3;
        if (i == 0) c.arm1.heading = t.arm1.heading;
      }
      int b = -1;
      double sl = 0.0;
      (void)fits(i, c, plan_ok[i] ? branch[i] : -1, -1e9, q, b, sl);
      q_[i] = q;
    }
    if (plan_ok[0]) {
      const auto& sign = body_.arm1.axis_sign;
      const double roll = kMaxTotal / body_.arm1.wheel_radius;  // the turn that rolls the wheel kMaxTotal
      c.wheel_angle -= std::clamp(sign[0] * (q_[0][0] - q_plan1[0]) + sign[1] * (q_[0][1] - q_plan1[1]), -roll, roll);
    }
    const bool held_back = stance < 1.0;
    if (held_back) ++guarded_;
    return held_back;
  }

  static constexpr double kGuardSlack = 0.03;  ///< rad
  static constexpr int kGuardSteps = 8;
  kinematics::WholeBodyParameters<double> body_ = robot::arms_whole_body<double>();
  kinematics::WheelArmd arm1_{body_.arm1};
  kinematics::LegArmd arm2_{body_.arm2}, arm3_{body_.arm3};
  std::array<Eigen::Vector3d, 3> q_{{motion::nominal_joints().segment<3>(0), motion::nominal_joints().segment<3>(3),
                                     motion::nominal_joints().segment<3>(6)}};
  long guarded_ = 0;

  std::vector<Key> keys_;
  double lead_in_ = 1.0;
  PoseEstimate estimate_;
  std::size_t k_ = 0;
  bool started_ = false;
  double last_t_ = 0.0;
  Eigen::Vector3d plan_p_ = Eigen::Vector3d::Zero();
  double d_ = 0.0, v_ = 0.0, psi_ = 0.0, w_ = 0.0;  ///< D (file comment) and its speeds
  double heading_offset_ = 0.0;                     ///< the wheel's held heading offset, rad
  std::uint8_t last_support_ = kAll;
  std::array<Contact, 3> contacts_{};
};

}  // namespace arms::mujoco::detail
