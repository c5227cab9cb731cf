// SPDX-License-Identifier: MIT
// TerrainPlanner (terrain.hpp) against independent oracles:
//  * the wheel's commanded angle, as the library's sampler integrates it, turns the wheel without slip
//    over every segment in which it stays on the ground: on level ground the wheel centre's travel / r
//    less the turn of Arm 1's fork, the shank angle phi1 + phi2 of Arm 1's own IK of the sampled command
//    (another route than the planner's whole-body IK);
//  * the friction the wheel needs against the planar statics of a tricycle on level ground and on an
//    incline, in closed form;
//  * the shortest move against the closed-form acceleration limit on level ground;
//  * exp7 plans at the corners of its step and lawn ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "arms/kinematics.hpp"
#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "mujoco/experiments.hpp"
#include "mujoco/terrain.hpp"
#include "support/test_config.hpp"

namespace {

using arms::mujoco::StepLawn;
using arms::mujoco::TerrainPlanner;

// Level ground as far as the tests go (the step far ahead).
StepLawn level_ground() {
  StepLawn g;
  g.x_step = 100.0;
  g.x_lawn = 101.0;
  return g;
}

// The shank angle phi1 + phi2 of Arm 1 reaching the sampled command (Arm 1's own IK).
double shank_angle(const arms::robot::RobotCommand<double>& c) {
  const arms::kinematics::WheelArmd arm(arms::robot::arms_arm1<double>());
  const auto r = arm.ik(c.arm1, arms::motion::nominal_joints().segment<3>(0));
  const auto& p = arm.parameters();
  return p.axis_sign[0] * r.q[0] + p.zero_offset[0] + p.axis_sign[1] * r.q[1] + p.zero_offset[1];
}

// Random plans on level ground: moves (feet down or lifted), the wheel rolled by Arm 1, posture shifts
// (the torso raised and lowered over the fixed contacts, Arm 1's fork turning with it). Over each of
// them the sampler's wheel angle must change by the wheel centre's travel / r less the fork's turn: no
// slip. The travel from the planned torso x (exact at keyframes) plus the sampled Arm 1 command.
TEST(TerrainPlanner, WheelRollsWithoutSlip) {
  std::mt19937_64 rng(arms::test::kSeed + 2701);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = arms::robot::arms_arm1<double>().wheel_radius;
  for (long trial = 0; trial < arms::test::scaled(20); ++trial) {
    TerrainPlanner p(level_ground(), arms::motion::Stance{});
    for (int step = 0; step < 6; ++step) {
      const double pick = u(rng);
      if (pick < 0.4) {
        const bool lifted = u(rng) < 0.5;
        if (lifted) p.lift_feet(true, 1.0);
        // With the feet down the legs reach about 0.1 m each way (the crawl's step).
        p.move((u(rng) < 0.3 ? -1.0 : 1.0) * (0.02 + (lifted ? 0.25 : 0.06) * u(rng)), 0.5 + 2.0 * u(rng), lifted);
        if (lifted) {
          p.lift_feet(false, 1.0);
        } else {  // the feet back under the hips (the crawl's steps)
          p.step_foot(3, p.torso_x() + 0.05, 0.6);
          p.step_foot(2, p.torso_x() + 0.05, 0.6);
        }
      } else if (pick < 0.7) {  // Arm 1's wheel to x_B 0.40-0.47 m
        p.roll_wheel(0.40 + 0.07 * u(rng) - (p.state().wheel_contact.x() - p.torso_x()), 0.5 + u(rng));
      } else {
        const double x = p.torso_x() + 0.02 * (u(rng) - 0.5);
        p.shift_torso(x, p.rest_height(x) + 0.03 * u(rng), 0.8 + u(rng));
        p.shift_torso(x, p.rest_height(x), 0.8 + u(rng));
      }
    }
    ASSERT_TRUE(p.ok()) << p.message();
    const std::vector<arms::mujoco::PlannedPose> plan = p.planned(0.0005);
    const arms::motion::Generated g = p.finish();
    ASSERT_TRUE(g.ok()) << g.message;
    arms::motion::Samplerd sampler(g.scenario);
    const double t0 = g.scenario.start_time();
    const auto torso_x = [&](double t) {  // the plan's x at a keyframe time (sampled every 0.5 ms)
      const auto i = static_cast<std::size_t>(std::llround(t / 0.0005));
      return plan[std::min(i, plan.size() - 1)].x;
    };
    ASSERT_FALSE(p.rolls().empty());
    for (const TerrainPlanner::Roll& roll : p.rolls()) {
      const auto a = sampler.sample(t0 + roll.t0), b = sampler.sample(t0 + roll.t1);
      const double travel =
          (torso_x(roll.t1) + b.command.arm1.position.x()) - (torso_x(roll.t0) + a.command.arm1.position.x());
      const double expected = travel / r - (shank_angle(b.command) - shank_angle(a.command));
      EXPECT_NEAR(b.command.wheel_angle - a.command.wheel_angle, expected, 2e-4)
          << "trial " << trial << ", segment " << roll.t0 << "-" << roll.t1 << " s: travel " << travel << " shank "
          << shank_angle(a.command) << " -> " << shank_angle(b.command) << " x " << torso_x(roll.t0) << " -> "
          << torso_x(roll.t1) << " arm1 x " << a.command.arm1.position.x() << " -> " << b.command.arm1.position.x();
      EXPECT_NEAR(b.command.wheel_angle - a.command.wheel_angle, roll.turn, 1e-9);
    }
  }
}

// The tricycle's statics in closed form, in the frame of a plane of incline theta under the wheel and the
// passive wheels (x' up it): gravity (-g sin theta, -g cos theta), the contacts at z' = 0, the centre of
// mass at (x'_c, z'_c); the wheel's tangential force F = a + g sin theta, N_w + N_p = g cos theta, and no
// moment about the centre of mass: N_w = ((x'_c - x'_p) g cos theta - z'_c F) / (x'_w - x'_p).
double tricycle_friction(const Eigen::Vector2d& com, double xw, double xp, double theta, double a) {
  const double g = TerrainPlanner::kGravity;
  const double f = a + g * std::sin(theta);
  const double nw = ((com.x() - xp) * g * std::cos(theta) - com.y() * f) / (xw - xp);
  return std::fabs(f) / nw;
}

TEST(TerrainPlanner, WheelFrictionIsTheTricyclesStatics) {
  std::mt19937_64 rng(arms::test::kSeed + 2702);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const arms::robot::PassiveWheels pw =
      arms::robot::arms_mass_properties(arms::robot::arms_whole_body<double>()).passive;
  const double rw = arms::robot::arms_arm1<double>().wheel_radius;
  for (long trial = 0; trial < arms::test::scaled(100); ++trial) {
    // Level ground: the home posture moved along x, the wheel rolled out or in.
    {
      TerrainPlanner p(level_ground(), arms::motion::Stance{});
      p.move(0.5 * u(rng), 1.0, false);
      p.roll_wheel(-0.04 + 0.09 * u(rng), 0.6);
      const TerrainPlanner::State st = p.state();
      const Eigen::Vector2d com = p.centre_of_mass_xz(st);
      const double a = -2.0 + 4.0 * u(rng);
      const double xp = st.pose.x + pw.axle_x;
      EXPECT_NEAR(p.wheel_friction_needed(st, a), tricycle_friction(com, st.wheel_contact.x(), xp, 0.0, a), 1e-9);
    }
    // An incline under the whole robot (the lawn from far behind): the torso pitched with it.
    {
      StepLawn g;
      g.x_step = -20.0;
      g.x_lawn = -10.0;
      g.height = 0.0;
      g.slope = 0.17 * u(rng);
      TerrainPlanner p(g, arms::motion::Stance{});
      TerrainPlanner::State st = p.state();
      const double th = g.slope;
      // Pitched nose-up by theta, the passive wheels and the wheel on the plane.
      st.pose.pitch = -th;
      const Eigen::Vector3d axle_b(pw.axle_x, 0.0, pw.axle_z);
      const double x = 0.3 * u(rng);
      const Eigen::Vector3d axle_g0 = st.pose.rotation() * axle_b;
      const double axle_x = x + axle_g0.x();
      st.pose.x = x;
      st.pose.height = g.sphere_centre_z(axle_x, pw.radius) - axle_g0.z();
      const double xw = x + (0.40 + 0.1 * u(rng)) * std::cos(th);
      st.wheel_contact = Eigen::Vector3d(xw, 0.0, g.sphere_centre_z(xw, rw) - rw);
      st.foot2 = arms::motion::KeyframeBuilder::to_ground(st.pose, Eigen::Vector3d(0.05, -0.2, -0.25));
      st.foot3 = arms::motion::KeyframeBuilder::to_ground(st.pose, Eigen::Vector3d(0.05, 0.2, -0.25));
      const Eigen::Vector2d com = p.centre_of_mass_xz(st);
      // Into the incline's frame: x' along it from its line z = ground(x) through x = 0.
      const auto along = [&](double px, double pz) {
        const double z0 = g.ground(0.0);
        return Eigen::Vector2d(px * std::cos(th) + (pz - z0) * std::sin(th),
                               -px * std::sin(th) + (pz - z0) * std::cos(th));
      };
      // The contact points: the spheres' centres less their radius along the plane's normal.
      const Eigen::Vector2d cw = along(xw, g.sphere_centre_z(xw, rw)),
                            cp = along(axle_x, g.sphere_centre_z(axle_x, pw.radius));
      const Eigen::Vector2d c = along(com.x(), com.y());
      const double a = -1.0 + 2.0 * u(rng);
      EXPECT_NEAR(p.wheel_friction_needed(st, a), tricycle_friction(c, cw.x(), cp.x(), th, a), 1e-9)
          << "slope " << th << " a " << a;
    }
  }
}

// On level ground nothing is held (no friction needed at rest), so the usable friction is q = the
// acceleration share x the design friction; a smoothstep move by d both drives and brakes at 6 |d| / T^2,
// so T = sqrt(6 |d| / a) with a the smaller of the two largest accelerations within q, in closed form
// from the statics above (theta = 0): |a| (x_w - x_p) = q ((x_c - x_p) g -+ z_c |a|).
TEST(TerrainPlanner, ShortestMoveOnLevelGround) {
  std::mt19937_64 rng(arms::test::kSeed + 2703);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const arms::robot::PassiveWheels pw =
      arms::robot::arms_mass_properties(arms::robot::arms_whole_body<double>()).passive;
  const double g = TerrainPlanner::kGravity;
  const double q = TerrainPlanner::kAccelerationShare * TerrainPlanner::kDesignFriction;
  for (long trial = 0; trial < arms::test::scaled(50); ++trial) {
    TerrainPlanner p(level_ground(), arms::motion::Stance{});
    p.roll_wheel(-0.04 + 0.09 * u(rng), 0.6);
    const TerrainPlanner::State st = p.state();
    const double d = (u(rng) < 0.5 ? -1.0 : 1.0) * (0.01 + 0.5 * u(rng));
    const std::vector<TerrainPlanner::State> states(9, st);  // the geometry does not change on level ground
    const Eigen::Vector2d c = p.centre_of_mass_xz(st);
    const double xw = st.wheel_contact.x(), xp = st.pose.x + pw.axle_x;
    const double forward = q * g * (c.x() - xp) / ((xw - xp) + q * c.y());   // a > 0
    const double backward = q * g * (c.x() - xp) / ((xw - xp) - q * c.y());  // a < 0
    const double expected = std::sqrt(6.0 * std::fabs(d) / std::min(forward, backward));
    EXPECT_NEAR(p.min_duration(states, d), expected, 1e-6 * expected) << "d " << d;
  }
}

// exp7 at the corners of its step and lawn ranges: the planner finds every duration (the wheel holds the robot on the
// lawn at the design friction) and the builder's stability check passes.
TEST(TerrainPlanner, Exp7PlansOverItsRange) {
  std::vector<std::pair<double, double>> corners = {{40.0, 0.0}, {40.0, 10.0}, {80.0, 0.0}, {80.0, 10.0}};
#ifdef ARMS_SANITIZED_BUILD
  // Under the sanitizers (they look for memory and undefined-behaviour faults, not for more plans) the
  // highest step with the steepest lawn only: build_exp7 plans the same moves at every corner (the step
  // up, the plateau, up the lawn and the way back) with other numbers. The Release build plans all four.
  corners.erase(corners.begin(), corners.begin() + 3);
#endif
  for (const auto& [step, lawn] : corners) {  // the corners of the ranges
    {
      arms::mujoco::RunOptions o;
      o.experiment = "exp7";
      o.step_mm = step;
      o.slope_deg = lawn;
      arms::mujoco::Experiment e;
      std::string error;
      EXPECT_TRUE(arms::mujoco::build_experiment(o, e, error)) << "step " << step << " lawn " << lawn << ": " << error;
    }
  }
}

}  // namespace
