// SPDX-License-Identifier: MIT
//! @file
//! The MuJoCo model (MJCF) of the whole ARMS robot, generated from the
//! library's own parameters: the arms' geometry, joint axes, signs and zero
//! offsets (kinematics::WholeBodyParameters), Table I's angle limits and
//! torques (robot::kArmsJoints), the wheel radius, and the assumed masses of
//! robot/mass_properties.hpp. So the model and the kinematics cannot drift
//! apart (tests/test_model.cpp: MuJoCo's forward kinematics = the library's FK).
//!
//! ## Body tree (frames = the link frames of robot/mass_properties.hpp)
//! @code
//!   world
//!   +- floor (plane z = 0, friction an option; priority 1, so every contact with the ground has the
//!      ground's friction: MuJoCo otherwise takes the larger of the two geoms' coefficients)
//!   +- torso (free joint; torso frame Sigma_B)
//!      +- passive_wheel_l / _r   hinge about y, sphere contact
//!      +- arm1_thigh  theta11 (y)  +- arm1_shank theta12 (y)  +- arm1_fork theta13 (z) + spring13 (z)
//!      |                                                          +- wheel theta_w (y), sphere contact
//!      +- arm2_hip theta21 (x) +- arm2_thigh theta22 (y) +- arm2_shank theta23 (y) + spring23 (y), foot
//!      +- arm3_...  (mirror image)
//!      +- arm4_yaw theta41 (z) +- arm4_link theta42 (y)
//! @endcode
//! A joint's axis is axis_sign_j times the kinematic axis and its body is turned
//! by zero_offset_j about it, so qpos = theta_j (the motor's joint angle).
//!
//! ## The paper's elasticity (assumed stiffness, ModelOptions)
//! Arm 1 has "a spring between the motors for theta13 and theta_w": spring13, a
//! passive spring-damper hinge about the steering axis between the theta13 motor
//! and the wheel fork. Arms 2 and 3 are series elastic: spring23 / spring33, a
//! passive spring-damper hinge at the knee between the theta23 motor and the
//! shank. Composed in one body (MuJoCo applies a body's joints in order), the
//! motor's rotor inertia (armature) sits on the motor coordinate and the link on
//! motor + spring angle: the kinetic energy of a series elastic actuator. The
//! encoders read the motor joints (examples/mujoco/mujoco_backend.hpp).
//!
//! ## Contacts
//! The robot's collision geoms collide with the floor and with free objects,
//! never with each other: the wheel (sphere of the wheel radius at the wheel
//! centre: the contact a radius below the centre, the kinematics' zero-camber
//! model), the passive wheels, the feet (spheres of radius foot_radius centred on
//! the kinematic foot point: the simulation raises the feet's commanded height by
//! that radius), the torso box (a fall: the torso touches the ground) and Arm 4's tip.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "arms/kinematics.hpp"
#include "arms/robot.hpp"

namespace arms::mujoco {

//! Everything about the model that is not a library parameter (ASSUMED values, docs/simulation.md).
struct ModelOptions {
  double timestep = 0.00025;    ///< s: one MuJoCo step per servo period Tc
  double friction = 0.8;        ///< ground (and feet, wheels) sliding friction coefficient
  double mass_scale = 1.0;      ///< every link mass and inertia times this
  double spring13_stiffness = 60.0;   ///< Nm/rad, Arm 1 steering spring (ASSUMED)
  double spring13_damping = 0.3;      ///< Nm s/rad
  double knee_spring_stiffness = 400.0;  ///< Nm/rad, Arms 2/3 series elasticity (ASSUMED)
  double knee_spring_damping = 1.0;      ///< Nm s/rad
  double foot_radius = 0.015;   ///< m
  //! Reflected rotor inertia per motor, kg m^2: ASSUMED rotor inertias of the SGM7A class (6.5e-6 kg m^2
  //! for the 01, 4e-6 for the A5, 2.2e-5 for the 04) times the gear ratio squared (21^2, 21^2, 5^2,
  //! drivers/board.hpp's ratios), with the gearbox's own inertia neglected.
  double armature_large = 0.0029;  ///< the 20.8 Nm joints (SGM7A-01, gear 21)
  double armature_small = 0.0018;  ///< the 10.6 Nm joints (SGM7A-A5, gear 21)
  double armature_wheel = 0.00055;  ///< theta_w (SGM7A-04, gear 5)
  double joint_friction = 0.05;     ///< Coulomb friction of each motor joint (gear), Nm (ASSUMED)
  double joint_damping = 0.02;      ///< viscous friction of each motor joint, Nm s/rad (ASSUMED)
  //! Extra attributes of <option>. Default: elliptic friction cones with impratio 10. With MuJoCo's
  //! default (pyramidal cones, impratio 1) the soft friction constraints let an object squeezed by the
  //! feet creep down through the grasp at about 7 mm/s (exp3); elliptic cones and impratio 10 stiffen
  //! the friction relative to the normal force: 0.4 mm/s.
  std::string option_attributes = "cone=\"elliptic\" impratio=\"10\"";
  std::string extra_assets;     ///< MJCF inserted into <asset>
  std::string extra_worldbody;  ///< MJCF inserted into <worldbody> (objects of an experiment)
  std::string extra_torso;      ///< MJCF inserted into the torso body
  std::string extra_arm4_link;  ///< MJCF inserted into Arm 4's link body (e.g. a gripper site)
  std::string extra_equality;   ///< MJCF inserted into <equality>
  //! The floor plane's orientation (world from course frame): identity = level ground; a rotation about y
  //! by -slope makes the floor an incline rising along +x (the terrain experiments, experiments.hpp).
  Eigen::Matrix3d floor_rotation = Eigen::Matrix3d::Identity();
};

//! The motor joints' names in robot::Joint order (Table I's names), as in the model.
inline constexpr std::array<const char*, robot::kJointCount> kMotorJointNames = {
    {"theta11", "theta12", "theta13", "theta21", "theta22", "theta23", "theta31", "theta32", "theta33", "theta41",
     "theta42", "theta_w"}};

namespace detail {

//! Shortest round-trip decimal of a double.
inline std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}
inline std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
inline std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
inline std::string inertial(const robot::LinkMass& l, double scale) {
  // MuJoCo needs positive masses and inertias; a massless link gets a token 1 g.
  const double m = l.mass > 0.0 ? l.mass * scale : 1e-3;
  Eigen::Vector3d i = l.inertia * scale;
  for (int k = 0; k < 3; ++k) i[k] = std::fmax(i[k], 1e-7);
  return "<inertial pos=\"" + vec(l.com) + "\" mass=\"" + num(m) + "\" diaginertia=\"" + vec(i) + "\"/>\n";
}
//! A motor joint with Table I's range (the wheel: unlimited).
inline std::string motor_joint(robot::Joint j, const Eigen::Vector3d& axis, double sign, const ModelOptions& o) {
  const robot::JointSpec& spec = robot::arms_joint(j);
  const double armature = j == robot::Joint::kWheel ? o.armature_wheel
                          : spec.limits.torque_max > 15.0 ? o.armature_large
                                                          : o.armature_small;
  std::string s = "<joint name=\"" + std::string(spec.name) + "\" type=\"hinge\" axis=\"" + vec(sign * axis) + "\"";
  if (std::isfinite(spec.limits.angle_min)) {
    // Table I's range widened by the encoder check's margin: the trajectory keeps the reference inside
    // the limits, the model's hard stops only catch a joint that ran away.
    s += " limited=\"true\" range=\"" + num(spec.limits.angle_min - 0.1) + " " + num(spec.limits.angle_max + 0.1) + "\"";
  } else {
    s += " limited=\"false\"";
  }
  s += " armature=\"" + num(armature) + "\" frictionloss=\"" + num(o.joint_friction) + "\" damping=\"" +
       num(o.joint_damping) + "\"/>\n";
  return s;
}
inline std::string spring_joint(const char* name, const Eigen::Vector3d& axis, double k, double c) {
  return std::string("<joint name=\"") + name + "\" type=\"hinge\" axis=\"" + vec(axis) +
         "\" limited=\"true\" range=\"-0.5 0.5\" stiffness=\"" + num(k) + "\" damping=\"" + num(c) +
         "\" armature=\"0.0001\"/>\n";
}
inline Eigen::Matrix3d rot(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}
// Collision classes: the robot's geoms (contype 2, conaffinity 1) touch the floor and objects
// (contype 1, conaffinity 3), never each other. Visual geoms touch nothing.
inline constexpr const char* kRobotContact = " contype=\"2\" conaffinity=\"1\" condim=\"3\"";
inline constexpr const char* kVisual = " contype=\"0\" conaffinity=\"0\" group=\"1\"";

}  // namespace detail

//! The MJCF of the ARMS robot for the kinematics `body` and masses `masses` (see the file comment).
//! The torso starts at (0, 0, start_height), level; joints at 0 (set qpos before stepping).
[[nodiscard]] inline std::string arms_mjcf(const kinematics::WholeBodyParameters<double>& body,
                                           const robot::MassProperties& masses, const ModelOptions& o,
                                           double start_height = 0.25) {
  using detail::num;
  using detail::vec;
  using robot::Joint;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();
  const double ms = o.mass_scale;
  std::ostringstream x;
  x << "<mujoco model=\"arms\">\n"
    << "<!-- Generated by arms_sim from the arms_control library's parameters (examples/mujoco/arms_model.hpp). -->\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option timestep=\"" << num(o.timestep) << "\" gravity=\"0 0 -9.81\" " << o.option_attributes << "/>\n"
    << "<size njmax=\"500\" nconmax=\"200\"/>\n"
    << "<visual><global offwidth=\"640\" offheight=\"480\"/><quality shadowsize=\"2048\"/></visual>\n"
    << "<asset>\n"
    << "<texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.82 0.82 0.78\" rgb2=\"0.7 0.7 0.66\" "
       "width=\"256\" height=\"256\"/>\n"
    << "<material name=\"grid\" texture=\"grid\" texrepeat=\"8 8\" reflectance=\"0.05\"/>\n"
    << "<material name=\"torso\" rgba=\"0.25 0.35 0.55 1\"/>\n"
    << "<material name=\"link\" rgba=\"0.85 0.55 0.2 1\"/>\n"
    << "<material name=\"wheel\" rgba=\"0.15 0.15 0.15 1\"/>\n"
    << o.extra_assets << "</asset>\n"
    << "<worldbody>\n"
    << "<light pos=\"0 -1 3\" dir=\"0 0.3 -1\" directional=\"true\" diffuse=\"0.8 0.8 0.8\"/>\n"
    << "<geom name=\"floor\" type=\"plane\" size=\"10 10 0.1\" quat=\"" << detail::quat(o.floor_rotation)
    << "\" material=\"grid\" contype=\"1\" conaffinity=\"3\" condim=\"3\" priority=\"1\" friction=\""
    << num(o.friction) << " 0.005 0.0001\"/>\n"
    << "<body name=\"torso\" pos=\"0 0 " << num(start_height) << "\">\n"
    << "<freejoint name=\"torso\"/>\n"
    << detail::inertial(masses.torso, ms)
    << "<geom name=\"torso\" type=\"box\" size=\"0.2 0.12 0.05\" material=\"torso\"" << detail::kRobotContact
    << "/>\n"
    << "<site name=\"torso\" pos=\"0 0 0\" size=\"0.01\"/>\n";
  // Passive wheels.
  for (const double side : {1.0, -1.0}) {
    const robot::PassiveWheels& p = masses.passive;
    x << "<body name=\"passive_wheel_" << (side > 0 ? "l" : "r") << "\" pos=\""
      << vec(Eigen::Vector3d(p.axle_x, side * p.half_track, p.axle_z)) << "\">\n"
      << "<joint name=\"passive_" << (side > 0 ? "l" : "r") << "\" type=\"hinge\" axis=\"0 1 0\" limited=\"false\" "
      << "damping=\"0.001\"/>\n"
      << detail::inertial(masses.passive_wheel, ms) << "<geom type=\"sphere\" size=\"" << num(p.radius)
      << "\" material=\"wheel\"" << detail::kRobotContact << "/>\n"
      << "</body>\n";
  }
  // Arm 1.
  {
    const auto& a = body.arm1;
    x << "<body name=\"arm1_thigh\" pos=\"" << vec(a.mount_position) << "\" quat=\""
      << detail::quat(a.mount_rotation * detail::rot(1, a.zero_offset[0])) << "\">\n"
      << detail::motor_joint(Joint::kTheta11, ey, a.axis_sign[0], o) << detail::inertial(masses.arm1_thigh, ms)
      << "<geom type=\"capsule\" fromto=\"0 0 0 0 0 " << num(-a.thigh) << "\" size=\"0.02\" material=\"link\""
      << detail::kVisual << "/>\n"
      << "<body name=\"arm1_shank\" pos=\"0 " << num(a.lateral_offset) << " " << num(-a.thigh) << "\" quat=\""
      << detail::quat(detail::rot(1, a.zero_offset[1])) << "\">\n"
      << detail::motor_joint(Joint::kTheta12, ey, a.axis_sign[1], o) << detail::inertial(masses.arm1_shank, ms)
      << "<geom type=\"capsule\" fromto=\"0 0 0 0 0 " << num(-a.shank + a.wheel_radius) << "\" size=\"0.018\" "
      << "material=\"link\"" << detail::kVisual << "/>\n"
      << "<body name=\"arm1_fork\" pos=\"0 0 " << num(-a.shank) << "\" quat=\""
      << detail::quat(detail::rot(2, a.zero_offset[2])) << "\">\n"
      << detail::motor_joint(Joint::kTheta13, ez, a.axis_sign[2], o)
      << detail::spring_joint("spring13", ez, o.spring13_stiffness, o.spring13_damping)
      << detail::inertial(masses.arm1_fork, ms)
      << "<geom type=\"box\" pos=\"0 0 " << num(a.wheel_radius + 0.01) << "\" size=\"0.02 0.03 0.01\" "
      << "material=\"link\"" << detail::kVisual << "/>\n"
      << "<site name=\"wheel_centre\" pos=\"0 0 0\" size=\"0.01\"/>\n"
      << "<body name=\"wheel\" pos=\"0 0 0\">\n"
      << detail::motor_joint(Joint::kWheel, ey, 1.0, o) << detail::inertial(masses.wheel, ms)
      << "<geom name=\"wheel\" type=\"sphere\" size=\"" << num(a.wheel_radius) << "\" rgba=\"0 0 0 0\""
      << detail::kRobotContact << "/>\n"
      << "<geom type=\"cylinder\" quat=\"0.70710678118654757 0.70710678118654757 0 0\" size=\""
      << num(a.wheel_radius) << " 0.015\" material=\"wheel\"" << detail::kVisual << "/>\n"
      << "<geom type=\"box\" size=\"" << num(0.8 * a.wheel_radius) << " 0.016 0.006\" rgba=\"0.9 0.9 0.9 1\""
      << detail::kVisual << "/>\n"
      << "</body>\n</body>\n</body>\n</body>\n";
  }
  // Arms 2 and 3.
  for (int k = 0; k < 2; ++k) {
    const auto& a = k == 0 ? body.arm2 : body.arm3;
    const std::string arm = k == 0 ? "arm2" : "arm3";
    const Joint j1 = k == 0 ? Joint::kTheta21 : Joint::kTheta31;
    const Joint j2 = k == 0 ? Joint::kTheta22 : Joint::kTheta32;
    const Joint j3 = k == 0 ? Joint::kTheta23 : Joint::kTheta33;
    robot::LinkMass hip = masses.leg_hip;
    if (k == 1) hip.com.y() = -hip.com.y();
    x << "<body name=\"" << arm << "_hip\" pos=\"" << vec(a.mount_position) << "\" quat=\""
      << detail::quat(a.mount_rotation * detail::rot(0, a.zero_offset[0])) << "\">\n"
      << detail::motor_joint(j1, ex, a.axis_sign[0], o) << detail::inertial(hip, ms)
      << "<geom type=\"capsule\" fromto=\"-0.03 0 0 0.03 0 0\" size=\"0.022\" material=\"link\"" << detail::kVisual
      << "/>\n"
      << "<body name=\"" << arm << "_thigh\" pos=\"0 " << num(a.hip_offset) << " 0\" quat=\""
      << detail::quat(detail::rot(1, a.zero_offset[1])) << "\">\n"
      << detail::motor_joint(j2, ey, a.axis_sign[1], o) << detail::inertial(masses.leg_thigh, ms)
      << "<geom type=\"capsule\" fromto=\"0 0 0 0 0 " << num(-a.thigh) << "\" size=\"0.018\" material=\"link\""
      << detail::kVisual << "/>\n"
      << "<body name=\"" << arm << "_shank\" pos=\"0 0 " << num(-a.thigh) << "\" quat=\""
      << detail::quat(detail::rot(1, a.zero_offset[2])) << "\">\n"
      << detail::motor_joint(j3, ey, a.axis_sign[2], o)
      << detail::spring_joint(k == 0 ? "spring23" : "spring33", ey, o.knee_spring_stiffness, o.knee_spring_damping)
      << detail::inertial(masses.leg_shank, ms)
      << "<geom type=\"capsule\" fromto=\"0 0 0 0 0 " << num(-a.shank) << "\" size=\"0.014\" material=\"link\""
      << detail::kVisual << "/>\n"
      << "<geom name=\"foot" << (k + 2) << "\" type=\"sphere\" pos=\"0 0 " << num(-a.shank) << "\" size=\""
      << num(o.foot_radius) << "\" rgba=\"0.2 0.2 0.2 1\"" << detail::kRobotContact << "/>\n"
      << "<site name=\"foot" << (k + 2) << "\" pos=\"0 0 " << num(-a.shank) << "\" size=\"0.005\"/>\n"
      << "</body>\n</body>\n</body>\n";
  }
  // Arm 4.
  {
    const auto& a = body.arm4;
    x << "<body name=\"arm4_yaw\" pos=\"" << vec(a.mount_position) << "\" quat=\""
      << detail::quat(a.mount_rotation * detail::rot(2, a.zero_offset[0])) << "\">\n"
      << detail::motor_joint(Joint::kTheta41, ez, a.axis_sign[0], o) << detail::inertial(masses.arm4_yaw, ms)
      << "<geom type=\"cylinder\" pos=\"0 0 " << num(0.5 * a.shoulder_offset) << "\" size=\"0.03 "
      << num(0.5 * std::fabs(a.shoulder_offset)) << "\" material=\"link\"" << detail::kVisual << "/>\n"
      << "<body name=\"arm4_link\" pos=\"0 0 " << num(a.shoulder_offset) << "\" quat=\""
      << detail::quat(detail::rot(1, a.zero_offset[1])) << "\">\n"
      << detail::motor_joint(Joint::kTheta42, ey, a.axis_sign[1], o) << detail::inertial(masses.arm4_link, ms)
      << "<geom type=\"capsule\" fromto=\"0 0 0 " << num(a.link_length) << " 0 0\" size=\"0.016\" material=\"link\""
      << detail::kVisual << "/>\n"
      << "<site name=\"ee4\" pos=\"" << num(a.link_length) << " 0 0\" size=\"0.01\"/>\n"
      << o.extra_arm4_link << "</body>\n</body>\n";
  }
  x << o.extra_torso << "</body>\n" << o.extra_worldbody << "</worldbody>\n";
  x << "<equality>\n" << o.extra_equality << "</equality>\n";
  x << "<actuator>\n";
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const double f = robot::kArmsJoints[j].limits.torque_max;
    x << "<motor name=\"" << kMotorJointNames[j] << "\" joint=\"" << kMotorJointNames[j]
      << "\" ctrllimited=\"true\" ctrlrange=\"" << num(-f) << " " << num(f) << "\" gear=\"1\"/>\n";
  }
  x << "</actuator>\n</mujoco>\n";
  return x.str();
}

}  // namespace arms::mujoco
