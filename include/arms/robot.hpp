// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the robot/ area: the ARMS joint set and the per-joint pipeline.
#pragma once

#include "arms/robot/arms_joints.hpp"
#include "arms/robot/joint_controller.hpp"
#include "arms/robot/tricycle.hpp"
