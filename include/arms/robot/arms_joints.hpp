// SPDX-License-Identifier: MIT
//! @file
//! The ARMS joint set: the 12 motors of Table I of the paper, as constexpr data.
//!
//! Angle, velocity and torque limits are Table I's. Table I gives no
//! acceleration limits; this library assumes +-200 rad/s^2 for every motor:
//!  * a joint's peak acceleration is about torque_max / J_eff. With assumed
//!    effective (reflected rotor + link) inertias of 0.05 kg m^2 for the
//!    20.8 Nm joints, 0.025 kg m^2 for the 10.6 Nm joints and 0.05 kg m^2
//!    (wheel plus its share of the body) for the 20.1 Nm wheel, that is about
//!    400 rad/s^2 everywhere;
//!  * half of it is kept in reserve for gravity, friction, contact and for the
//!    feedback of the angle controller (PSMC) to correct tracking errors, so
//!    the reference asks for at most 200 rad/s^2;
//!  * at 14.97 rad/s that is a 75 ms, 0.56 rad stop: fast for a robot this size.
//! The inertias are assumptions, not CAD values: override the limits with
//! measured ones (`auto limits = arms_joint("theta32")->limits; limits.acceleration_max = ...;`).
//!
//! Ground floor: this header includes nothing above trajectory/joint_limits.hpp, so the
//! kinematics defaults, the gains and the robot parameters can all build on it. The PSMC gain
//! policy built on these rows is robot/arms_gains.hpp.
#pragma once

#include "arms/config.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>

#include "arms/trajectory/joint_limits.hpp"

namespace arms::robot {

//! Index of each motor in the ARMS joint set (the order of Table I).
enum class Joint : std::uint8_t {
  kTheta11 = 0, kTheta12, kTheta13,  ///< Arm 1 (theta13 steers the active wheel)
  kTheta21, kTheta22, kTheta23,      ///< Arm 2
  kTheta31, kTheta32, kTheta33,      ///< Arm 3 (mirror of Arm 2)
  kTheta41, kTheta42,                ///< Arm 4 (manipulation)
  kWheel,                            ///< the active wheel theta_w (no angle limits)
};

inline constexpr std::size_t kJointCount = 12;  ///< motors of ARMS

//! The acceleration limit this library assumes for every ARMS motor, rad/s^2 (see the file comment).
inline constexpr double kAssumedAccelerationLimit = 200.0;

//! One row of Table I.
struct JointSpec {
  std::string_view name;       ///< "theta11" ... "theta42", "theta_w"
  JointLimits<double> limits;  ///< rad, rad/s, rad/s^2, Nm
  std::string_view motor;      ///< Yaskawa servo motor model (paper, Section II)
  double inertia;              ///< assumed effective inertia at the joint, kg m^2 (see the file comment)
};

namespace detail {
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kA = kAssumedAccelerationLimit;
constexpr JointSpec spec(std::string_view name, double min_deg, double max_deg, double vmax, double tmax,
                         std::string_view motor, double inertia) {
  return {name, {min_deg * kDeg, max_deg * kDeg, -vmax, vmax, -kA, kA, tmax}, motor, inertia};
}
}  // namespace detail

//! Table I of the paper (angles converted to rad), plus the assumed acceleration limits and the
//! assumed effective inertias (last column, kg m^2; see the file comment).
inline constexpr std::array<JointSpec, kJointCount> kArmsJoints = {{
    //           name    min deg  max deg  vmax   torque  motor              inertia (assumed)
    detail::spec("theta11", -110, 110, 14.97, 20.8, "SGM7A-01A6AHC01", 0.05),
    detail::spec("theta12", -110, 95, 14.97, 20.8, "SGM7A-01A6AHC01", 0.05),
    detail::spec("theta13", -180, 180, 14.97, 20.8, "SGM7A-01A6AHC01", 0.05),
    detail::spec("theta21", -90, 30, 14.97, 20.8, "SGM7A-01A6AHC01", 0.05),
    detail::spec("theta22", -110, 110, 14.97, 10.6, "SGM7A-A5A6AHC01", 0.025),
    detail::spec("theta23", -120, 120, 14.97, 10.6, "SGM7A-A5A6AHC01", 0.025),
    detail::spec("theta31", -30, 90, 14.97, 20.8, "SGM7A-01A6AHC01", 0.05),
    detail::spec("theta32", -110, 110, 14.97, 10.6, "SGM7A-A5A6AHC01", 0.025),
    detail::spec("theta33", -120, 120, 14.97, 10.6, "SGM7A-A5A6AHC01", 0.025),
    detail::spec("theta41", -180, 180, 14.97, 10.6, "SGM7A-A5A6AHC01", 0.025),
    detail::spec("theta42", -115, 115, 14.97, 10.6, "SGM7A-A5A6AHC01", 0.025),
    JointSpec{"theta_w", {-detail::kInf, detail::kInf, -62.83, 62.83, -detail::kA, detail::kA, 20.1},
              "SGM7A-04A6AH101", 0.05},
}};

//! The spec of one motor by index.
[[nodiscard]] constexpr const JointSpec& arms_joint(Joint joint) noexcept {
  return kArmsJoints[static_cast<std::size_t>(joint)];
}

//! The spec of one motor by name ("theta32", "theta_w"; "wheel" is accepted
//! for "theta_w"), or nullptr when there is no such motor.
[[nodiscard]] constexpr const JointSpec* arms_joint(std::string_view name) noexcept {
  if (name == "wheel") name = "theta_w";
  for (const JointSpec& spec : kArmsJoints) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

}  // namespace arms::robot
