// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the kinematics/ area: closed-form IK, FK and Jacobians
//! of the four ARMS arms (paper Fig. 3, "inverse kinematics") and their parameter structs;
//! the ARMS values are robot/arms_geometry.hpp.
#pragma once

#include "arms/config.hpp"

#include "arms/kinematics/arm_geometry.hpp"
#include "arms/kinematics/geometry_error.hpp"
#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/planar_two_link.hpp"
#include "arms/kinematics/wheel_arm.hpp"
#include "arms/kinematics/whole_body.hpp"
