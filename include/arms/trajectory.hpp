// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the trajectory/ area: joint limits, braking, step 1, step 2, the no-overshoot lookahead, and their composition.
#pragma once

#include "arms/config.hpp"

#include "arms/trajectory/angle_limit_filter.hpp"
#include "arms/trajectory/braking.hpp"
#include "arms/trajectory/joint_limits.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "arms/trajectory/target_lookahead.hpp"
#include "arms/trajectory/velocity_acceleration_modifier.hpp"
