// SPDX-License-Identifier: MIT
//! @file
//! Test-wide settings: the multiplier of randomized instance counts.
//! Raise it for long runs: `./trajectory_test_joint_trajectory_modifier --arms-scale=100`
//! or `ARMS_TEST_SCALE=100 ctest`. A fraction lowers them (at least one instance each), for slow
//! targets: `ARMS_TEST_SCALE=0.05` under an emulator (scripts/test-aarch64.sh).
#pragma once

#include <algorithm>
#include <cstdint>

namespace arms::test {

double& scale_storage() noexcept;

//! How many random instances a test runs: its CI count times the scale, rounded, at least 1.
[[nodiscard]] inline long scaled(long ci_count) noexcept {
  return std::max(1L, static_cast<long>(static_cast<double>(ci_count) * scale_storage() + 0.5));
}

//! Whether a test runs the whole fixed list of its cases (layouts, corners) rather than the ones CI
//! runs (each test's comment says which and why): at a scale above 1, the long runs
//! (`ARMS_TEST_SCALE=3 ctest -R BlockLayout`).
[[nodiscard]] inline bool full_case_lists() noexcept { return scale_storage() > 1.0; }

//! The base seed of every randomized test; each test derives its own from it.
inline constexpr std::uint64_t kSeed = 20261212;

}  // namespace arms::test
