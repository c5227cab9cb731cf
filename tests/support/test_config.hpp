// SPDX-License-Identifier: MIT
//! @file
//! Test-wide settings: the multiplier of randomized instance counts.
//! Raise it for long runs: `./trajectory_test_joint_trajectory_modifier --arms-scale=100`
//! or `ARMS_TEST_SCALE=100 ctest`.
#pragma once

#include <algorithm>
#include <cstdint>

namespace arms::test {

long& scale_storage() noexcept;

//! How many random instances a test runs: its CI count times the scale.
[[nodiscard]] inline long scaled(long ci_count) noexcept { return ci_count * scale_storage(); }

//! The base seed of every randomized test; each test derives its own from it.
inline constexpr std::uint64_t kSeed = 20261212;

}  // namespace arms::test
