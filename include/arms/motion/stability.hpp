// SPDX-License-Identifier: MIT
//! @file
//! Static stability of a scenario: with the link masses known
//! (robot/mass_properties.hpp), the robot's centre of mass must stay over the
//! support polygon of the contacts that are on the ground, with a margin, at
//! every sample. The motion generator is kinematic (generators.hpp); this is the
//! check that its scenarios can be carried out slowly without tipping.
//!
//! ## Model (the generators' own: flat ground z = 0, level torso)
//! From one sampled command (torso frame):
//!  * the torso height is h = r - alpha1_z (the wheel is always on the ground, its contact a
//!    radius r below its centre: the kinematics' zero-camber model);
//!  * a foot is in support when its height above the ground, h + alpha_z, is below
//!    `contact_tolerance`; the passive wheels when h + axle_z - radius is;
//!  * the support polygon is the convex hull of the supporting contact points projected on the
//!    ground (wheel contact below its centre, feet, passive wheels), the centre of mass is
//!    robot::centre_of_mass() of the joint angles the arms' IK gives for the command (tracked
//!    from motion::nominal_joints(), as the controller does), plus a carried object.
//! The margin is the signed distance of the centre of mass from the polygon's boundary
//! (positive inside).
//!
//! ## On an incline
//! The generators' ground is a plane and the torso parallel to it; on an incline of slope theta
//! the same scenario holds in the incline's frame, and only gravity turns: StabilityOptions::gravity
//! is its direction in the torso frame, (-sin theta, 0, -cos theta) going up a slope that rises along
//! the torso's x. The centre of mass is then projected onto the ground plane along gravity (the line
//! c + s g meets z = -h at s = (-h - c_z) / g_z), not straight down: the point the weight acts through,
//! so the margin is the static tipping margin on the incline (c_x moves by -(h + c_z) tan theta). Static only: accelerations (the speed ramps) shift the zero-moment point
//! by h a / g, about 3 mm at the generators' 0.1 m/s^2: inside the stated margin.
#pragma once

#include "arms/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Core>

#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/wheel_arm.hpp"
#include "arms/motion/generators.hpp"
#include "arms/motion/scenario.hpp"
#include "arms/motion/scenario_sampler.hpp"
#include "arms/robot/mass_properties.hpp"

namespace arms::motion {

//! The margin the ARMS scenarios are designed for, m: 3 cm (an error of the assumed centre of mass
//! of that size, 12 % of the support triangle's smallest inradius, still leaves the robot standing).
inline constexpr double kRequiredStabilityMargin = 0.03;

//! Signed distance of `p` from the boundary of the convex hull of the first `n` points (n <= 8),
//! positive inside, m. Fewer than three points not on one line: -infinity (no area to stand on).
//! Hull by Andrew's monotone chain; inside, the distance is the smallest distance to an edge's line
//! (the polygon is convex); outside, minus the largest distance outside an edge's line (a lower bound
//! of the true distance's magnitude). noexcept, no heap.
[[nodiscard]] inline double support_margin(const std::array<Eigen::Vector2d, 8>& points, std::size_t n,
                                           const Eigen::Vector2d& p) noexcept {
  n = std::min<std::size_t>(n, 8);
  std::array<Eigen::Vector2d, 8> pts = points;
  // Insertion sort by (x, y): at most 8 points.
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector2d v = pts[i];
    std::size_t j = i;
    while (j > 0 && (pts[j - 1].x() > v.x() || (!(pts[j - 1].x() < v.x()) && pts[j - 1].y() > v.y()))) {
      pts[j] = pts[j - 1];
      --j;
    }
    pts[j] = v;
  }
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::array<Eigen::Vector2d, 17> hull;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = n - 1, t = k + 1; n >= 2 && i-- > 0;) {  // upper hull
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  if (k < 4) return -std::numeric_limits<double>::infinity();  // k - 1 distinct hull vertices < 3
  double inside = std::numeric_limits<double>::infinity();
  double outside = 0.0;
  for (std::size_t i = 0; i + 1 < k; ++i) {  // counter-clockwise: left of every edge is inside
    const Eigen::Vector2d e = hull[i + 1] - hull[i];
    const double d = cross(hull[i], hull[i + 1], p) / e.norm();
    inside = std::min(inside, d);
    outside = std::min(outside, d);
  }
  return inside >= 0.0 ? inside : outside;
}

//! Where the line of the weight through the centre of mass `com` (torso frame) meets the ground plane
//! z = -h (the torso `h` above the ground, parallel to it): com + s g with s = (-h - com_z) / g_z for the
//! gravity direction g (g_z < 0; the file comment's "On an incline"). Straight down (g = -z): com's xy.
[[nodiscard]] inline Eigen::Vector2d weight_line_on_ground(const Eigen::Vector3d& com, double h,
                                                           const Eigen::Vector3d& g) noexcept {
  const double s = (-h - com.z()) / g.z();
  return com.head<2>() + s * g.head<2>();
}

//! Which contacts count as support, and what is carried.
struct StabilityOptions {
  double contact_tolerance = 0.002;  ///< m: a foot or passive wheel this close to the ground supports
  double carried_mass = 0.0;         ///< kg, an object hanging from Arm 4's end effector (pick_bag)
  double carried_from = std::numeric_limits<double>::infinity();  ///< s: carried from this scenario time on
  Eigen::Vector3d carried_offset = Eigen::Vector3d(0.0, 0.0, -0.1);  ///< object's centre of mass from the end effector, torso frame, m
  //! When set (finite): the object is held at this torso-frame point instead (e.g. between the feet), m.
  Eigen::Vector3d carried_point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  //! Gravity's direction in the torso frame (unit, pointing into the ground: z < 0; see "On an incline").
  //! Default: straight down, level ground.
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -1.0);
};

//! The stability of one sample.
struct StabilitySample {
  double margin = 0.0;                            ///< m, positive: the centre of mass is inside
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< torso frame, m
  int supports = 0;                               ///< contacts in support (wheel, feet, passive wheels)
};

//! Evaluates commands one after the other (the IK is tracked from the previous sample's angles).
class StabilityChecker {
 public:
  StabilityChecker(const RobotModel& model, const robot::MassProperties& masses, const StabilityOptions& options = {})
      : model_(model), masses_(masses), options_(options), arm1_(model.body.arm1), arm2_(model.body.arm2),
        arm3_(model.body.arm3), arm4_(model.body.arm4) {}

  //! The stability of `command` at scenario time t (s).
  [[nodiscard]] StabilitySample evaluate(const robot::RobotCommand<double>& c, double t) noexcept {
    q_.segment<3>(0) = arm1_.ik(c.arm1, q_.segment<3>(0)).q;
    q_.segment<3>(3) = arm2_.ik(c.arm2, q_.segment<3>(3)).q;
    q_.segment<3>(6) = arm3_.ik(c.arm3, q_.segment<3>(6)).q;
    q_.segment<2>(9) = arm4_.ik(c.arm4, q_.segment<2>(9)).q;
    const double h = model_.body.arm1.wheel_radius - c.arm1.position.z();
    std::array<Eigen::Vector2d, 8> pts;
    std::size_t n = 0;
    pts[n++] = c.arm1.position.head<2>();
    if (h + c.arm2.z() < options_.contact_tolerance) pts[n++] = c.arm2.head<2>();
    if (h + c.arm3.z() < options_.contact_tolerance) pts[n++] = c.arm3.head<2>();
    const robot::PassiveWheels& pw = masses_.passive;
    if (h + pw.axle_z - pw.radius < options_.contact_tolerance) {
      pts[n++] = Eigen::Vector2d(pw.axle_x, pw.half_track);
      pts[n++] = Eigen::Vector2d(pw.axle_x, -pw.half_track);
    }
    const bool carried = options_.carried_mass > 0.0 && t >= options_.carried_from;
    const Eigen::Vector3d object = options_.carried_point.allFinite()
                                       ? options_.carried_point
                                       : (arm4_.fk(q_.segment<2>(9)) + options_.carried_offset).eval();
    const robot::CentreOfMass com =
        robot::centre_of_mass(model_.body, masses_, q_, object, carried ? options_.carried_mass : 0.0);
    StabilitySample s;
    s.com = com.position;
    s.supports = static_cast<int>(n);
    s.margin = options_.gravity.z() < 0.0 ? support_margin(pts, n, weight_line_on_ground(com.position, h, options_.gravity))
                                          : -std::numeric_limits<double>::infinity();
    return s;
  }

 private:
  RobotModel model_;
  robot::MassProperties masses_;
  StabilityOptions options_;
  kinematics::WheelArmd arm1_;
  kinematics::LegArmd arm2_, arm3_;
  kinematics::PanTiltArmd arm4_;
  Eigen::Matrix<double, 11, 1> q_ = nominal_joints();
};

//! The worst sample of a scenario.
struct StabilityReport {
  double worst_margin = std::numeric_limits<double>::infinity();  ///< m
  double worst_time = 0.0;                                         ///< s (scenario time)
  Eigen::Vector3d worst_com = Eigen::Vector3d::Zero();             ///< torso frame, m
  long samples = 0;
  [[nodiscard]] bool ok(double required = kRequiredStabilityMargin) const noexcept { return worst_margin >= required; }
};

//! Samples `scenario` every `dt` s from its start to its end and reports the smallest margin.
[[nodiscard]] inline StabilityReport check_stability(const Scenario& scenario, const RobotModel& model,
                                                     const robot::MassProperties& masses,
                                                     const StabilityOptions& options = {}, double dt = 0.0005) {
  StabilityChecker checker(model, masses, options);
  Samplerd sampler(scenario);
  StabilityReport r;
  const double t0 = scenario.start_time(), t1 = scenario.end_time();
  for (long k = 0;; ++k) {
    const double t = std::min(t0 + static_cast<double>(k) * dt, t1);
    const StabilitySample s = checker.evaluate(sampler.sample(t).command, t);
    ++r.samples;
    if (s.margin < r.worst_margin) {
      r.worst_margin = s.margin;
      r.worst_time = t;
      r.worst_com = s.com;
    }
    if (t >= t1) break;
  }
  return r;
}

}  // namespace arms::motion
