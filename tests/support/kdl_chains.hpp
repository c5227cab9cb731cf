// SPDX-License-Identifier: MIT
//! @file
//! orocos-kdl chains built from the same parameter structs as the closed-form
//! arms (test and benchmark only: KDL is an independent FK/Jacobian oracle and
//! the numerical IK baseline). Each chain starts with a fixed segment to the
//! mount frame; joint scale/offset carry axis_sign and zero_offset.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>

#include <Eigen/Core>

#include "arms/kinematics.hpp"

namespace arms::test {

//! A segment whose tip is `local_tip` in the joint's rotated frame. KDL's
//! Segment constructor stores joint.pose(0)^-1 f_tip (the tip is given in the
//! parent frame at joint input 0, where a joint offset already applies), so
//! pass joint.pose(0) local_tip to get pose(q) = joint.pose(q) local_tip.
inline KDL::Segment kdl_segment(const KDL::Joint& joint, const KDL::Frame& local_tip) {
  return KDL::Segment(joint, joint.pose(0.0) * local_tip);
}

inline KDL::Frame kdl_mount(const Eigen::Matrix3d& r, const Eigen::Vector3d& p) {
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(p[0], p[1], p[2]));
}

//! Arm 1: RotY (theta11), RotY (theta12), RotZ (theta13, about the shank); the tip frame has
//! x = rolling direction, y = axle, z = steering axis (up the shank), origin = wheel centre.
inline KDL::Chain kdl_chain(const arms::kinematics::WheelArmParametersd& p) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), kdl_mount(p.mount_rotation, p.mount_position)));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotY, p.axis_sign[0], p.zero_offset[0]),
                                KDL::Frame(KDL::Vector(0, p.lateral_offset, -p.thigh))));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotY, p.axis_sign[1], p.zero_offset[1]),
                                KDL::Frame(KDL::Vector(0, 0, -p.shank))));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotZ, p.axis_sign[2], p.zero_offset[2]), KDL::Frame()));
  return chain;
}

//! Arms 2 and 3: RotX (abduction), offset d along y, RotY, thigh, RotY, shank.
inline KDL::Chain kdl_chain(const arms::kinematics::LegArmParametersd& p) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), kdl_mount(p.mount_rotation, p.mount_position)));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotX, p.axis_sign[0], p.zero_offset[0]),
                                KDL::Frame(KDL::Vector(0, p.hip_offset, 0))));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotY, p.axis_sign[1], p.zero_offset[1]),
                                KDL::Frame(KDL::Vector(0, 0, -p.thigh))));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotY, p.axis_sign[2], p.zero_offset[2]),
                                KDL::Frame(KDL::Vector(0, 0, -p.shank))));
  return chain;
}

//! Arm 4: RotZ (yaw), shoulder offset along z, RotY (pitch), link along x.
inline KDL::Chain kdl_chain(const arms::kinematics::PanTiltArmParametersd& p) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), kdl_mount(p.mount_rotation, p.mount_position)));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotZ, p.axis_sign[0], p.zero_offset[0]),
                                KDL::Frame(KDL::Vector(0, 0, p.shoulder_offset))));
  chain.addSegment(kdl_segment(KDL::Joint(KDL::Joint::RotY, p.axis_sign[1], p.zero_offset[1]),
                                KDL::Frame(KDL::Vector(p.link_length, 0, 0))));
  return chain;
}

}  // namespace arms::test
