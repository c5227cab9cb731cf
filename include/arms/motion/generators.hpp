// SPDX-License-Identifier: MIT
//! @file
//! Generators of scenarios for the paper's configurations (paper Sec. II,
//! Fig. 1 and Exps. 2, 3, 6): standing up and down on Arms 1-3,
//! wheeled driving with Arms 2 and 3 lifted, wheeled-legged tripedal walking,
//! wheeled driving while grasping with Arms 2, 3 and 4, and raising the torso
//! to pick a bag with Arm 4. Each returns a Scenario of sparse keyframes
//! (scenario_sampler.hpp interpolates them) built from parameters with units,
//! each through a KeyframeBuilder (keyframe_builder.hpp).
//!
//! ## Model (docs/motion.md)
//! Flat ground z = 0 and the torso pose of kinematics/whole_body.hpp; the torso
//! stays level (pitch = roll = 0). Every keyframe is built in the ground frame
//! (torso pose, the wheel's contact and heading, the feet, Arm 4's joint angles),
//! then WholeBody::torso_ik() gives the joint angles of Arms 1-3 and each arm's
//! fk() the alpha_i stored: so every keyframe is reachable inside the joint limits
//! by construction (a keyframe whose IK is not kOk makes the generator fail with
//! kUnreachable and the time and arm). Arm 4's point is PanTiltArm::fk() of its
//! joint angles: on its sphere.
//!
//! The home posture (Stance) is the wheeled-legged one of Fig. 1(a): the torso at
//! `height` with (ASSUMED) its passive wheels touching the ground, Arm 1's wheel ahead,
//! both feet on the ground. Walking and driving happen at that height (the paper:
//! "move forward with the active and passive wheels' rotation and the gait of
//! Arms 2 and 3"); standing raises the torso on Arms 1-3 (Fig. 1(e)). Every generator
//! starts and ends at rest in the home posture (pick_bag() ends holding the bag), so
//! concatenate() joins them. The body moves as the tricycle of robot/tricycle.hpp:
//! twist (v, omega) of the passive axle midpoint A (x_B = passive_axle_x), the active
//! wheel's contact point ahead of it.
//!
//! Allocation: generators allocate (they build a Scenario); they are configuration
//! code, run before the experiment, and report errors by status.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/whole_body.hpp"
#include "arms/motion/keyframe_builder.hpp"
#include "arms/motion/scenario.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/robot/robot_command.hpp"
#include "arms/robot/tricycle.hpp"

namespace arms::motion {

namespace detail {

//! smoothstep 3 s^2 - 2 s^3 on [0, 1], clamped: the cubic Hermite with zero end slopes (the sampler's
//! shape between two keyframes of a ramp).
[[nodiscard]] inline double smoothstep(double s) noexcept {
  if (s <= 0.0) return 0.0;
  if (s >= 1.0) return 1.0;
  return s * s * (3.0 - 2.0 * s);
}
//! Integral of smoothstep from 0 to s (s in [0, 1]): s^3 - s^4 / 2.
[[nodiscard]] inline double smoothstep_integral(double s) noexcept {
  if (s <= 0.0) return 0.0;
  if (s >= 1.0) return 0.5 + (s - 1.0);
  return s * s * s * (1.0 - 0.5 * s);
}

[[nodiscard]] inline bool finite_positive(double x) noexcept { return std::isfinite(x) && x > 0.0; }
[[nodiscard]] inline bool finite_nonnegative(double x) noexcept { return std::isfinite(x) && x >= 0.0; }

[[nodiscard]] inline Generated invalid(const std::string& message) {
  Generated g;
  g.status = GeneratorStatus::kInvalidParameters;
  g.message = message;
  return g;
}

[[nodiscard]] inline bool stance_valid(const Stance& s) noexcept {
  return finite_positive(s.height) && std::isfinite(s.wheel_x) && std::isfinite(s.foot_x) &&
         finite_positive(s.foot_y) && std::isfinite(s.arm4_yaw) && std::isfinite(s.arm4_pitch);
}

//! The tricycle command for (v, omega) at the stance's wheel, or an error message.
[[nodiscard]] inline bool wheel_command(const RobotModel& model, const Stance& stance, double v, double omega,
                                        robot::TricycleCommand<double>& out, std::string& message) {
  const robot::TricycleGeometry<double> g = model.tricycle_for(stance.wheel_x, 0.0);
  if (g.validate() != robot::TricycleError::kNone) {
    message = std::string("tricycle geometry: ") + robot::to_string(g.validate());
    return false;
  }
  out = robot::Tricycle<double>(g).inverse(v, omega, 0.0);
  if (out.status != robot::TricycleStatus::kOk) {
    message = std::string("the twist (v, omega) needs more than the wheel can do: ") + robot::to_string(out.status);
    return false;
  }
  return true;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------------------
// Standing up and down on Arms 1-3
// ---------------------------------------------------------------------------------------------------------

//! Standing up / down: the torso rises (or lowers) vertically, level, with the three contacts fixed on the ground.
struct StandParameters {
  Stance stance{};              ///< home posture (its height is the low one)
  double raised_height = 0.32;  ///< torso height standing, m (> 0; default: 7 cm up, legs and Arm 1 short of stretched)
  double duration = 3.0;        ///< s (> 0); the paper's Exp. 6 takes 7 s, the joints allow much less
};

namespace detail {
[[nodiscard]] inline Generated stand(const StandParameters& p, const RobotModel& model, bool up) {
  if (!stance_valid(p.stance) || !finite_positive(p.raised_height) || !finite_positive(p.duration)) {
    return invalid("stand: stance, raised_height (m) and duration (s) must be finite, heights and duration > 0");
  }
  KeyframeBuilder b(model);
  KeyframeBuilder::State low = b.home(p.stance);
  KeyframeBuilder::State high = low;
  high.pose.height = p.raised_height;  // contacts fixed in the ground frame, the torso moves up
  // alpha = c - t is affine in the height, so two keyframes give exactly the vertical motion
  // (smoothstep in time between them) with the contacts fixed.
  b.add(0.0, up ? low : high);
  b.add(p.duration, up ? high : low);
  return b.finish();
}
}  // namespace detail

//! Standing up: home posture -> torso at raised_height (contacts fixed). Two keyframes.
[[nodiscard]] inline Generated stand_up(const StandParameters& p = {}, const RobotModel& model = {}) {
  return detail::stand(p, model, true);
}
//! Standing down: torso at raised_height -> home posture (contacts fixed). Two keyframes.
[[nodiscard]] inline Generated stand_down(const StandParameters& p = {}, const RobotModel& model = {}) {
  return detail::stand(p, model, false);
}

// ---------------------------------------------------------------------------------------------------------
// Wheeled driving (Arms 2 and 3 lifted)
// ---------------------------------------------------------------------------------------------------------

//! Wheeled driving on the active and passive wheels with Arms 2 and 3 lifted (Fig. 1(c)).
//! Timeline: lift the feet (lift_time), steer theta13 to the tricycle's angle (steer_time), ramp the
//! wheel rate up (ramp_time), cruise (cruise_time), ramp down, steer back to straight, put the feet down.
//! The body twist is s(t) (v, omega) with s the smoothstep ramps, so the path is an arc of radius v / omega.
struct DriveParameters {
  Stance stance{};
  double v = 0.3;             ///< forward speed of the passive axle midpoint, m/s (|.| <= the wheel limit)
  double omega = 0.0;         ///< yaw rate, rad/s
  double cruise_time = 3.0;   ///< s (>= 0) at full speed
  double ramp_time = 1.0;     ///< s (> 0), each of the speed-up and slow-down
  double steer_time = 0.5;    ///< s (> 0), each of the steering in and out
  double lift_time = 1.0;     ///< s (> 0), each of lifting and lowering the feet
  //! Arm 3's lifted foot, torso frame, m (Arm 2's is its mirror image y -> -y). Default: tucked up and forward.
  Eigen::Vector3d lifted_foot = Eigen::Vector3d(0.20, 0.20, -0.12);
  double foot_clearance = 0.04;  ///< m (>= 0): the feet first rise this much above the ground, then move
};

namespace detail {

//! Appends the feet lifting to (up) or lowering from (!up) the torso-frame points `lifted2`, `lifted3` (m)
//! while Arm 4 moves between ground.q4 and `q4_lifted`: rise `clearance` above the ground, move horizontally
//! under the lifted points, rise to them (three straight legs of the path, so that no leg passes close
//! to its hip, where a folded knee runs out of range). Durations 0.25, 0.4, 0.35 of `duration` (reversed down).
inline void lift_feet(KeyframeBuilder& b, double& t, const KeyframeBuilder::State& ground,
                      const Eigen::Vector3d& lifted2, const Eigen::Vector3d& lifted3, double clearance,
                      double duration, bool up, const Eigen::Vector2d& q4_lifted) {
  using State = KeyframeBuilder::State;
  std::array<State, 4> path{{ground, ground, ground, ground}};
  const Eigen::Vector3d rise(0.0, 0.0, clearance);
  path[1].foot2 += rise;
  path[1].foot3 += rise;
  path[2].foot2 = KeyframeBuilder::to_ground(ground.pose, Eigen::Vector3d(lifted2.x(), lifted2.y(), 0.0));
  path[2].foot3 = KeyframeBuilder::to_ground(ground.pose, Eigen::Vector3d(lifted3.x(), lifted3.y(), 0.0));
  path[2].foot2.z() = path[1].foot2.z();
  path[2].foot3.z() = path[1].foot3.z();
  path[3].foot2 = KeyframeBuilder::to_ground(ground.pose, lifted2);
  path[3].foot3 = KeyframeBuilder::to_ground(ground.pose, lifted3);
  const double fraction[3] = {0.25, 0.4, 0.35};
  for (std::size_t i = 0; i < 4; ++i) {
    const double w = static_cast<double>(i) / 3.0;
    path[i].q4 = (1.0 - w) * ground.q4 + w * q4_lifted;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (up) {
      t += fraction[i] * duration;
      b.add(t, path[i + 1]);
    } else {
      t += fraction[2 - i] * duration;
      b.add(t, path[2 - i]);
    }
  }
}

//! Appends steer in, ramp up, cruise, ramp down, steer out, all with the state `base` (torso-fixed arms).
inline void drive_phase(KeyframeBuilder& b, double& t, KeyframeBuilder::State base, double heading, double rate,
                        double steer_time, double ramp_time, double cruise_time) {
  const double straight = base.wheel_heading;
  base.wheel_heading = straight + heading;
  t += steer_time;
  b.add(t, base);
  base.wheel_rate = rate;
  t += ramp_time;
  b.add(t, base);
  if (cruise_time > 0.0) {
    t += cruise_time;
    b.add(t, base);
  }
  base.wheel_rate = 0.0;
  t += ramp_time;
  b.add(t, base);
  base.wheel_heading = straight;
  t += steer_time;
  b.add(t, base);
}

}  // namespace detail

//! Wheeled driving (DriveParameters). Fails with kWheelLimit if (v, omega) needs more than the wheel's
//! rate limit or steering range.
[[nodiscard]] inline Generated drive(const DriveParameters& p = {}, const RobotModel& model = {}) {
  using detail::finite_positive;
  if (!detail::stance_valid(p.stance) || !std::isfinite(p.v) || !std::isfinite(p.omega) ||
      !detail::finite_nonnegative(p.cruise_time) || !finite_positive(p.ramp_time) || !finite_positive(p.steer_time) ||
      !finite_positive(p.lift_time) || !p.lifted_foot.allFinite() || !detail::finite_nonnegative(p.foot_clearance)) {
    return detail::invalid("drive: speeds must be finite, times > 0 (cruise_time >= 0), lifted_foot finite, clearance >= 0");
  }
  robot::TricycleCommand<double> wheel;
  std::string message;
  if (!detail::wheel_command(model, p.stance, p.v, p.omega, wheel, message)) {
    Generated g = detail::invalid("drive: " + message);
    g.status = GeneratorStatus::kWheelLimit;
    return g;
  }
  KeyframeBuilder b(model);
  // Arms 2/3 lifted and the wheel contact fixed in the torso frame: alpha_i do not depend on the torso's
  // ground pose while driving, so the keyframes are built at the start pose.
  const KeyframeBuilder::State ground = b.home(p.stance);
  double t = 0.0;
  b.add(t, ground);
  const Eigen::Vector2d q4(p.stance.arm4_yaw, p.stance.arm4_pitch);
  const Eigen::Vector3d lifted2(p.lifted_foot.x(), -p.lifted_foot.y(), p.lifted_foot.z());
  detail::lift_feet(b, t, ground, lifted2, p.lifted_foot, p.foot_clearance, p.lift_time, true, q4);
  KeyframeBuilder::State lifted = ground;
  lifted.foot2 = KeyframeBuilder::to_ground(ground.pose, lifted2);
  lifted.foot3 = KeyframeBuilder::to_ground(ground.pose, p.lifted_foot);
  detail::drive_phase(b, t, lifted, wheel.steering, wheel.wheel_rate, p.steer_time, p.ramp_time, p.cruise_time);
  detail::lift_feet(b, t, ground, lifted2, p.lifted_foot, p.foot_clearance, p.lift_time, false, q4);
  return b.finish();
}

// ---------------------------------------------------------------------------------------------------------
// Wheeled-legged tripedal walking
// ---------------------------------------------------------------------------------------------------------

//! Wheeled-legged tripedal walking (Fig. 1(a), Exp. 2): Arms 2 and 3 step alternately (half a period apart)
//! while the wheel drives the body at v = step_length / period, turning at yaw rate omega with theta13.
//! Timeline: steer in (steer_time), speed up with both feet down (ramp_time), `cycles` gait cycles, slow down
//! with both feet down, steer out. In stance a foot is fixed on the ground (its footprint is where the home
//! posture puts it at mid-stance), so in the torso frame it moves backwards at the body speed; a swing lifts
//! it `clearance` nearly vertically, carries it over the apex `step_height` above the ground and sets it down.
struct WalkParameters {
  Stance stance{};
  double step_length = 0.10;  ///< distance between consecutive footprints of one foot = v period, m (> 0)
  double step_height = 0.04;  ///< apex of a swing above the ground, m (> clearance)
  double period = 1.2;        ///< gait cycle of one leg, s (> 0)
  double duty = 0.75;         ///< stance fraction of a cycle, in [0.55, 0.95] (> 0.5: one foot always down)
  int cycles = 3;             ///< gait cycles (steps of each leg), 1..100
  double omega = 0.0;         ///< yaw rate while walking, rad/s (steered with theta13)
  double ramp_time = 1.0;     ///< speed-up and slow-down, s (> 0)
  double steer_time = 0.5;    ///< steering in and out, s (> 0)
  double clearance = 0.01;    ///< lift before moving forward, m (>= 0, < step_height)
  double clearance_fraction = 0.2;  ///< fraction of the swing spent lifting (and lowering), in (0, 0.4]
  //! Keyframes per ramp (>= 1): the ramp's smoothstep is sampled, so the stance feet follow the body to
  //! within a fraction of a millimetre (docs/motion.md has the measured slip).
  int ramp_keyframes = 4;
};

//! The body motion of a walk or a drive: twist s(t) (v, omega), s the documented ramps.
struct BodyProfile {
  double v = 0.0;          ///< m/s
  double omega = 0.0;      ///< rad/s
  double ramp_up = 0.0;    ///< start of the speed-up, s
  double ramp_time = 1.0;  ///< s
  double ramp_down = 0.0;  ///< start of the slow-down, s

  //! s(t) in [0, 1].
  [[nodiscard]] double scale(double t) const noexcept {
    return detail::smoothstep((t - ramp_up) / ramp_time) - detail::smoothstep((t - ramp_down) / ramp_time);
  }
  //! Integral of s from 0 to t, s.
  [[nodiscard]] double integral(double t) const noexcept {
    return ramp_time * (detail::smoothstep_integral((t - ramp_up) / ramp_time) -
                        detail::smoothstep_integral((t - ramp_down) / ramp_time));
  }
  //! Pose of the passive axle midpoint A at time t from (0, 0, 0): (x, y, yaw) in closed form (an arc).
  [[nodiscard]] Eigen::Vector3d axle_pose(double t) const noexcept {
    const double u = integral(t);
    const double yaw = omega * u;
    const double s = v * u;  // arc length, m
    if (std::fabs(yaw) < 1e-9) return {s * (1.0 - yaw * yaw / 6.0), s * yaw / 2.0, yaw};
    const double r = v / omega;
    return {r * std::sin(yaw), r * (1.0 - std::cos(yaw)), yaw};
  }
};

//! The walking generator (WalkParameters). profile, when given, receives the body motion.
[[nodiscard]] inline Generated walk(const WalkParameters& p = {}, const RobotModel& model = {},
                                    BodyProfile* profile = nullptr) {
  using detail::finite_positive;
  using State = KeyframeBuilder::State;
  if (!detail::stance_valid(p.stance) || !finite_positive(p.step_length) || !finite_positive(p.period) ||
      !std::isfinite(p.duty) || p.duty < 0.55 || p.duty > 0.95 || p.cycles < 1 || p.cycles > 100 ||
      !std::isfinite(p.omega) || !finite_positive(p.ramp_time) || !finite_positive(p.steer_time) ||
      !detail::finite_nonnegative(p.clearance) || !std::isfinite(p.step_height) || !(p.step_height > p.clearance) ||
      !std::isfinite(p.clearance_fraction) || !(p.clearance_fraction > 0.0) || p.clearance_fraction > 0.4 ||
      p.ramp_keyframes < 1 || p.ramp_keyframes > 100) {
    return detail::invalid(
        "walk: step_length, period, ramp_time, steer_time > 0; duty in [0.55, 0.95]; cycles in 1..100; "
        "0 <= clearance < step_height; clearance_fraction in (0, 0.4]; ramp_keyframes in 1..100");
  }
  const double v = p.step_length / p.period;
  robot::TricycleCommand<double> wheel;
  std::string message;
  if (!detail::wheel_command(model, p.stance, v, p.omega, wheel, message)) {
    Generated g = detail::invalid("walk: " + message);
    g.status = GeneratorStatus::kWheelLimit;
    return g;
  }
  const double swing = (1.0 - p.duty) * p.period;
  const double t_walk = p.steer_time + p.ramp_time;  // first lift-off
  const double t_last_td = t_walk + (p.cycles - 1) * p.period + 0.5 * p.period + swing;
  BodyProfile body{v, p.omega, p.steer_time, p.ramp_time, t_last_td};
  const double t_end = t_last_td + p.ramp_time + p.steer_time;
  if (profile != nullptr) *profile = body;

  KeyframeBuilder b(model);
  const Stance& s = p.stance;
  // Torso pose at t: A's pose, the torso origin -passive_axle_x ahead of A along the heading.
  const auto pose_at = [&](double t) {
    const Eigen::Vector3d a = body.axle_pose(t);
    kinematics::TorsoPose<double> pose;
    pose.yaw = a.z();
    pose.x = a.x() - model.passive_axle_x * std::cos(a.z());
    pose.y = a.y() - model.passive_axle_x * std::sin(a.z());
    pose.height = s.height;
    return pose;
  };
  const Eigen::Vector3d home_b[2] = {Eigen::Vector3d(s.foot_x, -s.foot_y, -s.height),
                                     Eigen::Vector3d(s.foot_x, s.foot_y, -s.height)};
  // Swing k of leg j (0: Arm 2, 1: Arm 3) lifts off at lift_off(j, k) and touches down `swing` later.
  const auto lift_off = [&](int j, int k) { return t_walk + k * p.period + 0.5 * p.period * j; };
  // Footprint of leg j's stance number k (0: initial, cycles: final), ground frame.
  const auto footprint = [&](int j, int k) {
    double t_mid;
    if (k == 0) {
      t_mid = 0.0;
    } else if (k == p.cycles) {
      t_mid = t_end;
    } else {
      t_mid = 0.5 * (lift_off(j, k - 1) + swing + lift_off(j, k));
    }
    return KeyframeBuilder::to_ground(pose_at(t_mid), home_b[j]);
  };
  // Leg j's foot at time t, ground frame: on its footprint in stance, on the swing curve otherwise.
  const double c = p.clearance_fraction;
  const auto foot_at = [&](int j, double t) {
    for (int k = 0; k < p.cycles; ++k) {
      const double lo = lift_off(j, k);
      if (t > lo && t < lo + swing) {
        const double u = (t - lo) / swing;
        const Eigen::Vector3d a = footprint(j, k);
        const Eigen::Vector3d bb = footprint(j, k + 1);
        // Horizontal: 0 while lifting, smoothstep across, 1 while lowering; height: ramps to the clearance,
        // the apex at mid-swing. The keyframes sample it at u = 0, c, 1/2, 1 - c, 1.
        const double across = detail::smoothstep((u - c) / (1.0 - 2.0 * c));
        double z;
        if (u <= c) {
          z = p.clearance * u / c;
        } else if (u >= 1.0 - c) {
          z = p.clearance * (1.0 - u) / c;
        } else {
          const double w = (u - c) / (1.0 - 2.0 * c);  // 0..1 across the top
          z = p.clearance + (p.step_height - p.clearance) * std::sin(3.14159265358979323846 * w);
        }
        Eigen::Vector3d f = a + across * (bb - a);
        f.z() = z;
        return f;
      }
      if (t <= lo) return footprint(j, k);
    }
    return footprint(j, p.cycles);
  };

  // Keyframe times: steering, ramps (sampled), every swing's five events (the other foot is in stance
  // then, because duty > 0.5 and the legs are half a period apart), the end.
  std::vector<double> times;
  const auto push = [&times](double t) {
    if (t > times.back() + 1e-9) times.push_back(t);  // events that coincide (to rounding) are one keyframe
  };
  times.push_back(0.0);
  push(p.steer_time);
  for (int i = 1; i < p.ramp_keyframes; ++i) push(p.steer_time + p.ramp_time * i / p.ramp_keyframes);
  push(t_walk);
  const double events[5] = {0.0, c, 0.5, 1.0 - c, 1.0};
  for (int k = 0; k < p.cycles; ++k) {
    for (int j = 0; j < 2; ++j) {
      for (const double e : events) {
        push(lift_off(j, k) + e * swing);
      }
    }
  }
  for (int i = 1; i < p.ramp_keyframes; ++i) push(t_last_td + p.ramp_time * i / p.ramp_keyframes);
  push(t_last_td + p.ramp_time);
  push(t_end);

  const Eigen::Vector2d q4(s.arm4_yaw, s.arm4_pitch);
  for (const double t : times) {
    State st;
    st.pose = pose_at(t);
    st.wheel_contact = KeyframeBuilder::to_ground(st.pose, Eigen::Vector3d(s.wheel_x, 0.0, -s.height));
    const bool steered = t > 0.0 && t < t_end;
    st.wheel_heading = st.pose.yaw + (steered ? wheel.steering : 0.0);
    st.foot2 = foot_at(0, t);
    st.foot3 = foot_at(1, t);
    st.q4 = q4;
    st.wheel_rate = body.scale(t) * wheel.wheel_rate;
    if (!b.add(t, st)) break;
  }
  return b.finish();
}

// ---------------------------------------------------------------------------------------------------------
// Wheeled driving while grasping with Arms 2, 3 and 4
// ---------------------------------------------------------------------------------------------------------

//! Wheeled driving while grasping (Fig. 1(d), Exp. 3): Arms 2 and 3 take an object in front of the torso
//! from both sides, Arm 4 points at it, the robot drives (as drive()) and puts it down again.
//! Timeline: lift the feet and open them beside the object (reach_time; Arm 4 turns to the object meanwhile),
//! close on it (grasp_time), drive (steer, ramp, cruise, ramp, steer), open (grasp_time), feet back down.
struct DriveGraspParameters {
  Stance stance{};
  Eigen::Vector3d object = Eigen::Vector3d(0.28, 0.0, -0.14);  ///< object centre, torso frame, m (11 cm above the ground at home)
  double half_width = 0.15;   ///< half the object's width along y_B: the feet press at y = +-half_width, m (> 0)
  double opening = 0.04;      ///< extra half width of the open hands, m (>= 0)
  double reach_time = 2.0;    ///< s (> 0)
  double grasp_time = 1.0;    ///< s (> 0)
  double v = 0.15;            ///< m/s
  double omega = 0.0;         ///< rad/s
  double cruise_time = 3.0;   ///< s (>= 0)
  double ramp_time = 1.5;     ///< s (> 0)
  double steer_time = 0.5;    ///< s (> 0)
  double foot_clearance = 0.04;  ///< the feet first rise this much, m (>= 0)
};

[[nodiscard]] inline Generated drive_grasp(const DriveGraspParameters& p = {}, const RobotModel& model = {}) {
  using detail::finite_positive;
  using State = KeyframeBuilder::State;
  if (!detail::stance_valid(p.stance) || !p.object.allFinite() || !finite_positive(p.half_width) ||
      !detail::finite_nonnegative(p.opening) || !finite_positive(p.reach_time) || !finite_positive(p.grasp_time) ||
      !std::isfinite(p.v) || !std::isfinite(p.omega) || !detail::finite_nonnegative(p.cruise_time) ||
      !finite_positive(p.ramp_time) || !finite_positive(p.steer_time) || !detail::finite_nonnegative(p.foot_clearance)) {
    return detail::invalid("drive-grasp: object finite; half_width, times > 0; opening, cruise_time, clearance >= 0");
  }
  robot::TricycleCommand<double> wheel;
  std::string message;
  if (!detail::wheel_command(model, p.stance, p.v, p.omega, wheel, message)) {
    Generated g = detail::invalid("drive-grasp: " + message);
    g.status = GeneratorStatus::kWheelLimit;
    return g;
  }
  // Arm 4 points at the object: its end-effector on the sphere, along the shoulder -> object direction.
  const kinematics::PanTiltArm<double> arm4(model.body.arm4);
  const kinematics::IkResult<double, 2> aim = arm4.ik_direction(p.object - arm4.shoulder(), Eigen::Vector2d::Zero());
  if (aim.status != kinematics::IkStatus::kOk) {
    Generated g = detail::invalid("drive-grasp: Arm 4 cannot point at the object");
    g.status = GeneratorStatus::kUnreachable;
    g.arm = 4;
    g.ik_status = aim.status;
    return g;
  }
  KeyframeBuilder b(model);
  const State ground = b.home(p.stance);
  const auto hands = [&](double half) {
    State st = ground;
    st.foot2 = KeyframeBuilder::to_ground(ground.pose, p.object + Eigen::Vector3d(0.0, -half, 0.0));
    st.foot3 = KeyframeBuilder::to_ground(ground.pose, p.object + Eigen::Vector3d(0.0, half, 0.0));
    st.q4 = aim.q;
    return st;
  };
  const State open = hands(p.half_width + p.opening);
  const State closed = hands(p.half_width);
  const Eigen::Vector3d open2 = p.object + Eigen::Vector3d(0.0, -(p.half_width + p.opening), 0.0);
  const Eigen::Vector3d open3 = p.object + Eigen::Vector3d(0.0, p.half_width + p.opening, 0.0);
  double t = 0.0;
  b.add(t, ground);
  detail::lift_feet(b, t, ground, open2, open3, p.foot_clearance, p.reach_time, true, aim.q);
  t += p.grasp_time;
  b.add(t, closed);
  detail::drive_phase(b, t, closed, wheel.steering, wheel.wheel_rate, p.steer_time, p.ramp_time, p.cruise_time);
  t += p.grasp_time;
  b.add(t, open);
  detail::lift_feet(b, t, ground, open2, open3, p.foot_clearance, p.reach_time, false, aim.q);
  return b.finish();
}

// ---------------------------------------------------------------------------------------------------------
// Raising the torso to pick a bag with Arm 4, and lowering it
// ---------------------------------------------------------------------------------------------------------

//! Exp. 6: the torso rises on Arms 1-3 (contacts fixed), Arm 4 reaches over the bag's handle, goes down to it,
//! (the gripper closes: not a channel), lifts it, and the torso lowers to the home posture holding it.
//! Arm 4 is given by joint angles (theta41, theta42), rad: its points are on its sphere by construction.
struct PickBagParameters {
  Stance stance{};
  double raised_height = 0.32;  ///< m (> 0)
  double stand_time = 3.0;      ///< raising, and lowering, s (> 0)
  Eigen::Vector2d approach = Eigen::Vector2d(0.0, 0.35);  ///< Arm 4 above the handle, rad
  Eigen::Vector2d grasp = Eigen::Vector2d(0.0, 0.65);     ///< Arm 4 at the handle, rad
  Eigen::Vector2d lifted = Eigen::Vector2d(0.0, 0.15);    ///< Arm 4 holding the bag up, rad
  double reach_time = 2.0;      ///< rest -> approach, s (> 0)
  double grasp_time = 1.0;      ///< approach -> handle, and handle -> lifted, s (> 0)
  double hold_time = 1.0;       ///< at the handle while the gripper closes, s (> 0)
};

[[nodiscard]] inline Generated pick_bag(const PickBagParameters& p = {}, const RobotModel& model = {}) {
  using detail::finite_positive;
  using State = KeyframeBuilder::State;
  if (!detail::stance_valid(p.stance) || !finite_positive(p.raised_height) || !finite_positive(p.stand_time) ||
      !p.approach.allFinite() || !p.grasp.allFinite() || !p.lifted.allFinite() || !finite_positive(p.reach_time) ||
      !finite_positive(p.grasp_time) || !finite_positive(p.hold_time)) {
    return detail::invalid("pick-bag: heights and times > 0, Arm 4 angles finite");
  }
  KeyframeBuilder b(model);
  State st = b.home(p.stance);
  double t = 0.0;
  b.add(t, st);
  st.pose.height = p.raised_height;
  t += p.stand_time;
  b.add(t, st);
  st.q4 = p.approach;
  t += p.reach_time;
  b.add(t, st);
  st.q4 = p.grasp;
  t += p.grasp_time;
  b.add(t, st);
  t += p.hold_time;
  b.add(t, st);
  st.q4 = p.lifted;
  t += p.grasp_time;
  b.add(t, st);
  st.pose.height = p.stance.height;
  t += p.stand_time;
  b.add(t, st);
  return b.finish();
}

// ---------------------------------------------------------------------------------------------------------
// Composition
// ---------------------------------------------------------------------------------------------------------

//! The scenarios of `parts` one after the other, `gap` s apart (concatenate()). Fails on the first error.
[[nodiscard]] inline Generated sequence(const std::vector<Generated>& parts, double gap = 0.5) {
  Generated out;
  for (const Generated& part : parts) {
    if (!part.ok()) return part;
    if (out.scenario.empty()) {
      out.scenario = part.scenario;
      continue;
    }
    Scenario joined;
    const ConcatError e = concatenate(out.scenario, part.scenario, gap, joined, 1e-9);
    if (e != ConcatError::kNone) return detail::invalid("sequence: the parts do not join (gap < 0, or gap 0 and a jump)");
    out.scenario = std::move(joined);
  }
  if (out.scenario.empty()) return detail::invalid("sequence: no parts");
  return out;
}

//! The demo: stand up, stand down, walk (WalkParameters, 3 cycles), drive (DriveParameters), with 0.5 s holds.
[[nodiscard]] inline Generated demo(const RobotModel& model = {}) {
  WalkParameters walk_parameters;
  DriveParameters drive_parameters;
  drive_parameters.omega = 0.3;
  return sequence({stand_up({}, model), stand_down({}, model), walk(walk_parameters, model),
                   drive(drive_parameters, model)},
                  0.5);
}

}  // namespace arms::motion
