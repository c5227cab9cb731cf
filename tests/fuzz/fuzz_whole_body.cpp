// SPDX-License-Identifier: MIT
// Fuzz target: the whole-body solver (kinematics/whole_body.hpp), float and double, from a
// standing pose with any end-effector target and pointing (raw bit patterns, NaN/inf, every
// magnitude, points near the robot) and perturbed or absurd contacts. The promise checked:
// finite input gives a status other than kInvalidInput, finite errors, a finite pose and angles
// inside the joint limits (non-finite input: kInvalidInput and the start, clamped); a reported
// position error matches the pose returned; "ok" is never said of a target out of reach.
#include <cmath>
#include <cstdint>

#include "arms/kinematics.hpp"
#include "fuzz_input.hpp"

namespace {

namespace kin = arms::kinematics;
using arms::fuzz::Input;

template <typename Scalar>
void run(Input& in) {
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  using Joints = typename kin::WholeBody<Scalar>::Joints;
  static const kin::WholeBody<Scalar> body;
  kin::TorsoPose<Scalar> pose{};
  pose.height = Scalar(0.3);
  const Joints q = Joints::Zero();
  const auto r = pose.rotation();
  kin::GroundContacts<Scalar> contacts;
  contacts.foot2 = pose.translation() + r * body.arm2().fk(q.template segment<3>(3));
  contacts.foot3 = pose.translation() + r * body.arm3().fk(q.template segment<3>(6));
  contacts.wheel = pose.translation() + r * body.arm1().contact(q.template segment<3>(0), r.transpose() * -V3::UnitZ());
  const auto point = [&](Scalar typical, const V3& around) {
    const std::uint8_t how = in.byte();
    if (how & 1) return V3(in.any<Scalar>(typical), in.any<Scalar>(typical), in.any<Scalar>(typical));
    return V3(around + V3(static_cast<Scalar>(in.uniform(-0.5, 0.5)), static_cast<Scalar>(in.uniform(-0.5, 0.5)),
                          static_cast<Scalar>(in.uniform(-0.5, 0.5))));
  };
  kin::EndEffectorTarget<Scalar> target;
  const auto ee0 = body.end_effector(pose, q.template segment<2>(9));
  target.position = point(Scalar(1), ee0.position);
  target.pointing = point(Scalar(1), ee0.pointing);
  const std::uint8_t which = in.byte();
  if (which & 1) contacts.foot2 = point(Scalar(0.3), contacts.foot2);
  if (which & 2) contacts.foot3 = point(Scalar(0.3), contacts.foot3);
  if (which & 4) contacts.wheel = point(Scalar(0.3), contacts.wheel);
  if (which & 8) contacts.wheel_heading = in.any<Scalar>(Scalar(3));
  const auto res = body.solve(contacts, target, pose, q);
  ARMS_FUZZ_CHECK(res.q.allFinite());
  {
    const auto& p = body.parameters();
    const auto in_limits = [&](Eigen::Index first, const auto& lo, const auto& hi) {
      for (std::size_t i = 0; i < lo.size(); ++i) {
        const Scalar x = res.q[first + static_cast<Eigen::Index>(i)];
        ARMS_FUZZ_CHECK(x >= lo[i] && x <= hi[i]);
      }
    };
    in_limits(0, p.arm1.angle_min, p.arm1.angle_max);
    in_limits(3, p.arm2.angle_min, p.arm2.angle_max);
    in_limits(6, p.arm3.angle_min, p.arm3.angle_max);
    in_limits(9, p.arm4.angle_min, p.arm4.angle_max);
  }
  const bool finite_input = target.position.allFinite() && target.pointing.allFinite() &&
                            target.pointing.cwiseAbs().maxCoeff() > Scalar(0) && contacts.wheel.allFinite() &&
                            contacts.foot2.allFinite() && contacts.foot3.allFinite() &&
                            std::isfinite(contacts.wheel_heading);
  if (!finite_input) {
    ARMS_FUZZ_CHECK(res.status == kin::WholeBodyStatus::kInvalidInput);
    return;
  }
  ARMS_FUZZ_CHECK(res.status != kin::WholeBodyStatus::kInvalidInput);
  ARMS_FUZZ_CHECK(res.pose.finite());
  ARMS_FUZZ_CHECK(std::isfinite(res.position_error) && std::isfinite(res.pointing_error));
  ARMS_FUZZ_CHECK(std::isfinite(res.contact_error) && std::isfinite(res.heading_error));
  const auto ee = body.end_effector(res.pose, res.q.template segment<2>(9));
  const Eigen::Vector3d miss = ee.position.template cast<double>() - target.position.template cast<double>();
  const double m = miss.cwiseAbs().maxCoeff();
  const double dist = m > 0 ? m * (miss / m).norm() : 0.0;
  if (dist < 1e6) {
    const double tol = (sizeof(Scalar) == 4 ? 1e-3 : 1e-9) * std::fmax(1.0, dist);
    ARMS_FUZZ_CHECK(std::fabs(dist - static_cast<double>(res.position_error)) <= tol);
  }
  if (dist > 10.0) ARMS_FUZZ_CHECK(res.status != kin::WholeBodyStatus::kOk);
}

}  // namespace

ARMS_FUZZ_FLOAT_OR_DOUBLE(run)
