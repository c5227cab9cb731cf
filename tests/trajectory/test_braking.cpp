// SPDX-License-Identifier: MIT
// braking.hpp against independent oracles: D(p) against the braking path summed step by step,
// largest_safe_step() against a bisection on the simulated excursion, and braking exactness: a
// reference that takes the largest safe step and then brakes (brake_step, in the scalar type)
// stops at or before the point, and short of it by at most the rounding margin, which is
// below T^2 |a| / 2 at the resolution floor. Random counts scale with --arms-scale=N.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "arms/detail/integer_round.hpp"
#include "arms/trajectory/braking.hpp"
#include "support/test_config.hpp"

namespace {

using LD = long double;

//! Where the braking path from x with first step u >= 0 stops (u, then u - A, u - 2A, ... while > 0).
LD excursion(LD u, LD brake) {
  LD x = 0;
  for (LD s = u; s > 0; s -= brake) x += s;
  return x;
}

template <typename Scalar>
void run(std::uint64_t seed, long count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const auto log_uniform = [&](double lo, double hi) { return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * unit(rng)); };
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  double worst_short = 0;  // rest short of the point, in units of the brake A
  for (long n = 0; n < count; ++n) {
    const auto brake = static_cast<Scalar>(log_uniform(1e-7, 1e-1));
    const arms::BrakeRate<Scalar> rate = arms::BrakeRate<Scalar>::of(brake);
    // D(p) against the step-by-step sum (p up to 300 brakes).
    const auto p = static_cast<Scalar>(log_uniform(1e-3, 300) * static_cast<double>(brake));
    const LD d_oracle = excursion(static_cast<LD>(p), static_cast<LD>(brake)) - static_cast<LD>(p);
    ASSERT_NEAR(static_cast<double>(arms::braking_distance(p, rate)), static_cast<double>(d_oracle),
                64 * eps * (static_cast<double>(d_oracle) + static_cast<double>(p)));
    // The largest safe step against bisection on the excursion, at a position x (the angle scale).
    const double scale_max = static_cast<double>(brake) / (16 * eps);  // the resolution floor: A >= 16 eps S
    const auto x = static_cast<Scalar>((unit(rng) < 0.5 ? -1 : 1) * unit(rng) * scale_max * 0.5);
    const auto gap = static_cast<Scalar>(log_uniform(1e-3, 2e4) * static_cast<double>(brake));
    const Scalar y = x + gap;
    const Scalar g = y - x;  // the gap as the scalar type sees it
    const Scalar u = arms::largest_safe_step(g, rate, std::fabs(x) + std::fabs(y));
    LD lo = 0;
    LD hi = static_cast<LD>(g);
    for (int i = 0; i < 100; ++i) {
      const LD mid = 0.5L * (lo + hi);
      (excursion(mid, static_cast<LD>(brake)) <= static_cast<LD>(g) ? lo : hi) = mid;
    }
    const LD m = std::floor(lo / static_cast<LD>(brake)) + 1;
    const LD margin = 4 * static_cast<LD>(eps) * (std::fabs(static_cast<LD>(x)) + std::fabs(static_cast<LD>(y))) * (m + 1);
    ASSERT_LE(static_cast<LD>(u), lo + 8 * static_cast<LD>(eps) * static_cast<LD>(g)) << "n=" << n;
    ASSERT_GE(static_cast<LD>(u), lo - margin - 8 * static_cast<LD>(eps) * static_cast<LD>(g)) << "n=" << n;
    // Braking exactness in the scalar type: from rest at x, each sample takes the largest safe step
    // towards y, at most one brake faster than the last step and never less than the braking step
    // (what step 2's second branch and the stop target do), until at rest.
    const Scalar t = Scalar(1);  // T = 1: accelerations are per-sample velocity changes
    Scalar r2 = x;
    Scalar r1 = x;
    for (int k = 0; k < 200000; ++k) {
      const Scalar braked = arms::brake_step(r1, r2, t, -brake, brake);
      const Scalar fastest = (r1 - r2) + brake;
      const Scalar safe = r1 + std::min(fastest, arms::largest_safe_step(y - r1, rate, std::fabs(r1) + std::fabs(y)));
      const Scalar next = safe > braked ? safe : braked;
      r2 = r1;
      r1 = next;
      if (r1 == r2 && k > 0) break;
    }
    ASSERT_EQ(r1, r2) << "did not come to rest";
    ASSERT_LE(r1, y) << "n=" << n << ": passed the point";
    worst_short = std::max(worst_short, static_cast<double>(y - r1) / static_cast<double>(brake));
    {
      ASSERT_LE(static_cast<double>(y - r1), 0.5 * static_cast<double>(brake) + 8 * eps * std::fabs(static_cast<double>(y)))
          << "n=" << n << ": rests short of the point by more than the margin";
    }
  }
  std::printf("[ braking ] %s: worst rest short of the point %.3g brakes (bound 0.5)\n",
              sizeof(Scalar) == 4 ? "float" : "double", worst_short);
}

TEST(Braking, ClosedFormsAndExactnessDouble) { run<double>(arms::test::kSeed + 60, arms::test::scaled(20000)); }
TEST(Braking, ClosedFormsAndExactnessFloat) { run<float>(arms::test::kSeed + 61, arms::test::scaled(20000)); }

TEST(Braking, NoGapAndNoNaN) {
  const arms::BrakeRate<double> rate = arms::BrakeRate<double>::of(1e-4);
  EXPECT_EQ(arms::largest_safe_step(0.0, rate, 1.0), 0.0);
  EXPECT_EQ(arms::largest_safe_step(-1.0, rate, 1.0), 0.0);
  EXPECT_EQ(arms::largest_safe_step(std::numeric_limits<double>::quiet_NaN(), rate, 1.0), 0.0);
  EXPECT_EQ(arms::braking_distance(-1.0, rate), 0.0);
  // From rest one brake away: the whole gap in one step (D(A) = 0), less the margin.
  EXPECT_NEAR(arms::largest_safe_step(1e-4, rate, 2.0), 1e-4, 1e-14);
}

// detail::floor_value / ceil_value (the rounding braking.hpp and the stop
// prediction use) against std::floor / std::ceil: the same value for every x,
// bit for bit (sign included) for x >= +0, the only difference allowed being
// the sign of a zero result. x: integers and their neighbours, halves, values
// at and around 2^(digits-1) and 2^digits, every binade, infinities, NaN.
template <typename Scalar>
void check_integer_round(std::uint64_t seed, long count) {
  std::mt19937_64 rng(seed);
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  const Scalar limit = std::ldexp(Scalar(1), std::numeric_limits<Scalar>::digits - 1);
  const auto same = [](Scalar a, Scalar b, bool sign) {
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
    return !(a < b) && !(b < a) && (!sign || std::signbit(a) == std::signbit(b));
  };
  std::uniform_int_distribution<int> kind(0, 6), exponent(-40, std::numeric_limits<Scalar>::digits + 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (long n = 0; n < count; ++n) {
    Scalar x{};
    switch (kind(rng)) {
      case 0: x = static_cast<Scalar>(std::floor(unit(rng) * 1e6)); break;
      case 1: x = std::nextafter(static_cast<Scalar>(std::floor(unit(rng) * 1e6)), unit(rng) < 0.5 ? kInf : -kInf); break;
      case 2: x = static_cast<Scalar>(std::floor(unit(rng) * 1e6)) + Scalar(0.5); break;
      case 3: x = std::nextafter(limit * (unit(rng) < 0.5 ? Scalar(1) : Scalar(2)), unit(rng) < 0.5 ? kInf : Scalar(0)); break;
      case 4: x = unit(rng) < 0.1 ? (unit(rng) < 0.5 ? kInf : std::numeric_limits<Scalar>::quiet_NaN()) : Scalar(0); break;
      default: x = std::ldexp(static_cast<Scalar>(unit(rng)), exponent(rng)); break;
    }
    if (unit(rng) < 0.5) x = -x;
    const bool nonnegative = !std::signbit(x);
    ASSERT_TRUE(same(arms::detail::floor_value(x), std::floor(x), nonnegative)) << "floor of " << x;
    ASSERT_TRUE(same(arms::detail::ceil_value(x), std::ceil(x), nonnegative)) << "ceil of " << x;
  }
}

TEST(Braking, IntegerRoundingIsTheLibrarysBitForBit) {
  check_integer_round<double>(arms::test::kSeed + 62, arms::test::scaled(200000));
  check_integer_round<float>(arms::test::kSeed + 63, arms::test::scaled(200000));
}

}  // namespace
