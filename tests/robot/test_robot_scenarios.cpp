// SPDX-License-Identifier: MIT
// The whole robot end to end: every motion generator's scenario and every bundled scenario file
// (examples/scenarios) through RobotController against 12 mock joints (sim::JointPlant with the
// assumed inertias, friction, no gravity), sampled as the firmware would (update every T, control
// twice per period). Asserted: no fault bit at any sample (no unreachable target, no encoder
// reaction, no stale reference), every motor's reference inside (I1)-(I3) recomputed from the
// frames, |tau| <= torque_max, and the joints track their references.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include "arms/motion.hpp"
#include "arms/robot/robot_controller.hpp"
#include "arms/sim/joint_plant.hpp"
#include "support/limits_check.hpp"

namespace {

using arms::robot::kJointCount;
using Angles = std::array<double, kJointCount>;

std::string scenarios_dir() {
  std::string here = __FILE__;  // .../tests/robot/test_robot_scenarios.cpp
  for (int i = 0; i < 3; ++i) here = here.substr(0, here.find_last_of('/'));
  return here + "/examples/scenarios/";
}

struct Run {
  double worst_tracking = 0;  // rad, max |reference - angle| over all motors and samples
  long saturated = 0;         // controller samples with a motor at |tau| = F
  long samples = 0;
};

Run run(const arms::motion::Scenario& scenario, const std::string& name) {
  const auto p = arms::robot::arms_robot<double>();
  arms::motion::Sampler<double> sampler(scenario);
  // The robot stands in the scenario's first posture (IK from the generator's nominal joints).
  Angles start{};
  const auto nominal = arms::motion::nominal_joints();
  for (std::size_t j = 0; j < 11; ++j) start[j] = nominal[static_cast<Eigen::Index>(j)];
  {
    arms::robot::RobotTrajectory<double> probe(p, start);
    (void)probe.step(sampler.sample_const(sampler.start_time()).command);
    start = probe.joint_command();
  }
  arms::robot::RobotController<double> robot(p, start);
  EXPECT_TRUE(robot.config().ok());
  std::array<arms::sim::JointPlant<double>, kJointCount> plants;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    arms::sim::JointPlantParams<double> pp;
    pp.inertia = arms::robot::kArmsJoints[j].inertia;
    plants[j] = arms::sim::JointPlant<double>(pp, start[j]);
  }
  std::array<std::vector<double>, kJointCount> refs;
  arms::robot::ServoOutput<double> out;
  Run r;
  const double T = p.trajectory_period();
  const auto periods = static_cast<long>((sampler.end_time() - sampler.start_time()) / T) + 400;
  for (long k = 1; k <= periods; ++k) {
    const auto& frame = robot.update(sampler.sample(sampler.start_time() + static_cast<double>(k) * T).command);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      refs[j].push_back(frame.current[j]);
      EXPECT_EQ(frame.faults[j], 0) << name << " k=" << k << " motor " << j;
    }
    for (int i = 0; i < 2; ++i) {
      Angles m{};
      for (std::size_t j = 0; j < kJointCount; ++j) m[j] = plants[j].angle();
      robot.control(m, out);
      ++r.samples;
      if (out.any & arms::robot::fault::kTorqueSaturated) ++r.saturated;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if ((out.faults[j] & arms::robot::fault::kFaultBits) != 0) {
          ADD_FAILURE() << name << " k=" << k << " motor " << j << " faults " << out.faults[j];
          return r;
        }
        EXPECT_LE(std::fabs(out.tau[j]), p.joints[j].limits.torque_max);
        r.worst_tracking = std::fmax(r.worst_tracking, std::fabs(out.reference[j] - m[j]));
        plants[j].step(out.tau[j]);
      }
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_TRUE(arms::test::satisfies_limits(p.joints[j].limits, T, start[j], refs[j], 16.0, nullptr))
        << name << " motor " << j;
  }
  return r;
}

void expect_tracked(const arms::motion::Generated& g, const std::string& name) {
  ASSERT_TRUE(g.ok()) << name << ": " << g.message;
  const Run r = run(g.scenario, name);
  // Smooth scenarios within the rate limits are tracked to a few mrad by PSMC (w = 50 rad/s); the
  // bound leaves a margin over the 3.7 mrad measured on the demo.
  EXPECT_LT(r.worst_tracking, 0.01) << name;
  EXPECT_LT(static_cast<double>(r.saturated), 1e-3 * static_cast<double>(r.samples)) << name;
}

TEST(RobotScenarios, EveryGeneratorRunsWithoutFaults) {
  expect_tracked(arms::motion::stand_up(), "stand_up");
  expect_tracked(arms::motion::stand_down(), "stand_down");
  expect_tracked(arms::motion::drive(), "drive");
  expect_tracked(arms::motion::walk(), "walk");
  expect_tracked(arms::motion::drive_grasp(), "drive_grasp");
  expect_tracked(arms::motion::pick_bag(), "pick_bag");
}

TEST(RobotScenarios, EveryBundledFileRunsWithoutFaults) {
  for (const char* file : {"demo.csv", "stand_and_look.csv"}) {
    std::ifstream in(scenarios_dir() + file);
    ASSERT_TRUE(in.good()) << scenarios_dir() + file;
    arms::motion::Scenario s;
    const auto parsed = arms::motion::parse_scenario(in, s);
    ASSERT_TRUE(parsed.ok()) << file << ": " << parsed.message();
    arms::motion::Generated g;
    g.scenario = s;
    expect_tracked(g, file);
  }
}

}  // namespace
