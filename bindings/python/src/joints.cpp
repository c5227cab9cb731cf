// SPDX-License-Identifier: MIT
//! @file
//! JointLimits, TrajectorySettings (double; the float classes convert from
//! them) and the ARMS joint set (Table I of the paper with the library's
//! assumed accelerations and inertias).
#include "arms/config.hpp"

#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/trajectory/joint_limits.hpp"
#include "common.hpp"

namespace arms_python {
namespace {

std::string repr(const arms::JointLimits<double>& l) {
  return "JointLimits(angle_min=" + py::repr(py::float_(l.angle_min)).cast<std::string>() +
         ", angle_max=" + py::repr(py::float_(l.angle_max)).cast<std::string>() +
         ", velocity_min=" + py::repr(py::float_(l.velocity_min)).cast<std::string>() +
         ", velocity_max=" + py::repr(py::float_(l.velocity_max)).cast<std::string>() +
         ", acceleration_min=" + py::repr(py::float_(l.acceleration_min)).cast<std::string>() +
         ", acceleration_max=" + py::repr(py::float_(l.acceleration_max)).cast<std::string>() +
         ", torque_max=" + py::repr(py::float_(l.torque_max)).cast<std::string>() + ")";
}

}  // namespace

void bind_joints(py::module_& m) {
  using Limits = arms::JointLimits<double>;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  py::class_<Limits>(m, "JointLimits",
                     "Limits of one joint: angles in rad, velocities in rad/s, accelerations in rad/s^2, torque in "
                     "Nm.\nA plain record: construction never fails; validate() says what is wrong, and every "
                     "component built from invalid limits raises ValueError.")
      .def(py::init([](double angle_min, double angle_max, double velocity_min, double velocity_max,
                       double acceleration_min, double acceleration_max, double torque_max) {
             return Limits{angle_min, angle_max, velocity_min, velocity_max, acceleration_min, acceleration_max,
                           torque_max};
           }),
           py::arg("angle_min") = -kInf, py::arg("angle_max") = kInf, py::arg("velocity_min") = -1.0,
           py::arg("velocity_max") = 1.0, py::arg("acceleration_min") = -1.0, py::arg("acceleration_max") = 1.0,
           py::arg("torque_max") = kInf)
      .def_readwrite("angle_min", &Limits::angle_min, "rad (-inf: no lower angle limit)")
      .def_readwrite("angle_max", &Limits::angle_max, "rad (+inf: no upper angle limit)")
      .def_readwrite("velocity_min", &Limits::velocity_min, "rad/s, < 0")
      .def_readwrite("velocity_max", &Limits::velocity_max, "rad/s, > 0")
      .def_readwrite("acceleration_min", &Limits::acceleration_min, "rad/s^2, < 0")
      .def_readwrite("acceleration_max", &Limits::acceleration_max, "rad/s^2, > 0")
      .def_readwrite("torque_max", &Limits::torque_max, "Nm, > 0 (+inf: no torque limit)")
      .def("has_angle_limits", &Limits::has_angle_limits, "True when at least one angle limit is finite.")
      .def("validate", &Limits::validate, "ConfigError.None_ when the limits are valid on their own.")
      .def("__repr__", &repr)
      .def("__copy__", [](const Limits& l) { return l; })
      .def("__deepcopy__", [](const Limits& l, py::dict) { return l; }, py::arg("memo"));

  using Settings = arms::TrajectorySettings<double>;
  py::class_<Settings>(m, "TrajectorySettings",
                       "Settings of the trajectory modification: period T (s), QP weights w1, w2 "
                       "(dimensionless), mode.")
      .def(py::init([](double period, double w1, double w2, arms::TrajectoryMode mode) {
             return Settings{period, w1, w2, mode};
           }),
           py::arg("period") = 0.0005, py::arg("w1") = 1.0, py::arg("w2") = 1.0,
           py::arg("mode") = arms::TrajectoryMode::kPaper)
      .def_readwrite("period", &Settings::period, "T, the sample period, s (ARMS: 0.0005)")
      .def_readwrite("w1", &Settings::w1, "weight of (e1 - e0)^2, in [1e-6, 1e6]")
      .def_readwrite("w2", &Settings::w2, "weight of (e2 - e1)^2, in [1e-6, 1e6]")
      .def_readwrite("mode", &Settings::mode, "TrajectoryMode.Paper (eq. (1)-(3)) or TrajectoryMode.NoOvershoot")
      .def("validate", &Settings::validate, py::arg("limits"),
           "ConfigError.None_ when the settings and their combination with `limits` are valid.")
      .def("range", &Settings::range, py::arg("limits"),
           "The joint's range R, rad: finite commands beyond +-R are clamped (CommandOutOfRange).")
      .def("__repr__", [](const Settings& s) {
        return "TrajectorySettings(period=" + py::repr(py::float_(s.period)).cast<std::string>() +
               ", w1=" + py::repr(py::float_(s.w1)).cast<std::string>() +
               ", w2=" + py::repr(py::float_(s.w2)).cast<std::string>() + ", mode=TrajectoryMode." +
               (s.mode == arms::TrajectoryMode::kNoOvershoot ? "NoOvershoot" : "Paper") + ")";
      });

  using arms::robot::JointSpec;
  py::class_<JointSpec>(m, "JointSpec",
                        "One row of Table I of the paper: name, limits (rad, rad/s, rad/s^2, Nm), motor model, "
                        "assumed effective inertia (kg m^2). The accelerations (+-200 rad/s^2) and inertias are "
                        "this library's assumptions, not the paper's.")
      .def_property_readonly("name", [](const JointSpec& s) { return std::string(s.name); })
      .def_property_readonly("limits", [](const JointSpec& s) { return s.limits; }, "a copy of the JointLimits")
      .def_property_readonly("motor", [](const JointSpec& s) { return std::string(s.motor); })
      .def_readonly("inertia", &JointSpec::inertia, "assumed effective inertia at the joint, kg m^2")
      .def("default_gains", [](const JointSpec& s) { return arms::robot::arms_default_gains<double>(s); },
           "The library's default PSMC gains for this motor: tune_psmc(inertia, 50 rad/s, 3/w, torque_max).")
      .def("__repr__", [](const JointSpec& s) { return "JointSpec(" + std::string(s.name) + ")"; });

  m.def(
      "joints",
      [] {
        std::vector<JointSpec> out(arms::robot::kArmsJoints.begin(), arms::robot::kArmsJoints.end());
        return out;
      },
      "The 12 ARMS motors in the order of Table I (theta11 ... theta42, theta_w).");
  m.def(
      "joint",
      [](const std::string& name) {
        const JointSpec* spec = arms::robot::arms_joint(std::string_view(name));
        if (spec == nullptr) {
          throw py::value_error("unknown joint \"" + name + "\" (theta11 ... theta42, theta_w or wheel)");
        }
        return *spec;
      },
      py::arg("name"), "One ARMS motor by name (\"theta32\", \"theta_w\"; \"wheel\" is theta_w). ValueError if unknown.");
  m.attr("ASSUMED_ACCELERATION_LIMIT") = arms::robot::kAssumedAccelerationLimit;
  m.attr("DEFAULT_BANDWIDTH") = arms::robot::kDefaultBandwidth;
}

}  // namespace arms_python
