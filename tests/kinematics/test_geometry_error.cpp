// SPDX-License-Identifier: MIT
// Tests of the shared parameter checks (arms/kinematics/geometry_error.hpp).
// Oracles: rotations built by Eigen's AngleAxis (valid) and perturbed or reflected copies (invalid,
// with the perturbation known by construction); the ranges and signs listed by hand.
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/kinematics/geometry_error.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

#include <Eigen/Geometry>

#include "support/test_config.hpp"

namespace {

namespace kin = arms::kinematics;
namespace kd = arms::kinematics::detail;
using E = kin::GeometryError;

TEST(GeometryError, EveryErrorHasADistinctName) {
  std::set<std::string> names;
  for (const E e : {E::kNone, E::kNotFinite, E::kLengthNotPositive, E::kAxisSignInvalid, E::kMountNotRotation,
                    E::kAngleRangeEmpty, E::kAngleRangeTooWide}) {
    names.insert(kin::to_string(e));
  }
  EXPECT_EQ(names.size(), 7u);
  EXPECT_STREQ(kin::to_string(static_cast<E>(99)), "unknown error");
}

TEST(GeometryError, SignsAreExactlyPlusOrMinusOne) {
  EXPECT_EQ(kd::check_sign(1.0), E::kNone);
  EXPECT_EQ(kd::check_sign(-1.0f), E::kNone);
  for (const double s : {0.0, -0.0, 2.0, std::nextafter(1.0, 2.0), std::nextafter(-1.0, 0.0),
                         std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(kd::check_sign(s), E::kAxisSignInvalid) << s;
  }
}

TEST(GeometryError, Ranges) {
  const double pi = kd::kPi<double>;
  EXPECT_EQ(kd::check_range(-pi, pi), E::kNone);
  EXPECT_EQ(kd::check_range(0.0, 1e-12), E::kNone);
  EXPECT_EQ(kd::check_range(1.0, 1.0), E::kAngleRangeEmpty);
  EXPECT_EQ(kd::check_range(1.0, -1.0), E::kAngleRangeEmpty);
  EXPECT_EQ(kd::check_range(-pi - 1e-9, 0.0), E::kAngleRangeTooWide);
  EXPECT_EQ(kd::check_range(0.0, std::numeric_limits<double>::infinity()), E::kNotFinite);
  // Table I's +-180 deg in float rounds past pi: accepted.
  EXPECT_EQ(kd::check_range(-180.0f * 3.14159265358979f / 180.0f, 180.0f * 3.14159265358979f / 180.0f), E::kNone);
}

TEST(GeometryError, RotationsAcceptedPerturbedOnesRejected) {
  std::mt19937_64 rng(arms::test::kSeed + 601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (long i = 0; i < arms::test::scaled(2000); ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Matrix3d r = Eigen::AngleAxisd(3.0 * u(rng), axis).toRotationMatrix();
    ASSERT_EQ(kd::check_rotation(r), E::kNone);
    Eigen::Matrix3d bent = r;
    bent(i % 3, (i / 3) % 3) += (i % 2 ? 1.0 : -1.0) * 1e-4;  // far beyond the 1e-6 tolerance
    ASSERT_EQ(kd::check_rotation(bent), E::kMountNotRotation);
    ASSERT_EQ(kd::check_rotation(Eigen::Matrix3d(-r)), E::kMountNotRotation);  // a reflection: det -1
    Eigen::Matrix3d nan = r;
    nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
    ASSERT_EQ(kd::check_rotation(nan), E::kNotFinite);
  }
}

struct Params {
  Eigen::Vector3d mount_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mount_rotation = Eigen::Matrix3d::Identity();
  std::array<double, 2> axis_sign{{1.0, -1.0}};
  std::array<double, 2> zero_offset{{0.0, 0.5}};
  std::array<double, 2> angle_min{{-1.0, -2.0}};
  std::array<double, 2> angle_max{{1.0, 2.0}};
};
struct ParamsF {
  Eigen::Vector3f mount_position;
  Eigen::Matrix3f mount_rotation;
  std::array<float, 2> axis_sign{}, zero_offset{}, angle_min{}, angle_max{};
};

TEST(GeometryError, SharedChecksAndCast) {
  Params p;
  EXPECT_EQ(kd::check_mount_and_joints(p), E::kNone);
  p.zero_offset[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(kd::check_mount_and_joints(p), E::kNotFinite);
  p = {};
  p.axis_sign[0] = 0.5;
  EXPECT_EQ(kd::check_mount_and_joints(p), E::kAxisSignInvalid);
  p = {};
  p.angle_min[1] = 3.0;
  EXPECT_EQ(kd::check_mount_and_joints(p), E::kAngleRangeEmpty);
  p = {};
  p.mount_position = Eigen::Vector3d(1.0, 2.0, 3.0);
  ParamsF f;
  kd::cast_mount_and_joints<float>(p, f);
  EXPECT_TRUE(f.mount_position.isApprox(Eigen::Vector3f(1.0f, 2.0f, 3.0f), 0.0f));
  EXPECT_TRUE(f.mount_rotation.isIdentity(0.0f));
  EXPECT_EQ(kd::check_mount_and_joints(f), E::kNone);
  EXPECT_EQ(f.angle_min[1], -2.0f);
  EXPECT_EQ(f.zero_offset[1], 0.5f);
}

}  // namespace
