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
//! it). Moves: the body rolls on the active wheel and the passive wheels (the wheel rolling without slip
//! along its path on the terrain: "Rolling"), the feet fixed on the ground or lifted; swings lift one foot
//! (or the wheel) over its way and set it down on the terrain; posture shifts move the torso over fixed
//! contacts (raising it lifts the passive wheels off). Every segment records which contacts support the
//! robot during it (SupportMask), and check_stability() checks the centre of mass over their polygon
//! with the stated margin at every 0.5 ms sample (the contacts and the centre of mass turned by the
//! torso's pitch into the ground frame, where the weight acts straight down).
//!
//! ## Rolling (the wheel's angle where the wheel stays on the ground)
//! The wheel is position-controlled like every joint, and so are the legs whose feet stand on the ground:
//! any difference between the wheel's commanded turn and the turn that rolls it along its commanded path
//! is a fight between the wheel and the feet through the ground, bounded only by friction (the weaker
//! contact slips: the feet, which carry least). So every segment in which the wheel stays on the ground
//! (moves, carries, the wheel rolled by Arm 1, posture shifts and pitches over it) gets keyframes along it
//! (kRollKeyframes) with the wheel angle that rolls it without slip: the wheel's turn about the course's
//! y axis is the torso's pitch + the shank angle phi1 + phi2 + theta_w (wheel_arm.hpp, steering 0), and
//! rolling without slip turns it by the centre's path on the terrain / r, so theta_w changes by that path
//! / r less the change of pitch + phi1 + phi2 (fork_angle()). The keyframe rates are the central
//! differences of that angle, scaled so that the sampler's integral of them over the segment
//! (detail::hermite_integral(), the sampler's interpolant, with zero tangents at the segment's rest ends)
//! is the segment's turn exactly (the smoothstep speed sampled at a few keyframes integrates short).
//!
//! ## Friction (designed for a ground friction of at least kDesignFriction = 0.5)
//! The passive wheels roll freely: only the active wheel (and the feet, when they bear) can hold and
//! accelerate the robot along the ground. wheel_friction_needed() is the planar statics of the tricycle
//! (the weight on the active and the passive wheels only; the feet's share, a few N each, is the margin):
//! the wheel's tangential over its normal force for a given acceleration. A move (move()) is made at
//! least long enough (min_duration()) that at each of its keyframes the smoothstep's acceleration
//! d (6 - 12 s) / T^2 needs at most what holding the robot there needs plus kAccelerationShare of the
//! rest of the design friction (soft contacts creep as the ratio nears the cone's edge); a plan whose
//! wheel cannot hold the robot at all at the design friction is refused (docs/simulation.md, "Terrain",
//! has the numbers).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "arms/detail/exact_compare.hpp"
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
  //! The incline (rad) of the plane a sphere of radius r resting on the terrain at x touches: the lawn's
  //! where its tangent height is the higher one (sphere_centre_z), else 0.
  [[nodiscard]] double contact_slope(double x, double r) const noexcept {
    if (x < x_step) return 0.0;
    const double plateau = height + r;
    const double lawn = height + (x - x_lawn) * std::tan(slope) + r / std::cos(slope);
    return lawn > plateau ? slope : 0.0;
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

namespace detail {
//! The integral from t[0] to t.back() of the sampler's interpolant of the keyframe values y at times t
//! (scenario_sampler.hpp: the cubic Hermite through them with the Fritsch-Carlson / Brodlie tangents),
//! with zero tangents at both ends: what the sampler integrates into the wheel's commanded angle over a
//! rolling segment that starts and ends at rest (TerrainPlanner's "Rolling"). Per segment of length h
//! the integral of the Hermite cubic is h (y0 + y1) / 2 + h^2 (m0 - m1) / 12.
inline double hermite_integral(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> m(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    const double d0 = (y[k] - y[k - 1]) / h0, d1 = (y[k + 1] - y[k]) / h1;
    if (d0 * d1 > 0.0) {
      const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
      const double cap = 3.0 * std::fmin(std::fabs(d0), std::fabs(d1));
      m[k] = (w1 + w2) / (w1 / d0 + w2 / d1);
      m[k] = d0 > 0.0 ? std::fmin(m[k], cap) : std::fmax(m[k], -cap);
      if (arms::detail::exactly_equal(d0, d1)) m[k] = d0;  // as the sampler: linear stays linear
    }
  }
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = t[k + 1] - t[k];
    sum += h * (0.5 * (y[k] + y[k + 1]) + h * (m[k] - m[k + 1]) / 12.0);
  }
  return sum;
}
}  // namespace detail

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

  //! Moves the body by d along x in `duration` (smoothstep; longer where the friction needs it: min_duration()),
  //! rolling on the active and passive wheels: the feet fixed on the ground (lifted = false) or carried
  //! lifted at `lifted2/3` (torso frame).
  void move(double d, double duration, bool lifted) {
    const double x0 = st_.pose.x;
    const auto place = [this, x0, d, lifted](double s) {
      const double x = x0 + d * motion::detail::smoothstep(s);
      st_.pose.x = x;
      st_.pose.height = rest_height(x);
      if (follow_) settle(x);
      st_.wheel_contact = wheel_on_ground(x + wheel_dx_);
      if (lifted) {
        st_.foot2 = motion::KeyframeBuilder::to_ground(st_.pose, lifted2_);
        st_.foot3 = motion::KeyframeBuilder::to_ground(st_.pose, lifted3_);
      }
      return static_cast<std::uint8_t>(lifted ? (kWheel | kPassive) : kAll);
    };
    roll(d, duration, kRollKeyframes, true, place);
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
    const double x0 = st_.pose.x;
    const auto place = [this, x0, d, height](double s) {
      const double x = x0 + d * motion::detail::smoothstep(s);
      st_.pose.x = x;
      st_.pose.height = height;
      st_.wheel_contact = wheel_on_ground(x + wheel_dx_);
      return static_cast<std::uint8_t>(kWheel | kFoot2 | kFoot3);
    };
    roll(d, duration, kRollKeyframes, false, place);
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
  //! Moves foot 2 or 3 through the air straight to the ground-frame point `to` in `duration` (one
  //! keyframe; `to` its present point: held there), the torso still; the others support it as in swing().
  void foot_to(int which, const Eigen::Vector3d& to, double duration) {
    Eigen::Vector3d& p = which == 2 ? st_.foot2 : st_.foot3;
    const std::uint8_t mask =
        static_cast<std::uint8_t>(kAll & ~(which == 2 ? kFoot2 : kFoot3) & ~(raised_ ? kPassive : 0));
    st_.wheel_rate = 0.0;
    p = to;
    add(t_ + duration, mask);
  }
  //! Rolls the wheel by dx along x (smoothstep in `duration`), the torso and the feet still: Arm 1
  //! stretches or folds as its wheel rolls.
  void roll_wheel(double dx, double duration) {
    const double x0 = st_.wheel_contact.x();
    const auto place = [this, x0, dx](double s) {
      st_.wheel_contact = wheel_on_ground(x0 + dx * motion::detail::smoothstep(s));
      return static_cast<std::uint8_t>(raised_ ? (kWheel | kFoot2 | kFoot3) : kAll);
    };
    roll(dx, duration, kRollKeyframes, false, place);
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
    const bool off_before = raised_, off_after = height > rest_height_pitched(x) + 1e-6;
    const std::uint8_t mask = (off_before || off_after) ? (kWheel | kFoot2 | kFoot3) : kAll;
    const double x0 = st_.pose.x, h0 = st_.pose.height;
    const auto place = [this, x0, h0, x, height, mask](double s) {
      const double w = motion::detail::smoothstep(s);
      st_.pose.x = x0 + (x - x0) * w;
      st_.pose.height = h0 + (height - h0) * w;
      return mask;
    };
    roll(0.0, duration, kRollKeyframes, false, place);
    raised_ = off_after;
    wheel_dx_ = st_.wheel_contact.x() - x;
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
    if (!carry_wheel && (wheel_ground - st_.wheel_contact).norm() < 1e-9) {
      // The wheel stays on the ground: keyframes along the turn, the wheel rolling with its fork (roll()).
      const double p0 = st_.pose.pitch;
      const auto place = [this, p0, pitch, axle_b, axle_g](double s) {
        st_.pose.pitch = p0 + (-pitch - p0) * motion::detail::smoothstep(s);
        const Eigen::Vector3d tr = axle_g - st_.pose.rotation() * axle_b;
        st_.pose.x = tr.x();
        st_.pose.height = tr.z();
        return static_cast<std::uint8_t>(kAll);
      };
      roll(0.0, duration, kRollKeyframes, false, place);
      wheel_dx_ = st_.wheel_contact.x() - st_.pose.x;
      pitched_ = pitch > 0.0;
      return;
    }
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

  //! Keyframes per rolling segment (file comment, "Rolling").
  static constexpr int kRollKeyframes = 32;
  //! The ground friction the plan is designed for (the low end of arms_sim's --friction range).
  static constexpr double kDesignFriction = 0.5;
  static constexpr double kGravity = 9.81;  ///< m/s^2

  //! The centre of mass of state `st` in the course's (x, z) plane (the arms' IK from the last solution).
  [[nodiscard]] Eigen::Vector2d centre_of_mass_xz(const State& st) const {
    const kinematics::GroundContacts<double> contacts = st.contacts();
    Eigen::Matrix<double, kinematics::kArmJointCount, 1> q = com_seed_;
    const kinematics::PostureResult<double> posture = whole_.torso_ik(st.pose, contacts, q);
    q = posture.q;
    q.segment<2>(9) = st.q4;
    com_seed_ = q;
    const robot::CentreOfMass com = robot::centre_of_mass(model_.body, masses_, q, Eigen::Vector3d::Zero(), 0.0);
    const Eigen::Vector3d p = motion::KeyframeBuilder::to_ground(st.pose, com.position);
    return {p.x(), p.z()};
  }
  //! The friction the active wheel needs, |tangential| / normal force, to give the robot in state `st` the
  //! acceleration `a` (m/s^2, signed, along the passive wheels' ground) with the weight on the active and the
  //! passive wheels only (file comment, "Friction"); +inf when a normal force would not be positive.
  [[nodiscard]] double wheel_friction_needed(const State& st, double a) const {
    const Eigen::Vector2d c = centre_of_mass_xz(st);
    const double rw = model_.body.arm1.wheel_radius, rp = masses_.passive.radius;
    const double xw = st.wheel_contact.x();
    const double tw = g_.contact_slope(xw, rw);
    const Eigen::Vector2d pw(xw + rw * std::sin(tw), g_.sphere_centre_z(xw, rw) - rw * std::cos(tw));
    const Eigen::Vector3d axle = motion::KeyframeBuilder::to_ground(
        st.pose, Eigen::Vector3d(masses_.passive.axle_x, 0.0, masses_.passive.axle_z));
    const double tp = g_.contact_slope(axle.x(), rp);
    const Eigen::Vector2d pp(axle.x() + rp * std::sin(tp), axle.z() - rp * std::cos(tp));
    const Eigen::Vector2d nw(-std::sin(tw), std::cos(tw)), ttw(std::cos(tw), std::sin(tw)),
        np(-std::sin(tp), std::cos(tp));
    const auto cross = [](const Eigen::Vector2d& r, const Eigen::Vector2d& f) { return r.x() * f.y() - r.y() * f.x(); };
    // Unknowns (N_w, F_w, N_p) per unit mass: the forces give the acceleration against gravity, and no
    // moment about the centre of mass (the torso does not pitch).
    Eigen::Matrix3d m;
    m << nw.x(), ttw.x(), np.x(), nw.y(), ttw.y(), np.y(), cross(pw - c, nw), cross(pw - c, ttw), cross(pp - c, np);
    const Eigen::Vector3d rhs(a * std::cos(tp), kGravity + a * std::sin(tp), 0.0);
    const Eigen::Vector3d f = m.fullPivLu().solve(rhs);
    if (!(f[0] > 0.0 && f[2] > 0.0)) return std::numeric_limits<double>::infinity();
    return std::fabs(f[1]) / f[0];
  }
  //! The largest |a| (m/s^2, in the direction `sign`) for which wheel_friction_needed(st, sign |a|) stays within
  //! kDesignFriction (bisection, 60 halvings of [0, 10 m/s^2]); negative when even a = 0 needs more.
  [[nodiscard]] double allowed_acceleration(const State& st, double sign) const {
    const double held = wheel_friction_needed(st, 0.0);
    if (!(held <= kDesignFriction)) return -1.0;
    const double usable = held + kAccelerationShare * (kDesignFriction - held);
    double lo = 0.0, hi = 10.0;
    if (wheel_friction_needed(st, sign * hi) <= usable) return hi;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (wheel_friction_needed(st, sign * mid) <= usable ? lo : hi) = mid;
    }
    return lo;
  }
  static constexpr double kAccelerationShare = 0.25;
  //! The shortest duration (s) of a smoothstep move by d (m) through the states `states` (at s = k / (n - 1))
  //! whose acceleration d (6 - 12 s) / T^2 stays within allowed_acceleration() at every one; +inf when a
  //! state cannot be held at all at the design friction.
  [[nodiscard]] double min_duration(const std::vector<State>& states, double d) const {
    double t2 = 0.0;
    const std::size_t n = states.size();
    for (std::size_t k = 0; k < n; ++k) {
      const double s = n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 0.0;
      const double shape = d * (6.0 - 12.0 * s);  // the acceleration x T^2
      const double allowed = allowed_acceleration(states[k], shape >= 0.0 ? 1.0 : -1.0);
      if (allowed < 0.0) return std::numeric_limits<double>::infinity();
      if (shape != 0.0) t2 = std::max(t2, std::fabs(shape) / std::max(allowed, 1e-12));
    }
    return std::sqrt(t2);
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

  //! The smallest distance (rad) of Arms 1-3's planned joints from their angle limits over the scenario,
  //! every dt, which joint (0-8) and when (s): the sampled commands (what the controller's IK is given)
  //! through each arm's IK from the nominal joints, each sample's IK from the previous sample's answer,
  //! as the controller runs it. margin -1, joint -1 when a sample's IK is not kOk or an arm's branch
  //! differs from its branch at the start (then `when` is that sample's time).
  struct JointMargin {
    double margin = std::numeric_limits<double>::infinity(), when = 0.0;
    int joint = -1;
  };
  [[nodiscard]] JointMargin joint_margin(const motion::Scenario& scenario, double dt = 0.0005) const {
    motion::Samplerd sampler(scenario);
    const kinematics::WheelArmd a1(model_.body.arm1);
    const kinematics::LegArmd a2(model_.body.arm2), a3(model_.body.arm3);
    Eigen::Matrix<double, kinematics::kArmJointCount, 1> q = motion::nominal_joints();
    JointMargin out;
    std::array<int, 3> branch{-1, -1, -1};
    for (double t = 0.0; t <= t_ + 1e-9; t += dt) {
      const robot::RobotCommand<double> c = sampler.sample(scenario.start_time() + t).command;
      const auto r1 = a1.ik(c.arm1, q.segment<3>(0));
      const auto r2 = a2.ik(c.arm2, q.segment<3>(3));
      const auto r3 = a3.ik(c.arm3, q.segment<3>(6));
      q.segment<3>(0) = r1.q;
      q.segment<3>(3) = r2.q;
      q.segment<3>(6) = r3.q;
      const std::array<int, 3> now{r1.branch, r2.branch, r3.branch};
      if (branch[0] < 0) branch = now;
      if (r1.status != kinematics::IkStatus::kOk || r2.status != kinematics::IkStatus::kOk ||
          r3.status != kinematics::IkStatus::kOk || now != branch) {
        return {-1.0, t, -1};
      }
      for (int j = 0; j < 9; ++j) {
        const auto& lim = robot::kArmsJoints[static_cast<std::size_t>(j)].limits;
        const double m = std::min(q[j] - lim.angle_min, lim.angle_max - q[j]);
        if (m < out.margin) out = {m, t, j};
      }
    }
    return out;
  }

  //! One rolling segment as planned: its start and end time (s), the wheel centre's course x at both ends
  //! (m) and the wheel's commanded turn over it (rad, the sampler's integral of the rates: the path / r).
  struct Roll {
    double t0 = 0.0, t1 = 0.0, wx0 = 0.0, wx1 = 0.0, turn = 0.0;
  };
  [[nodiscard]] const std::vector<Roll>& rolls() const noexcept { return rolls_; }
  //! One keyframe as planned: its time (s, from the scenario's start), the torso's pose (ground frame) and
  //! the support during the segment that ends at it (SupportBits; the first keyframe's: kAll).
  struct PlanKey {
    double t = 0.0;
    kinematics::TorsoPose<double> pose;
    std::uint8_t support = kAll;
  };
  [[nodiscard]] const std::vector<PlanKey>& keys() const noexcept { return keys_; }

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
    rates_.push_back(st_.wheel_rate);
    xs_.push_back(st_.pose.x);
    pitches_.push_back(st_.pose.pitch);
    masks_.push_back(mask);
    keys_.push_back(PlanKey{t, st_.pose, mask});
  }

  //! The wheel centre's path on the terrain from course x a to b: its length (signed like b - a), m.
  [[nodiscard]] double wheel_path(double a, double b) const noexcept {
    const double r = model_.body.arm1.wheel_radius;
    const int n = 400;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double x0 = a + (b - a) * i / n, x1 = a + (b - a) * (i + 1) / n;
      sum += std::hypot(x1 - x0, g_.sphere_centre_z(x1, r) - g_.sphere_centre_z(x0, r));
    }
    return b >= a ? sum : -sum;
  }
  //! d/dx of the wheel centre's height on the terrain at course x.
  [[nodiscard]] double wheel_path_slope(double x) const noexcept {
    const double r = model_.body.arm1.wheel_radius;
    return (g_.sphere_centre_z(x + 1e-4, r) - g_.sphere_centre_z(x - 1e-4, r)) / 2e-4;
  }
  //! The turn of Arm 1's fork about the course's y axis in state `st` (rad, up to a constant): the torso's
  //! pitch plus the shank angle phi1 + phi2 (wheel_arm.hpp) of the arms' IK. The wheel's own turn is this
  //! plus theta_w (the wheel joint turns about the fork's y axis, steering 0).
  [[nodiscard]] double fork_angle(const State& st) const {
    const kinematics::GroundContacts<double> contacts = st.contacts();
    const kinematics::PostureResult<double> posture = whole_.torso_ik(st.pose, contacts, com_seed_);
    com_seed_.segment<9>(0) = posture.q.segment<9>(0);
    const kinematics::WheelArmParameters<double>& a1 = model_.body.arm1;
    return st.pose.pitch + a1.axis_sign[0] * posture.q[0] + a1.axis_sign[1] * posture.q[1];
  }
  //! A segment of n keyframes at s = k/n, k = 1..n, of `duration` in which the wheel stays on the ground
  //! (file comment, "Rolling"): place(s) sets the torso and the contacts and returns the support. The
  //! wheel's commanded angle at each keyframe is the one that rolls it without slip: its centre's path on
  //! the terrain / r less the turn of its fork (fork_angle()); the keyframe rates are its central
  //! differences (0 at both ends: the segment starts and ends at rest), scaled so that the sampler's
  //! integral of them over the segment is the total exactly. friction_limited (a move of the body by d):
  //! at least min_duration() of the segment's states.
  template <class Place>
  void roll(double d, double duration, int n, bool friction_limited, const Place& place) {
    if (failed_) return;
    const double r = model_.body.arm1.wheel_radius;
    std::vector<State> states{st_};
    std::vector<std::uint8_t> masks;
    for (int k = 1; k <= n; ++k) {
      masks.push_back(place(static_cast<double>(k) / n));
      states.push_back(st_);
    }
    if (friction_limited) {
      const double t_min = min_duration(states, d);
      if (!std::isfinite(t_min)) {
        failed_ = true;
        message_ = "at t = " + std::to_string(t_) + " s the wheel cannot hold the robot at friction " +
                   std::to_string(kDesignFriction);
        return;
      }
      duration = std::max(duration, t_min);
    }
    const auto un = static_cast<std::size_t>(n);
    std::vector<double> theta(un + 1, 0.0);
    const double wx0 = states[0].wheel_contact.x(), phi0 = fork_angle(states[0]);
    for (std::size_t k = 1; k <= un; ++k) {
      if (masks[k - 1] & kWheel) {
        theta[k] = wheel_path(wx0, states[k].wheel_contact.x()) / r - (fork_angle(states[k]) - phi0);
      }
    }
    // The sampler's tangent at the first keyframe (rate 0) is 0, so that the integral is the segment's own,
    // unless the keyframe before it rolled the other way (a monotone crossing of 0): then a 0.1 s rest first.
    if (n >= 2 && rates_.size() >= 2 && rates_[rates_.size() - 2] * (theta[2] - theta[0]) < 0.0) {
      st_ = states[0];
      hold(0.1);
    }
    const double t0 = t_;
    std::vector<double> t(un + 1, t0), y(un + 1, 0.0);
    for (std::size_t k = 1; k <= un; ++k) t[k] = t0 + duration * static_cast<double>(k) / n;
    for (std::size_t k = 1; k < un; ++k) y[k] = (theta[k + 1] - theta[k - 1]) / (t[k + 1] - t[k - 1]);
    const double integral = detail::hermite_integral(t, y);
    const double scale = std::fabs(theta[un]) > 1e-9 && integral * theta[un] > 0.0 ? theta[un] / integral : 1.0;
    for (std::size_t k = 1; k <= un; ++k) {
      st_ = states[k];
      st_.wheel_rate = scale * y[k];
      add(t[k], masks[k - 1]);
    }
    rolls_.push_back(Roll{t0, t_, wx0, states[un].wheel_contact.x(), theta[un]});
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
  kinematics::WholeBody<double> whole_{model_.body};
  mutable Eigen::Matrix<double, kinematics::kArmJointCount, 1> com_seed_ = motion::nominal_joints();
  std::vector<Roll> rolls_;
  std::vector<PlanKey> keys_;
  std::vector<double> times_, xs_, pitches_, rates_;
  std::vector<std::uint8_t> masks_;
};

//! Ends a terrain experiment's plan (exp5, exp7): the scenario `p` generated, statically stable with the
//! required margin at every sample, into `e` (scenario, stance, planned path, the terrain's world geoms).
//! `margin` is the plan's smallest stability margin, m. false and `error` ("NAME scenario: ...") otherwise.
template <class Terrain>
bool finish_terrain_plan(BasicTerrainPlanner<Terrain>& p, const char* name, const motion::Stance& stance,
                         std::string worldbody, Experiment& e, double& margin, std::string& error) {
  const motion::Generated gen = p.finish();
  if (!gen.ok()) {
    error = std::string(name) + " scenario: " + gen.message;
    return false;
  }
  double when = 0.0;
  std::tie(margin, when) = p.check_stability(gen.scenario);
  if (!(margin >= motion::kRequiredStabilityMargin)) {
    char buf[200];
    std::snprintf(buf, sizeof(buf), "%s scenario: statically unstable (margin %.3f m < %.3f m at t = %.2f s)", name,
                  margin, motion::kRequiredStabilityMargin, when);
    error = buf;
    return false;
  }
  e.scenario = gen.scenario;
  e.stance = stance;
  e.planned_min_height = stance.height;
  e.planned = p.planned();
  e.model.extra_worldbody = std::move(worldbody);
  return true;
}

//! The planner on exp7's step and lawn.
using TerrainPlanner = BasicTerrainPlanner<StepLawn>;

}  // namespace arms::mujoco
