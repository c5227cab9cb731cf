// SPDX-License-Identifier: MIT
// Tests of the joint-range helpers (arms/kinematics/detail/joint_range.hpp).
// Oracles: brute force over the candidates with the rule written out (sort by the cost pair with
// the index as the last key; the preferred branch first), std::clamp per component.
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/kinematics/detail/joint_range.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <utility>

#include "support/test_config.hpp"

namespace {

namespace kd = arms::kinematics::detail;
using Vector3 = Eigen::Vector3d;
using Limits = std::array<double, 3>;

TEST(JointRange, ClampIntoAndInsideAgreeWithStdClamp) {
  std::mt19937_64 rng(arms::test::kSeed + 501);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    Limits lo{}, hi{};
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = u(rng);
      hi[k] = lo[k] + std::fabs(u(rng));
    }
    const Vector3 q(u(rng), u(rng), u(rng));
    const Vector3 c = kd::clamp_into(q, lo, hi);
    bool in = true;
    for (int j = 0; j < 3; ++j) {
      const auto k = static_cast<std::size_t>(j);
      ASSERT_TRUE(std::equal_to<double>{}(c[j], std::clamp(q[j], lo[k], hi[k])));
      in = in && q[j] >= lo[k] && q[j] <= hi[k];
    }
    ASSERT_EQ(kd::inside(q, lo, hi), in);
    ASSERT_TRUE(kd::inside(c, lo, hi));
  }
  Vector3 nan(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_FALSE(kd::inside(nan, Limits{{-1, -1, -1}}, Limits{{1, 1, 1}}));
}

TEST(JointRange, ChooseBranchIsThePreferredElseTheNearestFeasible) {
  std::mt19937_64 rng(arms::test::kSeed + 502);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const Limits lo{{-1.0, -1.0, -1.0}}, hi{{1.0, 1.0, 1.0}};
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    Vector3 candidate[4];
    for (Vector3& c : candidate) c = Vector3(u(rng), u(rng), u(rng)) * (i % 3 == 0 ? 0.5 : 1.0);
    const Vector3 current(u(rng), u(rng), u(rng));
    const auto preferred = static_cast<std::uint8_t>(i % 6 == 5 ? 0xFF : i % 5);  // 0xFF: none (kClosestBranch)
    std::uint8_t feasible = 0;
    const int got = kd::choose_branch(candidate, 4, lo, hi, current, preferred, feasible);
    // Oracle.
    std::uint8_t mask = 0;
    int expected = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int b = 0; b < 4; ++b) {
      const Vector3& c = candidate[b];
      if (!((c.array() >= -1.0).all() && (c.array() <= 1.0).all())) continue;
      mask = static_cast<std::uint8_t>(mask | (1u << b));
      const double d = (c - current).squaredNorm();
      if (expected < 0 || d < best) {
        expected = b;
        best = d;
      }
    }
    if (preferred < 4 && ((static_cast<unsigned>(mask) >> preferred) & 1u) != 0) expected = preferred;
    ASSERT_EQ(got, expected) << i;
    ASSERT_EQ(feasible, mask);
  }
}

TEST(JointRange, NearestClampedIsTheLexicographicMinimum) {
  std::mt19937_64 rng(arms::test::kSeed + 503);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_int_distribution<int> level(0, 2);
  const Limits lo{{-1.0, -0.5, -2.0}}, hi{{1.0, 0.5, 0.0}};
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    Vector3 candidate[4];
    for (Vector3& c : candidate) c = Vector3(u(rng), u(rng), u(rng));
    // Costs with exact ties in the first key (coarse levels) and NaN now and then.
    std::array<std::pair<double, double>, 4> costs{};
    for (auto& c : costs) {
      c = {static_cast<double>(level(rng)), u(rng)};
      if (i % 50 == 0) c.first = std::numeric_limits<double>::quiet_NaN();
    }
    int calls = 0;
    const auto cost = [&](const Vector3& q) {
      // The cost is evaluated on the clamped candidate, in order.
      EXPECT_TRUE(kd::inside(q, lo, hi));
      return costs[static_cast<std::size_t>(calls++)];
    };
    Vector3 q = Vector3::Constant(99.0);
    std::pair<double, double> best;
    const int got = kd::nearest_clamped(candidate, 4, lo, hi, cost, q, best);
    ASSERT_EQ(calls, 4);
    // Oracle: the first index of the lexicographic minimum among non-NaN first keys.
    int expected = -1;
    for (int b = 0; b < 4; ++b) {
      const auto& c = costs[static_cast<std::size_t>(b)];
      if (std::isnan(c.first)) continue;
      if (expected < 0 || std::tie(c.first, c.second) < std::tie(costs[static_cast<std::size_t>(expected)].first,
                                                                   costs[static_cast<std::size_t>(expected)].second)) {
        expected = b;
      }
    }
    ASSERT_EQ(got, expected) << i;
    if (expected >= 0) {
      ASSERT_TRUE(q.isApprox(kd::clamp_into(candidate[expected], lo, hi), 0.0));
      ASSERT_TRUE(std::equal_to<double>{}(best.second, costs[static_cast<std::size_t>(expected)].second));
    } else {
      ASSERT_TRUE(q.isApprox(Vector3::Constant(99.0), 0.0));
    }
  }
}

}  // namespace
