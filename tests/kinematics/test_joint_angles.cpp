// SPDX-License-Identifier: MIT
// Tests of the shared angle conventions (arms/kinematics/detail/joint_angles.hpp).
// Oracles: atan2(sin a, cos a) in long double for the wrap (same angle modulo 2 pi, inside
// [-pi, pi]); the forward map phi = sign theta + offset written out for to_joint().
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/kinematics/detail/joint_angles.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "support/test_config.hpp"

namespace {

namespace kd = arms::kinematics::detail;

template <typename Scalar>
void wrap_matches_atan2(std::uint64_t seed, double tolerance) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> exponent(-6.0, 6.0);
  for (long i = 0; i < arms::test::scaled(200000); ++i) {
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    const auto a = static_cast<Scalar>(sign * std::pow(10.0, exponent(rng)));
    const Scalar w = kd::wrap_angle(a);
    ASSERT_GE(w, -kd::kPi<Scalar>) << a;
    ASSERT_LE(w, kd::kPi<Scalar>) << a;
    const long double x = static_cast<long double>(a);
    const long double expected = std::atan2(std::sin(x), std::cos(x));
    // Same angle modulo 2 pi: compare on the circle (+-pi are the same point).
    const long double diff = std::remainder(static_cast<long double>(w) - expected, 2.0L * 3.14159265358979323846264L);
    ASSERT_LE(std::fabs(static_cast<double>(diff)), tolerance * std::max(1.0, std::fabs(static_cast<double>(a)))) << a;
    if (a >= -kd::kPi<Scalar> && a <= kd::kPi<Scalar>) {
      ASSERT_EQ(std::memcmp(&w, &a, sizeof a), 0);  // untouched
    }
  }
}

TEST(JointAngles, WrapIsTheSameAngleInsideMinusPiPiDouble) { wrap_matches_atan2<double>(arms::test::kSeed + 401, 4e-16); }
TEST(JointAngles, WrapIsTheSameAngleInsideMinusPiPiFloat) { wrap_matches_atan2<float>(arms::test::kSeed + 402, 2e-7); }

TEST(JointAngles, ToJointInvertsGeometricAngles) {
  std::mt19937_64 rng(arms::test::kSeed + 403);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (long i = 0; i < arms::test::scaled(10000); ++i) {
    const std::array<double, 3> sign = {{i % 2 ? 1.0 : -1.0, i % 3 ? 1.0 : -1.0, i % 5 ? -1.0 : 1.0}};
    const std::array<double, 3> offset = {{u(rng), u(rng), u(rng)}};
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const Eigen::Vector3d phi = kd::geometric_angles(q, sign, offset);
    for (int j = 0; j < 3; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double forward = sign[k] * q[j] + offset[k];
      ASSERT_EQ(std::memcmp(&phi[j], &forward, sizeof forward), 0);
      // theta is only defined modulo 2 pi: compare on the circle.
      const double back = kd::to_joint(phi[j], sign[k], offset[k]);
      ASSERT_NEAR(std::remainder(back - q[j], 2.0 * kd::kPi<double>), 0.0, 1e-14);
      ASSERT_LE(std::fabs(back), kd::kPi<double>);
    }
  }
}

TEST(JointAngles, AllFinite) {
  Eigen::Vector3d v(1.0, -2.0, 1e308);
  EXPECT_TRUE(kd::all_finite(v));
  v[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(kd::all_finite(v));
  v[1] = 0.0;
  v[2] = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(kd::all_finite(v));
}

}  // namespace
