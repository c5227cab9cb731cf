// SPDX-License-Identifier: MIT
//! @file
//! The vocabulary the scenario generators (generators.hpp) share, and the tool they build with:
//! the robot they plan for (RobotModel), its home posture (Stance), the IK start that fixes the
//! branches (nominal_joints()), a generator's result (Generated), and KeyframeBuilder, which turns
//! ground-frame states (torso pose, wheel contact and heading, feet, Arm 4's angles) into keyframes
//! through WholeBody::torso_ik() and the arms' FK. Every keyframe it adds is reachable inside the
//! joint limits by construction; one that is not ends the build with kUnreachable, the time and the arm.
//! A user's own generator can build with it too.
//!
//! Allocation: the builder allocates (it builds a Scenario and messages); configuration code.
#pragma once

#include "arms/config.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "arms/kinematics/detail/joint_angles.hpp"
#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/wheel_arm.hpp"
#include "arms/kinematics/whole_body.hpp"
#include "arms/motion/scenario.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "arms/robot/robot_command.hpp"
#include "arms/robot/tricycle.hpp"

namespace arms::motion {

//! The robot the generators plan for.
struct RobotModel {
  kinematics::WholeBodyParameters<double> body = robot::arms_whole_body<double>();  ///< the four arms
  //! x_B of the passive wheels' axle midpoint (the tricycle's frame A), m. ASSUMED -0.15 m (tricycle.hpp).
  double passive_axle_x = -0.15;
  //! Tricycle geometry; contact_x and contact_y are recomputed from the posture (wheel contact - A), and
  //! wheel_radius is taken from body.arm1. Table I's theta13 range and 62.83 rad/s wheel rate limit.
  robot::TricycleGeometry<double> tricycle{};

  //! The tricycle for a wheel contact at x_B = wheel_x, y_B = wheel_y (m).
  [[nodiscard]] robot::TricycleGeometry<double> tricycle_for(double wheel_x, double wheel_y) const noexcept {
    robot::TricycleGeometry<double> g = tricycle;
    g.wheel_radius = body.arm1.wheel_radius;
    g.contact_x = wheel_x - passive_axle_x;
    g.contact_y = wheel_y;
    return g;
  }
};

//! The home posture (file comment). Defaults: ASSUMED values that fit arms_whole_body() and Table I
//! with margin (every arm well inside its workspace and limits; tests/motion check it).
struct Stance {
  double height = 0.25;      ///< torso origin above the ground, m (passive wheels touching: ASSUMED)
  double wheel_x = 0.40;     ///< x_B of Arm 1's wheel contact point, m (y_B: Arm 1's plane)
  double foot_x = 0.05;      ///< x_B of the feet, m
  double foot_y = 0.20;      ///< |y_B| of the feet, m (Arm 2 at -foot_y, Arm 3 at +foot_y)
  double arm4_yaw = 0.0;     ///< Arm 4's theta41 at rest, rad
  double arm4_pitch = 0.0;   ///< Arm 4's theta42 at rest, rad (positive: pointing down)
};

//! Outcome of a generator.
enum class GeneratorStatus : std::uint8_t {
  kOk = 0,             ///< the scenario is built
  kInvalidParameters,  ///< a parameter is NaN, infinite or out of its documented range (see `message`)
  kUnreachable,        ///< a keyframe's IK is not kOk (see `time`, `arm`, `ik_status`)
  kWheelLimit,         ///< the wheel rate or steering needed exceeds the tricycle's limits
};

[[nodiscard]] constexpr const char* to_string(GeneratorStatus status) noexcept {
  switch (status) {
    case GeneratorStatus::kOk: return "ok";
    case GeneratorStatus::kInvalidParameters: return "invalid parameters";
    case GeneratorStatus::kUnreachable: return "a keyframe is unreachable";
    case GeneratorStatus::kWheelLimit: return "the wheel rate or steering exceeds its limit";
  }
  return "unknown";
}

//! A generated scenario, or why there is none.
struct Generated {
  GeneratorStatus status = GeneratorStatus::kOk;
  Scenario scenario;  ///< the keyframes (empty unless kOk)
  double time = 0.0;  ///< kUnreachable: the keyframe's time, s
  int arm = 0;        ///< kUnreachable: the arm (1..4)
  kinematics::IkStatus ik_status = kinematics::IkStatus::kOk;  ///< kUnreachable: that arm's IK status
  std::string message;  ///< a sentence for users (empty when kOk)

  [[nodiscard]] bool ok() const noexcept { return status == GeneratorStatus::kOk; }
};

//! A start for the arms' IK branch choice (closest branch to it): Arm 1 with the thigh forward and the
//! shank down (knee branch 0, phi2 > 0), so that the steering axis stays near vertical; the legs with the
//! knee forward of the foot... i.e. their branch 0; Arm 4 at zero. Every generated scenario is tracked
//! continuously from it (tests/motion), and a controller should start its IK from it.
[[nodiscard]] inline Eigen::Matrix<double, kinematics::kArmJointCount, 1> nominal_joints() noexcept {
  Eigen::Matrix<double, kinematics::kArmJointCount, 1> q = Eigen::Matrix<double, kinematics::kArmJointCount, 1>::Zero();
  q[0] = -1.2;  // theta11, rad
  q[1] = 1.2;   // theta12, rad
  q[4] = -0.8;  // theta22, rad
  q[5] = 1.5;   // theta23, rad
  q[7] = -0.8;  // theta32, rad
  q[8] = 1.5;   // theta33, rad
  return q;
}

//! Builds keyframes from ground-frame states through torso_ik() and the arms' FK (file comment).
class KeyframeBuilder {
 public:
  using Vector3 = Eigen::Vector3d;
  using Vector2 = Eigen::Vector2d;

  explicit KeyframeBuilder(const RobotModel& model)
      : model_(model), body_(model.body), arm1_(model.body.arm1), arm2_(model.body.arm2), arm3_(model.body.arm3),
        arm4_(model.body.arm4) {}

  //! One ground-frame state.
  struct State {
    kinematics::TorsoPose<double> pose{};  ///< torso pose, ground frame (level)
    Vector3 wheel_contact = Vector3::Zero();  ///< ground frame, m (z = 0)
    double wheel_heading = 0.0;               ///< ground azimuth of the rolling direction, rad
    Vector3 foot2 = Vector3::Zero();          ///< ground frame, m (z = 0: on the ground)
    Vector3 foot3 = Vector3::Zero();          ///< ground frame, m
    Vector2 q4 = Vector2::Zero();             ///< Arm 4's theta41, theta42, rad
    double wheel_rate = 0.0;                  ///< rad/s

    //! The ground contacts of this state (the wheel's, with its heading, and the feet), as the whole-body
    //! IK takes them.
    [[nodiscard]] kinematics::GroundContacts<double> contacts() const noexcept {
      kinematics::GroundContacts<double> c;
      c.wheel = wheel_contact;
      c.wheel_heading = wheel_heading;
      c.foot2 = foot2;
      c.foot3 = foot3;
      return c;
    }
  };

  //! The state of the home posture `s` at torso pose (x, y, yaw) (feet on the ground).
  [[nodiscard]] State home(const Stance& s, double x = 0.0, double y = 0.0, double yaw = 0.0,
                           double heading = 0.0) const noexcept {
    State st;
    st.pose.x = x;
    st.pose.y = y;
    st.pose.height = s.height;
    st.pose.yaw = yaw;
    st.wheel_contact = to_ground(st.pose, Vector3(s.wheel_x, 0.0, -s.height));
    st.wheel_heading = yaw + heading;
    st.foot2 = to_ground(st.pose, Vector3(s.foot_x, -s.foot_y, -s.height));
    st.foot3 = to_ground(st.pose, Vector3(s.foot_x, s.foot_y, -s.height));
    st.q4 = Vector2(s.arm4_yaw, s.arm4_pitch);
    return st;
  }

  //! p_G = t + R p_B.
  [[nodiscard]] static Vector3 to_ground(const kinematics::TorsoPose<double>& pose, const Vector3& p_b) noexcept {
    return pose.translation() + pose.rotation() * p_b;
  }
  //! p_B = R^T (p_G - t).
  [[nodiscard]] static Vector3 to_torso(const kinematics::TorsoPose<double>& pose, const Vector3& p_g) noexcept {
    return pose.rotation().transpose() * (p_g - pose.translation());
  }

  //! Appends the keyframe of `state` at time `t` (s). false (and the result's error set) if unreachable, out
  //! of order or refused by Scenario::add() (e.g. keyframes too steep: scenario.hpp).
  bool add(double t, const State& state) {
    if (failed_) return false;
    Eigen::Matrix<double, kinematics::kArmJointCount, 1> current = q_;
    current.segment<2>(9) = state.q4;
    const kinematics::PostureResult<double> posture = body_.torso_ik(state.pose, state.contacts(), current);
    for (std::size_t a = 0; a < 3; ++a) {
      if (posture.arm_status[a] != kinematics::IkStatus::kOk) return fail(t, static_cast<int>(a) + 1, posture.arm_status[a]);
    }
    const Vector2 q4 = state.q4;
    for (std::size_t j = 0; j < 2; ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      if (!(q4[i] >= model_.body.arm4.angle_min[j] && q4[i] <= model_.body.arm4.angle_max[j])) {
        return fail(t, 4, kinematics::IkStatus::kJointLimit);
      }
    }
    q_ = posture.q;
    q_.segment<2>(9) = q4;
    robot::RobotCommand<double> command;
    command.arm1 = arm1_.fk(q_.segment<3>(0));
    // Keep the heading continuous across keyframes (atan2 wraps at +-pi).
    if (have_heading_) {
      command.arm1.heading = last_heading_ + kinematics::detail::wrap_angle(command.arm1.heading - last_heading_);
    }
    have_heading_ = true;
    last_heading_ = command.arm1.heading;
    command.arm2 = arm2_.fk(q_.segment<3>(3));
    command.arm3 = arm3_.fk(q_.segment<3>(6));
    command.arm4 = arm4_.fk(q4);
    const Keyframe k = Keyframe::from_command(t, command, state.wheel_rate);
    if (const KeyframeError e = scenario_.add(k); e != KeyframeError::kNone) {
      failed_ = true;
      result_.status = GeneratorStatus::kInvalidParameters;
      result_.time = t;
      result_.message = e == KeyframeError::kTimeNotIncreasing
                            ? "keyframe times not increasing at t = " + std::to_string(t) + " s (a duration is 0?)"
                            : "keyframe at t = " + std::to_string(t) + " s: " + to_string(e);
      return false;
    }
    return true;
  }

  //! The result: the scenario, or the first error.
  [[nodiscard]] Generated finish() {
    if (!failed_) {
      result_.status = GeneratorStatus::kOk;
      result_.scenario = std::move(scenario_);
    }
    return std::move(result_);
  }

  [[nodiscard]] const RobotModel& model() const noexcept { return model_; }

 private:
  bool fail(double t, int arm, kinematics::IkStatus status) {
    failed_ = true;
    result_.status = GeneratorStatus::kUnreachable;
    result_.time = t;
    result_.arm = arm;
    result_.ik_status = status;
    result_.message = "Arm " + std::to_string(arm) + " cannot reach its keyframe at t = " + std::to_string(t) +
                      " s (" + kinematics::to_string(status) + ")";
    return false;
  }

  RobotModel model_;
  kinematics::WholeBody<double> body_;
  kinematics::WheelArm<double> arm1_;
  kinematics::LegArm<double> arm2_;
  kinematics::LegArm<double> arm3_;
  kinematics::PanTiltArm<double> arm4_;
  Eigen::Matrix<double, kinematics::kArmJointCount, 1> q_ = nominal_joints();
  Scenario scenario_;
  Generated result_;
  bool failed_ = false;
  bool have_heading_ = false;
  double last_heading_ = 0.0;
};

}  // namespace arms::motion
