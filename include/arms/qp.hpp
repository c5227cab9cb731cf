// SPDX-License-Identifier: MIT
//! @file
//! Umbrella header of the qp/ area: the exact step-1 QP.
#pragma once

#include "arms/config.hpp"

#include "arms/qp/rate_qp.hpp"
