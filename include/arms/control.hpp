// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the control/ area: the proxy-based sliding mode controller (paper eq. (4)),
//! the hold between the two rates and the per-joint pipeline of Fig. 3.
#pragma once

#include "arms/config.hpp"

#include "arms/control/joint_config.hpp"
#include "arms/control/joint_controller.hpp"
#include "arms/control/psmc.hpp"
#include "arms/control/reference_hold.hpp"
