// SPDX-License-Identifier: MIT
// Tests of KeyframeBuilder (arms/motion/keyframe_builder.hpp).
// Oracles: the contacts mapped into the torso frame by hand (Eigen::AngleAxis for the yaw; the
// wheel centre a wheel radius above its contact), Arm 4's sphere |a4 - shoulder| = link length,
// and states built to fail one way each (a foot out of reach, Arm 4 past a limit, a repeated time).
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/motion/keyframe_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "support/test_config.hpp"

namespace {

namespace motion = arms::motion;
namespace kin = arms::kinematics;
using motion::KeyframeBuilder;
using Eigen::Vector3d;

// p_B = R_z(yaw)^T (p_G - t) for a level torso.
Vector3d torso_frame(const kin::TorsoPosed& pose, const Vector3d& p_g) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(pose.yaw, Vector3d::UnitZ()).toRotationMatrix();
  return r.transpose() * (p_g - Vector3d(pose.x, pose.y, pose.height));
}

TEST(KeyframeBuilder, KeyframesHoldTheContactsInTheTorsoFrame) {
  const motion::RobotModel model;
  std::mt19937_64 rng(arms::test::kSeed + 901);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  KeyframeBuilder b(model);
  const motion::Stance stance;
  const kin::PanTiltArmd arm4(model.body.arm4);
  double t = 0.0;
  for (int i = 0; i < arms::test::scaled(200); ++i) {
    // Small random body moves around the home posture (feet on the ground, level torso).
    KeyframeBuilder::State st = b.home(stance, 2.0 * u(rng), 2.0 * u(rng), 3.0 * u(rng), 0.2 * u(rng));
    st.pose.height += 0.02 * u(rng);
    st.q4 = Eigen::Vector2d(0.3 * u(rng), 0.3 * u(rng));
    st.wheel_rate = u(rng);
    ASSERT_TRUE(b.add(t, st)) << i;
    t += 0.1;
  }
  const motion::Generated g = b.finish();
  ASSERT_TRUE(g.ok()) << g.message;
  // Rebuild each state (same seed) and compare with the stored keyframes.
  std::mt19937_64 again(arms::test::kSeed + 901);
  KeyframeBuilder rebuild(model);
  double previous_heading = 0.0;
  for (std::size_t i = 0; i < g.scenario.size(); ++i) {
    KeyframeBuilder::State st = rebuild.home(stance, 2.0 * u(again), 2.0 * u(again), 3.0 * u(again), 0.2 * u(again));
    st.pose.height += 0.02 * u(again);
    st.q4 = Eigen::Vector2d(0.3 * u(again), 0.3 * u(again));
    st.wheel_rate = u(again);
    const motion::Keyframe& k = g.scenario.keyframes()[i];
    EXPECT_NEAR((k.point(2) - torso_frame(st.pose, st.foot2)).norm(), 0.0, 1e-9) << i;
    EXPECT_NEAR((k.point(3) - torso_frame(st.pose, st.foot3)).norm(), 0.0, 1e-9) << i;
    const Vector3d centre = torso_frame(st.pose, st.wheel_contact + model.body.arm1.wheel_radius * Vector3d::UnitZ());
    EXPECT_NEAR((k.point(1) - centre).norm(), 0.0, 1e-9) << i;
    EXPECT_NEAR((k.point(4) - arm4.shoulder()).norm(), model.body.arm4.link_length, 1e-12) << i;
    EXPECT_EQ(k.value[motion::channel::kWheelRate], st.wheel_rate);
    // The heading is continuous from keyframe to keyframe (no 2 pi jump at +-pi).
    if (i > 0) {
      EXPECT_LE(std::fabs(k.value[motion::channel::kHeading] - previous_heading), kin::detail::kPi<double>);
    }
    previous_heading = k.value[motion::channel::kHeading];
  }
}

TEST(KeyframeBuilder, UnreachableKeyframeNamesTheArmAndTheTime) {
  const motion::RobotModel model;
  KeyframeBuilder b(model);
  KeyframeBuilder::State st = b.home(motion::Stance{});
  ASSERT_TRUE(b.add(0.0, st));
  KeyframeBuilder::State far = st;
  far.foot2 = st.foot2 + Vector3d(0.0, -2.0, 0.0);  // 2 m sideways: beyond the leg
  EXPECT_FALSE(b.add(1.5, far));
  EXPECT_FALSE(b.add(2.0, st));  // after a failure nothing is added
  const motion::Generated g = b.finish();
  EXPECT_EQ(g.status, motion::GeneratorStatus::kUnreachable);
  EXPECT_EQ(g.arm, 2);
  EXPECT_EQ(g.time, 1.5);
  EXPECT_NE(g.ik_status, kin::IkStatus::kOk);
  EXPECT_TRUE(g.scenario.empty());
  EXPECT_NE(g.message.find("Arm 2"), std::string::npos) << g.message;
}

TEST(KeyframeBuilder, Arm4PastItsLimitAndRepeatedTimesFail) {
  const motion::RobotModel model;
  {
    KeyframeBuilder b(model);
    KeyframeBuilder::State st = b.home(motion::Stance{});
    st.q4[1] = model.body.arm4.angle_max[1] + 0.1;
    EXPECT_FALSE(b.add(0.0, st));
    const motion::Generated g = b.finish();
    EXPECT_EQ(g.status, motion::GeneratorStatus::kUnreachable);
    EXPECT_EQ(g.arm, 4);
    EXPECT_EQ(g.ik_status, kin::IkStatus::kJointLimit);
  }
  {
    KeyframeBuilder b(model);
    const KeyframeBuilder::State st = b.home(motion::Stance{});
    ASSERT_TRUE(b.add(1.0, st));
    EXPECT_FALSE(b.add(1.0, st));
    const motion::Generated g = b.finish();
    EXPECT_EQ(g.status, motion::GeneratorStatus::kInvalidParameters);
    EXPECT_NE(g.message.find("not increasing"), std::string::npos) << g.message;
  }
}

TEST(KeyframeBuilder, EveryGeneratorStatusHasADistinctName) {
  using S = motion::GeneratorStatus;
  EXPECT_STRNE(motion::to_string(S::kOk), motion::to_string(S::kInvalidParameters));
  EXPECT_STRNE(motion::to_string(S::kUnreachable), motion::to_string(S::kWheelLimit));
  EXPECT_STREQ(motion::to_string(static_cast<S>(99)), "unknown");
}

}  // namespace
