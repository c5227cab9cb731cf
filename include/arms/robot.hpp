// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the robot/ area: the ARMS joint set, gains, geometry and link masses,
//! the whole-robot controller (two rates) and the wheeled-driving kinematics.
#pragma once

#include "arms/config.hpp"

#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/robot/faults.hpp"
#include "arms/robot/latest_value.hpp"
#include "arms/robot/mass_properties.hpp"
#include "arms/robot/robot_command.hpp"
#include "arms/robot/robot_controller.hpp"
#include "arms/robot/reference_frame.hpp"
#include "arms/robot/robot_parameters.hpp"
#include "arms/robot/robot_servo.hpp"
#include "arms/robot/robot_trajectory.hpp"
#include "arms/robot/tricycle.hpp"
