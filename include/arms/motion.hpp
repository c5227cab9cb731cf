// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the motion/ area: scenarios as data (keyframes), their CSV form, their
//! real-time interpolation into robot::RobotCommand (monotone C1), the generators of the
//! paper's configurations built with a KeyframeBuilder, and their static-stability check.
//! See docs/motion.md.
#pragma once

#include "arms/config.hpp"

#include "arms/motion/generators.hpp"
#include "arms/motion/keyframe_builder.hpp"
#include "arms/motion/scenario.hpp"
#include "arms/motion/scenario_csv.hpp"
#include "arms/motion/scenario_sampler.hpp"
#include "arms/motion/stability.hpp"
