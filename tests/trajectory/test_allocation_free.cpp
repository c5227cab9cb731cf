// SPDX-License-Identifier: MIT
// "No heap" proved by counting: global operator new/delete are replaced in
// this test executable (support/allocation_counter.cpp), and the per-sample
// calls run 10^5 times inside a counting window that must see zero allocations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "arms/control/joint_controller.hpp"
#include "arms/control/psmc.hpp"
#include "arms/kinematics.hpp"
#include "arms/qp/rate_qp.hpp"
#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "support/allocation_counter.hpp"
#include "support/streams.hpp"
#include "support/test_config.hpp"

namespace {

using arms::test::count_allocations;

TEST(AllocationFree, CounterSeesAnAllocation) {  // the instrument works
  const long n = count_allocations([] {
    std::vector<int> v(10);
    v[0] = 1;
    EXPECT_EQ(v[0], 1);
  });
  EXPECT_GE(n, 1);
}

template <typename Scalar>
void modifier_does_not_allocate() {
  const auto lim = arms::robot::arms_joint(arms::robot::Joint::kTheta32).limits.template cast<Scalar>();
  arms::JointTrajectoryModifier<Scalar> joint(lim, {}, Scalar(0));
  arms::JointTrajectoryModifier<Scalar> wheel(arms::robot::arms_joint(arms::robot::Joint::kWheel).limits.template cast<Scalar>(), {}, Scalar(0));
  // A stream that exercises every branch: QP active, braking, non-finite commands.
  std::mt19937_64 rng(arms::test::kSeed + 40);
  arms::test::RandomJoint j{arms::robot::arms_joint(arms::robot::Joint::kTheta32).limits, {}};
  const std::vector<double> cmd = arms::test::random_stream(rng, j, arms::test::StreamKind::kMixed, 100000, true);
  std::vector<Scalar> out(cmd.size());
  long braking = 0;
  const long n = count_allocations([&] {
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      const auto s = joint.step(static_cast<Scalar>(cmd[k]));
      const auto w = wheel.step(static_cast<Scalar>(cmd[k]));
      out[k] = s.theta_ref + w.theta_ref;
      braking += s.braking;
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(braking, 100);  // the braking branch really ran
}

TEST(AllocationFree, TrajectoryModifierDouble) { modifier_does_not_allocate<double>(); }
TEST(AllocationFree, TrajectoryModifierFloat) { modifier_does_not_allocate<float>(); }

TEST(AllocationFree, QpSolve) {
  std::mt19937_64 rng(arms::test::kSeed + 41);
  std::vector<arms::qp::RateQpProblem<double, 3>> problems(100000);
  for (auto& p : problems) {
    p.command = {arms::test::uniform(rng, -1, 1), arms::test::uniform(rng, -1, 1), arms::test::uniform(rng, -1, 1)};
    p.ref1 = arms::test::uniform(rng, -0.01, 0.01);
    p.ref2 = p.ref1 - arms::test::uniform(rng, -0.007, 0.007);
    p.weight = {1, 1, 1};
    p.step_min = -0.0075;
    p.step_max = 0.0075;
    p.curvature_min = -5e-5;
    p.curvature_max = 5e-5;
  }
  double sum = 0;
  const long n = count_allocations([&] {
    for (const auto& p : problems) sum += arms::qp::solve(p).phi[0];
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

// PSMC and the whole joint pipeline, with NaN measurements mixed in.
template <typename Scalar>
void joint_controller_does_not_allocate() {
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  arms::JointControllerConfig<Scalar> c;
  c.limits = spec.limits.template cast<Scalar>();
  c.gains = arms::robot::arms_default_gains<Scalar>(spec);
  arms::JointController<Scalar> joint(c, Scalar(0));
  ASSERT_EQ(joint.config_error(), arms::JointConfigError::kNone);
  arms::Psmc<Scalar> psmc(c.gains, c.controller_period(), Scalar(0));
  std::mt19937_64 rng(arms::test::kSeed + 42);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Scalar> theta(200000);
  for (std::size_t k = 0; k < theta.size(); ++k) {
    theta[k] = k % 997 == 0 ? std::numeric_limits<Scalar>::quiet_NaN() : static_cast<Scalar>(u(rng));
  }
  Scalar sum = 0;
  const long n = count_allocations([&] {
    for (std::size_t k = 0; k + 1 < theta.size(); k += 2) {
      (void)joint.update_reference(static_cast<Scalar>(3 * u(rng)));
      sum += joint.control(theta[k]).tau + joint.control(theta[k + 1]).tau;
      sum += psmc.step(theta[k], theta[k + 1]).tau;
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(AllocationFree, JointControllerAndPsmcDouble) { joint_controller_does_not_allocate<double>(); }
TEST(AllocationFree, JointControllerAndPsmcFloat) { joint_controller_does_not_allocate<float>(); }

// Per-arm inverse and forward kinematics.
TEST(AllocationFree, LegArmKinematics) {
  const arms::kinematics::LegArm<double> arm(arms::robot::arms_arm2<double>());
  std::mt19937_64 rng(arms::test::kSeed + 43);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const Eigen::Vector3d current = Eigen::Vector3d::Zero();
  double sum = 0;
  const long n = count_allocations([&] {
    for (int k = 0; k < 100000; ++k) {
      const Eigen::Vector3d target(u(rng), u(rng), u(rng));
      const auto r = arm.ik(target, current);
      sum += r.q.sum() + arm.fk(r.q).sum();
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
