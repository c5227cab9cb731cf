// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the motion/ area (issue 5, section 2): scenarios as data
//! (CSV keyframes, monotone C1 interpolation into robot::RobotCommand) and the
//! generators of the paper's configurations. See docs/motion.md.
#pragma once

#include "arms/config.hpp"

#include "arms/motion/generators.hpp"
#include "arms/motion/scenario.hpp"
