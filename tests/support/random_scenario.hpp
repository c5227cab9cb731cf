// SPDX-License-Identifier: MIT
//! @file
//! Random valid scenarios for the motion tests (tests/motion/test_scenario*.cpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <random>

#include <gtest/gtest.h>

#include "arms/motion/scenario.hpp"

namespace arms::test {

//! n keyframes from a random start time; `wild`: values up to 1e20 in magnitude and steps from 1e-5 s.
inline motion::Scenario random_scenario(std::mt19937_64& rng, std::size_t n, bool wild) {
  using motion::Keyframe;
  using motion::Scenario;

  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> dt(0.01, 2.0);
  Scenario s;
  double t = u(rng) * 5.0;
  for (std::size_t i = 0; i < n; ++i) {
    Keyframe k;
    k.t = t;
    for (double& v : k.value) v = wild ? u(rng) * std::pow(10.0, 20.0 * u(rng)) : u(rng);
    EXPECT_EQ(s.add(k), motion::KeyframeError::kNone);
    t += wild ? dt(rng) * std::pow(10.0, 3.0 * u(rng)) : dt(rng);
  }
  return s;
}

}  // namespace arms::test
