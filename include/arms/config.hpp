// SPDX-License-Identifier: MIT
//! @file
//! Included first by every arms_control header: the language check, and the
//! house rules every header follows.
//!
//! ## Layers (lowest first; a header includes only its own layer or lower ones)
//! detail < qp < trajectory < control < kinematics < sim, io < robot < motion, then the
//! umbrella headers arms/<area>.hpp and arms/arms.hpp. The order is written
//! down once, in cmake/layers.cmake, and checked by the `layers` test.
//!
//! ## Namespaces
//! Every folder arms/<area>/ has the namespace arms::<area>, except the
//! single-joint pipeline of the paper, trajectory/ and control/, which is the
//! library's core and lives in arms:: itself (arms::JointTrajectoryModifier,
//! arms::Psmc, arms::JointController).
#pragma once

#if defined(_MSVC_LANG)
#define ARMS_CPLUSPLUS _MSVC_LANG
#else
#define ARMS_CPLUSPLUS __cplusplus
#endif

#if ARMS_CPLUSPLUS < 201703L
#error "arms_control requires C++17 or newer (e.g. -std=c++17, or CMake: target_compile_features(... cxx_std_17))"
#endif
