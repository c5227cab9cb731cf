// SPDX-License-Identifier: MIT
// Fuzz target: the four per-arm IKs and FKs (ARMS geometry), float and double, with any target
// (raw bit patterns, NaN/inf, every magnitude, points the arm reaches), any current angles and
// branch request. The promise checked: the angles are finite and inside the joint limits; the
// error is finite unless the input was not (kInvalidTarget); "ok" means FK(q) is on the target;
// a target FK made from angles inside the limits is reached; a target beyond reach is not "ok";
// FK of finite angles up to 1e6 rad is finite.
#include <cmath>
#include <cstdint>

#include "arms/kinematics.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "fuzz_input.hpp"

namespace {

namespace kin = arms::kinematics;
using arms::fuzz::Input;

template <typename Scalar, typename Vector, std::size_t N>
void check_inside(const Vector& q, const std::array<Scalar, N>& lo, const std::array<Scalar, N>& hi) {
  for (std::size_t i = 0; i < N; ++i) {
    const auto j = static_cast<Eigen::Index>(i);
    ARMS_FUZZ_CHECK(std::isfinite(q[j]));
    ARMS_FUZZ_CHECK(q[j] >= lo[i] && q[j] <= hi[i]);
  }
}

template <typename Scalar, std::size_t N>
Eigen::Matrix<Scalar, static_cast<int>(N), 1> angles(Input& in, const std::array<Scalar, N>& lo,
                                                      const std::array<Scalar, N>& hi, bool inside) {
  Eigen::Matrix<Scalar, static_cast<int>(N), 1> q;
  for (std::size_t i = 0; i < N; ++i) {
    const auto j = static_cast<Eigen::Index>(i);
    q[j] = inside ? static_cast<Scalar>(in.uniform(static_cast<double>(lo[i]), static_cast<double>(hi[i])))
                  : in.any<Scalar>(Scalar(2));
  }
  return q;
}

template <typename Scalar>
double distance(const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b) {
  const Eigen::Vector3d d = a.template cast<double>() - b.template cast<double>();
  const double m = d.cwiseAbs().maxCoeff();
  return m > 0 ? m * (d / m).norm() : 0.0;
}

template <typename Scalar>
void run(Input& in) {
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  const double reached_tol = sizeof(Scalar) == 4 ? 2e-3 : 1e-7;  // m: FK(q) vs the target when "ok"
  const std::uint8_t what = in.byte();
  const bool from_fk = what & 0x10;  // the target is FK of angles inside the limits
  const auto branch = static_cast<std::uint8_t>((what & 0x20) ? in.byte() % 5 : kin::kClosestBranch);
  if ((what & 3) <= 1) {  // Arms 2 and 3
    const kin::LegArm<Scalar> arm((what & 3) == 0 ? arms::robot::arms_arm2<Scalar>() : arms::robot::arms_arm3<Scalar>());
    const auto& p = arm.parameters();
    const V3 q_true = angles<Scalar, 3>(in, p.angle_min, p.angle_max, true);
    const V3 target = from_fk ? arm.fk(q_true) : V3(in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)));
    const V3 current = angles<Scalar, 3>(in, p.angle_min, p.angle_max, !(what & 0x40));
    const auto r = arm.ik(target, current, branch);
    check_inside(r.q, p.angle_min, p.angle_max);
    if (r.status == kin::IkStatus::kInvalidTarget) return;
    ARMS_FUZZ_CHECK(std::isfinite(r.error) && r.error >= Scalar(0));
    if (r.status == kin::IkStatus::kOk) ARMS_FUZZ_CHECK(distance<Scalar>(arm.fk(r.q), target) <= reached_tol);
    if (from_fk) ARMS_FUZZ_CHECK(static_cast<double>(r.error) <= reached_tol);
    const double reach = std::fabs(static_cast<double>(p.hip_offset)) + static_cast<double>(p.thigh + p.shank);
    if (distance<Scalar>(target, p.mount_position) > 1.01 * reach) ARMS_FUZZ_CHECK(r.status != kin::IkStatus::kOk);
    // FK of any angles up to 1e6 rad is finite (far beyond that, in float, a sum of two angles
    // overflows: not a promise).
    const V3 q_any = angles<Scalar, 3>(in, p.angle_min, p.angle_max, false);
    if (q_any.allFinite() && q_any.cwiseAbs().maxCoeff() <= Scalar(1e6)) ARMS_FUZZ_CHECK(arm.fk(q_any).allFinite());
  } else if ((what & 3) == 2) {  // Arm 1
    const kin::WheelArm<Scalar> arm(arms::robot::arms_arm1<Scalar>());
    const auto& p = arm.parameters();
    const V3 q_true = angles<Scalar, 3>(in, p.angle_min, p.angle_max, true);
    kin::WheelTarget<Scalar> target = arm.fk(q_true);
    if (!from_fk) {
      target.position = V3(in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)));
      target.heading = in.any<Scalar>(Scalar(3));
    }
    const V3 current = angles<Scalar, 3>(in, p.angle_min, p.angle_max, !(what & 0x40));
    const auto r = arm.ik(target, current, branch);
    check_inside(r.q, p.angle_min, p.angle_max);
    if (r.status == kin::IkStatus::kInvalidTarget) return;
    ARMS_FUZZ_CHECK(std::isfinite(r.error) && r.error >= Scalar(0) && std::isfinite(r.heading_error));
    if (r.status == kin::IkStatus::kOk) ARMS_FUZZ_CHECK(distance<Scalar>(arm.fk(r.q).position, target.position) <= reached_tol);
    if (from_fk) ARMS_FUZZ_CHECK(static_cast<double>(r.error) <= reached_tol);
    const double reach = std::fabs(static_cast<double>(p.lateral_offset)) + static_cast<double>(p.thigh + p.shank);
    if (distance<Scalar>(target.position, p.mount_position) > 1.01 * reach) ARMS_FUZZ_CHECK(r.status != kin::IkStatus::kOk);
  } else {  // Arm 4: a point or a direction
    using V2 = Eigen::Matrix<Scalar, 2, 1>;
    const kin::PanTiltArm<Scalar> arm(arms::robot::arms_arm4<Scalar>());
    const auto& p = arm.parameters();
    const V2 q_true = angles<Scalar, 2>(in, p.angle_min, p.angle_max, true);
    const V3 target = from_fk ? arm.fk(q_true) : V3(in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)), in.any<Scalar>(Scalar(0.3)));
    const V2 current = angles<Scalar, 2>(in, p.angle_min, p.angle_max, !(what & 0x40));
    const auto r = (what & 0x80) ? arm.ik_direction(target, current, branch) : arm.ik(target, current, branch);
    check_inside(r.q, p.angle_min, p.angle_max);
    if (r.status == kin::IkStatus::kInvalidTarget) {
      ARMS_FUZZ_CHECK(!target.allFinite() || !current.allFinite() || !(target.cwiseAbs().maxCoeff() > Scalar(0)));
      return;
    }
    ARMS_FUZZ_CHECK(std::isfinite(r.error) && r.error >= Scalar(0));
    if (!(what & 0x80)) {
      if (r.status == kin::IkStatus::kOk) ARMS_FUZZ_CHECK(distance<Scalar>(arm.fk(r.q), target) <= reached_tol);
      if (from_fk) ARMS_FUZZ_CHECK(static_cast<double>(r.error) <= reached_tol);
      const double reach = std::fabs(static_cast<double>(p.shoulder_offset)) + static_cast<double>(p.link_length);
      if (distance<Scalar>(target, p.mount_position) > 1.01 * reach + 1.0) ARMS_FUZZ_CHECK(r.status != kin::IkStatus::kOk);
    }
  }
}

}  // namespace

ARMS_FUZZ_FLOAT_OR_DOUBLE(run)
