// SPDX-License-Identifier: MIT
// Step 1 alone (the wheel's path): the spec's indexing, the 2-sample delay,
// (I2)-(I3) against the accepted references, and the non-finite window rule.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "arms/trajectory/velocity_acceleration_modifier.hpp"
#include "support/streams.hpp"
#include "support/test_config.hpp"

namespace {

using arms::JointLimits;
using arms::TrajectorySettings;
using arms::VelocityAccelerationModifier;

// The modifier builds, each sample, the QP of the spec from c = (cmd[k-2],
// cmd[k-1], cmd[k]) and the final references (theta_ref[k-1], theta_ref[k-2]).
// Replaying the same bookkeeping by hand here and calling the solver must
// give the same phi_ref, bit for bit; references accepted by the caller
// (here: something other than phi_ref) must be the ones used next.
TEST(VelocityAccelerationModifier, UsesTheSpecIndexing) {
  std::mt19937_64 rng(arms::test::kSeed + 20);
  for (long n = 0; n < arms::test::scaled(2000); ++n) {
    const arms::test::RandomJoint j = arms::test::random_joint(rng);
    const std::vector<double> cmd =
        arms::test::random_stream(rng, j, static_cast<arms::test::StreamKind>(n % 7), 300, false);
    VelocityAccelerationModifier<double> m(j.limits, j.settings, cmd[0]);
    std::vector<double> c{cmd[0], cmd[0]};  // theta_cmd[-2], theta_cmd[-1]
    std::vector<double> r{cmd[0], cmd[0]};  // theta_ref[-2], theta_ref[-1]
    const double t = j.settings.period;
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      c.push_back(cmd[k]);
      arms::qp::RateQpProblem<double, 3> p;
      p.command = {c[c.size() - 3], c[c.size() - 2], c[c.size() - 1]};
      p.ref1 = r[r.size() - 1];
      p.ref2 = r[r.size() - 2];
      p.weight = {1, j.settings.w1, j.settings.w2};
      p.step_min = t * j.limits.velocity_min;
      p.step_max = t * j.limits.velocity_max;
      p.curvature_min = t * t * j.limits.acceleration_min;
      p.curvature_max = t * t * j.limits.acceleration_max;
      const double expected = arms::qp::solve(p).phi[0];
      const auto got = m.propose(cmd[k]);
      ASSERT_EQ(got.phi_ref, expected) << "n=" << n << " k=" << k;
      // The caller's final reference: sometimes phi_ref, sometimes a braking step.
      const double final_ref = (k % 5 == 0) ? arms::brake_step(p.ref1, p.ref2, t, j.limits.acceleration_min,
                                                               j.limits.acceleration_max)
                                            : got.phi_ref;
      m.accept(final_ref);
      r.push_back(final_ref);
      ASSERT_EQ(m.ref1(), final_ref);
      ASSERT_EQ(m.ref2(), r[r.size() - 2]);
    }
  }
}

// Step 1 alone keeps (I2)-(I3) for any stream, at any angle (the wheel has no angle limits).
TEST(VelocityAccelerationModifier, RatesHoldForTheWheel) {
  std::mt19937_64 rng(arms::test::kSeed + 21);
  for (long n = 0; n < arms::test::scaled(5000); ++n) {
    arms::test::RandomJoint j = arms::test::random_joint(rng);
    const std::vector<double> cmd =
        arms::test::random_stream(rng, j, static_cast<arms::test::StreamKind>(n % 7), 1000, n % 3 == 0);
    j.limits.angle_min = -std::numeric_limits<double>::infinity();
    j.limits.angle_max = std::numeric_limits<double>::infinity();
    const double start = std::isfinite(cmd[0]) ? cmd[0] : 0.0;
    VelocityAccelerationModifier<double> m(j.limits, j.settings, start);
    const double t = j.settings.period;
    double r1 = start;
    double r2 = start;
    for (const double c : cmd) {
      const double phi = m.step(c).phi_ref;
      ASSERT_TRUE(std::isfinite(phi));
      const double scale = 16 * std::numeric_limits<double>::epsilon() * std::max({1.0, std::abs(phi), std::abs(r1)});
      ASSERT_LE(phi - r1, t * j.limits.velocity_max + scale);
      ASSERT_GE(phi - r1, t * j.limits.velocity_min - scale);
      ASSERT_LE((phi - r1) - (r1 - r2), t * t * j.limits.acceleration_max + scale);
      ASSERT_GE((phi - r1) - (r1 - r2), t * t * j.limits.acceleration_min - scale);
      r2 = r1;
      r1 = phi;
    }
  }
}

// A NaN at sample j is in the windows of samples j, j+1, j+2: exactly those brake.
TEST(VelocityAccelerationModifier, NonFiniteCommandRejectsExactlyThreeSamples) {
  const JointLimits<double> lim{-2, 2, -15, 15, -200, 200, 10};
  VelocityAccelerationModifier<double> m(lim, TrajectorySettings<double>{}, 0.0);
  for (int k = 0; k < 50; ++k) EXPECT_FALSE(m.step(0.001 * k).command_rejected);
  EXPECT_TRUE(m.step(std::numeric_limits<double>::quiet_NaN()).command_rejected);
  EXPECT_TRUE(m.step(0.05).command_rejected);
  EXPECT_TRUE(m.step(0.05).command_rejected);
  EXPECT_FALSE(m.step(0.05).command_rejected);
}

// Feasible commands come out bit-identical, exactly two samples late.
TEST(VelocityAccelerationModifier, TwoSampleDelay) {
  const JointLimits<double> lim{-2, 2, -15, 15, -200, 200, 10};
  VelocityAccelerationModifier<double> m(lim, TrajectorySettings<double>{}, 0.0);
  std::vector<double> cmd(400);
  for (std::size_t k = 0; k < cmd.size(); ++k) cmd[k] = 0.3 * (1 - std::cos(2.0 * 0.0005 * static_cast<double>(k)));
  for (std::size_t k = 0; k < cmd.size(); ++k) {
    const auto s = m.step(cmd[k]);
    EXPECT_EQ(s.phi_ref, k >= 2 ? cmd[k - 2] : 0.0);
    EXPECT_EQ(s.qp_status, arms::qp::RateQpStatus::kUnmodified);
  }
}

}  // namespace
