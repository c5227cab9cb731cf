// SPDX-License-Identifier: MIT
// robot/faults.hpp: the bits are distinct single bits, kCount covers them, and each has the
// log name written here (an independent list: the names tools and logs key on).
#include "arms/robot/faults.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

namespace fault = arms::robot::fault;

TEST(Faults, EveryBitHasItsStableName) {
  const struct {
    arms::robot::FaultMask bit;
    const char* name;
  } expected[] = {
      {fault::kTargetUnreachable, "target_unreachable"},   {fault::kTargetJointLimit, "target_joint_limit"},
      {fault::kTargetInvalid, "target_invalid"},           {fault::kTargetSingular, "target_singular"},
      {fault::kOutsideAngleLimits, "outside_angle_limits"}, {fault::kEncoderNotFinite, "encoder_not_finite"},
      {fault::kEncoderOutOfRange, "encoder_out_of_range"}, {fault::kEncoderJump, "encoder_jump"},
      {fault::kTorqueHeld, "torque_held"},                 {fault::kTorqueZero, "torque_zero"},
      {fault::kReengaged, "reengaged"},                    {fault::kReferenceStale, "reference_stale"},
      {fault::kReferenceLost, "reference_lost"},           {fault::kTorqueSaturated, "torque_saturated"},
      {fault::kNotConfigured, "not_configured"},           {fault::kEncoderLost, "encoder_lost"},
      {fault::kBeyondResolution, "beyond_resolution"},
  };
  ASSERT_EQ(static_cast<int>(std::size(expected)), fault::kCount);
  arms::robot::FaultMask all = 0;
  for (int b = 0; b < fault::kCount; ++b) {
    const auto& e = expected[b];
    EXPECT_EQ(e.bit, arms::robot::FaultMask{1} << b) << e.name;  // bit b, in order
    ASSERT_NE(fault::name(b), nullptr) << b;
    EXPECT_EQ(std::string(fault::name(b)), e.name) << b;
    all |= e.bit;
  }
  EXPECT_EQ(all, (arms::robot::FaultMask{1} << fault::kCount) - 1);  // no gaps
  EXPECT_EQ(fault::kFaultBits & ~all, 0u);
  for (const int b : {-1, fault::kCount, 31, 32, 1000}) EXPECT_EQ(fault::name(b), nullptr) << b;
  static_assert(fault::name(0) != nullptr, "usable in constant expressions");
}

// The informational bits are the ones outside kFaultBits.
TEST(Faults, InformationalBitsAreNotFaults) {
  const std::set<arms::robot::FaultMask> informational = {fault::kTargetSingular, fault::kReengaged,
                                                         fault::kTorqueSaturated};
  for (int b = 0; b < fault::kCount; ++b) {
    const arms::robot::FaultMask bit = arms::robot::FaultMask{1} << b;
    EXPECT_EQ((fault::kFaultBits & bit) == 0, informational.count(bit) == 1) << fault::name(b);
  }
}

}  // namespace
