// SPDX-License-Identifier: MIT
// Tests of the public IK result types (arms/kinematics/ik_status.hpp).
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/kinematics/ik_status.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

namespace kin = arms::kinematics;

TEST(IkStatus, EveryStatusHasADistinctName) {
  using S = kin::IkStatus;
  std::set<std::string> names;
  for (const S s : {S::kOk, S::kUnreachable, S::kJointLimit, S::kInvalidTarget}) names.insert(kin::to_string(s));
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(names.count("unknown"), 0u);
  EXPECT_STREQ(kin::to_string(static_cast<S>(77)), "unknown");
  static_assert(kin::to_string(S::kOk)[0] == 'o', "to_string is constexpr");
}

TEST(IkStatus, ResultDefaultsToZeroAnglesAndOk) {
  const kin::IkResult<float, 3> r;
  EXPECT_TRUE(r.q.isZero(0.0f));
  EXPECT_EQ(r.status, kin::IkStatus::kOk);
  EXPECT_EQ(r.branch, 0u);
  EXPECT_EQ(r.feasible_branches, 0u);
  EXPECT_FALSE(r.singular);
  EXPECT_EQ(kin::kClosestBranch, 0xFF);
}

}  // namespace
