// SPDX-License-Identifier: MIT
// The mock joint: analytic solutions as oracles for friction, viscosity,
// gravity and the contact stop.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "arms/sim/joint_plant.hpp"
#include "support/test_config.hpp"

namespace {

using arms::sim::JointPlant;
using arms::sim::JointPlantParams;
using arms::sim::PlantError;

JointPlantParams<double> frictionless() {
  JointPlantParams<double> p;
  p.viscous = 0;
  p.coulomb = 0;
  return p;
}

// Below the breakaway torque the joint does not move at all: not a creep, not a chatter.
TEST(JointPlant, StictionHoldsBelowBreakaway) {
  std::mt19937_64 rng(arms::test::kSeed + 60);
  for (int n = 0; n < 200; ++n) {
    JointPlantParams<double> p;
    p.coulomb = std::uniform_real_distribution<double>(0.05, 2)(rng);
    const double tau = std::uniform_real_distribution<double>(-0.999, 0.999)(rng) * p.coulomb;
    JointPlant<double> plant(p, 0.3);
    for (int k = 0; k < 4000; ++k) plant.step(tau);
    EXPECT_EQ(plant.angle(), 0.3);
    EXPECT_EQ(plant.velocity(), 0.0);
  }
}

// Above breakaway with viscosity: v(t) -> (tau - f_c) / b, with time constant J / b.
TEST(JointPlant, SlidingReachesTheViscousSteadyState) {
  JointPlantParams<double> p;
  p.inertia = 0.02;
  p.viscous = 0.1;
  p.coulomb = 0.4;
  JointPlant<double> plant(p);
  const double tau = 1.0;
  const double t_end = 0.1;  // 0.5 time constants: compare the transient, not only the end
  const int steps = static_cast<int>(t_end / p.dt);
  for (int k = 0; k < steps; ++k) plant.step(tau);
  const double v_inf = (tau - p.coulomb) / p.viscous;
  const double expected = v_inf * (1 - std::exp(-p.viscous * t_end / p.inertia));
  EXPECT_NEAR(plant.velocity(), expected, 1e-3 * v_inf);  // backward Euler, h = 25 us: O(h b / J) = 1e-4 relative
  for (int k = 0; k < 40000; ++k) plant.step(tau);
  EXPECT_NEAR(plant.velocity(), v_inf, 1e-9);
}

// No friction, constant torque: theta(t) = theta0 + v0 t + tau t^2 / (2 J); energy equals work.
TEST(JointPlant, ConstantTorqueMatchesTheAnalyticParabola) {
  const JointPlantParams<double> p = frictionless();
  JointPlant<double> plant(p, 0.1, -0.5);
  const double tau = 0.2;
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) plant.step(tau);
  const double t = steps * p.dt;
  EXPECT_NEAR(plant.velocity(), -0.5 + tau / p.inertia * t, 1e-9);
  EXPECT_NEAR(plant.angle(), 0.1 - 0.5 * t + tau * t * t / (2 * p.inertia), 1e-3);
  const double kinetic = 0.5 * p.inertia * (plant.velocity() * plant.velocity() - 0.25);
  const double work = tau * (plant.angle() - 0.1);
  EXPECT_NEAR(kinetic, work, 1e-3 * std::abs(work));
}

// A frictionless pendulum keeps its energy (semi-implicit Euler is symplectic: bounded error).
TEST(JointPlant, PendulumConservesEnergy) {
  JointPlantParams<double> p = frictionless();
  p.gravity = 2.0;
  JointPlant<double> plant(p, 1.0);
  const auto energy = [&] { return 0.5 * p.inertia * plant.velocity() * plant.velocity() - p.gravity * std::cos(plant.angle()); };
  const double e0 = energy();
  double worst = 0;
  for (int k = 0; k < 40000; ++k) {
    plant.step(0.0);
    worst = std::max(worst, std::abs(energy() - e0));
  }
  EXPECT_LT(worst, 1e-3 * std::abs(e0));
  // The torque m g l sin(theta0) holds it at theta0 (friction on, to rest).
  JointPlantParams<double> q = p;
  q.coulomb = 0.01;
  JointPlant<double> held(q, 0.7);
  for (int k = 0; k < 4000; ++k) held.step(q.gravity * std::sin(0.7));
  EXPECT_EQ(held.angle(), 0.7);
}

// Pushed into the wall, the joint settles where the spring balances the push, within the friction band.
TEST(JointPlant, WallHoldsAndCanBeSwitchedOff) {
  JointPlantParams<double> p;
  p.wall_angle = -0.5;
  JointPlant<double> plant(p, 0.0);
  plant.set_wall(true);
  const double push = -6.0;  // Nm, towards the wall below
  double deepest = 0;
  for (int k = 0; k < 20000; ++k) {
    plant.step(push);
    deepest = std::max(deepest, p.wall_angle - plant.angle());
  }
  const double penetration = p.wall_angle - plant.angle();
  EXPECT_GT(penetration, 0);
  EXPECT_LE(std::abs(p.wall_stiffness * penetration + push), p.coulomb + 1e-9);
  // Energy bound on the impact: k pen^2 / 2 <= kinetic energy at contact + |push| pen,
  // and the kinetic energy at contact is at most |push| times the 0.5 rad run-up.
  const double impact = std::abs(push) * 0.5;
  const double bound = (std::abs(push) + std::sqrt(push * push + 2 * p.wall_stiffness * impact)) / p.wall_stiffness;
  EXPECT_LT(deepest, bound);
  EXPECT_GT(deepest, 0.3 * bound);  // and the damper does not make the wall implausibly soft or hard
  EXPECT_EQ(plant.velocity(), 0.0);
  plant.set_wall(false);
  for (int k = 0; k < 2000; ++k) plant.step(push);
  EXPECT_LT(plant.angle(), p.wall_angle - 0.1);  // passes through once the wall is gone
}

TEST(JointPlant, ValidateRejectsBadParameters) {
  JointPlantParams<double> p;
  EXPECT_EQ(p.validate(), PlantError::kNone);
  p.inertia = 0;
  EXPECT_EQ(p.validate(), PlantError::kInertiaNotPositive);
  p = {};
  p.coulomb = -1;
  EXPECT_EQ(p.validate(), PlantError::kNegativeParameter);
  p = {};
  p.dt = std::nan("");
  EXPECT_EQ(p.validate(), PlantError::kNotFinite);
  p = {};
  p.substeps = 0;
  EXPECT_EQ(p.validate(), PlantError::kStepNotPositive);
  p = {};
  p.wall_stiffness = 1e9;
  EXPECT_EQ(p.validate(), PlantError::kWallTooStiff);
  JointPlant<double> bad(p, 0.2);
  bad.step(5.0);
  EXPECT_EQ(bad.angle(), 0.2);  // an invalid plant does not move
  EXPECT_STRNE(arms::sim::to_string(PlantError::kWallTooStiff), "");
}

}  // namespace
