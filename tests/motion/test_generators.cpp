// SPDX-License-Identifier: MIT
// Tests of the scenario generators (arms/motion/generators.hpp) and of the bundled
// scenario files (examples/scenarios/*.csv).
// Oracles: each arm's closed-form IK along the sampled commands every 0.5 ms
// (status, joint rates by differences of consecutive solutions, Table I limits);
// for driving, the torso pose integrated with Tricycle::forward from the sampled
// steering (the wheel's rolling direction from WheelArm FK of the IK solution) and
// the differentiated wheel angle, against RK4 of the unicycle model driven by the
// commanded twist s(t) (v, omega) built here from the parameters (its smoothstep
// ramps); for walking, the stance feet's ground positions from that integrated pose;
// for standing, alpha = c - t written out by hand.
#include "arms/motion/generators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "arms/robot/arms_geometry.hpp"
#include "arms/motion/scenario_csv.hpp"
#include "arms/motion/scenario_sampler.hpp"
#include "arms/robot/arms_joints.hpp"
#include "support/test_config.hpp"

namespace {

using namespace arms;
using motion::Generated;
using motion::Samplerd;
using motion::Scenario;

constexpr double kDt = 0.0005;  // the trajectory period T, s

struct Tracked {
  double max_joint_rate = 0.0;  // rad/s
  double max_wheel_rate = 0.0;  // rad/s
  long samples = 0;
};

// Samples every 0.5 ms, IK of every arm tracked from nominal_joints(); asserts kOk, finite, rates.
Tracked track(const Scenario& scenario, const std::string& name) {
  const auto body = robot::arms_whole_body<double>();
  const kinematics::WheelArmd a1(body.arm1);
  const kinematics::LegArmd a2(body.arm2), a3(body.arm3);
  const kinematics::PanTiltArmd a4(body.arm4);
  const auto qn = motion::nominal_joints();
  Eigen::Vector3d q1 = qn.segment<3>(0), q2 = qn.segment<3>(3), q3 = qn.segment<3>(6);
  Eigen::Vector2d q4 = qn.segment<2>(9);
  Samplerd sampler(scenario);
  Tracked out;
  const long n = static_cast<long>(std::floor(scenario.duration() / kDt)) + 1;
  const double joint_max = robot::arms_joint(robot::Joint::kTheta11).limits.velocity_max;
  const double wheel_max = robot::arms_joint(robot::Joint::kWheel).limits.velocity_max;
  for (long i = 0; i < n; ++i) {
    const double t = scenario.start_time() + static_cast<double>(i) * kDt;
    const auto smp = sampler.sample(t);
    EXPECT_TRUE(smp.command.finite()) << name << " t=" << t;
    const auto r1 = a1.ik(smp.command.arm1, q1);
    const auto r2 = a2.ik(smp.command.arm2, q2);
    const auto r3 = a3.ik(smp.command.arm3, q3);
    const auto r4 = a4.ik(smp.command.arm4, q4);
    if (r1.status != kinematics::IkStatus::kOk || r2.status != kinematics::IkStatus::kOk ||
        r3.status != kinematics::IkStatus::kOk || r4.status != kinematics::IkStatus::kOk) {
      ADD_FAILURE() << name << " t=" << t << ": " << to_string(r1.status) << " " << to_string(r2.status) << " "
                    << to_string(r3.status) << " " << to_string(r4.status);
      return out;
    }
    if (i > 0) {  // the first sample only picks the branches
      const double rate = std::max(std::max((r1.q - q1).cwiseAbs().maxCoeff(), (r2.q - q2).cwiseAbs().maxCoeff()),
                                   std::max((r3.q - q3).cwiseAbs().maxCoeff(), (r4.q - q4).cwiseAbs().maxCoeff())) / kDt;
      out.max_joint_rate = std::max(out.max_joint_rate, rate);
    }
    out.max_wheel_rate = std::max(out.max_wheel_rate, std::fabs(smp.wheel_rate));
    q1 = r1.q;
    q2 = r2.q;
    q3 = r3.q;
    q4 = r4.q;
    ++out.samples;
  }
  EXPECT_LE(out.max_joint_rate, joint_max) << name;
  EXPECT_LE(out.max_wheel_rate, wheel_max) << name;
  std::printf("%-22s %3zu keyframes %6.2f s: max joint rate %6.3f rad/s, max wheel rate %6.3f rad/s\n", name.c_str(),
              scenario.size(), scenario.duration(), out.max_joint_rate, out.max_wheel_rate);
  return out;
}

void expect_ok_and_tracked(const Generated& g, const std::string& name) {
  ASSERT_TRUE(g.ok()) << name << ": " << g.message;
  ASSERT_GE(g.scenario.size(), 2u);
  // Starts and ends at rest.
  EXPECT_EQ(g.scenario.front().value[motion::channel::kWheelRate], 0.0) << name;
  EXPECT_EQ(g.scenario.back().value[motion::channel::kWheelRate], 0.0) << name;
  const Tracked t = track(g.scenario, name);
  EXPECT_GT(t.samples, 0);
}

TEST(Generators, DefaultsAreReachableEverySample) {
  expect_ok_and_tracked(motion::stand_up(), "stand_up");
  expect_ok_and_tracked(motion::stand_down(), "stand_down");
  expect_ok_and_tracked(motion::drive(), "drive");
  expect_ok_and_tracked(motion::walk(), "walk");
  expect_ok_and_tracked(motion::drive_grasp(), "drive_grasp");
  expect_ok_and_tracked(motion::pick_bag(), "pick_bag");
  expect_ok_and_tracked(motion::demo(), "demo");
}

TEST(Generators, RandomParametersAreReachableEverySample) {
  std::mt19937_64 rng(arms::test::kSeed + 20);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const long n = arms::test::scaled(6);
  for (long i = 0; i < n; ++i) {
    motion::WalkParameters w;
    w.step_length = 0.04 + 0.08 * u(rng);
    w.step_height = 0.02 + 0.04 * u(rng);
    w.period = 0.8 + 1.0 * u(rng);
    w.duty = 0.6 + 0.3 * u(rng);
    w.omega = -0.3 + 0.6 * u(rng);
    w.cycles = 1 + static_cast<int>(i % 3);
    expect_ok_and_tracked(motion::walk(w), "walk random " + std::to_string(i));
    motion::DriveParameters d;
    d.v = -0.5 + 1.5 * u(rng);
    d.omega = -0.6 + 1.2 * u(rng);
    d.cruise_time = 2.0 * u(rng);
    expect_ok_and_tracked(motion::drive(d), "drive random " + std::to_string(i));
    motion::StandParameters s;
    s.raised_height = 0.27 + 0.06 * u(rng);
    s.duration = 1.0 + 2.0 * u(rng);
    expect_ok_and_tracked(motion::stand_up(s), "stand random " + std::to_string(i));
  }
}

std::string scenarios_dir() {
  std::string here = __FILE__;  // .../tests/motion/test_generators.cpp
  for (int i = 0; i < 3; ++i) here = here.substr(0, here.find_last_of('/'));
  return here + "/examples/scenarios/";
}

TEST(Generators, BundledScenariosParseAndAreReachableEverySample) {
  for (const char* file : {"demo.csv", "stand_and_look.csv"}) {
    std::ifstream in(scenarios_dir() + file);
    ASSERT_TRUE(in.good()) << scenarios_dir() + file;
    Scenario s;
    const auto r = motion::parse_scenario(in, s);
    ASSERT_TRUE(r.ok()) << file << ": " << r.message();
    track(s, file);
  }
  // demo.csv is what `arms_scenario demo` writes: the generator's keyframes, bit for bit.
  std::ifstream in(scenarios_dir() + "demo.csv");
  Scenario s;
  ASSERT_TRUE(motion::parse_scenario(in, s).ok());
  EXPECT_TRUE(s == motion::demo().scenario) << "regenerate examples/scenarios/demo.csv (see its first lines)";
}

TEST(Generators, StandingKeepsTheContactsOnTheGround) {
  // alpha = c - t for a level torso (written out here, not through torso_ik()).
  motion::StandParameters p;
  const Generated g = motion::stand_up(p);
  ASSERT_TRUE(g.ok());
  const motion::Stance& s = p.stance;
  const double r = robot::arms_arm1<double>().wheel_radius;
  const double heights[2] = {s.height, p.raised_height};
  for (std::size_t k = 0; k < 2; ++k) {
    const motion::Keyframe& key = g.scenario.keyframes()[k];
    const double h = heights[k];
    EXPECT_NEAR((key.point(1) - Eigen::Vector3d(s.wheel_x, 0.0, -h + r)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((key.point(2) - Eigen::Vector3d(s.foot_x, -s.foot_y, -h)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((key.point(3) - Eigen::Vector3d(s.foot_x, s.foot_y, -h)).norm(), 0.0, 1e-12);
  }
  // In between, the sampled feet stay on the ground (z_G = height(t) + alpha_z = 0) with the torso's
  // height the same smoothstep: x, y of the contacts never move.
  Samplerd sampler(g.scenario);
  for (int i = 0; i <= 100; ++i) {
    const auto c = sampler.sample(p.duration * i / 100.0).command;
    EXPECT_NEAR(c.arm2.x(), s.foot_x, 1e-12);
    EXPECT_NEAR(c.arm3.y(), s.foot_y, 1e-12);
    EXPECT_NEAR(c.arm1.position.z() - c.arm2.z(), r, 1e-12);  // wheel and feet on one ground plane
  }
}

// RK4 of the unicycle x' = v s cos(yaw), y' = v s sin(yaw), yaw' = omega s for the axle midpoint A.
struct Unicycle {
  double v, omega, ramp_up, ramp_time, ramp_down;
  [[nodiscard]] double scale(double t) const {
    const auto ss = [](double x) { return x <= 0.0 ? 0.0 : (x >= 1.0 ? 1.0 : x * x * (3.0 - 2.0 * x)); };
    return ss((t - ramp_up) / ramp_time) - ss((t - ramp_down) / ramp_time);
  }
  [[nodiscard]] Eigen::Vector3d f(double t, const Eigen::Vector3d& x) const {
    const double s = scale(t);
    return {v * s * std::cos(x.z()), v * s * std::sin(x.z()), omega * s};
  }
  [[nodiscard]] Eigen::Vector3d step(double t, const Eigen::Vector3d& x, double h) const {
    const Eigen::Vector3d k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                          k4 = f(t + h, x + h * k3);
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

// Integrates A's pose from the sampled commands through Tricycle::forward (midpoint rule on the
// differentiated wheel angle); calls visit(t, pose_A, command) every sample.
template <typename Visit>
Eigen::Vector3d integrate_wheel(const Scenario& scenario, const motion::RobotModel& model, double wheel_x, Visit visit) {
  const robot::Tricycled tricycle(model.tricycle_for(wheel_x, 0.0));
  const kinematics::WheelArmd a1(model.body.arm1);
  Samplerd sampler(scenario);
  Eigen::Vector3d q1 = motion::nominal_joints().segment<3>(0);
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  auto prev = sampler.sample(0.0);
  double prev_delta = 0.0;
  const long n = static_cast<long>(std::floor(scenario.duration() / kDt));
  for (long i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    const auto smp = sampler.sample(t);
    const auto r1 = a1.ik(smp.command.arm1, q1);
    q1 = r1.q;
    const Eigen::Vector3d f = a1.fk_pose(q1).rolling;  // level torso: the ground heading in A
    const double delta = std::atan2(f.y(), f.x());
    const double rate = (smp.command.wheel_angle - prev.command.wheel_angle) / kDt;
    const auto tw = tricycle.forward(0.5 * (delta + prev_delta), rate);
    const double yaw_mid = pose.z() + 0.5 * kDt * tw.omega;
    pose += kDt * Eigen::Vector3d(tw.v * std::cos(yaw_mid), tw.v * std::sin(yaw_mid), tw.omega);
    visit(t, pose, smp.command);
    prev = smp;
    prev_delta = delta;
  }
  return pose;
}

TEST(Generators, DrivingFollowsTheCommandedTwist) {
  std::mt19937_64 rng(arms::test::kSeed + 21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (long i = 0; i < arms::test::scaled(8); ++i) {
    motion::DriveParameters p;
    p.v = i == 0 ? 0.3 : -0.4 + 1.2 * u(rng);
    p.omega = i == 0 ? 0.3 : -0.8 + 1.6 * u(rng);
    p.cruise_time = 1.0 + 2.0 * u(rng);
    const motion::RobotModel model;
    const Generated g = motion::drive(p, model);
    ASSERT_TRUE(g.ok()) << g.message;
    // The commanded twist per the documented timeline: ramp up after lift + steer, down after the cruise.
    const double up = p.lift_time + p.steer_time;
    const Unicycle ref{p.v, p.omega, up, p.ramp_time, up + p.ramp_time + p.cruise_time};
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    double t_ref = 0.0;
    double err = 0.0;
    integrate_wheel(g.scenario, model, p.stance.wheel_x, [&](double t, const Eigen::Vector3d& pose, const auto&) {
      while (t_ref + 1e-12 < t) {
        x = ref.step(t_ref, x, kDt);
        t_ref += kDt;
      }
      err = std::max(err, std::hypot(pose.x() - x.x(), pose.y() - x.y()) + 0.3 * std::fabs(pose.z() - x.z()));
    });
    const double distance = std::fabs(p.v) * (p.cruise_time + p.ramp_time);
    worst = std::max(worst, err / std::max(distance, 0.1));
    EXPECT_LT(err, 1e-5 * std::max(distance, 0.1) + 1e-7) << "v " << p.v << " omega " << p.omega;
    EXPECT_NEAR(x.z(), p.omega * (p.cruise_time + p.ramp_time), 1e-9);  // the RK4 itself: yaw = omega int s
  }
  std::printf("driving: worst pose error (wheel-integrated vs commanded) per metre driven: %.3g\n", worst);
}

TEST(Generators, WalkingStanceFeetStayOnTheirFootprints) {
  for (const double omega : {0.0, 0.2, -0.3}) {
    motion::WalkParameters p;
    p.omega = omega;
    const motion::RobotModel model;
    motion::BodyProfile body;
    const Generated g = motion::walk(p, model, &body);
    ASSERT_TRUE(g.ok()) << g.message;
    // Body speed matches the gait: v = step_length / period.
    EXPECT_DOUBLE_EQ(body.v, p.step_length / p.period);
    // Torso origin from A: -passive_axle_x ahead along the heading; foot_G = t + R alpha (level torso).
    const auto to_ground = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& alpha) {
      const double c = std::cos(a.z()), s = std::sin(a.z());
      const Eigen::Vector2d t(a.x() - model.passive_axle_x * c, a.y() - model.passive_axle_x * s);
      return Eigen::Vector3d(t.x() + c * alpha.x() - s * alpha.y(), t.y() + s * alpha.x() + c * alpha.y(),
                             p.stance.height + alpha.z());
    };
    // A foot is in stance when it is on the ground (z_G < 1e-12 m: rounding only, so the first instants of a
    // lift-off, where z grows as s^2, are not counted); its ground position must not move then.
    Eigen::Vector3d anchor[2];
    double anchor_time[2] = {0.0, 0.0};
    bool down[2] = {false, false};
    double slip = 0.0, steady_slip = 0.0;
    int touchdowns = 0;
    // Full speed: stances that begin after the speed-up, until one swing before the slow-down (the last
    // segment before it already bends towards the ramp's secant).
    const double steady_from = p.steer_time + p.ramp_time, steady_to = body.ramp_down - (1.0 - p.duty) * p.period;
    integrate_wheel(g.scenario, model, p.stance.wheel_x, [&](double t, const Eigen::Vector3d& a, const auto& c) {
      const Eigen::Vector3d feet[2] = {to_ground(a, c.arm2), to_ground(a, c.arm3)};
      for (int j = 0; j < 2; ++j) {
        const bool on = feet[j].z() < 1e-12;
        if (on && !down[j]) {
          anchor[j] = feet[j];
          anchor_time[j] = t;
          ++touchdowns;
        }
        if (on) {
          const double d = std::hypot(feet[j].x() - anchor[j].x(), feet[j].y() - anchor[j].y());
          slip = std::max(slip, d);
          if (anchor_time[j] > steady_from && t < steady_to) steady_slip = std::max(steady_slip, d);  // stances at full speed
        }
        down[j] = on;
      }
    });
    EXPECT_EQ(touchdowns, 2 * (p.cycles + 1));  // initial stances + one per swing
    // Straight steady walking is exact (equal secants: linear Hermite segments); ramps and turns are
    // sampled, so a small slip remains there.
    EXPECT_LT(steady_slip, omega == 0.0 ? 1e-5 : 2e-3) << "omega " << omega;
    EXPECT_LT(slip, 3e-3) << "omega " << omega;
    std::printf("walking omega %+.1f rad/s: stance slip %.3g m overall, %.3g m at full speed\n", omega, slip,
                steady_slip);
  }
}

TEST(Generators, BadParametersAndLimitsGiveAStatus) {
  motion::WalkParameters w;
  w.period = 0.0;
  EXPECT_EQ(motion::walk(w).status, motion::GeneratorStatus::kInvalidParameters);
  w = {};
  w.duty = 0.4;
  EXPECT_EQ(motion::walk(w).status, motion::GeneratorStatus::kInvalidParameters);
  w = {};
  w.step_height = std::nan("");
  EXPECT_EQ(motion::walk(w).status, motion::GeneratorStatus::kInvalidParameters);
  motion::DriveParameters d;
  d.v = 10.0;  // 167 rad/s at r = 0.06 m > 62.83
  const Generated fast = motion::drive(d);
  EXPECT_EQ(fast.status, motion::GeneratorStatus::kWheelLimit);
  EXPECT_TRUE(fast.scenario.empty());
  motion::StandParameters s;
  s.raised_height = 0.6;  // beyond the legs' reach
  const Generated high = motion::stand_up(s);
  EXPECT_EQ(high.status, motion::GeneratorStatus::kUnreachable);
  EXPECT_GE(high.arm, 1);
  EXPECT_LE(high.arm, 3);
  EXPECT_FALSE(high.message.empty());
  motion::PickBagParameters b;
  b.grasp.y() = 3.0;  // beyond theta42's 115 deg
  EXPECT_EQ(motion::pick_bag(b).status, motion::GeneratorStatus::kUnreachable);
  EXPECT_EQ(motion::pick_bag(b).arm, 4);
}

TEST(Generators, SequenceJoinsAtRest) {
  const Generated g = motion::sequence({motion::stand_up(), motion::stand_down(), motion::walk()}, 0.5);
  ASSERT_TRUE(g.ok()) << g.message;
  EXPECT_EQ(g.scenario.size(), 2u + 2u + motion::walk().scenario.size());
  const Generated bad = motion::sequence({motion::stand_up(), motion::walk()}, 0.0);  // raised != home
  EXPECT_EQ(bad.status, motion::GeneratorStatus::kInvalidParameters);
}

}  // namespace
