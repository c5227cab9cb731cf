// SPDX-License-Identifier: MIT
// robot/robot_trajectory.hpp: the trajectory rate's reactions to targets (unreachable,
// past a joint limit, non-finite, beyond the wheel's resolution), against the arms' own IK.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/wheel_arm.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/robot/robot_trajectory.hpp"
#include "support/robot_fixtures.hpp"
#include "support/test_config.hpp"

namespace {

using arms::robot::kJointCount;
namespace fault = arms::robot::fault;
using Angles = arms::test::RobotAngles;
using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;
using arms::test::command_for;
using arms::test::Plants;
using arms::test::random_angles;
using arms::test::standing_angles;

TEST(RobotTrajectory, UnreachableTargetCommandsTheNearestReachableAnswer) {
  const auto p = arms::robot::arms_robot<double>();
  arms::robot::RobotTrajectory<double> traj(p, standing_angles());
  auto cmd = command_for(standing_angles());
  cmd.arm2 = Vector3(0.05, -2.0, -0.2);  // 2 m away: outside the workspace
  const auto& frame = traj.step(cmd);
  const arms::kinematics::LegArm<double> arm2(p.ik_geometry().arm2);
  const Angles s = standing_angles();
  const auto ik = arm2.ik(cmd.arm2, Vector3(s[3], s[4], s[5]));
  ASSERT_EQ(ik.status, arms::kinematics::IkStatus::kUnreachable);
  EXPECT_EQ(traj.arm_status()[1], arms::kinematics::IkStatus::kUnreachable);
  for (std::size_t j = 3; j < 6; ++j) {
    EXPECT_TRUE(frame.faults[j] & fault::kTargetUnreachable);
    EXPECT_EQ(traj.joint_command()[j], ik.q[static_cast<Eigen::Index>(j - 3)]);
    EXPECT_GE(traj.joint_command()[j], p.joints[j].limits.angle_min);
    EXPECT_LE(traj.joint_command()[j], p.joints[j].limits.angle_max);
  }
  for (std::size_t j : {0u, 1u, 2u, 6u, 7u, 8u, 9u, 10u, 11u}) EXPECT_EQ(frame.faults[j], 0) << j;
}

TEST(RobotTrajectory, JointLimitTargetsAreFlagged) {
  // Targets the IK reaches only outside the joint limits (found by search, checked with the arm's
  // own IK): the controller commands the IK's clamped answer and flags kTargetJointLimit. The
  // clamped answer may be on another branch far from the start: the branch guard is off here
  // (branch_step_max = inf; BranchGuard* below test it on).
  auto p = arms::robot::arms_robot<double>();
  p.branch_step_max = std::numeric_limits<double>::infinity();
  const Angles s = standing_angles();
  const arms::kinematics::LegArm<double> arm2(p.ik_geometry().arm2);
  std::mt19937_64 rng(arms::test::kSeed + 7);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  int found = 0;
  for (int i = 0; i < 20000 && found < 20; ++i) {
    const Vector3 target(u(rng), u(rng), u(rng));
    const auto ik = arm2.ik(target, Vector3(s[3], s[4], s[5]));
    if (ik.status != arms::kinematics::IkStatus::kJointLimit) continue;
    ++found;
    arms::robot::RobotTrajectory<double> traj(p, s);
    auto cmd = command_for(s);
    cmd.arm2 = target;
    const auto& frame = traj.step(cmd);
    for (std::size_t j = 3; j < 6; ++j) {
      EXPECT_TRUE(frame.faults[j] & fault::kTargetJointLimit);
      EXPECT_EQ(traj.joint_command()[j], ik.q[static_cast<Eigen::Index>(j - 3)]);
    }
  }
  EXPECT_GT(found, 0);
}

// The wheel has no angle limits: a command beyond its resolution range is refused and held
// (kBeyondResolution), in double (DBL_MAX would make the reference NaN) and in float (beyond
// 26 rad T^2 amax is below the rounding and the reference would stall).
TEST(RobotTrajectory, WheelCommandBeyondResolutionIsHeld) {
  {
    const auto p = arms::robot::arms_robot<double>();
    EXPECT_GT(p.continuous_range(11), 1e9);
    EXPECT_EQ(p.continuous_range(4), std::numeric_limits<double>::infinity());
    arms::robot::RobotTrajectory<double> traj(p, standing_angles());
    auto cmd = command_for(standing_angles());
    cmd.wheel_angle = std::numeric_limits<double>::max();
    for (int k = 0; k < 10; ++k) {
      const auto& frame = traj.step(cmd);
      EXPECT_TRUE(frame.faults[11] & fault::kBeyondResolution);
      EXPECT_EQ(frame.current[11], 0.0);
    }
  }
  {
    const auto p = arms::robot::arms_robot<float>();
    const float range = p.continuous_range(11);
    // The rule: T^2 amax is 16 float ulps of the range.
    EXPECT_NEAR(static_cast<double>(range), 0.0005 * 0.0005 * 200.0 / (16.0 * 1.1920929e-7), 1e-3);
    std::array<float, kJointCount> start{};
    for (std::size_t j = 0; j < kJointCount; ++j) start[j] = static_cast<float>(standing_angles()[j]);
    arms::robot::RobotTrajectory<float> traj(p, start);
    auto cmd = command_for(standing_angles()).cast<float>();
    cmd.wheel_angle = 2.0f * range;
    const auto& frame = traj.step(cmd);
    EXPECT_TRUE(frame.faults[11] & fault::kBeyondResolution);
    EXPECT_EQ(traj.joint_command()[11], 0.0f);
    cmd.wheel_angle = 0.5f * range;  // inside: taken
    (void)traj.step(cmd);
    EXPECT_EQ(traj.joint_command()[11], 0.5f * range);
  }
}

// One edit narrows a joint for the IK too: the motor's limit. A target that needs theta22 beyond
// the narrowed limit is answered inside it (kTargetJointLimit), by the arm's own IK with the
// narrowed range (the oracle: a LegArm built by hand with that range).
TEST(RobotTrajectory, NarrowedMotorLimitNarrowsTheIk) {
  auto p = arms::robot::arms_robot<double>();
  const double narrowed = 0.5;
  p.joints[4].limits.angle_max = narrowed;  // theta22, Table I: 110 deg
  ASSERT_TRUE(arms::robot::validate(p).ok());
  auto by_hand = arms::robot::arms_arm2<double>();
  by_hand.angle_max[1] = narrowed;
  const arms::kinematics::LegArm<double> arm2(by_hand);
  Angles goal = standing_angles();
  goal[4] = 1.0;  // beyond the narrowed limit, inside Table I's
  const auto cmd = command_for(goal);
  const Angles s = standing_angles();
  const auto ik = arm2.ik(cmd.arm2, Vector3(s[3], s[4], s[5]));
  arms::robot::RobotTrajectory<double> traj(p, s);
  const auto& frame = traj.step(cmd);
  for (std::size_t j = 3; j < 6; ++j) {
    EXPECT_EQ(traj.joint_command()[j], ik.q[static_cast<Eigen::Index>(j - 3)]) << j;
  }
  EXPECT_LE(traj.joint_command()[4], narrowed);
  EXPECT_EQ(traj.arm_status()[1], ik.status);
  EXPECT_EQ(static_cast<bool>(frame.faults[4] & fault::kTargetJointLimit),
            ik.status == arms::kinematics::IkStatus::kJointLimit);
  // The narrowing mattered: Table I's range gives theta22 = 1.0 for this target.
  const arms::kinematics::LegArm<double> wide(arms::robot::arms_arm2<double>());
  EXPECT_NEAR(wide.ik(cmd.arm2, Vector3(s[3], s[4], s[5])).q[1], 1.0, 1e-9);
}

TEST(RobotTrajectory, DefaultConstructedIsNotConfigured) {
  arms::robot::RobotTrajectory<double> traj;
  EXPECT_EQ(traj.config().error, arms::robot::RobotConfigError::kNotConfigured);
  const auto& frame = traj.step(command_for(standing_angles()));
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(frame.faults[j], fault::kNotConfigured);
}

TEST(RobotTrajectory, NonFiniteWheelCommandHoldsTheWheel) {
  const auto p = arms::robot::arms_robot<double>();
  arms::robot::RobotTrajectory<double> traj(p, standing_angles());
  auto cmd = command_for(standing_angles());
  cmd.wheel_angle = 1.0;
  (void)traj.step(cmd);
  cmd.wheel_angle = std::numeric_limits<double>::infinity();
  const auto& frame = traj.step(cmd);
  EXPECT_EQ(traj.joint_command()[11], 1.0);
  EXPECT_TRUE(frame.faults[11] & fault::kTargetInvalid);
  EXPECT_TRUE(std::isfinite(frame.current[11]));
}

// ---- The branch guard (robot_trajectory.hpp, "No branch change far from the present one") ----

// Each arm's IK branch of joint angles q, from the arms' geometry alone (the models in wheel_arm.hpp,
// leg_arm.hpp, pan_tilt_arm.hpp; no IK): Arm 1 bit 0 phi2 <= 0; Arms 2 and 3 bit 0 phi3 <= 0, bit 1 the
// foot above the pitch axis (Z = -l1 cos phi2 - l2 cos(phi2 + phi3) > 0); Arm 4 bit 0 cos phi2 < 0.
int oracle_branch(std::size_t arm, const Angles& q) {
  const auto k = arms::robot::arms_robot<double>().ik_geometry();
  const auto phi = [&q](std::size_t j, double sign, double zero) { return sign * q[j] + zero; };
  if (arm == 0) return phi(1, k.arm1.axis_sign[1], k.arm1.zero_offset[1]) <= 0.0 ? 1 : 0;
  if (arm == 3) return std::cos(phi(10, k.arm4.axis_sign[1], k.arm4.zero_offset[1])) < 0.0 ? 1 : 0;
  const auto& g = arm == 1 ? k.arm2 : k.arm3;
  const std::size_t f = arm == 1 ? 3 : 6;
  const double p2 = phi(f + 1, g.axis_sign[1], g.zero_offset[1]), p3 = phi(f + 2, g.axis_sign[2], g.zero_offset[2]);
  const double z = -g.thigh * std::cos(p2) - g.shank * std::cos(p2 + p3);
  return (p3 <= 0.0 ? 1 : 0) | (z > 0.0 ? 2 : 0);
}

// Random targets (continuous sweeps and steps, to angles up to 0.4 rad past the limits, so that an
// arm's present branch often leaves them while another branch reaches the target): between two
// periods an arm's joint commands change branch (by the geometric oracle above) only within
// branch_step_max of every joint. A held arm's present branch (the IK given it as the preferred one)
// indeed does not reach the target inside the limits, and its answer is far. Both the holds and the
// allowed far moves on one branch occur (the test would see a jump).
TEST(RobotTrajectory, BranchGuardNeverJumpsToAFarBranch) {
  const auto p = arms::robot::arms_robot<double>();
  const auto k = p.ik_geometry();
  const arms::kinematics::WheelArm<double> a1(k.arm1);
  const arms::kinematics::LegArm<double> a2(k.arm2), a3(k.arm3);
  const arms::kinematics::PanTiltArm<double> a4(k.arm4);
  const double d = p.branch_step_max;
  std::mt19937_64 rng(arms::test::kSeed + 31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long holds = 0, would_jump = 0, far_moves = 0, oracle_changes = 0;
  for (long run = 0; run < arms::test::scaled(12); ++run) {
    const Angles start = random_angles(rng, 0.05);
    arms::robot::RobotTrajectory<double> traj(p, start);
    ASSERT_TRUE(traj.config().ok());
    Angles from = start, to = random_angles(rng, -0.4);
    for (int i = 0; i < 3000; ++i) {
      const int phase = i % 60;
      if (phase == 0) {
        from = to;
        to = random_angles(rng, -0.4);
      }
      const bool step = u(rng) < 0.02;  // now and then a step command
      Angles q{};
      const double w = step ? 1.0 : static_cast<double>(phase) / 59.0;
      for (std::size_t j = 0; j < kJointCount; ++j) q[j] = from[j] + w * (to[j] - from[j]);
      const auto cmd = command_for(q);
      const Angles before = traj.joint_command();
      const auto branches = traj.arm_branch();
      const auto status = traj.arm_status();
      const auto& frame = traj.step(cmd);
      const Angles& after = traj.joint_command();
      for (std::size_t arm = 0; arm < 4; ++arm) {
        const auto slice = arms::robot::kArmSlices[arm];
        double move = 0.0;
        for (std::size_t j = slice.first; j < slice.first + slice.count; ++j) {
          move = std::max(move, std::fabs(after[j] - before[j]));
        }
        // The geometric oracle applies to answers on a branch (kOk, kUnreachable: the projection is
        // reached on the branch); a clamped answer (kJointLimit) is its branch's candidate clamped
        // into the limits, which can lie in another geometric class: there the IK's branch label
        // (arm_branch()) is what the guard keeps.
        const bool on_branch = traj.arm_status()[arm] != arms::kinematics::IkStatus::kJointLimit &&
                               status[arm] != arms::kinematics::IkStatus::kJointLimit;
        if (on_branch && oracle_branch(arm, after) != oracle_branch(arm, before)) {
          ASSERT_LE(move, d + 1e-12) << "arm " << arm + 1 << " run " << run << " step " << i;
          ++oracle_changes;
        }
        if (traj.arm_branch()[arm] != branches[arm] && branches[arm] != arms::kinematics::kClosestBranch) {
          ASSERT_LE(move, d + 1e-12) << "arm " << arm + 1 << " run " << run << " step " << i;
        } else if (move > d) {
          ++far_moves;
        }
        const bool unchanged = move == 0.0 && (frame.faults[slice.first] & fault::kTargetJointLimit);
        if (!unchanged || branches[arm] == arms::kinematics::kClosestBranch) continue;
        // An unchanged command flagged kTargetJointLimit: either the IK's own answer is the same (a
        // target held past the limits on the present branch), or it is a hold, and then the present
        // branch (the IK given it as preferred) does not reach the target inside the limits and the
        // answer is on another branch, far.
        bool hold = false;
        const auto check = [&](const auto& ik) {
          double far = 0.0;
          for (std::size_t i2 = 0; i2 < slice.count; ++i2) {
            far = std::max(far, std::fabs(ik.q[static_cast<Eigen::Index>(i2)] - before[slice.first + i2]));
          }
          if (far == 0.0) return true;
          hold = true;
          return ik.branch != branches[arm] && far > d;
        };
        const Vector3 c3(before[slice.first], before[slice.first + 1], slice.count == 3 ? before[slice.first + 2] : 0.0);
        bool justified = false;
        if (arm == 0) justified = check(a1.ik(cmd.arm1, c3, branches[0]));
        if (arm == 1) justified = check(a2.ik(cmd.arm2, c3, branches[1]));
        if (arm == 2) justified = check(a3.ik(cmd.arm3, c3, branches[2]));
        if (arm == 3) justified = check(a4.ik(cmd.arm4, Vector2(before[9], before[10]), branches[3]));
        EXPECT_TRUE(justified) << "a needless hold: arm " << arm + 1 << " run " << run << " step " << i;
        if (!hold) continue;
        ++holds;
        if (arm == 0) {
          const auto free = a1.ik(cmd.arm1, c3);  // the stand-alone IK's choice: another branch, far
          if (free.branch != branches[0] && free.status == arms::kinematics::IkStatus::kOk) ++would_jump;
        }
      }
    }
  }
  EXPECT_GT(holds, 0);
  EXPECT_GT(would_jump, 0);
  EXPECT_GT(far_moves, 0);
  EXPECT_GT(oracle_changes, 0);  // branch changes through the arms' singular poses, within the bound
}

// exp5's hazard: Arm 1 folding past theta12's limit (95 deg = 1.658 rad) on its elbow branch, where the
// mirrored branch (theta12 about -1.7 rad) reaches the target inside the limits. The controller keeps
// theta12's command on its branch, at most at the limit, flags kTargetJointLimit while the target is
// past it, and follows the target again (FK to 1e-9 m) once it is back. With the guard off
// (branch_step_max = inf) the same targets make the command jump to the other elbow.
TEST(RobotTrajectory, BranchGuardKeepsArm1OnItsElbowPastTheLimit) {
  const double limit = arms::robot::kArmsJoints[1].limits.angle_max;
  for (const bool guard : {true, false}) {
    auto p = arms::robot::arms_robot<double>();
    if (!guard) p.branch_step_max = std::numeric_limits<double>::infinity();
    const arms::kinematics::WheelArm<double> a1(p.ik_geometry().arm1);
    Angles q = standing_angles();
    q[0] = -1.29;
    q[1] = 1.55;
    q[2] = 0.0;
    arms::robot::RobotTrajectory<double> traj(p, q);
    double lowest = 10.0, highest = -10.0;
    int flagged = 0;
    for (int i = 0; i <= 800; ++i) {
      // theta12's target 1.55 -> 1.80 -> 1.55 rad (0.14 rad past the limit) over 0.4 s.
      const double s = i <= 400 ? i / 400.0 : (800 - i) / 400.0;
      Angles target = q;
      target[1] = 1.55 + 0.25 * s;
      const auto& frame = traj.step(command_for(target));
      const double c = traj.joint_command()[1];
      lowest = std::min(lowest, c);
      highest = std::max(highest, c);
      if (target[1] > limit + 1e-3 && (frame.faults[0] & fault::kTargetJointLimit)) ++flagged;
      if (i == 800) {
        const Angles& jc = traj.joint_command();
        const auto reached = a1.fk(Vector3(jc[0], jc[1], jc[2]));
        if (guard) {
          EXPECT_LT((reached.position - command_for(target).arm1.position).norm(), 1e-9);
        }
      }
    }
    if (guard) {
      EXPECT_GT(lowest, 1.5);  // never the other elbow
      EXPECT_LE(highest, limit);
      EXPECT_GT(flagged, 100);
      EXPECT_EQ(traj.arm_branch()[0], oracle_branch(0, traj.joint_command()));
    } else {
      EXPECT_LT(lowest, -1.0);  // the hazard: the stand-alone choice takes the mirrored elbow
    }
  }
}

}  // namespace
