// SPDX-License-Identifier: MIT
//! @file
//! Everything in arms_control.
#pragma once

#include "arms/config.hpp"

#include "arms/control.hpp"
#include "arms/io.hpp"
#include "arms/kinematics.hpp"
#include "arms/motion.hpp"
#include "arms/qp.hpp"
#include "arms/robot.hpp"
#include "arms/sim.hpp"
#include "arms/trajectory.hpp"
