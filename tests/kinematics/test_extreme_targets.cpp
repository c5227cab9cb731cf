// SPDX-License-Identifier: MIT
// Every IK (per arm and whole body) on targets of every finite magnitude, 1e-300 .. max of the
// scalar type, both signs: the angles finite and inside the joint limits, the error finite, and
// a target beyond the arm's reach never reported reached (1e200 used to give status ok, error NaN:
// r^2 overflowed). Random counts scale with --arms-scale=N (or ARMS_TEST_SCALE).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "arms/kinematics.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "support/test_config.hpp"

namespace {

namespace kin = arms::kinematics;

//! +-10^u, u uniform over every decade the type has, or 0, or +-max.
template <typename Scalar>
Scalar extreme(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
  const double pick = unit(rng);
  if (pick < 0.05) return Scalar(0);
  if (pick < 0.1) return static_cast<Scalar>(sign) * std::numeric_limits<Scalar>::max();
  const double top = std::log10(static_cast<double>(std::numeric_limits<Scalar>::max()));
  const double bottom = std::log10(static_cast<double>(std::numeric_limits<Scalar>::min()));
  const double u = bottom + (top - bottom) * unit(rng);
  return static_cast<Scalar>(std::fmin(sign * std::pow(10.0, u), static_cast<double>(std::numeric_limits<Scalar>::max())));
}

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> extreme_point(std::mt19937_64& rng) {
  return {extreme<Scalar>(rng), extreme<Scalar>(rng), extreme<Scalar>(rng)};
}

template <typename Scalar, std::size_t N, typename Vector>
bool inside(const Vector& q, const std::array<Scalar, N>& lo, const std::array<Scalar, N>& hi) {
  for (std::size_t i = 0; i < N; ++i) {
    const auto j = static_cast<Eigen::Index>(i);
    if (!std::isfinite(q[j]) || q[j] < lo[i] || q[j] > hi[i]) return false;
  }
  return true;
}

//! How far `target` is from `origin`, without overflow.
template <typename Scalar>
double distance(const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b) {
  const Eigen::Vector3d d = a.template cast<double>() - b.template cast<double>();
  const double m = d.cwiseAbs().maxCoeff();
  return m > 0 ? m * (d / m).norm() : 0.0;
}

template <typename Scalar>
void run_arms(std::uint64_t seed, long count) {
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  using V2 = Eigen::Matrix<Scalar, 2, 1>;
  std::mt19937_64 rng(seed);
  const kin::WheelArm<Scalar> arm1(arms::robot::arms_arm1<Scalar>());
  const kin::LegArm<Scalar> arm2(arms::robot::arms_arm2<Scalar>());
  const kin::LegArm<Scalar> arm3(arms::robot::arms_arm3<Scalar>());
  const kin::PanTiltArm<Scalar> arm4(arms::robot::arms_arm4<Scalar>());
  long far = 0;
  for (long n = 0; n < count; ++n) {
    const V3 target = extreme_point<Scalar>(rng);
    // Arms 2 and 3.
    for (const kin::LegArm<Scalar>* leg : {&arm2, &arm3}) {
      const auto& p = leg->parameters();
      const auto r = leg->ik(target, V3::Zero());
      ASSERT_TRUE(std::isfinite(r.error)) << target.transpose();
      ASSERT_GE(r.error, Scalar(0));
      ASSERT_TRUE((inside<Scalar, 3>(r.q, p.angle_min, p.angle_max))) << target.transpose();
      const double reach = std::fabs(static_cast<double>(p.hip_offset)) + static_cast<double>(p.thigh + p.shank);
      if (distance<Scalar>(target, p.mount_position) > 1.01 * reach) {
        ASSERT_NE(r.status, kin::IkStatus::kOk) << target.transpose();
        ++far;
      }
    }
    // Arm 1.
    {
      const auto& p = arm1.parameters();
      const auto r = arm1.ik({target, extreme<Scalar>(rng)}, V3::Zero());
      ASSERT_TRUE(std::isfinite(r.error)) << target.transpose();
      ASSERT_TRUE(std::isfinite(r.heading_error)) << target.transpose();
      ASSERT_TRUE((inside<Scalar, 3>(r.q, p.angle_min, p.angle_max))) << target.transpose();
      const double reach = std::fabs(static_cast<double>(p.lateral_offset)) + static_cast<double>(p.thigh + p.shank);
      if (distance<Scalar>(target, p.mount_position) > 1.01 * reach) {
        ASSERT_NE(r.status, kin::IkStatus::kOk);
      }
    }
    // Arm 4: a point and a direction.
    {
      const auto& p = arm4.parameters();
      const auto r = arm4.ik(target, V2::Zero());
      ASSERT_TRUE(std::isfinite(r.error)) << target.transpose();
      ASSERT_TRUE((inside<Scalar, 2>(r.q, p.angle_min, p.angle_max))) << target.transpose();
      const double reach = std::fabs(static_cast<double>(p.shoulder_offset)) + static_cast<double>(p.link_length);
      if (distance<Scalar>(target, p.mount_position) > 1.01 * reach + 1.0) {
        ASSERT_NE(r.status, kin::IkStatus::kOk);
      }
      if (target.cwiseAbs().maxCoeff() > Scalar(0)) {
        const auto d = arm4.ik_direction(target, V2::Zero());
        ASSERT_NE(d.status, kin::IkStatus::kInvalidTarget) << "a direction of any finite length > 0 is valid";
        ASSERT_TRUE(std::isfinite(d.error));
        ASSERT_TRUE((inside<Scalar, 2>(d.q, p.angle_min, p.angle_max)));
      }
    }
  }
  EXPECT_GT(far, count);  // most extreme targets are far
}

TEST(ExtremeTargets, PerArmIkIsFiniteAndHonestDouble) { run_arms<double>(arms::test::kSeed + 700, arms::test::scaled(5000)); }
TEST(ExtremeTargets, PerArmIkIsFiniteAndHonestFloat) { run_arms<float>(arms::test::kSeed + 701, arms::test::scaled(5000)); }

// The reported case: Arm 2, target (0.05, -1e200, 0).
TEST(ExtremeTargets, ReportedCase) {
  const kin::LegArm<double> arm2(arms::robot::arms_arm2<double>());
  const auto r = arm2.ik(Eigen::Vector3d(0.05, -1e200, 0), Eigen::Vector3d::Zero());
  EXPECT_EQ(r.status, kin::IkStatus::kUnreachable);
  EXPECT_TRUE(std::isfinite(r.error));
  EXPECT_NEAR(r.error / 1e200, 1.0, 1e-6);
}

// Found on aarch64 (GCC contracts a * b + c into a fused multiply-add there by default): Arm 1 in
// float, a target 2e32 m away. The pulled-in point's span rounded to just above the pull
// threshold and ik() recursed until the stack overflowed; the pulled call no longer pulls again.
// On a target without fused multiply-adds this passed before the fix too.
TEST(ExtremeTargets, FarTargetIsPulledInOnceWheelArmFloat) {
  using V3 = Eigen::Matrix<float, 3, 1>;
  const kin::WheelArm<float> arm1(arms::robot::arms_arm1<float>());
  const auto& p = arm1.parameters();
  const auto r = arm1.ik({V3(-0x1.35452cp-52f, 0x1.8d3b8p+82f, -0x1.b48a98p+107f), 0x1.1f4b24p-23f}, V3::Zero());
  EXPECT_NE(r.status, kin::IkStatus::kOk);
  EXPECT_TRUE(std::isfinite(r.error));
  EXPECT_NEAR(static_cast<double>(r.error) / 0x1.b48a98p+107, 1.0, 1e-3);
  EXPECT_TRUE((inside<float, 3>(r.q, p.angle_min, p.angle_max)));
}

// The whole-body solver, from a standing pose, with far targets, far pointing lengths and far
// contacts: finite errors, angles inside the limits, never reported reached.
template <typename Scalar>
void run_whole_body(std::uint64_t seed, long count) {
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  using Joints = typename kin::WholeBody<Scalar>::Joints;
  std::mt19937_64 rng(seed);
  const kin::WholeBody<Scalar> body;
  kin::TorsoPose<Scalar> pose{};
  pose.height = Scalar(0.3);
  const Joints q = Joints::Zero();
  // Contacts where the arms are at q = 0 from that pose (ground frame).
  const auto r = pose.rotation();
  kin::GroundContacts<Scalar> contacts;
  contacts.foot2 = pose.translation() + r * body.arm2().fk(q.template segment<3>(3));
  contacts.foot3 = pose.translation() + r * body.arm3().fk(q.template segment<3>(6));
  contacts.wheel = pose.translation() + r * body.arm1().contact(q.template segment<3>(0), r.transpose() * -V3::UnitZ());
  for (long n = 0; n < count; ++n) {
    kin::EndEffectorTarget<Scalar> target;
    target.position = extreme_point<Scalar>(rng);
    target.pointing = extreme_point<Scalar>(rng);
    if (!(target.pointing.cwiseAbs().maxCoeff() > Scalar(0))) target.pointing = V3::UnitX();
    kin::GroundContacts<Scalar> c = contacts;
    if (n % 4 == 3) c.foot2 = extreme_point<Scalar>(rng);
    const auto res = body.solve(c, target, pose, q);
    ASSERT_NE(res.status, kin::WholeBodyStatus::kInvalidInput) << target.position.transpose();
    ASSERT_TRUE(std::isfinite(res.position_error)) << target.position.transpose();
    ASSERT_TRUE(std::isfinite(res.pointing_error));
    ASSERT_TRUE(std::isfinite(res.contact_error));
    ASSERT_TRUE(res.q.allFinite());
    ASSERT_TRUE(res.pose.finite());
    if (distance<Scalar>(target.position, pose.translation()) > 10.0) {
        ASSERT_NE(res.status, kin::WholeBodyStatus::kOk);
      }
  }
}

TEST(ExtremeTargets, WholeBodyIsFiniteAndHonestDouble) {
  run_whole_body<double>(arms::test::kSeed + 702, arms::test::scaled(400));
}
TEST(ExtremeTargets, WholeBodyIsFiniteAndHonestFloat) {
  run_whole_body<float>(arms::test::kSeed + 703, arms::test::scaled(400));
}

}  // namespace
