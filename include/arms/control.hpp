// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the control/ area: the proxy-based sliding mode controller (paper eq. (4)).
#pragma once

#include "arms/control/psmc.hpp"
