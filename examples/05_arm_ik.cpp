// SPDX-License-Identifier: MIT
// 05: closed-form IK of one arm (Arm 2, a leg: abduction + two pitch joints). Every branch is
// computed; the feasible one closest to the current angles is taken unless one is asked for.
// A target out of reach gets the nearest reachable point and an honest status.
#include <arms/kinematics.hpp>
#include <arms/robot/arms_geometry.hpp>

#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc > 1) {
    std::puts("usage: 05_arm_ik  (no options): Arm 2's IK, both knee branches, an unreachable target");
    return std::strcmp(argv[1], "--help") == 0 ? 0 : 2;
  }
  namespace kin = arms::kinematics;
  const kin::LegArmd leg(arms::robot::arms_arm2());  // the ARMS geometry (assumed numbers) and Table I's limits
  const Eigen::Vector3d q(-0.2, 0.3, -0.9);    // theta21..theta23, rad
  const Eigen::Vector3d foot = leg.fk(q);       // torso frame, m

  const auto closest = leg.ik(foot, /*current=*/Eigen::Vector3d::Zero());
  // Branch bit 0 is the knee (1: phi3 <= 0): branch 0 reaches the same foot with the knee bent the other way.
  const auto asked = leg.ik(foot, Eigen::Vector3d::Zero(), /*preferred_branch=*/0);
  std::printf("foot (%.4f, %.4f, %.4f) m\n", foot.x(), foot.y(), foot.z());
  std::printf("closest branch %d: q = (%.4f, %.4f, %.4f), %s, error %.1e m\n", closest.branch, closest.q.x(),
              closest.q.y(), closest.q.z(), kin::to_string(closest.status), closest.error);
  std::printf("branch 0 asked:   q = (%.4f, %.4f, %.4f), %s, error %.1e m\n", asked.q.x(), asked.q.y(),
              asked.q.z(), kin::to_string(asked.status), asked.error);

  const auto far = leg.ik(Eigen::Vector3d(0.0, -0.16, -2.0), Eigen::Vector3d::Zero());
  std::printf("2 m below: %s, %.3f m short\n", kin::to_string(far.status), far.error);
  return asked.status == kin::IkStatus::kOk && far.status == kin::IkStatus::kUnreachable ? 0 : 1;
}
