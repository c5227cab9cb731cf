// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the sim/ area: the mock joint plant.
#pragma once

#include "arms/config.hpp"

#include "arms/sim/joint_plant.hpp"
