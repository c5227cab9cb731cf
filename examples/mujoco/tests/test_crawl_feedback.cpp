// SPDX-License-Identifier: MIT
// CrawlFeedback (crawl_feedback.hpp) against independent oracles, on seeded random plans:
//  * a swinging contact's corrected command, put through the torso's true pose (the estimate exact: no
//    noise, a pose held still), is moved along the torso's x only, to the world x of its planned command
//    through the plan's pose, once the aim is blended in (the wheel's heading turned by the yaw error); the other
//    contacts pass unchanged; after touch-down its offset from the plan's command stays what it was at touch-down
//    through its stance;
//  * the torso correction, on a plant whose stance contacts stay where they are in the world (the torso
//    goes where its commanded contact points best fit the contacts: a rigid fit), stays within its bounds
//    at every period and takes up a lag of up to 2.5 cm along the torso's x and 0.05 rad of yaw with the
//    estimate's noise on; it is applied to the stance commands as a shift along x and a turn about the
//    wheel; it is held with the passive wheels down;
//  * the reach guard keeps every arm's corrected command on the plan's IK branch and off its limits.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "arms/kinematics.hpp"
#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "mujoco/crawl_feedback.hpp"

namespace {

using arms::mujoco::detail::CrawlFeedback;
using Pose = arms::kinematics::TorsoPose<double>;

constexpr double kDt = 0.0005;  // the trajectory period, s
constexpr double kLeadIn = 1.0;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
Pose random_pose(std::mt19937_64& rng) {
  Pose p;
  p.x = uniform(rng, -0.5, 1.5);
  p.y = uniform(rng, -0.05, 0.05);
  p.height = uniform(rng, 0.2, 0.3);
  p.yaw = uniform(rng, -0.2, 0.2);
  p.pitch = uniform(rng, -0.12, 0.12);
  p.roll = uniform(rng, -0.03, 0.03);
  return p;
}
// The pose as a rigid transform, built from Eigen's angle-axis rotations (not TorsoPose::rotation()).
Eigen::Isometry3d transform(const Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      (Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p.pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(p.roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.x, p.y, p.height);
  return t;
}
Eigen::Vector3d& point(arms::robot::RobotCommand<double>& c, int i) {
  return i == 0 ? c.arm1.position : i == 1 ? c.arm2 : c.arm3;
}

TEST(CrawlFeedback, SwingAimsAtThePlannedWorldPointAndStanceHoldsIt) {
  std::mt19937_64 rng(20261224);
  const std::uint8_t bits[3] = {arms::mujoco::kWheel, arms::mujoco::kFoot2, arms::mujoco::kFoot3};
  for (int trial = 0; trial < 30; ++trial) {
    const int which = trial % 3;
    const std::uint8_t swing = static_cast<std::uint8_t>(arms::mujoco::kAll & ~bits[which]);
    // The plan: still until 1 s, the contact swings over (1, 2] with the torso still, then the torso moves
    // to another pose over (2, 3] (all in stance), still to 4 s.
    const Pose p1 = random_pose(rng), p2 = random_pose(rng);
    std::vector<CrawlFeedback::Key> keys{
        {0.0, p1, arms::mujoco::kAll}, {1.0, p1, arms::mujoco::kAll}, {1.5, p1, swing}, {2.0, p1, swing},
        {3.0, p2, arms::mujoco::kAll}, {4.0, p2, arms::mujoco::kAll}};
    CrawlFeedback fb(keys, kLeadIn);
    fb.seed(0);              // no noise
    fb.guard_reach = false;  // random points, not all within the arms' reach
    // The truth: off the plan by up to 3 cm and 0.06 rad, held still.
    Pose truth = p1;
    truth.x += uniform(rng, -0.03, 0.03);
    truth.y += uniform(rng, -0.03, 0.03);
    truth.height += uniform(rng, -0.03, 0.03);
    truth.yaw += uniform(rng, -0.06, 0.06);
    truth.pitch += uniform(rng, -0.06, 0.06);
    truth.roll += uniform(rng, -0.06, 0.06);
    const Eigen::Isometry3d t_true = transform(truth);
    const Eigen::Quaterniond q_true(t_true.linear());
    // World points: each contact at a[i] before the swing; the swinging one along a line to b after it.
    Eigen::Vector3d a[3], b;
    for (auto& v : a) v = Eigen::Vector3d(uniform(rng, -0.2, 0.8), uniform(rng, -0.3, 0.3), uniform(rng, 0.0, 0.06));
    b = a[which] + Eigen::Vector3d(uniform(rng, 0.02, 0.3), uniform(rng, -0.02, 0.02), uniform(rng, -0.03, 0.06));
    Eigen::Vector3d held = Eigen::Vector3d::Constant(std::nan(""));
    for (double tp = 0.0; tp <= 4.0 + 1e-9; tp += kDt) {
      // The plan's pose (linear between the keyframes, as planned) and its commands.
      Pose plan = p1;
      if (tp > 2.0) {
        const double w = std::min(tp - 2.0, 1.0);
        plan.x = p1.x + w * (p2.x - p1.x), plan.y = p1.y + w * (p2.y - p1.y);
        plan.height = p1.height + w * (p2.height - p1.height), plan.yaw = p1.yaw + w * (p2.yaw - p1.yaw);
        plan.pitch = p1.pitch + w * (p2.pitch - p1.pitch), plan.roll = p1.roll + w * (p2.roll - p1.roll);
      }
      const Eigen::Isometry3d t_plan = transform(plan);
      arms::robot::RobotCommand<double> c;
      Eigen::Vector3d world[3];
      for (int i = 0; i < 3; ++i) {
        world[i] = a[i];
        if (i == which && tp > 1.0) world[i] = a[i] + std::min(tp - 1.0, 1.0) * (b - a[i]);
        point(c, i) = t_plan.inverse() * world[i];
      }
      const arms::robot::RobotCommand<double> planned = c;
      fb.update(tp + kLeadIn, t_true.translation(), q_true, c);
      for (int i = 0; i < 3; ++i) {
        if (i != which || tp <= 1.0) {
          ASSERT_LT((point(c, i) - point(const_cast<arms::robot::RobotCommand<double>&>(planned), i)).norm(), 1e-12)
              << "trial " << trial << " contact " << i << " at " << tp;
        }
      }
      const Eigen::Vector3d cw = point(c, which);
      const Eigen::Vector3d cp = point(const_cast<arms::robot::RobotCommand<double>&>(planned), which);
      if (tp >= 1.0 + CrawlFeedback::kLiftShare + 1e-9 && tp <= 2.0 + 1e-9) {
        // Aimed: moved along the torso's x only, to the planned world point's x through the true pose.
        ASSERT_NEAR((t_true * cw).x(), world[which].x(), 1e-9) << "trial " << trial << " at " << tp;
        ASSERT_EQ(cw.y(), cp.y());
        ASSERT_EQ(cw.z(), cp.z());
        if (which == 0) {  // the wheel's heading turned by the torso's yaw error
          ASSERT_NEAR(c.arm1.heading, planned.arm1.heading + (p1.yaw - truth.yaw), 1e-9);
        }
      }
      if (tp > 2.0 + 1e-9) {
        if (std::isnan(held.x())) {
          held = cw - cp;
          EXPECT_NEAR((t_true * cw).x(), b.x(), 1e-6) << "touch-down, trial " << trial;
        }
        ASSERT_LT((cw - cp - held).norm(), 1e-12) << "trial " << trial << " at " << tp;
      }
    }
    EXPECT_FALSE(std::isnan(held.x()));
  }
}

TEST(CrawlFeedback, TorsoCorrectionIsBoundedAndTakesUpTheLag) {
  std::mt19937_64 rng(7);
  const std::uint8_t raised = arms::mujoco::kWheel | arms::mujoco::kFoot2 | arms::mujoco::kFoot3;
  for (int trial = 0; trial < 12; ++trial) {
    const Pose plan = random_pose(rng);
    // Raised (the passive wheels off) over (0.5, 6.5], then down to 8 s.
    std::vector<CrawlFeedback::Key> keys{{0.0, plan, arms::mujoco::kAll},
                                         {0.5, plan, arms::mujoco::kAll},
                                         {6.5, plan, raised},
                                         {8.0, plan, arms::mujoco::kAll}};
    CrawlFeedback fb(keys, kLeadIn);
    fb.seed(static_cast<std::uint64_t>(trial) + 1);  // the estimate's noise on
    fb.guard_reach = false;
    // The torso lags: the plan off by up to 2.5 cm along each axis and 0.05 rad of yaw; the contacts stand
    // where the plan's commands put them through that pose.
    Pose lag = plan;
    lag.x += uniform(rng, -0.025, 0.025), lag.y += uniform(rng, -0.025, 0.025), lag.height += uniform(rng, -0.02, 0.02);
    lag.yaw += uniform(rng, -0.05, 0.05);
    const Eigen::Isometry3d t_lag = transform(lag), t_plan = transform(plan);
    arms::robot::RobotCommand<double> planned;
    planned.arm1.position = Eigen::Vector3d(0.4, 0.0, -0.2);
    planned.arm2 = Eigen::Vector3d(0.1, -0.2, -0.22);
    planned.arm3 = Eigen::Vector3d(0.1, 0.2, -0.22);
    Eigen::Matrix3d world, body;
    for (int i = 0; i < 3; ++i) world.col(i) = t_lag * point(planned, i);
    arms::robot::RobotCommand<double> last = planned;
    double v_prev = 0.0, w_prev = 0.0, d_prev = 0.0;
    for (double tp = 0.0; tp <= 8.0 + 1e-9; tp += kDt) {
      // The plant: the torso where its commanded contact points best fit the contacts (Umeyama's rigid
      // fit of the commands onto the world points).
      for (int i = 0; i < 3; ++i) body.col(i) = point(last, i);
      const Eigen::Matrix4d fit = Eigen::umeyama(body, world, false);
      const Eigen::Matrix3d r_true = fit.topLeftCorner<3, 3>();
      const Eigen::Vector3d p_true = fit.topRightCorner<3, 1>();
      arms::robot::RobotCommand<double> c = planned;
      fb.update(tp + kLeadIn, p_true, Eigen::Quaterniond(r_true), c);
      // The bounds, at every period (rebased to 0 where the support changes: there the speed carries on).
      const double d = fb.correction(), psi = fb.correction_yaw();
      const double v = fb.correction_speed(), w = fb.correction_yaw_rate();
      ASSERT_LE(std::fabs(d), CrawlFeedback::kMaxOffset + 1e-12);
      ASSERT_LE(std::fabs(psi), CrawlFeedback::kMaxOffset + 1e-12);
      ASSERT_LE(std::fabs(v), CrawlFeedback::kMaxSpeed + 1e-9);
      ASSERT_LE(std::fabs(w), CrawlFeedback::kMaxSpeed + 1e-9);
      if (std::fabs(d) < CrawlFeedback::kMaxOffset - 1e-9) {
        ASSERT_LE(std::fabs(v - v_prev), CrawlFeedback::kMaxAcceleration * kDt + 1e-9);
        if (std::fabs(tp - 0.5) > kDt && std::fabs(tp - 6.5) > kDt) {
          ASSERT_NEAR(d - d_prev, v * kDt, 1e-12);
        }
      }
      if (std::fabs(psi) < CrawlFeedback::kMaxOffset - 1e-9) {
        ASSERT_LE(std::fabs(w - w_prev), CrawlFeedback::kMaxAcceleration * kDt + 1e-9);
      }
      // Applied as a shift along x and a turn about the wheel: the wheel only shifted (y, z the plan's), the
      // feet's distances to the wheel kept in the horizontal.
      ASSERT_EQ(c.arm1.position.y(), planned.arm1.position.y());
      ASSERT_EQ(c.arm2.z(), planned.arm2.z());
      ASSERT_NEAR((c.arm2 - c.arm1.position).head<2>().norm(), (planned.arm2 - planned.arm1.position).head<2>().norm(),
                  1e-12);
      if (tp <= 0.5) {
        ASSERT_EQ(d, 0.0);  // nothing before the passive wheels lift
        ASSERT_LT((c.arm2 - planned.arm2).norm(), 1e-12);
      }
      if (tp > 7.0) {  // held with the passive wheels down, once the speed has ramped to 0
        ASSERT_EQ((c.arm2 - last.arm2).norm(), 0.0) << "trial " << trial << " at " << tp;
        ASSERT_EQ(c.arm1.heading, last.arm1.heading);
      }
      if (std::fabs(tp - 6.5) < 0.5 * kDt) {  // the lag along the torso's x and in yaw taken up by the set-down
        EXPECT_LT(std::fabs((t_plan.linear().transpose() * (p_true - t_plan.translation())).x()), 0.003)
            << "trial " << trial;
        const Eigen::Vector3d x = r_true.col(0);
        EXPECT_LT(std::fabs(std::remainder(std::atan2(x.y(), x.x()) - plan.yaw, 2.0 * 3.14159265358979323846)), 0.01)
            << "trial " << trial;
      }
      last = c;
      d_prev = d, v_prev = v, w_prev = w;
    }
  }
}

// The reach guard: the torso off its plan by 4 cm and 0.05 rad, the passive wheels off all along, so the
// correction grows to its bound; every arm's output command, by its own IK (seeded with the angles the
// plan's command was made from), is on the plan's branch, reachable and at least kGuardSlack from every
// limit (or no closer than the plan's command), and within the correction's reach of the plan's command;
// where the guard binds, the correction stops growing (no wind-up).
// Postures drawn near Arm 1's theta12 limit (the guard must act: guarded() > 0) and in the interior (the
// correction passes untouched).
TEST(CrawlFeedback, ReachGuardKeepsEveryArmOffItsLimits) {
  std::mt19937_64 rng(99);
  const auto body = arms::robot::arms_whole_body<double>();
  const arms::kinematics::WheelArmd a1(body.arm1);
  const arms::kinematics::LegArmd a2(body.arm2), a3(body.arm3);
  const auto nominal = arms::motion::nominal_joints();
  const auto slack = [](const auto& p, const Eigen::Vector3d& q) {
    double s = 1e9;
    for (std::size_t j = 0; j < 3; ++j)
      s = std::min(
          {s, q[static_cast<Eigen::Index>(j)] - p.angle_min[j], p.angle_max[j] - q[static_cast<Eigen::Index>(j)]});
    return s;
  };
  const std::uint8_t raised = arms::mujoco::kWheel | arms::mujoco::kFoot2 | arms::mujoco::kFoot3;
  for (int trial = 0; trial < 8; ++trial) {
    const bool near_limit = trial % 2 == 0;
    Eigen::Vector3d q1 = nominal.segment<3>(0), q2 = nominal.segment<3>(3), q3 = nominal.segment<3>(6);
    q1[1] = near_limit ? body.arm1.angle_max[1] - uniform(rng, 0.031, 0.05) : q1[1] + uniform(rng, -0.1, 0.1);
    q2[1] += uniform(rng, -0.1, 0.1);
    q3[1] += uniform(rng, -0.1, 0.1);
    arms::robot::RobotCommand<double> plan;
    plan.arm1 = a1.fk(q1);
    plan.arm2 = a2.fk(q2);
    plan.arm3 = a3.fk(q3);
    const Pose p = random_pose(rng);
    CrawlFeedback fb({{0.0, p, arms::mujoco::kAll}, {0.2, p, raised}, {4.0, p, raised}}, kLeadIn);
    fb.seed(static_cast<std::uint64_t>(trial) + 5);
    Pose truth = p;
    const double sx = near_limit ? -1.0 : (trial % 4 == 1 ? 1.0 : -1.0);
    truth.x += sx * 0.04 * std::cos(p.yaw), truth.y += sx * 0.04 * std::sin(p.yaw);  // ahead or behind by 4 cm
    truth.yaw += 0.05;
    const Eigen::Isometry3d t_true = transform(truth);
    const double s1 = slack(body.arm1, q1), s2 = slack(body.arm2, q2), s3 = slack(body.arm3, q3);
    for (double tp = 0.0; tp <= 4.0 + 1e-9; tp += kDt) {
      arms::robot::RobotCommand<double> c = plan;
      fb.update(tp + kLeadIn, t_true.translation(), Eigen::Quaterniond(t_true.linear()), c);
      const auto r1 = a1.ik(c.arm1, q1);
      const auto r2 = a2.ik(c.arm2, q2), r3 = a3.ik(c.arm3, q3);
      ASSERT_EQ(r1.status, arms::kinematics::IkStatus::kOk) << "trial " << trial << " at " << tp;
      ASSERT_EQ(r2.status, arms::kinematics::IkStatus::kOk);
      ASSERT_EQ(r3.status, arms::kinematics::IkStatus::kOk);
      ASSERT_EQ(r1.branch, a1.ik(plan.arm1, q1).branch);
      ASSERT_GE(slack(body.arm1, r1.q), std::min(0.03, s1) - 1e-9) << "trial " << trial << " at " << tp;
      ASSERT_GE(slack(body.arm2, r2.q), std::min(0.03, s2) - 1e-9);
      ASSERT_GE(slack(body.arm3, r3.q), std::min(0.03, s3) - 1e-9);
      const double reach = std::sqrt(3.0) * CrawlFeedback::kMaxOffset + 0.05;  // |d| and the turn at 1 m
      ASSERT_LE((c.arm1.position - plan.arm1.position).norm(), reach);
    }
    if (near_limit) {
      EXPECT_GT(fb.guarded(), 0) << "trial " << trial;
    } else {
      EXPECT_EQ(fb.guarded(), 0) << "trial " << trial;
    }
    if (near_limit) {  // no wind-up: D stops growing where the guard holds the stance contacts back
      EXPECT_LT(std::fabs(fb.correction()), 0.02) << "trial " << trial;
    } else {
      EXPECT_GT(std::fabs(fb.correction()), 0.02) << "the correction grew, trial " << trial;
    }
  }
}

}  // namespace

namespace {

// The total bound (crawl_feedback.hpp): a torso that has lost its plan (still, 0.1-0.4 m behind or ahead
// of it and turned by up to 0.6 rad, the estimate's noise on) through 8 cycles of the crawl's phases
// (the passive wheels off, down, a foot's swing, the wheel's swing): at every period each contact's output
// command is within kMaxTotal of the plan's, the wheel's heading within kMaxTotalTurn and its angle within
// kMaxTotal / r. Without the bound the folded corrections add up phase after phase (4 cm per push) and
// the aim follows the whole error: the trials with the reach guard off must reach the bound (else the
// test could not fail); with the guard on, the guard's own pull towards the plan is also checked.
TEST(CrawlFeedback, CorrectionsStayWithinTheTotalBoundWhenThePlanIsLost) {
  std::mt19937_64 rng(2027);
  const std::uint8_t raised = arms::mujoco::kWheel | arms::mujoco::kFoot2 | arms::mujoco::kFoot3;
  const std::uint8_t all = arms::mujoco::kAll;
  const double r = arms::robot::arms_whole_body<double>().arm1.wheel_radius;
  for (int trial = 0; trial < 6; ++trial) {
    Pose p = random_pose(rng);
    std::vector<CrawlFeedback::Key> keys{{0.0, p, all}};
    double t = 0.0;
    for (int cycle = 0; cycle < 8; ++cycle) {
      const auto key = [&](double dt, std::uint8_t support) { keys.push_back({t += dt, p, support}); };
      key(0.3, all);
      p.x += 0.1 * std::cos(p.yaw), p.y += 0.1 * std::sin(p.yaw);
      key(1.0, raised);  // the push: the passive wheels off
      key(0.3, all);
      key(0.6, static_cast<std::uint8_t>(all & ~arms::mujoco::kFoot3));  // foot 3 swings
      key(0.2, all);
      key(0.9, static_cast<std::uint8_t>(all & ~arms::mujoco::kWheel));  // the wheel swings
    }
    CrawlFeedback fb(keys, kLeadIn);
    fb.seed(static_cast<std::uint64_t>(trial) + 11);
    fb.guard_reach = trial % 2 == 1;
    Pose truth = keys.front().pose;
    const double back = (trial % 3 == 0 ? 1.0 : -1.0) * uniform(rng, 0.1, 0.4);
    truth.x -= back * std::cos(truth.yaw), truth.y -= back * std::sin(truth.yaw);
    truth.yaw += uniform(rng, -0.6, 0.6);
    const Eigen::Isometry3d t_true = transform(truth);
    arms::robot::RobotCommand<double> planned;
    planned.arm1.position = Eigen::Vector3d(0.42, 0.0, -0.19);
    planned.arm1.heading = 0.0;
    planned.arm2 = Eigen::Vector3d(0.12, -0.2, -0.23);
    planned.arm3 = Eigen::Vector3d(0.12, 0.2, -0.23);
    double worst = 0.0;
    for (double tp = 0.0; tp <= t + 0.5; tp += kDt) {
      arms::robot::RobotCommand<double> c = planned;
      c.wheel_angle = 0.25 * tp;  // any planned wheel angle
      fb.update(tp + kLeadIn, t_true.translation(), Eigen::Quaterniond(t_true.linear()), c);
      for (int i = 0; i < 3; ++i) {
        const double e = (point(c, i) - point(planned, i)).norm();
        worst = std::max(worst, e);
        ASSERT_LE(e, CrawlFeedback::kMaxTotal + 1e-12) << "trial " << trial << " contact " << i << " at " << tp;
      }
      ASSERT_LE(std::fabs(c.arm1.heading - planned.arm1.heading), CrawlFeedback::kMaxTotalTurn + 1e-12);
      ASSERT_LE(std::fabs(c.wheel_angle - 0.25 * tp), CrawlFeedback::kMaxTotal / r + 1e-9) << "trial " << trial;
    }
    if (!fb.guard_reach) {
      EXPECT_GT(worst, CrawlFeedback::kMaxTotal - 1e-9) << "trial " << trial;
    }
  }
}

}  // namespace
