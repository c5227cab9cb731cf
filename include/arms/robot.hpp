// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the robot/ area: the ARMS joint set, the per-joint pipeline, the
//! whole-robot controller (two rates), the wheeled-driving kinematics and the link masses.
#pragma once

#include "arms/robot/arms_joints.hpp"
#include "arms/robot/joint_controller.hpp"
#include "arms/robot/latest_value.hpp"
#include "arms/robot/mass_properties.hpp"
#include "arms/robot/robot_command.hpp"
#include "arms/robot/robot_controller.hpp"
#include "arms/robot/robot_parameters.hpp"
#include "arms/robot/robot_servo.hpp"
#include "arms/robot/robot_trajectory.hpp"
#include "arms/robot/tricycle.hpp"
