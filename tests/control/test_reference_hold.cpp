// SPDX-License-Identifier: MIT
// control/reference_hold.hpp: the one hold of the T-rate reference, against a long double
// oracle of r_i = start + (i/span) (target - start), its end points, convexity and monotonicity.
#include "arms/control/reference_hold.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "support/test_config.hpp"

namespace {

using arms::ReferenceHold;
using arms::held_reference;

template <typename Scalar>
void check_random_ramps(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  const long count = arms::test::scaled(20000);
  for (long n = 0; n < count; ++n) {
    const Scalar a = static_cast<Scalar>(u(rng));
    const Scalar b = (n % 7 == 0) ? a : static_cast<Scalar>(u(rng));
    const int span = 1 + static_cast<int>(rng() % 16);
    Scalar previous = a;
    for (int i = 1; i <= span + 2; ++i) {
      const Scalar r = held_reference(ReferenceHold::kLinear, a, b, i, span);
      EXPECT_EQ(held_reference(ReferenceHold::kZeroOrder, a, b, i, span), b);
      if (i >= span) {
        ASSERT_EQ(r, b) << "the ramp ends on the target exactly";
      } else {
        const long double oracle = static_cast<long double>(a) + (static_cast<long double>(i) / span) *
                                                                      (static_cast<long double>(b) - a);
        const long double tol = 3.0L * std::numeric_limits<Scalar>::epsilon() *
                                std::max({1.0L, std::fabs(static_cast<long double>(a)),
                                          std::fabs(static_cast<long double>(b))});
        ASSERT_LE(std::fabs(static_cast<long double>(r) - oracle), tol) << i << "/" << span;
      }
      // A convex combination: between the end points (I1 at Tc), monotone towards the target.
      ASSERT_GE(r, std::min(a, b));
      ASSERT_LE(r, std::max(a, b));
      if (b >= a) { ASSERT_GE(r, previous); }
      if (b <= a) { ASSERT_LE(r, previous); }
      previous = r;
    }
  }
}

TEST(ReferenceHold, LinearRampMatchesTheOracleDouble) { check_random_ramps<double>(arms::test::kSeed + 90); }
TEST(ReferenceHold, LinearRampMatchesTheOracleFloat) { check_random_ramps<float>(arms::test::kSeed + 91); }

// Sub-sample steps are (target - start) / span each: the Tc-rate velocity is the T-rate one
// (I2 at Tc), to rounding.
TEST(ReferenceHold, StepsAreEqualParts) {
  const double a = 0.3, b = 0.3 + 2 * 0.0005 * 14.97;  // two T-rate steps at vmax
  const int span = 2;
  const double r1 = held_reference(ReferenceHold::kLinear, a, b, 1, span);
  const double r2 = held_reference(ReferenceHold::kLinear, a, b, 2, span);
  EXPECT_NEAR(r1 - a, (b - a) / span, 1e-15);
  EXPECT_NEAR(r2 - r1, (b - a) / span, 1e-15);
  EXPECT_EQ(std::string(arms::to_string(ReferenceHold::kLinear)), "linear");
  EXPECT_EQ(std::string(arms::to_string(ReferenceHold::kZeroOrder)), "zero-order");
}

}  // namespace
