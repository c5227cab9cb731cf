// SPDX-License-Identifier: MIT
// Tests of the ARMS joint set against Table I of the paper (arms-paper.tex, "Joint specifications").
#include "arms/robot/arms_joints.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <set>
#include <string>
#include <string_view>

namespace {

using arms::robot::JointSpec;

//! One row of Table I as printed in the paper: angles in degrees (NaN for "N/A"),
//! maximum absolute velocity in rad/s, maximum absolute torque in Nm; plus the motor model
//! from Section II ("Arm 1 ... SGM7A-01A6AHC01 for all joints; Arms 2 and 3 use
//! SGM7A-01A6AHC01 for theta21 and theta31 and SGM7A-A5A6AHC01 for the others; Arm 4 uses
//! SGM7A-A5A6AHC01 for all joints; the active wheel is driven by SGM7A-04A6AH101").
struct PaperRow {
  const char* name;
  double min_deg;
  double max_deg;
  double vel;
  double torque;
  const char* motor;
};

constexpr double kNA = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kM01 = "SGM7A-01A6AHC01";
constexpr const char* kMA5 = "SGM7A-A5A6AHC01";
constexpr const char* kM04 = "SGM7A-04A6AH101";

const PaperRow kTableI[] = {
    {"theta11", -110, 110, 14.97, 20.8, kM01},  // Arm 1
    {"theta12", -110, 95, 14.97, 20.8, kM01},
    {"theta13", -180, 180, 14.97, 20.8, kM01},
    {"theta21", -90, 30, 14.97, 20.8, kM01},  // Arm 2
    {"theta22", -110, 110, 14.97, 10.6, kMA5},
    {"theta23", -120, 120, 14.97, 10.6, kMA5},
    {"theta31", -30, 90, 14.97, 20.8, kM01},  // Arm 3
    {"theta32", -110, 110, 14.97, 10.6, kMA5},
    {"theta33", -120, 120, 14.97, 10.6, kMA5},
    {"theta41", -180, 180, 14.97, 10.6, kMA5},  // Arm 4
    {"theta42", -115, 115, 14.97, 10.6, kMA5},
    {"theta_w", kNA, kNA, 62.83, 20.1, kM04},  // Wheel
};

//! Degrees to radians with pi from acos(-1) in long double (independent of the header's constant).
double rad(double deg) {
  const long double pi = std::acos(-1.0L);
  return static_cast<double>(static_cast<long double>(deg) * pi / 180.0L);
}

TEST(ArmsJoints, RowsEqualTableI) {
  ASSERT_EQ(arms::robot::kJointCount, 12U);
  ASSERT_EQ(arms::robot::kArmsJoints.size(), std::size(kTableI));
  for (std::size_t i = 0; i < std::size(kTableI); ++i) {
    const PaperRow& row = kTableI[i];
    const JointSpec& spec = arms::robot::kArmsJoints[i];
    SCOPED_TRACE(row.name);
    EXPECT_EQ(spec.name, std::string_view(row.name));
    EXPECT_EQ(spec.motor, std::string_view(row.motor));
    if (std::isnan(row.min_deg)) {
      EXPECT_EQ(spec.limits.angle_min, -std::numeric_limits<double>::infinity());
      EXPECT_EQ(spec.limits.angle_max, std::numeric_limits<double>::infinity());
    } else {
      EXPECT_NEAR(spec.limits.angle_min, rad(row.min_deg), 1e-12);
      EXPECT_NEAR(spec.limits.angle_max, rad(row.max_deg), 1e-12);
    }
    // "Max. abs. vel." and "Max. abs. torque": symmetric limits.
    EXPECT_NEAR(spec.limits.velocity_max, row.vel, 1e-12);
    EXPECT_NEAR(spec.limits.velocity_min, -row.vel, 1e-12);
    EXPECT_NEAR(spec.limits.torque_max, row.torque, 1e-12);
  }
}

// Spot checks in plain numbers: -110 deg = -1.9198621771937625 rad, 95 deg = 1.6580627893946132 rad.
TEST(ArmsJoints, SpotChecksInRadians) {
  EXPECT_NEAR(arms::robot::kArmsJoints[1].limits.angle_min, -1.9198621771937625, 1e-12);
  EXPECT_NEAR(arms::robot::kArmsJoints[1].limits.angle_max, 1.6580627893946132, 1e-12);
  EXPECT_NEAR(arms::robot::kArmsJoints[2].limits.angle_max, 3.141592653589793, 1e-12);
  EXPECT_NEAR(arms::robot::kArmsJoints[3].limits.angle_max, 0.5235987755982988, 1e-12);  // 30 deg
}

TEST(ArmsJoints, EveryRowValidatesAtTheArmsSamplePeriod) {
  const arms::TrajectorySettings<double> settings{};
  ASSERT_EQ(settings.period, 0.0005);
  for (const JointSpec& spec : arms::robot::kArmsJoints) {
    EXPECT_EQ(spec.limits.validate(), arms::ConfigError::kNone) << spec.name;
    EXPECT_EQ(settings.validate(spec.limits), arms::ConfigError::kNone) << spec.name;
    // And in float, which a firmware build may use.
    const arms::JointLimits<float> limits_f = spec.limits.cast<float>();
    EXPECT_EQ(arms::TrajectorySettings<float>{}.validate(limits_f), arms::ConfigError::kNone) << spec.name;
  }
}

TEST(ArmsJoints, LookupByNameAndIndex) {
  for (std::size_t i = 0; i < std::size(kTableI); ++i) {
    const JointSpec* spec = arms::robot::arms_joint(std::string_view(kTableI[i].name));
    ASSERT_NE(spec, nullptr) << kTableI[i].name;
    EXPECT_EQ(spec, &arms::robot::kArmsJoints[i]);
    EXPECT_EQ(&arms::robot::arms_joint(static_cast<arms::robot::Joint>(i)), spec);
  }
  EXPECT_EQ(arms::robot::arms_joint("wheel"), &arms::robot::kArmsJoints[11]);
  EXPECT_EQ(&arms::robot::arms_joint(arms::robot::Joint::kWheel), &arms::robot::kArmsJoints[11]);
  EXPECT_EQ(&arms::robot::arms_joint(arms::robot::Joint::kTheta32), arms::robot::arms_joint("theta32"));
  EXPECT_EQ(&arms::robot::arms_joint(arms::robot::Joint::kTheta11), arms::robot::arms_joint("theta11"));
  for (const char* unknown : {"", "theta14", "theta43", "Theta11", "theta_W", "theta11 ", " theta11", "wheels",
                              "theta", "theta_", "w"}) {
    EXPECT_EQ(arms::robot::arms_joint(std::string_view(unknown)), nullptr) << '"' << unknown << '"';
  }
  // Not a prefix match: a longer name that starts with a real one.
  EXPECT_EQ(arms::robot::arms_joint(std::string_view("theta111")), nullptr);
  // An embedded NUL is part of the name.
  EXPECT_EQ(arms::robot::arms_joint(std::string_view("theta11\0", 8)), nullptr);
  // Usable at compile time.
  // (By value, not `!= nullptr`: GCC with -fsanitize=address cannot compare a global's address at compile time.)
  static_assert(arms::robot::arms_joint("theta32")->name == "theta32", "constexpr lookup");
  static_assert(arms::robot::arms_joint("nope") == nullptr, "constexpr lookup");
  // Names are unique.
  std::set<std::string> names;
  for (const JointSpec& spec : arms::robot::kArmsJoints) names.insert(std::string(spec.name));
  EXPECT_EQ(names.size(), arms::robot::kJointCount);
}

TEST(ArmsJoints, OnlyTheWheelHasNoAngleLimits) {
  for (const JointSpec& spec : arms::robot::kArmsJoints) {
    EXPECT_EQ(spec.limits.has_angle_limits(), spec.name != "theta_w") << spec.name;
  }
  EXPECT_FALSE(arms::robot::arms_joint("wheel")->limits.has_angle_limits());
}

// Table I gives no acceleration limits: the header documents an assumed +-200 rad/s^2 for
// every motor, and claims "at 14.97 rad/s that is a 75 ms, 0.56 rad stop".
TEST(ArmsJoints, AssumedAccelerationLimitAndItsStop) {
  EXPECT_EQ(arms::robot::kAssumedAccelerationLimit, 200.0);
  for (const JointSpec& spec : arms::robot::kArmsJoints) {
    EXPECT_EQ(spec.limits.acceleration_max, arms::robot::kAssumedAccelerationLimit) << spec.name;
    EXPECT_EQ(spec.limits.acceleration_min, -arms::robot::kAssumedAccelerationLimit) << spec.name;
  }
  const double v = arms::robot::arms_joint("theta32")->limits.velocity_max;  // 14.97
  const double a = arms::robot::kAssumedAccelerationLimit;
  EXPECT_NEAR(v / a, 0.075, 0.0005);           // 74.85 ms, "75 ms"
  EXPECT_NEAR(v * v / (2.0 * a), 0.56, 0.005);  // 0.5603 rad, "0.56 rad"
  // The discrete stop at T = 0.5 ms agrees: ceil(v / (T a)) samples, angle T sum (v - i T a).
  const double t = 0.0005;
  double nu = v;
  double angle = 0.0;
  int samples = 0;
  while (nu > 0.0) {
    nu = std::max(0.0, nu - t * a);
    angle += t * nu;
    ++samples;
  }
  EXPECT_NEAR(samples * t, 0.075, 0.0005);
  EXPECT_NEAR(angle, 0.56, 0.005);
  // "about 400 rad/s^2 everywhere" from torque_max / J_eff with the assumed inertias.
  EXPECT_NEAR(arms::robot::arms_joint("theta11")->limits.torque_max / 0.05, 400.0, 40.0);
  EXPECT_NEAR(arms::robot::arms_joint("theta32")->limits.torque_max / 0.025, 400.0, 40.0);
  EXPECT_NEAR(arms::robot::arms_joint("wheel")->limits.torque_max / 0.05, 400.0, 40.0);
}

// The assumed inertias are their own column: 0.05 kg m^2 behind the SGM7A-01 (20.8 Nm) joints and
// the SGM7A-04 wheel, 0.025 kg m^2 behind the SGM7A-A5 (10.6 Nm) joints (the file comment's values).
TEST(ArmsJoints, AssumedInertiaPerMotorModel) {
  for (const JointSpec& spec : arms::robot::kArmsJoints) {
    const double expected = spec.motor == std::string_view(kMA5) ? 0.025 : 0.05;
    EXPECT_EQ(spec.inertia, expected) << spec.name;
  }
}

}  // namespace
