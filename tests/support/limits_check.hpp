// SPDX-License-Identifier: MIT
//! @file
//! The (I1)-(I3) check shared by the trajectory tests (control-spec.md,
//! "Guarantees"): angle, velocity and acceleration limits of a reference
//! sequence, recomputed from the references themselves.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "arms/trajectory/joint_limits.hpp"

namespace arms::test {

//! Worst violations seen, in units of the tolerance's ulp scale (eps * S).
struct Violations {
  double angle = 0;         // (I1)
  double velocity = 0;      // (I2), in position units T * v
  double acceleration = 0;  // (I3), in position units T^2 * a
};

//! Checks (I1)-(I3) for one reference sequence. The differences are taken
//! here from the references themselves, not from the modifier's diagnostics.
//! Tolerance: `tol_ulps` * eps * S in position units, S = max(1, |angle limits|).
template <typename Scalar>
::testing::AssertionResult satisfies_limits(const JointLimits<Scalar>& lim, Scalar t, Scalar initial,
                                            const std::vector<Scalar>& ref, double tol_ulps, Violations* worst) {
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const double scale = std::max({1.0, std::abs(static_cast<double>(lim.angle_min)),
                                 std::abs(static_cast<double>(lim.angle_max)), std::abs(static_cast<double>(initial))});
  const double ulp = eps * scale;
  const double tol = tol_ulps * ulp;
  const double td = static_cast<double>(t);
  double r2 = static_cast<double>(initial);
  double r1 = r2;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const double r = static_cast<double>(ref[k]);
    if (!std::isfinite(r)) return ::testing::AssertionFailure() << "non-finite reference at k=" << k;
    const double step = r - r1;
    const double curv = (r - r1) - (r1 - r2);
    const double out_angle = std::max(static_cast<double>(lim.angle_min) - r, r - static_cast<double>(lim.angle_max));
    const double out_vel =
        std::max(td * static_cast<double>(lim.velocity_min) - step, step - td * static_cast<double>(lim.velocity_max));
    const double out_acc = std::max(td * td * static_cast<double>(lim.acceleration_min) - curv,
                                    curv - td * td * static_cast<double>(lim.acceleration_max));
    if (worst) {
      worst->angle = std::max(worst->angle, out_angle / ulp);
      worst->velocity = std::max(worst->velocity, out_vel / ulp);
      worst->acceleration = std::max(worst->acceleration, out_acc / ulp);
    }
    if (out_angle > tol || out_vel > tol || out_acc > tol) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "k=%zu ref=%.17g out_angle=%.3g out_vel=%.3g out_acc=%.3g (tol %.3g)", k, r,
                    out_angle, out_vel, out_acc, tol);
      return ::testing::AssertionFailure() << buf;
    }
    r2 = r1;
    r1 = r;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace arms::test
