// SPDX-License-Identifier: MIT
// Cross-check of the closed-form FK and Jacobians of all four arms against
// orocos-kdl chains built from the same parameters (tests/support/kdl_chains.hpp),
// for the ARMS defaults and for a tilted, sign-flipped, offset geometry.
// KDL is a test-only dependency (Debian liborocos-kdl-dev).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <Eigen/Geometry>

#include "arms/kinematics.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "support/kdl_chains.hpp"
#include "support/test_config.hpp"

namespace {

using Eigen::Vector3d;

template <typename Params>
Params tilt(Params p, double angle) {
  p.mount_rotation = Eigen::AngleAxisd(angle, Vector3d(0.3, -0.4, 0.87).normalized()).toRotationMatrix();
  p.mount_position += Vector3d(0.01, -0.02, 0.03);
  for (auto& s : p.axis_sign) s = -s;
  for (std::size_t j = 0; j < p.zero_offset.size(); ++j) p.zero_offset[j] = 0.1 * static_cast<double>(j + 1);
  return p;
}

template <typename Params>
KDL::JntArray random_q(const Params& p, std::mt19937_64& rng) {
  KDL::JntArray q(static_cast<unsigned>(p.angle_min.size()));
  for (std::size_t j = 0; j < p.angle_min.size(); ++j) {
    q(static_cast<unsigned>(j)) = std::uniform_real_distribution<double>(p.angle_min[j], p.angle_max[j])(rng);
  }
  return q;
}

Vector3d to_eigen(const KDL::Vector& v) { return {v.x(), v.y(), v.z()}; }

struct Worst {
  double position = 0, jacobian = 0, orientation = 0;
};

class KdlCrossCheck : public ::testing::TestWithParam<int> {};

TEST_P(KdlCrossCheck, LegArms) {
  for (const auto& base : {arms::robot::arms_arm2(), arms::robot::arms_arm3()}) {
    const auto p = GetParam() == 0 ? base : tilt(base, 0.7);
    const arms::kinematics::LegArmd arm(p);
    const KDL::Chain chain = arms::test::kdl_chain(p);
    ASSERT_EQ(chain.getNrOfJoints(), 3u);
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    std::mt19937_64 rng(arms::test::kSeed + 31);
    Worst worst;
    for (long i = 0; i < arms::test::scaled(20000); ++i) {
      const KDL::JntArray q = random_q(p, rng);
      const Vector3d qe(q(0), q(1), q(2));
      KDL::Frame frame;
      ASSERT_GE(fk.JntToCart(q, frame), 0);
      KDL::Jacobian j(3);
      ASSERT_GE(jac.JntToJac(q, j), 0);
      const double e = (arm.fk(qe) - to_eigen(frame.p)).norm();
      const double ej = (arm.jacobian(qe) - j.data.topRows<3>()).cwiseAbs().maxCoeff();
      worst.position = std::max(worst.position, e);
      worst.jacobian = std::max(worst.jacobian, ej);
      ASSERT_LT(e, 1e-12);
      ASSERT_LT(ej, 1e-12);
    }
    std::printf("KDL leg arm: worst FK %.3g m, Jacobian %.3g\n", worst.position, worst.jacobian);
  }
}

TEST_P(KdlCrossCheck, WheelArm) {
  const auto base = arms::robot::arms_arm1();
  const auto p = GetParam() == 0 ? base : tilt(base, -0.5);
  const arms::kinematics::WheelArmd arm(p);
  const KDL::Chain chain = arms::test::kdl_chain(p);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  std::mt19937_64 rng(arms::test::kSeed + 32);
  Worst worst;
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const KDL::JntArray q = random_q(p, rng);
    const Vector3d qe(q(0), q(1), q(2));
    KDL::Frame frame;
    ASSERT_GE(fk.JntToCart(q, frame), 0);
    KDL::Jacobian j(3);
    ASSERT_GE(jac.JntToJac(q, j), 0);
    const auto pose = arm.fk_pose(qe);
    const double e = (pose.centre - to_eigen(frame.p)).norm();
    const double eo = std::max((pose.rolling - to_eigen(frame.M.UnitX())).norm(),
                               (pose.axle - to_eigen(frame.M.UnitY())).norm());
    const double ej = (arm.jacobian(qe).topRows<3>() - j.data.topRows<3>()).cwiseAbs().maxCoeff();
    worst.position = std::max(worst.position, e);
    worst.orientation = std::max(worst.orientation, eo);
    worst.jacobian = std::max(worst.jacobian, ej);
    ASSERT_LT(e, 1e-12);
    ASSERT_LT(eo, 1e-12);
    ASSERT_LT(ej, 1e-12);
  }
  std::printf("KDL wheel arm: worst FK %.3g m, wheel axes %.3g, Jacobian %.3g\n", worst.position, worst.orientation,
              worst.jacobian);
}

TEST_P(KdlCrossCheck, PanTiltArm) {
  const auto base = arms::robot::arms_arm4();
  const auto p = GetParam() == 0 ? base : tilt(base, 1.1);
  const arms::kinematics::PanTiltArmd arm(p);
  const KDL::Chain chain = arms::test::kdl_chain(p);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  std::mt19937_64 rng(arms::test::kSeed + 33);
  Worst worst;
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const KDL::JntArray q = random_q(p, rng);
    const Eigen::Vector2d qe(q(0), q(1));
    KDL::Frame frame;
    ASSERT_GE(fk.JntToCart(q, frame), 0);
    KDL::Jacobian j(2);
    ASSERT_GE(jac.JntToJac(q, j), 0);
    const auto pose = arm.fk_pose(qe);
    Eigen::Matrix3d r;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r(a, b) = frame.M(a, b);
    const double e = (pose.position - to_eigen(frame.p)).norm();
    const double eo = (pose.rotation - r).cwiseAbs().maxCoeff();
    const double ej = (arm.jacobian(qe) - j.data).cwiseAbs().maxCoeff();
    worst.position = std::max(worst.position, e);
    worst.orientation = std::max(worst.orientation, eo);
    worst.jacobian = std::max(worst.jacobian, ej);
    ASSERT_LT(e, 1e-12);
    ASSERT_LT(eo, 1e-12);
    ASSERT_LT(ej, 1e-12);
  }
  std::printf("KDL pan-tilt arm: worst FK %.3g m, orientation %.3g, Jacobian %.3g\n", worst.position,
              worst.orientation, worst.jacobian);
}

INSTANTIATE_TEST_SUITE_P(Geometries, KdlCrossCheck, ::testing::Values(0, 1));

}  // namespace
