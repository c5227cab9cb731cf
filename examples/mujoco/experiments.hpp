// SPDX-License-Identifier: MIT
//! @file
//! The experiments of arms_sim (docs/simulation.md): each a scenario of the
//! motion generator (motion/generators.hpp) plus what the physics needs.
//! Adding one (the terrain experiments exp4, exp5, exp7) = one more builder here
//! and its name in kExperimentNames; the runner, the summary, the log and the
//! figures are shared.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "arms/motion.hpp"
#include "mujoco/exp5.hpp"
#include "mujoco/experiment.hpp"
#include "mujoco/terrain.hpp"

namespace arms::mujoco {

inline constexpr std::array<std::string_view, 7> kExperimentNames = {{"stand", "exp2", "exp3", "exp6", "exp4", "exp7", "exp5"}};

namespace detail {
//! The slip compensation of exp4 and exp3: the distance the wheel drives closed on a pose estimate of the torso.
//!
//! On a straight, unsteered course the plan moves the torso as the wheel rolls: x_plan - x0 =
//! r (theta_plan - theta_plan0) (x along the course, theta the wheel's angle command, r its radius). A wheel
//! that tracks its command and has slipped by s in all (exp4: the walk's feet and wheel, the braking; exp3: the
//! wheel while the held box is dragged off its block) leaves the torso
//! at x = x_plan + D - s when D / r is added to the command. D integrates the torso's error against the plan,
//! dD/dt = g(t) (x_plan - x_est) / tau = g(t) (s - D) / tau: first order, so D converges to s with time constant
//! tau whatever slipped before, the torso to its plan, and a slip that stops leaves D constant. It is closed on
//! the pose, not on the wheel's encoder (the encoder sees none of the slip). The gain g is a smoothstep from 0
//! to 1 over the drive's speed-up; D stops when the feet are set down (then the wheel must hold still): its speed
//! goes to 0 at the acceleration bound, a step in it would kick the wheel's PSMC.
//!
//! The friction cone bounds it. Driving down with the feet lifted, only the active wheel grips along the slope
//! (the passive wheels roll freely): it holds m g sin(theta) on its share of the normal load, 46 % at 10 deg,
//! so at friction 0.5 it uses 76 % of its cone at constant speed, and the wheel's torque ripple (its PSMC on
//! the quantized encoder, +-0.3 Nm, +-5 N at the rim) takes that to 94-98 %. A correction that asks the
//! wheel to brake harder while it slides makes it slide more (unbounded, the torso ran 11 cm down the slope).
//! So dD/dt is bounded by `max_speed` and its change by `max_acceleration`: on exp4's incline 1 cm/s and
//! 0.05 m/s^2 (0.6 N at the rim, 2 % of the wheel's cone at friction 0.5), so the correction never adds a
//! braking force of any size and takes up 1.5 cm per 1.5 s (the walk loses 1.75 cm at friction 0.5; the drive
//! is 5 s, the hold after it 1 s); on exp3's flat ground, where holding costs the wheel nothing and its cone
//! at friction 0.5 allows about 2 m/s^2, half the drive's speed and 0.15 m/s^2.
//!
//! The pose estimate stands for the robot's localization on the slope (visual or LiDAR odometry, or an external
//! tracker): the torso's position along the course at `rate_hz` with Gaussian noise of `sigma` m (--seed; seed
//! 0: none), held between samples with the plan's position at the same instant (against the plan now, the
//! estimate's age, up to 10 ms at the drive's 0.15 m/s, biased the correction by 0.75 mm on average); the
//! integration runs every trajectory period (in steps at the estimate's
//! rate, a 3 mrad step of the wheel's reference kicked its PSMC to half its torque).
struct SlipCompensation {
  double fade_start = 0.0, fade_time = 1.0, freeze = 1e9;  ///< run time, s
  double wheel_radius = 0.06;                               ///< m
  double tau = 0.5;                                         ///< the integrator's time constant, s
  double rate_hz = 100.0;                                   ///< the pose estimate's rate, Hz
  double sigma = 0.002;                                     ///< the pose estimate's noise, m (1 sigma)
  double max_speed = 0.01;                                  ///< the correction's speed bound, m/s
  double max_acceleration = 0.05;                           ///< the correction's acceleration bound, m/s^2
  Eigen::Matrix3d rotation_t = Eigen::Matrix3d::Identity();  ///< ground frame -> course frame
  std::mt19937_64 rng;
  std::normal_distribution<double> noise{0.0, 1.0};
  bool noisy = false, started = false;
  double x0 = 0.0, theta0 = 0.0, measured = 0.0, planned = 0.0, next_sample = 0.0, last_t = 0.0;
  double correction = 0.0, speed = 0.0;  ///< D, m, and its rate, m/s

  void seed(std::uint64_t s) {
    noisy = s != 0;
    rng.seed(s);
  }
  //! The correction to add to the wheel's angle command, rad, at run time t (s, called every trajectory
  //! period): `x` the torso's position along the course now (m, the physics' truth: the estimate is drawn from
  //! it at `rate_hz` and held), `wheel_command` the scenario's wheel angle command (rad, uncorrected).
  double update(double t, double x, double wheel_command) noexcept {
    if (!started) {
      x0 = x;
      theta0 = wheel_command;
      measured = planned = x0;
      last_t = t;
      started = true;
    }
    if (t >= next_sample) {  // a new pose estimate and the plan at its instant, held until the next
      next_sample += 1.0 / rate_hz;
      measured = x + (noisy ? sigma * noise(rng) : 0.0);
      planned = x0 + wheel_radius * (wheel_command - theta0);
    }
    const double dt = t - last_t;
    double target = 0.0;  // the correction's speed the error asks for, m/s
    if (t >= fade_start && t < freeze) {
      const double u = std::clamp((t - fade_start) / fade_time, 0.0, 1.0);
      target = u * u * (3.0 - 2.0 * u) * std::clamp((planned - measured) / tau, -max_speed, max_speed);
    }
    speed += std::clamp(target - speed, -max_acceleration * dt, max_acceleration * dt);  // after `freeze` to 0
    correction += speed * dt;
    last_t = t;
    return correction / wheel_radius;
  }
  //! update() on the torso's course position in `w`, added to `c`'s wheel angle.
  void apply(World& w, double t, robot::RobotCommand<double>& c) noexcept {
    c.wheel_angle += update(t, (rotation_t * w.torso_position()).x(), c.wheel_angle);
  }
};
}  // namespace detail

//! stand: stand up on Arms 1-3 from the resting pose, hold 2 s, stand down.
inline bool build_stand(const RunOptions&, Experiment& e, std::string& error) {
  e.name = "stand";
  motion::StandParameters p;
  const motion::Generated g = motion::sequence({motion::stand_up(p), motion::stand_down(p)}, 2.0);
  if (!g.ok()) {
    error = "stand scenario: " + g.message;
    return false;
  }
  e.scenario = g.scenario;
  e.stance = p.stance;
  e.planned_min_height = p.stance.height;
  return true;
}

//! exp2 (the paper's Exp. 2): wheeled-legged walking forward (3 cycles), walking while turning right
//! (theta13 steered with the gait of Arms 2 and 3, 3 cycles at -0.25 rad/s), then wheeled driving on
//! the active and passive wheels with Arms 2 and 3 lifted (0.3 m/s, 2 s cruise). The parts join at
//! rest in the home posture (sequence() with no gap: the walk's last keyframe is the drive's first).
inline bool build_exp2(const RunOptions&, Experiment& e, std::string& error) {
  e.name = "exp2";
  motion::WalkParameters forward;
  motion::WalkParameters turn;
  turn.omega = -0.25;
  motion::DriveParameters drive;
  drive.v = 0.3;
  drive.cruise_time = 2.0;
  const motion::Generated g = motion::sequence({motion::walk(forward), motion::walk(turn), motion::drive(drive)}, 0.0);
  if (!g.ok()) {
    error = "exp2 scenario: " + g.message;
    return false;
  }
  e.scenario = g.scenario;
  e.stance = forward.stance;
  e.planned_min_height = forward.stance.height;
  return true;
}

//! exp3 (the paper's Exp. 3): Arms 2, 3 and 4 take a bucket-sized free body (0.3 kg + --payload-kg,
//! 0.2 x 0.2 x 0.15 m) by squeezing it, contact friction only (no weld), then the robot drives forward
//! 0.15 m/s holding it and puts it down. The feet (Arms 2 and 3) are commanded 1.5 cm inside the object's
//! sides, so PSMC presses until its torque nears F: the torque-bounded grasp. The object rests on a
//! 4.5 cm block in front of the torso and behind the wheel, its centre 1 cm above the generator's grasp
//! height (0.11 m above the ground). Two choices the physics forced (docs/simulation.md):
//!  * grasping at or above the centre of a box resting on a fixed support lets the feet's friction hold
//!    the front of the robot up on the box: the wheel unloads and spins in place (seeds 2-4 and a 1 kg
//!    payload drove 35-96 % short). Grasping below the centre loads the wheel instead;
//!  * two point contacts leave the box free to swing about the line between them; the feet's pads get a
//!    torsional friction of 2 cm (a contact patch, MuJoCo's condim 4) instead of a point's 5 mm.
//!  * the squeezed box is dragged off its block (the box's friction on it 0.8): at the ground's friction 0.5
//!    with a 1 kg payload the wheel slipped at its friction cone for the first 1.7 s of the drive (the feet
//!    press the box onto the block, 24-42 N, so the drag is 19-32 N against the wheel's 22-25 N) and the
//!    robot drove 23-36 % short. The drive is closed on a pose estimate (detail::SlipCompensation, as
//!    exp4's) with the correction's speed up to half the drive's and 0.15 m/s^2: it makes the loss up once
//!    the box is off the block (0.668-0.675 m of 0.675 m at friction 0.5-1.2 with the 1 kg payload).
//! Carried: from the closed grasp to the release, the object's centre above 2 cm and within 0.15 m of
//! the feet's midpoint.
inline bool build_exp3(const RunOptions& o, Experiment& e, std::string& error) {
  e.name = "exp3";
  motion::DriveGraspParameters p;
  const double half = 0.10, height = 0.15, block = 0.045;
  p.object = Eigen::Vector3d(0.20, 0.0, -0.14);
  p.half_width = half + e.model.foot_radius - 0.015;  // the foot spheres' centres 1.5 cm inside the sides
  p.opening = 0.04;
  const motion::Generated g = motion::drive_grasp(p);
  if (!g.ok()) {
    error = "exp3 scenario: " + g.message;
    return false;
  }
  e.scenario = g.scenario;
  e.stance = p.stance;
  e.planned_min_height = p.stance.height;
  const double mass = 0.3 + o.payload_kg;
  const double block_friction = 0.8;
  const double torsional = 0.02;  // m: the feet's rubber pads (contact patch), see the comment above
  const double cz = block + 0.5 * height;  // resting on the block
  const double gx = p.object.x();          // ground frame = torso frame shifted by the home height at start
  char xml[1600];
  std::snprintf(xml, sizeof(xml),
                "<geom name=\"block\" type=\"box\" pos=\"%.6f 0 %.6f\" size=\"0.06 0.06 %.6f\" rgba=\"0.5 0.5 0.5 1\" "
                "contype=\"1\" conaffinity=\"3\" friction=\"%.6g 0.005 0.0001\"/>\n"
                "<body name=\"object\" pos=\"%.6f 0 %.6f\">\n<freejoint name=\"object\"/>\n"
                "<inertial pos=\"0 0 0\" mass=\"%.6f\" diaginertia=\"%.6g %.6g %.6g\"/>\n"
                "<geom name=\"object\" type=\"box\" size=\"%.6f %.6f %.6f\" rgba=\"0.2 0.6 0.3 1\" friction=\"0.8 %.6g 0.0001\" "
                "contype=\"1\" conaffinity=\"3\" condim=\"4\"/>\n</body>\n",
                gx, 0.5 * block, 0.5 * block, block_friction, gx, cz, mass, mass * (4 * half * half + height * height) / 12.0,
                mass * (4 * half * half + height * height) / 12.0, mass * 8 * half * half / 12.0, half, half, 0.5 * height, torsional);
  e.model.extra_worldbody = xml;
  e.has_object = true;
  e.object_body = "object";
  e.pickup_time = 1.0 + p.reach_time + p.grasp_time;  // lead-in + lift + close
  e.release_time = e.pickup_time + 2.0 * p.steer_time + 2.0 * p.ramp_time + p.cruise_time;
  auto slip = std::make_shared<detail::SlipCompensation>();
  slip->fade_start = e.pickup_time + p.steer_time;
  slip->fade_time = p.ramp_time;
  slip->freeze = e.release_time - p.steer_time;
  slip->max_speed = 0.5 * p.v;
  slip->max_acceleration = 0.15;
  slip->wheel_radius = robot::arms_arm1<double>().wheel_radius;
  slip->seed(o.seed);
  e.feedback = [slip](World& w, double t, robot::RobotCommand<double>& c) { slip->apply(w, t, c); };
  e.holder_distance = [](World& w) { return (w.body_position("object") - 0.5 * (w.site(1) + w.site(2))).norm(); };
  return true;
}

//! exp6 (the paper's Exp. 6): raise the torso with Arms 1-3, pick a bag (0.5 kg + --payload-kg, a
//! 0.10 x 0.05 x 0.16 m box with a handle, free body) from a 12 cm high stand beside the robot with Arm 4,
//! lower the torso holding it, then walk 3 cycles carrying it. The gripper is a weld constraint between
//! Arm 4's link and the bag, switched on at the grasp instant (half-way through the hold at the handle)
//! at the relative pose the two have then: no jump. Arm 4 reaches the handle sideways (theta41 = 90 deg:
//! its 0.25 m link cannot reach past the torso's front), then swings the bag up and forwards
//! (theta41 = 56 deg) so that it clears the stand when the torso is lowered.
inline bool build_exp6(const RunOptions& o, Experiment& e, std::string& error) {
  e.name = "exp6";
  constexpr double kHalfPi = 1.5707963267948966;
  motion::PickBagParameters p;
  p.approach = Eigen::Vector2d(kHalfPi, 0.2);
  p.grasp = Eigen::Vector2d(kHalfPi, 0.4);
  p.lifted = Eigen::Vector2d(kHalfPi - 0.6, 0.15);
  motion::WalkParameters w;
  w.stance.arm4_yaw = p.lifted[0];
  w.stance.arm4_pitch = p.lifted[1];
  const motion::Generated g = motion::sequence({motion::pick_bag(p), motion::walk(w)}, 0.0);
  if (!g.ok()) {
    error = "exp6 scenario: " + g.message;
    return false;
  }
  e.scenario = g.scenario;
  e.stance = p.stance;
  e.planned_min_height = p.stance.height;
  // The handle at Arm 4's end effector in the grasp pose, the torso raised (ground frame at the start).
  const kinematics::PanTiltArmd arm4(robot::arms_arm4<double>());
  const Eigen::Vector3d handle = arm4.fk(p.grasp) + Eigen::Vector3d(0.0, 0.0, p.raised_height);
  const double hx = 0.05, hy = 0.025, hz = 0.08, drop = 0.05;  // bag half sizes; handle above the bag's top
  const double bag_z = handle.z() - drop - hz;
  const double stand = bag_z - hz;  // the stand's top
  const double mass = 0.5 + o.payload_kg;
  char xml[2000];
  std::snprintf(xml, sizeof(xml),
                "<geom name=\"stand\" type=\"box\" pos=\"%.6f %.6f %.6f\" size=\"0.05 0.02 %.6f\" rgba=\"0.5 0.5 0.5 1\" "
                "contype=\"1\" conaffinity=\"3\"/>\n"
                "<body name=\"bag\" pos=\"%.6f %.6f %.6f\">\n<freejoint name=\"bag\"/>\n"
                "<inertial pos=\"0 0 0\" mass=\"%.6f\" diaginertia=\"%.6g %.6g %.6g\"/>\n"
                "<geom name=\"bag\" type=\"box\" size=\"%.6f %.6f %.6f\" rgba=\"0.6 0.2 0.2 1\" contype=\"1\" conaffinity=\"3\"/>\n"
                "<geom type=\"capsule\" fromto=\"%.6f 0 %.6f %.6f 0 %.6f\" size=\"0.008\" rgba=\"0.3 0.1 0.1 1\" "
                "contype=\"0\" conaffinity=\"0\"/>\n</body>\n",
                handle.x(), handle.y(), 0.5 * stand, 0.5 * stand, handle.x(), handle.y(), bag_z, mass,
                mass * (4 * hy * hy + 4 * hz * hz) / 12.0, mass * (4 * hx * hx + 4 * hz * hz) / 12.0,
                mass * (4 * hx * hx + 4 * hy * hy) / 12.0, hx, hy, hz, -0.04, hz + drop, 0.04, hz + drop);
  e.model.extra_worldbody = xml;
  e.model.extra_equality = "<weld name=\"gripper\" body1=\"arm4_link\" body2=\"bag\" active=\"false\"/>\n";
  e.has_object = true;
  e.object_body = "bag";
  const double grasp_instant = e.lead_in + p.stand_time + p.reach_time + p.grasp_time + 0.5 * p.hold_time;
  e.pickup_time = grasp_instant + 0.5 * p.hold_time + p.grasp_time;  // lifted off the stand
  e.reach_tolerance = 0.2;
  e.camera_azimuth = 225.0;  // from the front left: the bag's side
  e.holder_distance = [](World& wd) { return (wd.body_position("bag") - wd.site(3)).norm(); };
  auto done = std::make_shared<bool>(false);
  e.hook = [grasp_instant, done](World& wd, double t) {
    if (!*done && t >= grasp_instant) {
      *done = wd.activate_weld("gripper", "arm4_link", "bag");
    }
  };
  return true;
}

namespace detail {
//! Fails (error set) when `scenario` is not statically stable with motion::kRequiredStabilityMargin,
//! gravity along `gravity` (torso frame, stability.hpp's "On an incline").
inline bool require_stability(const motion::Scenario& scenario, const Eigen::Vector3d& gravity, const char* name,
                              std::string& error) {
  const motion::RobotModel model;
  motion::StabilityOptions so;
  so.gravity = gravity;
  const motion::StabilityReport r = motion::check_stability(scenario, model, robot::arms_mass_properties(model.body), so);
  if (r.ok()) return true;
  char buf[200];
  std::snprintf(buf, sizeof(buf), "%s scenario: statically unstable (margin %.3f m < %.3f m at t = %.2f s)", name,
                r.worst_margin, motion::kRequiredStabilityMargin, r.worst_time);
  error = buf;
  return false;
}

//! The ground friction a drive down an incline needs, by the friction cone of the active wheel: with the feet
//! lifted it is the only contact that grips along the slope (the passive wheels roll freely). Sampled at scenario
//! time t (on the drive, feet lifted): the centre of mass of the commanded posture (motion::StabilityChecker),
//! the weight's line through it on the ground plane (gravity turned by the slope theta towards the passive
//! wheels), and the wheel's share of the normal load on the tricycle of the wheel's contact and the passive axle:
//! share = (x_weight - x_axle) / (x_wheel - x_axle). The wheel must hold m g sin(theta) plus m a_max braking on
//! share m g cos(theta): mu >= (sin(theta) + a_max / g) / (share cos(theta)). (Left out: the braking shifts the
//! zero-moment point downhill by h a / g, about 5 mm, which lowers the share by 1 %, inside exp4's margin.)
//! Also returns the share. NaN when the weight's line is not between the axle and the wheel.
inline double drive_friction_needed(const motion::Scenario& scenario, double t, double theta, double a_max,
                                    double* share_out = nullptr) {
  const motion::RobotModel model;
  const robot::MassProperties masses = robot::arms_mass_properties(model.body);
  motion::StabilityOptions so;
  so.gravity = Eigen::Vector3d(-std::sin(theta), 0.0, -std::cos(theta));
  motion::StabilityChecker checker(model, masses, so);
  motion::Samplerd sampler(scenario);
  const robot::RobotCommand<double> c = sampler.sample(t).command;
  const motion::StabilitySample sample = checker.evaluate(c, t);
  const double h = model.body.arm1.wheel_radius - c.arm1.position.z();
  const Eigen::Vector2d weight = motion::weight_line_on_ground(sample.com, h, so.gravity);
  const double axle = masses.passive.axle_x, wheel = c.arm1.position.x();
  const double share = (weight.x() - axle) / (wheel - axle);
  if (share_out != nullptr) *share_out = share;
  if (!(share > 0.0 && share < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return (std::sin(theta) + a_max / 9.81) / (share * std::cos(theta));
}
//! exp4's drive down with the feet on the ground: the feet's press closed on the wheel's torque. The sliding feet
//! brake by mu N_feet; the wheel takes up the difference to m g sin(theta) within its cone, braking (torque > 0) or
//! pushing (< 0). The press that balances the two depends on the friction, the slope and the mass, so it is not
//! planned but regulated: while the robot drives at its cruise speed, the extra press d integrates the wheel's
//! torque, dd/dt = gain tau (braking: press harder, the feet take more of the brake; pushing: less), bounded to
//! +-`max_extra` and `max_rate`, held before the cruise (at rest the feet's static friction holds, the torque says
//! nothing about the sliding balance) and after it back to at least the planned press at `max_rate` (left lower,
//! the passive wheels took the load back at rest and the robot slid 3 cm down at friction 0.5, masses x0.8). About
//! 1.8 Nm per mm of press (0.5 mm moved the feet's share of the 12.5 kg robot's load by 25 % at 15 deg: at friction
//! 0.5, 15 N more brake, 0.9 Nm at the wheel's rim), so the gain 2.4 mm/(Nm s) settles with a time constant of about
//! 0.25 s. The torque is the wheel's servo command, which the robot's controller has.
struct PressControl {
  double start = 0.0, stop = 0.0;  ///< run time of the cruise, s
  double gain = 2.4e-3;            ///< m / (N m s)
  double max_extra = 0.0005;       ///< m
  double max_rate = 0.002;         ///< m/s
  double extra = 0.0, last_t = 0.0;
  int wheel = -1;  ///< the wheel's actuator

  //! The extra press, m, at run time t (s, called every trajectory period), `wheel_torque` the wheel's servo
  //! command now (N m, > 0 braking against the slope).
  double update(double t, double wheel_torque) noexcept {
    const double dt = t - last_t;
    last_t = t;
    if (t > start && t < stop && std::isfinite(wheel_torque)) {
      const double rate = std::clamp(gain * wheel_torque, -max_rate, max_rate);
      extra = std::clamp(extra + rate * dt, -max_extra, max_extra);
    } else if (t >= stop && extra < 0.0) {
      extra = std::min(0.0, extra + max_rate * dt);  // at rest the planned press holds (it unloads the passive wheels)
    }
    return extra;
  }
  //! update() on the wheel's command in `w`, the feet of `c` pressed by it.
  void apply(World& w, double t, robot::RobotCommand<double>& c) noexcept {
    if (wheel < 0) wheel = mj_name2id(w.model(), mjOBJ_ACTUATOR, "theta_w");
    const double d = update(t, wheel >= 0 ? w.data()->ctrl[wheel] : 0.0);
    c.arm2.z() -= d;
    c.arm3.z() -= d;
  }
};

//! `s` with the feet of Arms 2 and 3 pressed `press` m into the ground wherever they stand on it (their command
//! at the wheel's contact height, torso frame).
inline motion::Scenario press_stance_feet(const motion::Scenario& s, double press) {
  motion::Scenario out;
  for (motion::Keyframe k : s.keyframes()) {
    const double ground = k.value[motion::channel::kArm1 + 2] - robot::arms_arm1<double>().wheel_radius;
    for (const std::size_t arm : {motion::channel::kArm2, motion::channel::kArm3}) {
      if (std::fabs(k.value[arm + 2] - ground) < 1e-9) k.value[arm + 2] -= press;
    }
    (void)out.add(k);
  }
  return out;
}
}  // namespace detail

//! exp4 (the paper's Exp. 4): up a slope by wheeled-legged walking (5 cycles), down it again backwards at 0.15 m/s
//! (the walked distance). The slope (--slope-deg, 0-15, default 10) is the whole floor: a plane through the start
//! rising along the course's x, the robot starting on it, its torso parallel to it. In the incline's frame the
//! scenario is the flat-ground one (feet and wheel on the plane, the torso's attitude the slope's): only gravity
//! turns, by the slope, towards the foot of the slope. Static stability is checked with gravity so turned (the
//! weight's line through the support polygon on the incline). Not modelled: the transitions from level ground onto
//! the slope and off it at the top (edges the planar model does not have). Passing adds: the torso reaches 85 % of
//! the climb (the top) and ends within 15 % of it from the start (the bottom).
//!
//! Only the active wheel (braked by its servo) and the feet grip along the slope: the two passive wheels roll
//! freely. The planner knows the incline and the ground's friction and picks one of two modes by the friction cone
//! (the `terrain` key names it):
//!  * **drive**, the paper's: the walk in the home stance, then wheeled driving down with Arms 2 and 3 lifted. The
//!    wheel alone then holds the robot on its share of the load (detail::drive_friction_needed: 0.43 at 10 deg,
//!    0.68 at 15), chosen when the friction is at least kFrictionMargin times that.
//!  * **legs**, below it: the legs press down and carry what the passive wheels would. The walk's stance is
//!    narrower (feet at |y_B| 0.12 m, not 0.20) and its feet are commanded 2 mm into the ground wherever they stand:
//!    the servos' stiffness then lifts part of the torso off the passive wheels (standing at 15 deg their share
//!    falls from 45 % to 12 %, measured), and in a swing, when the support is the wheel, the stance foot and the
//!    swing side's passive wheel, that wheel's share (the statics of three contacts, no press changes it) is the
//!    weight line's distance from the line through the other two over its own: smaller the nearer the stance foot
//!    is to the middle (MuJoCo's contact forces at 15 deg: 45-48 % with the feet at 0.20 m, 37-38 % at 0.12), so
//!    the grip needs tan(theta) / 0.62 = 0.43 at 15 deg, not 0.50. The way down is driving with the feet on the
//!    ground, pressed 0.5 mm (at 15 deg and friction 0.5 the feet carry 59 % of the load, the wheel 21 %, the
//!    passive wheels 20 %, measured): the sliding feet brake by mu N_feet against m g sin(theta), the wheel takes
//!    up the difference within its cone, and the press is closed on the wheel's torque (detail::PressControl) so
//!    that the feet's brake balances the slope at any friction and mass (planned, at friction 0.65-0.74 the feet
//!    braked harder than the slope pulls and the wheel, pushing, stalled 23-31 cm short). So the robot holds as
//!    long as mu >= tan(theta) on the gripping contacts (0.27 at 15 deg); with the feet lifted at friction 0.5 it
//!    slid from the first instant. kFrictionMargin times tan(theta) plus the ramps' deceleration is checked (0.32
//!    at 15 deg): nothing in the stated ranges is refused.
//! The drive down is closed on a pose estimate in both modes (detail::SlipCompensation): open loop, the torso ends
//! down the slope of its start by what the wheel and the feet slipped (2.8 cm at friction 0.5, 10 deg, against the
//! 2 cm the net distance allows).
inline bool build_exp4(const RunOptions& o, Experiment& e, std::string& error) {
  e.name = "exp4";
  const double slope_deg = std::isnan(o.slope_deg) ? 10.0 : o.slope_deg;
  const double th = slope_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Vector3d gravity(-std::sin(th), 0.0, -std::cos(th));
  motion::WalkParameters up;
  up.cycles = 5;
  motion::DriveParameters down;
  down.v = -0.15;
  // The steering does not change on this straight course: the steer-out is a 1 s hold on the wheel, in which the
  // slip compensation takes up the braking's slip (4 of its time constants).
  down.steer_time = 1.0;
  const auto build_drive = [&](motion::Generated& walked, motion::Generated& g) {
    walked = motion::walk(up);
    if (!walked.ok()) return walked.message;
    down.stance = up.stance;
    const std::vector<PlannedPose> path = plan_path(walked.scenario, motion::RobotModel{}, up.stance);
    const double climb = path.back().x - path.front().x;
    down.cruise_time = std::max(0.0, climb / -down.v - down.ramp_time);  // each smoothstep ramp covers v ramp_time / 2
    g = motion::sequence({walked, motion::drive(down)}, 0.0);
    return g.ok() ? std::string() : g.message;
  };
  motion::Generated walked, g;
  std::string message = build_drive(walked, g);
  if (!message.empty()) {
    error = "exp4 scenario: " + message;
    return false;
  }
  const std::vector<PlannedPose> walk_path = plan_path(walked.scenario, motion::RobotModel{}, up.stance);
  const double climb = walk_path.back().x - walk_path.front().x;
  // The friction cone of the drive down with the feet lifted (detail::drive_friction_needed), sampled mid-cruise;
  // the smoothstep ramps' peak acceleration is 1.5 |v| / ramp_time. Driven so at kFrictionMargin times it or more:
  // at 1.03-1.06 times (15 deg at friction 0.7, 11 deg at 0.5 with masses x0.8) the wheel slid 2-6 cm, its torque
  // rippling by +-0.3 Nm (its PSMC on the quantized encoder) on the 1.1 Nm it holds at 10 deg.
  constexpr double kFrictionMargin = 1.1;
  const double t_walk = walked.scenario.end_time() - walked.scenario.start_time();
  const double t_cruise =
      g.scenario.start_time() + t_walk + down.lift_time + down.steer_time + down.ramp_time + 0.5 * down.cruise_time;
  double share = 0.0;
  const double a_max = 1.5 * std::fabs(down.v) / down.ramp_time;
  const double mu_drive = detail::drive_friction_needed(g.scenario, t_cruise, th, a_max, &share);
  const bool legs = !(o.friction >= kFrictionMargin * mu_drive);
  // legs: the grip of the wheel and the feet, the passive wheels unloaded: mu >= tan(theta) + a_max / (g cos(theta)).
  const double mu_legs = std::tan(th) + a_max / (9.81 * std::cos(th));
  constexpr double kWalkPress = 0.002, kDragPress = 0.0005;  // m: the feet commanded into the ground (see above)
  double t_drag = 0.0;                                       // legs: the drive's start, scenario time after the walk
  if (legs) {
    if (!(o.friction >= kFrictionMargin * mu_legs)) {
      char buf[320];
      std::snprintf(buf, sizeof(buf),
                    "exp4 scenario: the ground's friction %g cannot hold the robot on %g deg: with the passive wheels "
                    "unloaded the wheel and the feet need friction %.2f (%.2f with the margin %.1f)",
                    o.friction, slope_deg, mu_legs, kFrictionMargin * mu_legs, kFrictionMargin);
      error = buf;
      return false;
    }
    up.stance.foot_y = 0.12;
    message = build_drive(walked, g);  // the walk in the narrow stance (its distance is the home stance's)
    if (!message.empty()) {
      error = "exp4 scenario: " + message;
      return false;
    }
    // The drive with the feet on the ground: the home posture, the wheel's phases as drive()'s, a 1 s hold.
    const motion::RobotModel model;
    motion::KeyframeBuilder b(model);
    const motion::KeyframeBuilder::State ground = b.home(up.stance);
    robot::TricycleCommand<double> wheel;
    if (!motion::detail::wheel_command(model, up.stance, down.v, 0.0, wheel, message)) {
      error = "exp4 scenario: " + message;
      return false;
    }
    double t = 0.0;
    b.add(t, ground);
    motion::detail::drive_phase(b, t, ground, wheel.steering, wheel.wheel_rate, down.steer_time, down.ramp_time,
                                down.cruise_time);
    b.add(t + 1.0, ground);
    const motion::Generated drag = b.finish();
    if (!drag.ok()) {
      error = "exp4 scenario: " + drag.message;
      return false;
    }
    // 1 s between the two presses (the walk's ends at rest in the home posture, the drive's starts there).
    constexpr double kGap = 1.0;
    motion::Scenario both;
    const motion::Scenario walk_pressed = detail::press_stance_feet(walked.scenario, kWalkPress);
    const motion::Scenario drag_pressed = detail::press_stance_feet(drag.scenario, kDragPress);
    const motion::ConcatError joined = motion::concatenate(walk_pressed, drag_pressed, kGap, both);
    if (joined != motion::ConcatError::kNone) {
      error = "exp4 scenario: the walk and the drive do not join";
      return false;
    }
    g.scenario = both;
    t_drag = t_walk + kGap;
  }
  if (!detail::require_stability(g.scenario, gravity, "exp4", error)) return false;
  e.scenario = g.scenario;
  e.stance = up.stance;
  e.planned_min_height = up.stance.height;
  e.model.floor_rotation = Eigen::AngleAxisd(-th, Eigen::Vector3d::UnitY()).toRotationMatrix();
  char buf[240];
  if (legs) {
    std::snprintf(buf, sizeof(buf),
                  "slope %g deg (an incline rising along x, %.3f m climbed on it; down with the feet on the ground: "
                  "friction %g < %.2f the drive with them lifted needs, %.2f the legs' grip does)",
                  slope_deg, climb, o.friction, kFrictionMargin * mu_drive, mu_legs);
  } else {
    std::snprintf(buf, sizeof(buf),
                  "slope %g deg (an incline rising along x, %.3f m climbed on it; the drive down needs friction %.2f)",
                  slope_deg, climb, mu_drive);
  }
  e.terrain = buf;
  e.reach_x = 0.85 * climb;
  e.end_x_max = 0.15 * climb;
  // The slip compensation acts while the wheel drives down: faded in over the speed-up, frozen when the feet are
  // set down or, legs, at the drive's end (run time: the lead-in, the walk, the feet lifted or the gap, the steer-in).
  auto slip = std::make_shared<detail::SlipCompensation>();
  slip->fade_start = e.lead_in + (legs ? t_drag : t_walk + down.lift_time) + down.steer_time;
  slip->fade_time = down.ramp_time;
  slip->freeze = slip->fade_start + 2.0 * down.ramp_time + down.cruise_time + down.steer_time;
  slip->wheel_radius = robot::arms_arm1<double>().wheel_radius;
  slip->rotation_t = e.model.floor_rotation.transpose();
  slip->seed(o.seed);
  if (legs) {
    // The feet brake too, so the wheel's cone is not all that holds the robot: the correction may be faster (a
    // steady speed costs the sliding feet no force; the acceleration bound stays), to take up the walk's slip,
    // 5.3 cm at 15 deg, friction 0.5 and masses x1.2, within the 2.7 s cruise.
    slip->max_speed = 0.03;
    auto press = std::make_shared<detail::PressControl>();
    press->start = slip->fade_start + down.ramp_time;
    press->stop = press->start + down.cruise_time;
    e.feedback = [slip, press](World& w, double t, robot::RobotCommand<double>& c) {
      slip->apply(w, t, c);
      press->apply(w, t, c);
    };
  } else {
    e.feedback = [slip](World& w, double t, robot::RobotCommand<double>& c) { slip->apply(w, t, c); };
  }
  return true;
}

namespace detail {
//! A footprint near x that keeps the foot sphere off the step's edge region [x_step - 0.04, x_step + 0.05].
inline double footprint(double x, const StepLawn& g) {
  if (x > g.x_step - 0.04 && x < g.x_step + 0.05) return x < g.x_step + 0.005 ? g.x_step - 0.04 : g.x_step + 0.05;
  return x;
}
//! Crawls (the static wheeled-legged walk, terrain.hpp) to torso x = target: moves of at most 0.1 m, each
//! followed by a step of Arm 3's and Arm 2's feet to the home footprint (away from the step's edge).
inline void crawl(TerrainPlanner& p, const StepLawn& g, double target, double foot_x) {
  for (int i = 0; i < 100 && std::fabs(target - p.torso_x()) > 1e-9; ++i) {
    const double d = std::clamp(target - p.torso_x(), -0.1, 0.1);
    p.move(d, 0.6, false);
    const double f = footprint(p.torso_x() + foot_x, g);
    if (std::fabs(f - p.state().foot3.x()) > 0.01) p.step_foot(3, f, 0.6);
    if (std::fabs(f - p.state().foot2.x()) > 0.01) p.step_foot(2, f, 0.6);
  }
}
}  // namespace detail

//! exp7 (the paper's Exp. 7): drive to a step (--step-mm, 40-80, default 80), step over it by pulling
//! Arm 1's wheel up onto it and lifting the torso (on Arms 1-3) over its edge, walk across the plateau and
//! up a sloped lawn (--slope-deg, 0-10, default 8), come back down the lawn and the plateau by wheeled
//! driving, down the step the way it went up, and drive back to the starting side. Planned with the
//! terrain known (terrain.hpp): the torso level on the step and the plateau, pitched with the lawn on it,
//! its height set by the passive wheels on the terrain, the wheel and the feet on the terrain's heights,
//! static stability over the planned support contacts with the stated margin at every sample. Passing adds: the torso gets 0.1 m onto the lawn (x_lawn + 0.1)
//! and ends with the wheel on the starting side of the step.
inline bool build_exp7(const RunOptions& o, Experiment& e, std::string& error) {
  e.name = "exp7";
  const double step = (std::isnan(o.step_mm) ? 80.0 : o.step_mm) * 1e-3;
  const double slope_deg = std::isnan(o.slope_deg) ? 8.0 : o.slope_deg;
  StepLawn g;
  g.height = step;
  g.slope = slope_deg * 3.14159265358979323846 / 180.0;
  const motion::Stance stance;
  const double r = robot::arms_arm1<double>().wheel_radius;
  const double approach = 0.30;  // driven to the step, m
  // The numbers below are set by the reach of the arms (their workspaces at these heights): Arm 1's
  // wheel reaches x_B 0.40-0.52 m at the home height, 0.50-0.54 m 8 cm higher; a leg's knee folds to its
  // limit when its foot is within about 14-16 cm below the torso near the hip (x_B 0-0.13 m).
  const double x0 = approach;                 // the torso where the wheel is lifted
  // The step-up is planned with the passive wheels touching the face (torso x_step + 0.10, the feet 5.5 cm
  // past the edge), 1 cm further on than the way down. The crawl gets there within 1-4 mm (the wheel rolls
  // without slip: terrain.hpp "Rolling"). With the 2-4 cm it lost before, planned at the face, the feet
  // landed on the edge at mass x0.9 and seed 3 and slid off as the rear rose; planned 1 cm into the face,
  // the passive wheels stopped against it, the torso 1.1 cm short of the plan for the rest of the course.
  const double kTouch = 0.01;
  g.x_step = x0 + stance.wheel_x + 0.07;      // the wheel's contact 7 cm before the face
  g.x_lawn = g.x_step + 0.72;
  TerrainPlanner p(g, stance);
  // Drive to the step.
  p.lift_feet(true, 1.0);
  p.move(approach, 3.0, true);
  p.lift_feet(false, 1.0);
  // Pull Arm 1's wheel up onto the step: the feet ahead of the centre of mass (support: the feet and the
  // passive wheels), the torso pitched 0.15 rad nose-up about the passive wheels lifts the wheel with
  // Arm 1's posture kept (Arm 1 alone cannot: theta11's limit), the wheel moved over the plateau
  // (x_B 0.52 m, 0.21 m below the torso) and set down on it about 4 cm past the edge as the torso levels.
  const double ahead = 0.19, pitch = 0.15;
  p.step_foot(3, x0 + ahead, 0.8);
  p.step_foot(2, x0 + ahead, 0.8);
  p.pitch_up(pitch, 1.5, true);
  const Eigen::Vector3d lifted_b = motion::KeyframeBuilder::to_torso(p.state().pose, p.state().wheel_contact);
  p.wheel_to(motion::KeyframeBuilder::to_ground(p.state().pose, Eigen::Vector3d(0.52, 0.0, -0.21)), 1.0);
  p.pitch_up(0.0, 1.5, false, p.wheel_on_ground(p.state().wheel_contact.x()));
  p.step_foot(3, x0 + stance.foot_x, 0.8);
  p.step_foot(2, x0 + stance.foot_x, 0.8);
  // Crawl to the face, the feet kept on the lower ground (at most 4 cm before the face), until the
  // passive wheels touch it (torso x_step + 0.10; 1 cm before it on the way down): the feet then behind
  // the hips (x_B -0.14 m). Step the feet up onto the step 5.5 cm past its edge (4.5 cm on the way down),
  // behind the hips and the centre of mass (x_B -0.045 m), the torso pitched 0.1 rad nose-up about the passive wheels: it raises the hips 2-3 cm, which
  // keeps the knees off their fold limit at the top of the swing (level, the feet landed short, on the
  // edge, and slid off it when the torso rose). Then lift the rear on Arms 1-3 (the support the wheel and
  // the feet, the centre of mass between them) until the passive wheels are 1.5 cm above the plateau,
  // carry the torso 0.13 m over the edge with the wheel rolling along (Arm 1 keeps its reach), set the
  // passive wheels down on the plateau.
  const double at_face = g.x_step + 0.09 + kTouch, over = g.x_step + 0.22, at_face_back = g.x_step + 0.09;
  const double lifted_height = step + 0.265;
  const double foot_up = g.x_step + 0.045 + kTouch, foot_back = g.x_step + 0.045, foot_down = g.x_step - 0.04;
  const double pitch_feet = 0.1 * std::clamp((step - 0.04) / 0.04, 0.0, 1.0);
  const auto crawl_low = [&](double target) {  // the crawl, the feet on the lower ground
    for (int i = 0; i < 100 && std::fabs(target - p.torso_x()) > 1e-9; ++i) {
      p.move(std::clamp(target - p.torso_x(), -0.1, 0.1), 0.6, false);
      const double f = std::min(detail::footprint(p.torso_x() + stance.foot_x, g), foot_down);
      if (std::fabs(f - p.state().foot3.x()) > 0.01) p.step_foot(3, f, 0.6);
      if (std::fabs(f - p.state().foot2.x()) > 0.01) p.step_foot(2, f, 0.6);
    }
  };
  crawl_low(at_face);
  p.pitch_up(pitch_feet, 1.0, false, p.state().wheel_contact);
  p.swing(3, p.foot_on_ground(foot_up, p.state().foot3.y()), 1.0, 0.02);
  p.swing(2, p.foot_on_ground(foot_up, p.state().foot2.y()), 1.0, 0.02);
  p.pitch_up(0.0, 1.0, false, p.state().wheel_contact);
  p.shift_torso(at_face, lifted_height, 1.5);
  p.carry(over - at_face, lifted_height, 2.0);
  p.shift_torso(over, p.rest_height(over), 1.0);
  p.step_foot(3, over + stance.foot_x, 0.8);
  p.step_foot(2, over + stance.foot_x, 0.8);
  const double carry_dx = p.state().wheel_contact.x() - p.torso_x();
  p.roll_wheel(0.45 - carry_dx, 0.8);  // Arm 1 back to x_B 0.45 m, mid-reach
  // Walk across the plateau and up the lawn until the passive wheels are 0.1 m onto it, the torso
  // pitched with the terrain between the passive wheels and the wheel (level, theta11 reaches its limit
  // on the lawn and the robot slid back and fell).
  p.follow_slope(true);
  const double top = g.x_lawn + 0.25;
  detail::crawl(p, g, top, stance.foot_x);
  // Back down the lawn and the plateau by wheeled driving (Arms 2 and 3 lifted).
  p.lift_feet(true, 1.0);
  p.move(over - top, 5.0, true);
  p.lift_feet(false, 1.0);
  p.follow_slope(false);
  // Down the step the way it went up, in reverse.
  p.roll_wheel(carry_dx - (p.state().wheel_contact.x() - p.torso_x()), 0.8);
  p.step_foot(3, foot_back, 1.0);
  p.step_foot(2, foot_back, 1.0);
  p.shift_torso(over, lifted_height, 1.0);
  p.carry(at_face_back - over, lifted_height, 2.0);
  p.shift_torso(at_face_back, p.rest_height(at_face_back), 1.5);
  p.pitch_up(pitch_feet, 1.0, false, p.state().wheel_contact);
  p.swing(3, p.foot_on_ground(foot_down, p.state().foot3.y()), 1.0, 0.02);
  p.swing(2, p.foot_on_ground(foot_down, p.state().foot2.y()), 1.0, 0.02);
  p.pitch_up(0.0, 1.0, false, p.state().wheel_contact);
  crawl_low(x0);
  // Arm 1's wheel down the step the way it went up.
  p.step_foot(3, x0 + ahead, 0.8);
  p.step_foot(2, x0 + ahead, 0.8);
  p.pitch_up(pitch, 1.5, true);
  p.wheel_to(motion::KeyframeBuilder::to_ground(p.state().pose, lifted_b), 1.0);
  p.pitch_up(0.0, 1.5, false, p.wheel_on_ground(p.state().wheel_contact.x()));
  p.step_foot(3, x0 + stance.foot_x, 0.8);
  p.step_foot(2, x0 + stance.foot_x, 0.8);
  // Drive back past the start.
  p.lift_feet(true, 1.0);
  p.move(-0.3 - approach, 4.0, true);
  p.lift_feet(false, 1.0);
  if (!p.ok()) {
    error = "exp7 scenario: " + p.message();
    return false;
  }
  double margin = 0.0;
  if (!finish_terrain_plan(p, "exp7", stance, g.mjcf(o.friction), e, margin, error)) return false;
  // PSMC's M for the legs' load: with Arm 1's wheel lifted (onto the step and down it) the feet carry the
  // front, up to 80 % of the robot, about 5 kg per leg, 0.14 m ahead of the hip: 5 x 0.14^2 = 0.1 kg m^2
  // at the hip pitch (theta22/32), 4 x the library's 0.025 (Arm 1's case, Experiment::psmc_inertia). With
  // the library's M the legs rang there in a 3-4 Hz limit cycle at F (theta22/32), the passive wheels
  // bouncing and the feet sliding at up to 20 N (friction 0.5: the torso 2.5 cm back, the rear never
  // lifted). The hip roll and the knee at 2 x (0.1, 0.05 kg m^2): no motor saturates there then; the knee
  // at 0.1 saturates through its series spring.
  e.psmc_inertia = {{0.2, 0.2, 0.0, 0.1, 0.1, 0.05, 0.1, 0.1, 0.05, 0.0, 0.0, 0.0}};
  char buf[200];
  std::snprintf(buf, sizeof(buf), "step %g mm at x = %.2f m, plateau %.2f m, lawn %g deg (stability margin %.3f m)",
                step * 1e3, g.x_step, g.x_lawn - g.x_step, slope_deg, margin);
  e.terrain = buf;
  e.reach_x = g.x_lawn + 0.1;
  e.end_x_max = g.x_step - stance.wheel_x - r - 0.02;
  return true;
}

//! Builds experiment `o.experiment`; false and `error` when unknown or its scenario fails.
inline bool build_experiment(const RunOptions& o, Experiment& e, std::string& error) {
  if (o.experiment == "stand") return build_stand(o, e, error);
  if (o.experiment == "exp2") return build_exp2(o, e, error);
  if (o.experiment == "exp3") return build_exp3(o, e, error);
  if (o.experiment == "exp6") return build_exp6(o, e, error);
  if (o.experiment == "exp4") return build_exp4(o, e, error);
  if (o.experiment == "exp7") return build_exp7(o, e, error);
  if (o.experiment == "exp5") return build_exp5(o, e, error);
  error = "unknown experiment '" + o.experiment + "'";
  return false;
}

}  // namespace arms::mujoco
