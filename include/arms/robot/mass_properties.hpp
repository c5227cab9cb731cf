// SPDX-License-Identifier: MIT
//! @file
//! Masses and inertias of the ARMS links, and the whole robot's centre of mass
//! for given joint angles: what a static-stability check (motion/stability.hpp)
//! and a physics model (examples/mujoco) need beyond the kinematics.
//!
//! The paper gives no masses (no CAD is available): every number in
//! arms_mass_properties() is an ASSUMPTION, chosen so that
//!  * the whole robot weighs about 12.5 kg (the size Table I's 10.6-20.8 Nm
//!    joints carry with margin: in the physics model, docs/simulation.md,
//!    standing needs at most 58 % of Table I's torques and walking 71 %, apart
//!    from single touch-down samples);
//!  * the centre of mass lies well inside the support triangle of Arm 1's wheel
//!    and the two feet when the robot stands on Arms 1-3 (the torso's batteries
//!    and electronics are taken ahead of its centre, at x_B = 0.10 m).
//!
//! ## Link frames (the joint frames of the kinematics, docs/kinematics.md)
//! Each link's centre of mass is given in its own frame, the frame the joint
//! before it rotates (phi_j = axis_sign_j theta_j + zero_offset_j):
//! @code
//!   Arm 1   thigh: mount frame R_y(phi1)       shank: at (0, lateral, -l1) of the thigh, R_y(phi2)
//!           fork:  at (0, 0, -l2) of the shank (the wheel centre), R_z(phi3)    wheel: the fork's origin
//!   Arm 2/3 hip:   mount frame R_x(phi1)       thigh: at (0, d, 0) of the hip, R_y(phi2)
//!           shank: at (0, 0, -l1) of the thigh, R_y(phi3)
//!   Arm 4   yaw:   mount frame R_z(phi1)       link: at (0, 0, shoulder) of the yaw body, R_y(phi2)
//! @endcode
//! so the centre of mass of a link is a fixed point of the same chain whose end
//! point the arms' fk() computes (examples/mujoco/tests/test_model.cpp checks
//! centre_of_mass() against MuJoCo's, an independent physics engine, to 1e-9 m).
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "arms/kinematics/whole_body.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/arms_joints.hpp"

namespace arms::robot {

//! One rigid link: mass, centre of mass in the link frame, principal moments about it (link axes).
struct LinkMass {
  double mass = 0.0;                                  ///< kg (>= 0)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< link frame, m
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  ///< principal moments along the link frame's axes, kg m^2
};

//! The passive wheels on the torso (ASSUMED: the motion generator's passive axle at x_B = -0.15 m,
//! radius and axle height such that they touch the ground at the home height 0.25 m).
struct PassiveWheels {
  double axle_x = -0.15;       ///< x_B of the axle, m
  double half_track = 0.15;    ///< |y_B| of each wheel, m (track width 0.30 m, robot/tricycle.hpp)
  double axle_z = -0.20;       ///< z_B of the axle, m
  double radius = 0.05;        ///< m: axle_z - radius = -0.25 m, the home height
};

//! Every mass of the robot (ASSUMED, see the file comment), by link.
struct MassProperties {
  LinkMass torso;          ///< torso frame (with the electronics and batteries)
  LinkMass passive_wheel;  ///< each of the two, at its axle
  LinkMass arm1_thigh, arm1_shank, arm1_fork, wheel;
  LinkMass leg_hip, leg_thigh, leg_shank;  ///< Arm 2; Arm 3 is its mirror image (y -> -y)
  LinkMass arm4_yaw, arm4_link;
  PassiveWheels passive{};

  //! Every mass times `scale` (inertias too): a heavier or lighter robot of the same shape.
  [[nodiscard]] MassProperties scaled(double scale) const noexcept {
    MassProperties out = *this;
    LinkMass* links[] = {&out.torso,     &out.passive_wheel, &out.arm1_thigh, &out.arm1_shank,
                         &out.arm1_fork, &out.wheel,         &out.leg_hip,    &out.leg_thigh,
                         &out.leg_shank, &out.arm4_yaw,      &out.arm4_link};
    for (LinkMass* l : links) {
      l->mass *= scale;
      l->inertia *= scale;
    }
    return out;
  }

  //! The sum of all link masses (two passive wheels, two legs), kg.
  [[nodiscard]] double total() const noexcept {
    return torso.mass + 2.0 * passive_wheel.mass + arm1_thigh.mass + arm1_shank.mass + arm1_fork.mass + wheel.mass +
           2.0 * (leg_hip.mass + leg_thigh.mass + leg_shank.mass) + arm4_yaw.mass + arm4_link.mass;
  }
};

namespace detail {
//! A uniform rod of mass m and length l along the z axis of its frame, from 0 to -l (radius r).
[[nodiscard]] inline LinkMass rod_down(double m, double l, double r) noexcept {
  LinkMass out;
  out.mass = m;
  out.com = Eigen::Vector3d(0.0, 0.0, -0.5 * l);
  const double across = m * (3.0 * r * r + l * l) / 12.0;
  out.inertia = Eigen::Vector3d(across, across, 0.5 * m * r * r);
  return out;
}
//! A uniform box with full side lengths (a, b, c) centred at `com`.
[[nodiscard]] inline LinkMass box(double m, const Eigen::Vector3d& com, double a, double b, double c) noexcept {
  LinkMass out;
  out.mass = m;
  out.com = com;
  out.inertia = Eigen::Vector3d(m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0);
  return out;
}
//! A disc (wheel) of mass m, radius r, thickness w, axle along y, centred at the origin.
[[nodiscard]] inline LinkMass disc_y(double m, double r, double w) noexcept {
  LinkMass out;
  out.mass = m;
  const double across = m * (3.0 * r * r + w * w) / 12.0;
  out.inertia = Eigen::Vector3d(across, 0.5 * m * r * r, across);
  return out;
}
}  // namespace detail

//! The ASSUMED ARMS masses (file comment): 12.5 kg in all.
//! | link | kg | shape of the inertia |
//! |---|---|---|
//! | torso | 6.0 | box 0.40 x 0.24 x 0.10 m, centre of mass at (0.10, 0, 0) |
//! | passive wheel (each) | 0.2 | disc r = 0.05 m |
//! | Arm 1 thigh, shank | 0.9, 0.7 | rods 0.18 m (the theta12 and theta13 motors in them) |
//! | Arm 1 fork, wheel | 0.3, 0.6 | the theta_w motor in the fork; disc r = 0.06 m |
//! | Arm 2/3 hip, thigh, shank | 0.3, 0.7, 0.4 | rods (the knee motor in the thigh) |
//! | Arm 4 yaw body, link | 0.3, 0.5 | rod 0.05 m; rod 0.25 m |
[[nodiscard]] inline MassProperties arms_mass_properties(
    const kinematics::WholeBodyParameters<double>& body = robot::arms_whole_body<double>()) noexcept {
  MassProperties m;
  m.torso = detail::box(6.0, Eigen::Vector3d(0.10, 0.0, 0.0), 0.40, 0.24, 0.10);
  m.passive_wheel = detail::disc_y(0.2, m.passive.radius, 0.03);
  m.arm1_thigh = detail::rod_down(0.9, body.arm1.thigh, 0.03);
  m.arm1_shank = detail::rod_down(0.7, body.arm1.shank, 0.03);
  m.arm1_fork = detail::box(0.3, Eigen::Vector3d(0.0, 0.0, 0.03), 0.05, 0.05, 0.06);
  m.wheel = detail::disc_y(0.6, body.arm1.wheel_radius, 0.03);
  m.leg_hip = detail::box(0.3, Eigen::Vector3d(0.0, 0.5 * body.arm2.hip_offset, 0.0), 0.05, 0.05, 0.05);
  m.leg_thigh = detail::rod_down(0.7, body.arm2.thigh, 0.025);
  m.leg_shank = detail::rod_down(0.4, body.arm2.shank, 0.02);
  m.arm4_yaw = detail::box(0.3, Eigen::Vector3d(0.0, 0.0, 0.5 * body.arm4.shoulder_offset), 0.05, 0.05,
                           std::fabs(body.arm4.shoulder_offset) + 0.01);
  m.arm4_link = detail::rod_down(0.5, body.arm4.link_length, 0.02);
  // Arm 4's link points along x (not -z): rotate the rod.
  m.arm4_link.com = Eigen::Vector3d(0.5 * body.arm4.link_length, 0.0, 0.0);
  m.arm4_link.inertia = Eigen::Vector3d(m.arm4_link.inertia[2], m.arm4_link.inertia[0], m.arm4_link.inertia[1]);
  return m;
}

//! The frames of every link for the 11 arm joint angles q (robot::Joint order, torso frame).
struct LinkFrames {
  struct Frame {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    [[nodiscard]] Eigen::Vector3d point(const Eigen::Vector3d& p) const noexcept { return origin + rotation * p; }
  };
  Frame arm1_thigh, arm1_shank, arm1_fork;
  std::array<Frame, 2> hip, thigh, shank;  ///< Arm 2, Arm 3
  Frame arm4_yaw, arm4_link;
};

namespace detail {
[[nodiscard]] inline Eigen::Matrix3d rot(int axis, double angle) noexcept {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}
}  // namespace detail

//! The link frames of the chain in the file comment, torso frame. q: theta11..theta42 (11), rad.
[[nodiscard]] inline LinkFrames link_frames(const kinematics::WholeBodyParameters<double>& body,
                                            const Eigen::Matrix<double, 11, 1>& q) noexcept {
  using detail::rot;
  LinkFrames f;
  const auto phi = [](double sign, double offset, double theta) { return sign * theta + offset; };
  {
    const auto& a = body.arm1;
    f.arm1_thigh.origin = a.mount_position;
    f.arm1_thigh.rotation = a.mount_rotation * rot(1, phi(a.axis_sign[0], a.zero_offset[0], q[0]));
    f.arm1_shank.origin = f.arm1_thigh.point(Eigen::Vector3d(0.0, a.lateral_offset, -a.thigh));
    f.arm1_shank.rotation = f.arm1_thigh.rotation * rot(1, phi(a.axis_sign[1], a.zero_offset[1], q[1]));
    f.arm1_fork.origin = f.arm1_shank.point(Eigen::Vector3d(0.0, 0.0, -a.shank));
    f.arm1_fork.rotation = f.arm1_shank.rotation * rot(2, phi(a.axis_sign[2], a.zero_offset[2], q[2]));
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& a = k == 0 ? body.arm2 : body.arm3;
    const Eigen::Index first = k == 0 ? 3 : 6;
    f.hip[k].origin = a.mount_position;
    f.hip[k].rotation = a.mount_rotation * rot(0, phi(a.axis_sign[0], a.zero_offset[0], q[first]));
    f.thigh[k].origin = f.hip[k].point(Eigen::Vector3d(0.0, a.hip_offset, 0.0));
    f.thigh[k].rotation = f.hip[k].rotation * rot(1, phi(a.axis_sign[1], a.zero_offset[1], q[first + 1]));
    f.shank[k].origin = f.thigh[k].point(Eigen::Vector3d(0.0, 0.0, -a.thigh));
    f.shank[k].rotation = f.thigh[k].rotation * rot(1, phi(a.axis_sign[2], a.zero_offset[2], q[first + 2]));
  }
  {
    const auto& a = body.arm4;
    f.arm4_yaw.origin = a.mount_position;
    f.arm4_yaw.rotation = a.mount_rotation * rot(2, phi(a.axis_sign[0], a.zero_offset[0], q[9]));
    f.arm4_link.origin = f.arm4_yaw.point(Eigen::Vector3d(0.0, 0.0, a.shoulder_offset));
    f.arm4_link.rotation = f.arm4_yaw.rotation * rot(1, phi(a.axis_sign[1], a.zero_offset[1], q[10]));
  }
  return f;
}

//! Whole-robot centre of mass in the torso frame, m, and the total mass, kg.
struct CentreOfMass {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double mass = 0.0;
};

//! The robot's centre of mass (torso frame) for joint angles q, plus `extra` point masses
//! (torso frame: a carried object). The links' elastic deflections are neglected (mm).
[[nodiscard]] inline CentreOfMass centre_of_mass(const kinematics::WholeBodyParameters<double>& body,
                                                 const MassProperties& m, const Eigen::Matrix<double, 11, 1>& q,
                                                 const Eigen::Vector3d& extra_position = Eigen::Vector3d::Zero(),
                                                 double extra_mass = 0.0) noexcept {
  const LinkFrames f = link_frames(body, q);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  const auto add = [&](double mk, const Eigen::Vector3d& p) {
    sum += mk * p;
    mass += mk;
  };
  add(m.torso.mass, m.torso.com);
  for (const double side : {-1.0, 1.0}) {
    add(m.passive_wheel.mass, Eigen::Vector3d(m.passive.axle_x, side * m.passive.half_track, m.passive.axle_z));
  }
  add(m.arm1_thigh.mass, f.arm1_thigh.point(m.arm1_thigh.com));
  add(m.arm1_shank.mass, f.arm1_shank.point(m.arm1_shank.com));
  add(m.arm1_fork.mass, f.arm1_fork.point(m.arm1_fork.com));
  add(m.wheel.mass, f.arm1_fork.point(m.wheel.com));
  for (std::size_t k = 0; k < 2; ++k) {
    // Arm 3 is Arm 2's mirror image: its link centres of mass mirror Arm 2's (y -> -y in the link frame,
    // which the mirrored mount and hip offset already are, so only the hip's own offset flips).
    const Eigen::Vector3d hip_com(m.leg_hip.com.x(), k == 0 ? m.leg_hip.com.y() : -m.leg_hip.com.y(), m.leg_hip.com.z());
    add(m.leg_hip.mass, f.hip[k].point(hip_com));
    add(m.leg_thigh.mass, f.thigh[k].point(m.leg_thigh.com));
    add(m.leg_shank.mass, f.shank[k].point(m.leg_shank.com));
  }
  add(m.arm4_yaw.mass, f.arm4_yaw.point(m.arm4_yaw.com));
  add(m.arm4_link.mass, f.arm4_link.point(m.arm4_link.com));
  if (extra_mass > 0.0) add(extra_mass, extra_position);
  CentreOfMass out;
  out.mass = mass;
  out.position = mass > 0.0 ? (sum / mass).eval() : Eigen::Vector3d::Zero();
  return out;
}

}  // namespace arms::robot
