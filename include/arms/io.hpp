// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the io/ area: unit conversions for the paper's D/A and counter boards.
#pragma once

#include "arms/config.hpp"

#include "arms/io/board_conversion.hpp"
