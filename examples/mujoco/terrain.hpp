// SPDX-License-Identifier: MIT
//! @file
//! Terrain for arms_sim's exp7 (experiments.hpp) and the motion planned for it with the terrain known,
//! as the paper's motion generator is designed before each experiment.
//!
//! ## The terrain (StepLawn, course frame: x along the course, z up, the lower ground z = 0)
//! A step of height H at x_step (a box across the course), its top a plateau, then from x_lawn a lawn
//! rising at `slope` (a turned box whose top face starts at the plateau's far end). ground(x) is the
//! surface height; sphere_centre_z(x, r) the height of the centre of a sphere of radius r resting on it
//! at x, for the plateau and the lawn and the valley between them (there it rests on both planes: the
//! higher of the two tangent heights). Not for the step's edge: the planner never rolls a sphere over it.
//!
//! ## The plan (TerrainPlanner)
//! The generators' vocabulary (motion::KeyframeBuilder: ground-frame torso pose, wheel contact, feet),
//! with the torso level (or, with follow_slope(), pitched with the terrain between the passive wheels
//! and Arm 1's wheel; or pitched nose-up about the passive wheels by pitch_up()), its height set by the
//! passive wheels resting on the terrain; the
//! wheel's and the feet's heights follow the terrain (a sphere of the wheel's radius, of the foot's, on
//! it). Moves: the body rolls on the active wheel and the passive wheels (wheel rate = the wheel centre's
//! path speed / r, the path on the terrain), the feet fixed on the ground or lifted; swings lift one foot
//! (or the wheel) over its way and set it down on the terrain; posture shifts move the torso over fixed
//! contacts (raising it lifts the passive wheels off). Every segment records which contacts support the
//! robot during it (SupportMask), and check_stability() checks the centre of mass over their polygon
//! with the stated margin at every 0.5 ms sample (the contacts and the centre of mass turned by the
//! torso's pitch into the ground frame, where the weight acts straight down).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "mujoco/experiment.hpp"

namespace arms::mujoco {

//! The step and the lawn (file comment).
struct StepLawn {
  double x_step = 1.0;   ///< m, the step's face
  double height = 0.08;  ///< m, H
  double x_lawn = 1.8;   ///< m, where the lawn starts (the plateau's far end)
  double slope = 0.14;   ///< rad, the lawn's incline
  double lawn_length = 3.0;  ///< m, along the lawn

  [[nodiscard]] double ground(double x) const noexcept {
    if (x < x_step) return 0.0;
    if (x < x_lawn) return height;
    return height + (x - x_lawn) * std::tan(slope);
  }
  //! Centre height of a sphere of radius r resting on the terrain at x (not over the step's edge).
  [[nodiscard]] double sphere_centre_z(double x, double r) const noexcept {
    if (x < x_step) return r;
    const double plateau = height + r;
    const double lawn = height + (x - x_lawn) * std::tan(slope) + r / std::cos(slope);
    return std::max(plateau, lawn);
  }
  //! The MJCF of the step and the lawn (world geoms, the floor's friction).
  [[nodiscard]] std::string mjcf(double friction) const {
    const double half_y = 1.0;
    const double plateau_half = 0.5 * (x_lawn - x_step) + 0.5;  // under the lawn's start too
    const double thick = 0.1;  // the lawn box's half thickness
    const double c = std::cos(slope), s = std::sin(slope);
    // The lawn: a box turned by -slope about y, its top face from (x_lawn, H) up the slope.
    const double lx = x_lawn + 0.5 * lawn_length * c + thick * s;
    const double lz = height + 0.5 * lawn_length * s - thick * c;
    const double qw = std::cos(0.5 * slope), qy = -std::sin(0.5 * slope);
    char xml[1200];
    std::snprintf(xml, sizeof(xml),
                  "<geom name=\"step\" type=\"box\" pos=\"%.6f 0 %.6f\" size=\"%.6f %.6f %.6f\" rgba=\"0.55 0.5 0.45 1\" "
                  "contype=\"1\" conaffinity=\"3\" condim=\"3\" priority=\"1\" friction=\"%.6g 0.005 0.0001\"/>\n"
                  "<geom name=\"lawn\" type=\"box\" pos=\"%.6f 0 %.6f\" quat=\"%.9f 0 %.9f 0\" size=\"%.6f %.6f %.6f\" "
                  "rgba=\"0.35 0.6 0.3 1\" contype=\"1\" conaffinity=\"3\" condim=\"3\" priority=\"1\" friction=\"%.6g 0.005 0.0001\"/>\n",
                  x_step + plateau_half, 0.5 * height, plateau_half, half_y, 0.5 * height, friction, lx, lz, qw, qy,
                  0.5 * lawn_length, half_y, thick, friction);
    return xml;
  }
};

//! Which contacts support the robot during a segment.
enum SupportBits : std::uint8_t { kWheel = 1, kFoot2 = 2, kFoot3 = 4, kPassive = 8, kAll = 15 };

//! Plans keyframes on a terrain (file comment): a StepLawn, or any type with the same ground(x) and
//! sphere_centre_z(x, r) (blocks.hpp). Errors (an unreachable keyframe) end the plan: ok() false.
template <class Terrain>
class BasicTerrainPlanner {
 public:
  using State = motion::KeyframeBuilder::State;

  BasicTerrainPlanner(const Terrain& terrain, const motion::Stance& stance)
      : g_(terrain), stance_(stance), b_(model_), masses_(robot::arms_mass_properties(model_.body)) {
    st_ = b_.home(stance_);
    wheel_dx_ = stance_.wheel_x;
    add(0.0, kAll);
  }

  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] double torso_x() const noexcept { return st_.pose.x; }
  [[nodiscard]] const State& state() const noexcept { return st_; }
  //! The torso height with the passive wheels resting on the terrain at torso x.
  [[nodiscard]] double rest_height(double x) const noexcept {
    const robot::PassiveWheels& p = masses_.passive;
    return g_.sphere_centre_z(x + p.axle_x, p.radius) - p.axle_z;
  }
  //! The same with the torso at its present pitch (= rest_height(x) level).
  [[nodiscard]] double rest_height_pitched(double x) const noexcept {
    const robot::PassiveWheels& p = masses_.passive;
    const Eigen::Vector3d a = st_.pose.rotation() * Eigen::Vector3d(p.axle_x, 0.0, p.axle_z);
    return g_.sphere_centre_z(x + a.x(), p.radius) - a.z();
  }
  //! A foot's (sphere) ground point on the terrain at x (its command; the runner raises it by the radius).
  [[nodiscard]] Eigen::Vector3d foot_on_ground(double x, double y) const noexcept {
    return {x, y, g_.sphere_centre_z(x, kFootRadius) - kFootRadius};
  }
  [[nodiscard]] Eigen::Vector3d wheel_on_ground(double x) const noexcept {
    const double r = model_.body.arm1.wheel_radius;
    return {x, 0.0, g_.sphere_centre_z(x, r) - r};
  }

  //! Moves the body by d along x in `duration` (smoothstep), rolling on the active and passive wheels:
  //! the feet fixed on the ground (lifted = false) or carried lifted at `lifted2/3` (torso frame).
  void move(double d, double duration, bool lifted) {
    const double x0 = st_.pose.x, t0 = t_;
    const int n = 8;
    const double r = model_.body.arm1.wheel_radius;
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      const double x = x0 + d * motion::detail::smoothstep(s);
      st_.pose.x = x;
      st_.pose.height = rest_height(x);
      if (follow_) settle(x);
      const double wx = x + wheel_dx_;
      st_.wheel_contact = wheel_on_ground(wx);
      const double slope = (g_.sphere_centre_z(wx + 1e-4, r) - g_.sphere_centre_z(wx - 1e-4, r)) / 2e-4;
      const double speed = k == n ? 0.0 : d * 6.0 * s * (1.0 - s) / duration;  // dx/dt
      st_.wheel_rate = speed * std::sqrt(1.0 + slope * slope) / r;
      if (lifted) {
        st_.foot2 = motion::KeyframeBuilder::to_ground(st_.pose, lifted2_);
        st_.foot3 = motion::KeyframeBuilder::to_ground(st_.pose, lifted3_);
      }
      add(t0 + s * duration, lifted ? (kWheel | kPassive) : kAll);
    }
  }
  //! The torso pitched with the terrain (follow_slope(true)): nose-up by the terrain's incline between
  //! the passive wheels and Arm 1's wheel, the passive wheels resting on it, the torso's x = x.
  void follow_slope(bool on) noexcept { follow_ = on; }
  void settle(double x) noexcept {
    const robot::PassiveWheels& pw = masses_.passive;
    const Eigen::Vector3d axle_b(pw.axle_x, 0.0, pw.axle_z);
    double pitch = 0.0;
    for (int i = 0; i < 3; ++i) {
      st_.pose.pitch = -pitch;
      const Eigen::Vector3d a = st_.pose.rotation() * axle_b;
      const double xp = x + a.x(), xw = x + wheel_dx_;
      pitch = std::atan2(g_.ground(xw) - g_.ground(xp), xw - xp);
      st_.pose.pitch = -pitch;
      const Eigen::Vector3d a2 = st_.pose.rotation() * axle_b;
      st_.pose.x = x;
      st_.pose.height = g_.sphere_centre_z(x + a2.x(), pw.radius) - a2.z();
    }
  }
  //! Carries the torso by d along x at `height` (raised: the passive wheels off) in `duration`
  //! (smoothstep), the feet fixed and the wheel rolling with the torso (Arm 1 keeps its reach): the
  //! support is the wheel and the feet.
  void carry(double d, double height, double duration) {
    const double x0 = st_.pose.x, t0 = t_;
    const int n = 8;
    const double r = model_.body.arm1.wheel_radius;
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      const double x = x0 + d * motion::detail::smoothstep(s);
      st_.pose.x = x;
      st_.pose.height = height;
      const double wx = x + wheel_dx_;
      st_.wheel_contact = wheel_on_ground(wx);
      const double slope = (g_.sphere_centre_z(wx + 1e-4, r) - g_.sphere_centre_z(wx - 1e-4, r)) / 2e-4;
      const double speed = k == n ? 0.0 : d * 6.0 * s * (1.0 - s) / duration;
      st_.wheel_rate = speed * std::sqrt(1.0 + slope * slope) / r;
      add(t0 + s * duration, kWheel | kFoot2 | kFoot3);
    }
  }
  //! Swings foot 2 or 3 (or the wheel: 1) to the ground point `to`: up `clearance` above the higher of
  //! its start and end, across, down (0.3, 0.4, 0.3 of `duration`). The others support it.
  //! `lift_dx` / `land_dx`: the top of the lift is that much ahead of the start (the wheel rising along
  //! the reach of Arm 1), the top before the landing that much off the target (m, course x).
  void swing(int which, const Eigen::Vector3d& to, double duration, double clearance = 0.03, double lift_dx = 0.0,
             double land_dx = 0.0) {
    Eigen::Vector3d& p = which == 1 ? st_.wheel_contact : which == 2 ? st_.foot2 : st_.foot3;
    const std::uint8_t mask = static_cast<std::uint8_t>(kAll & ~(which == 1 ? kWheel : which == 2 ? kFoot2 : kFoot3) &
                                                        ~(raised_ ? kPassive : 0));
    const double top = std::max(p.z(), to.z()) + clearance;
    st_.wheel_rate = 0.0;
    p.z() = top;
    p.x() += lift_dx;
    add(t_ + 0.3 * duration, mask);
    p = Eigen::Vector3d(to.x() + land_dx, to.y(), top);
    add(t_ + 0.4 * duration, mask);
    p = to;
    add(t_ + 0.3 * duration, mask);
    if (which == 1) wheel_dx_ = st_.wheel_contact.x() - st_.pose.x;
  }
  //! Rolls the wheel by dx along x (smoothstep in `duration`), the torso and the feet still: Arm 1
  //! stretches or folds as its wheel rolls (rate = the wheel centre's path speed / r).
  void roll_wheel(double dx, double duration) {
    const double x0 = st_.wheel_contact.x(), t0 = t_;
    const int n = 6;
    const double r = model_.body.arm1.wheel_radius;
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      const double wx = x0 + dx * motion::detail::smoothstep(s);
      st_.wheel_contact = wheel_on_ground(wx);
      const double slope = (g_.sphere_centre_z(wx + 1e-4, r) - g_.sphere_centre_z(wx - 1e-4, r)) / 2e-4;
      st_.wheel_rate = k == n ? 0.0 : dx * 6.0 * s * (1.0 - s) / duration * std::sqrt(1.0 + slope * slope) / r;
      add(t0 + s * duration, raised_ ? (kWheel | kFoot2 | kFoot3) : kAll);
    }
    wheel_dx_ = st_.wheel_contact.x() - st_.pose.x;
  }
  //! Swings a foot to the terrain at x (its present y).
  void step_foot(int which, double x, double duration) {
    const Eigen::Vector3d& p = which == 2 ? st_.foot2 : st_.foot3;
    swing(which, foot_on_ground(x, p.y()), duration);
  }
  //! Moves the torso to (x, height) over the fixed contacts, its pitch kept (a posture shift; height
  //! above rest_height_pitched lifts the passive wheels off).
  void shift_torso(double x, double height, double duration) {
    const bool off_before = raised_;
    st_.pose.x = x;
    st_.pose.height = height;
    st_.wheel_rate = 0.0;
    raised_ = height > rest_height_pitched(x) + 1e-6;
    wheel_dx_ = st_.wheel_contact.x() - x;
    add(t_ + duration, (off_before || raised_) ? (kWheel | kFoot2 | kFoot3) : kAll);
  }
  //! Pitches the torso nose-up by `pitch` (rad, >= 0; 0: back to level) about the passive wheels' axle,
  //! which stay on the ground, the feet fixed: with carry_wheel, Arm 1's wheel stays where it is in the
  //! torso frame (it is lifted with the nose: the support is the feet and the passive wheels), else it
  //! stays on the ground (the landing). Nose-up raises the wheel by about 0.55 m x sin(pitch) while the
  //! arm keeps its posture: Arm 1 alone cannot lift its wheel 10 cm on its branch (theta11's limit).
  void pitch_up(double pitch, double duration, bool carry_wheel, const Eigen::Vector3d& wheel_ground = Eigen::Vector3d::Zero()) {
    const robot::PassiveWheels& pw = masses_.passive;
    const Eigen::Vector3d axle_b(pw.axle_x, 0.0, pw.axle_z);
    const Eigen::Vector3d axle_g = motion::KeyframeBuilder::to_ground(st_.pose, axle_b);
    const Eigen::Vector3d wheel_b = motion::KeyframeBuilder::to_torso(st_.pose, st_.wheel_contact);
    st_.pose.pitch = -pitch;
    const Eigen::Vector3d t = axle_g - st_.pose.rotation() * axle_b;
    st_.pose.x = t.x();
    st_.pose.height = t.z();
    st_.wheel_rate = 0.0;
    st_.wheel_contact = carry_wheel ? motion::KeyframeBuilder::to_ground(st_.pose, wheel_b) : wheel_ground;
    wheel_dx_ = st_.wheel_contact.x() - st_.pose.x;
    pitched_ = pitch > 0.0;
    add(t_ + duration, carry_wheel ? (kFoot2 | kFoot3 | kPassive) : kAll);
  }
  //! Moves the wheel (in the air) to the ground-frame point `to`, the torso still. The feet and the
  //! passive wheels support.
  void wheel_to(const Eigen::Vector3d& to, double duration) {
    st_.wheel_contact = to;
    st_.wheel_rate = 0.0;
    add(t_ + duration, kFoot2 | kFoot3 | kPassive);
    wheel_dx_ = st_.wheel_contact.x() - st_.pose.x;
  }
  //! The feet lifted to (lifted = true) or lowered from the torso-frame points `lifted2/3`, straight up
  //! `clearance` first (down last).
  void lift_feet(bool up, double duration, double clearance = 0.04) {
    const std::uint8_t mask = kWheel | kPassive;
    st_.wheel_rate = 0.0;
    // Three straight legs (motion::detail::lift_feet's path): up `clearance`, across under the lifted
    // points, up to them; down the same way onto the terrain under the home footprints.
    const Eigen::Vector3d l2 = motion::KeyframeBuilder::to_ground(st_.pose, lifted2_);
    const Eigen::Vector3d l3 = motion::KeyframeBuilder::to_ground(st_.pose, lifted3_);
    const Eigen::Vector3d f2 = up ? st_.foot2 : foot_on_ground(st_.pose.x + stance_.foot_x, -stance_.foot_y);
    const Eigen::Vector3d f3 = up ? st_.foot3 : foot_on_ground(st_.pose.x + stance_.foot_x, stance_.foot_y);
    const Eigen::Vector3d r2 = f2 + Eigen::Vector3d(0.0, 0.0, clearance), r3 = f3 + Eigen::Vector3d(0.0, 0.0, clearance);
    const Eigen::Vector3d a2(l2.x(), l2.y(), r2.z()), a3(l3.x(), l3.y(), r3.z());
    if (up) {
      st_.foot2 = r2, st_.foot3 = r3;
      add(t_ + 0.25 * duration, mask);
      st_.foot2 = a2, st_.foot3 = a3;
      add(t_ + 0.4 * duration, mask);
      st_.foot2 = l2, st_.foot3 = l3;
      add(t_ + 0.35 * duration, mask);
    } else {
      st_.foot2 = a2, st_.foot3 = a3;
      add(t_ + 0.35 * duration, mask);
      st_.foot2 = r2, st_.foot3 = r3;
      add(t_ + 0.4 * duration, mask);
      st_.foot2 = f2, st_.foot3 = f3;
      add(t_ + 0.25 * duration, kAll);
    }
  }
  void hold(double duration) {
    st_.wheel_rate = 0.0;
    add(t_ + duration, raised_ ? (kWheel | kFoot2 | kFoot3) : kAll);
  }

  [[nodiscard]] bool ok() const noexcept { return !failed_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  //! The scenario (call once, after the plan).
  [[nodiscard]] motion::Generated finish() { return b_.finish(); }
  //! The planned torso path, every dt, from the keyframes' torso x (linear between them, as a plan).
  [[nodiscard]] std::vector<PlannedPose> planned(double dt = 0.005) const {
    std::vector<PlannedPose> out;
    std::size_t k = 0;
    for (double t = 0.0; t <= t_ + 1e-9; t += dt) {
      while (k + 1 < times_.size() && times_[k + 1] < t) ++k;
      const std::size_t k1 = std::min(k + 1, times_.size() - 1);
      const double w = k1 == k ? 0.0 : std::clamp((t - times_[k]) / (times_[k1] - times_[k]), 0.0, 1.0);
      out.push_back(PlannedPose{t, (1.0 - w) * xs_[k] + w * xs_[k1], 0.0, 0.0});
    }
    return out;
  }

  //! The smallest static stability margin over the scenario, sampled every dt (file comment), and when.
  [[nodiscard]] std::pair<double, double> check_stability(const motion::Scenario& scenario, double dt = 0.0005) const {
    motion::Samplerd sampler(scenario);
    const kinematics::WheelArmd a1(model_.body.arm1);
    const kinematics::LegArmd a2(model_.body.arm2), a3(model_.body.arm3);
    const kinematics::PanTiltArmd a4(model_.body.arm4);
    Eigen::Matrix<double, kinematics::kArmJointCount, 1> q = motion::nominal_joints();
    double worst = std::numeric_limits<double>::infinity(), when = 0.0;
    std::size_t k = 0;
    for (double t = 0.0; t <= t_ + 1e-9; t += dt) {
      const robot::RobotCommand<double> c = sampler.sample(scenario.start_time() + t).command;
      q.segment<3>(0) = a1.ik(c.arm1, q.segment<3>(0)).q;
      q.segment<3>(3) = a2.ik(c.arm2, q.segment<3>(3)).q;
      q.segment<3>(6) = a3.ik(c.arm3, q.segment<3>(6)).q;
      q.segment<2>(9) = a4.ik(c.arm4, q.segment<2>(9)).q;
      while (k + 1 < times_.size() && times_[k + 1] < t) ++k;
      const std::uint8_t mask = masks_[std::min(k + 1, masks_.size() - 1)];
      // The torso's pitch (linear between the keyframes): the points and the centre of mass turned into
      // the ground frame, projected straight down.
      const std::size_t k1 = std::min(k + 1, times_.size() - 1);
      const double w = k1 == k ? 0.0 : std::clamp((t - times_[k]) / (times_[k1] - times_[k]), 0.0, 1.0);
      kinematics::TorsoPose<double> pose;
      pose.pitch = (1.0 - w) * pitches_[k] + w * pitches_[k1];
      const Eigen::Matrix3d rot = pose.rotation();
      const auto down = [&rot](const Eigen::Vector3d& p) { return (rot * p).head<2>().eval(); };
      std::array<Eigen::Vector2d, 8> pts;
      std::size_t n = 0;
      if (mask & kWheel) pts[n++] = down(c.arm1.position);
      if (mask & kFoot2) pts[n++] = down(c.arm2);
      if (mask & kFoot3) pts[n++] = down(c.arm3);
      if (mask & kPassive) {
        const double pz = masses_.passive.axle_z - masses_.passive.radius;
        pts[n++] = down(Eigen::Vector3d(masses_.passive.axle_x, masses_.passive.half_track, pz));
        pts[n++] = down(Eigen::Vector3d(masses_.passive.axle_x, -masses_.passive.half_track, pz));
      }
      const robot::CentreOfMass com = robot::centre_of_mass(model_.body, masses_, q, Eigen::Vector3d::Zero(), 0.0);
      const double m = motion::support_margin(pts, n, down(com.position));
      if (m < worst) {
        worst = m;
        when = t;
      }
    }
    return {worst, when};
  }

  static constexpr double kFootRadius = 0.015;  ///< ModelOptions::foot_radius
  Eigen::Vector3d lifted2_ = Eigen::Vector3d(0.20, -0.20, -0.12);  ///< torso frame (DriveParameters' lifted_foot)
  Eigen::Vector3d lifted3_ = Eigen::Vector3d(0.20, 0.20, -0.12);

 private:
  void add(double t, std::uint8_t mask) {
    if (failed_) return;
    if (!b_.add(t, st_)) {
      failed_ = true;
      motion::Generated g = b_.finish();
      message_ = g.message;
      return;
    }
    t_ = t;
    times_.push_back(t);
    xs_.push_back(st_.pose.x);
    pitches_.push_back(st_.pose.pitch);
    masks_.push_back(mask);
  }

  Terrain g_;
  motion::Stance stance_;
  motion::RobotModel model_{};
  motion::KeyframeBuilder b_;
  robot::MassProperties masses_;
  State st_{};
  double wheel_dx_ = 0.4;
  double t_ = 0.0;
  bool raised_ = false;
  bool pitched_ = false;
  bool follow_ = false;
  bool failed_ = false;
  std::string message_;
  std::vector<double> times_, xs_, pitches_;
  std::vector<std::uint8_t> masks_;
};

//! The planner on exp7's step and lawn.
using TerrainPlanner = BasicTerrainPlanner<StepLawn>;

}  // namespace arms::mujoco
