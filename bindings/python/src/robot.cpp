// SPDX-License-Identifier: MIT
//! @file
//! The whole robot: the scenario reader and sampler (motion/) and the 12-motor
//! RobotController with the ARMS defaults (robot::arms_robot()), on numpy arrays.
//! A robot command is 14 numbers in the scenario's column order with the wheel
//! angle last: a1x, a1y, a1z (m), a1h (rad), a2x..a2z, a3x..a3z, a4x..a4z (m), wheel_angle (rad).
#include "arms/config.hpp"

#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <string>

#include "arms/motion/scenario.hpp"
#include "arms/motion/scenario_csv.hpp"
#include "arms/motion/scenario_sampler.hpp"
#include "arms/robot/robot_controller.hpp"
#include "arms/robot/robot_parameters.hpp"
#include "common.hpp"

namespace arms_python {
namespace {

namespace motion = arms::motion;
namespace robot = arms::robot;
using Command = robot::RobotCommand<double>;
using Angles = std::array<double, robot::kJointCount>;
constexpr std::size_t kCommandSize = 14;

Command command_from(const DoubleArray& a) {
  if (a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(kCommandSize)) {
    throw py::value_error("a robot command has 14 numbers: a1x a1y a1z a1h a2x a2y a2z a3x a3y a3z a4x a4y a4z wheel_angle");
  }
  const double* v = a.data();
  Command c;
  c.arm1.position = Eigen::Vector3d(v[0], v[1], v[2]);
  c.arm1.heading = v[3];
  c.arm2 = Eigen::Vector3d(v[4], v[5], v[6]);
  c.arm3 = Eigen::Vector3d(v[7], v[8], v[9]);
  c.arm4 = Eigen::Vector3d(v[10], v[11], v[12]);
  c.wheel_angle = v[13];
  return c;
}

void store(const Command& c, double* o) {
  o[0] = c.arm1.position.x();
  o[1] = c.arm1.position.y();
  o[2] = c.arm1.position.z();
  o[3] = c.arm1.heading;
  for (int j = 0; j < 3; ++j) {
    o[4 + j] = c.arm2[j];
    o[7 + j] = c.arm3[j];
    o[10 + j] = c.arm4[j];
  }
  o[13] = c.wheel_angle;
}

Angles angles_from(const DoubleArray& a, const char* name) {
  if (a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(robot::kJointCount)) {
    throw py::value_error(std::string(name) + " must have 12 angles (rad), in the order of joints()");
  }
  Angles out{};
  for (std::size_t j = 0; j < robot::kJointCount; ++j) out[j] = a.data()[j];
  return out;
}

template <typename T, std::size_t N>
py::array_t<T> to_array(const std::array<T, N>& a) {
  py::array_t<T> out(static_cast<py::ssize_t>(N));
  for (std::size_t i = 0; i < N; ++i) out.mutable_data()[i] = a[i];
  return out;
}

//! ValueError text for a rejected robot configuration: the reason, the motor or arm it names
//! (RobotConfigResult::index, only for the errors that set it), the component's own reason, and
//! the enum value.
std::string robot_config_message(const robot::RobotConfigResult& r) {
  std::string text = "invalid robot configuration";
  using E = robot::RobotConfigError;
  if (r.error == E::kJointInvalid || r.error == E::kKinematicsLimitsWider || r.error == E::kStartNotFinite) {
    text += " (motor " + std::to_string(r.index) + ")";
  } else if (r.error == E::kKinematicsInvalid) {
    text += " (arm " + std::to_string(r.index + 1) + ")";
  }
  text += std::string(": ") + robot::to_string(r.error);
  if (r.error == E::kJointInvalid) {
    text += std::string(": ") + arms::to_string(r.joint_error);
    if (r.joint_error == arms::JointConfigError::kTrajectoryInvalid) text += std::string(": ") + arms::to_string(r.trajectory_error);
    if (r.joint_error == arms::JointConfigError::kControllerInvalid) text += std::string(": ") + arms::to_string(r.controller_error);
  } else if (r.error == E::kKinematicsInvalid) {
    text += std::string(": ") + arms::kinematics::to_string(r.geometry_error);
  }
  return text + " (" + enum_name(r.error) + ")";
}

motion::Scenario parsed(const motion::ParseResult& r, motion::Scenario&& s) {
  if (!r.ok()) throw py::value_error("invalid scenario: " + r.message() + " (" + enum_name(r.status) + ")");
  return std::move(s);
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<motion::Scenario>(m, "Scenario",
                               "A validated, time-ordered list of keyframes: t (s) and the 14 channels a1x a1y a1z "
                               "(m) a1h (rad) a2x..a4z (m) wheel_rate (rad/s).")
      .def_static(
          "from_array",
          [](const DoubleArray& keyframes) {
            if (keyframes.ndim() != 2 || keyframes.shape(1) != static_cast<py::ssize_t>(motion::kColumnCount)) {
              throw py::value_error("keyframes must have shape (n, 15): t and the 14 channels");
            }
            motion::Scenario s;
            for (py::ssize_t i = 0; i < keyframes.shape(0); ++i) {
              motion::Keyframe k;
              k.t = keyframes.at(i, 0);
              for (std::size_t c = 0; c < motion::kChannelCount; ++c) {
                k.value[c] = keyframes.at(i, static_cast<py::ssize_t>(c + 1));
              }
              std::size_t field = 0;
              const motion::KeyframeError e = s.check(k, &field);
              if (e != motion::KeyframeError::kNone) {
                throw py::value_error("invalid scenario: keyframe " + std::to_string(i) + ", field " +
                                      std::string(motion::kColumns[field]) + ": " + motion::to_string(e) + " (" +
                                      enum_name(e) + ")");
              }
              (void)s.add(k);
            }
            return s;
          },
          py::arg("keyframes"), "A scenario from an (n, 15) array; ValueError naming the keyframe and field.")
      .def("keyframes",
           [](const motion::Scenario& s) {
             py::array_t<double> out({static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(motion::kColumnCount)});
             for (std::size_t i = 0; i < s.size(); ++i) {
               const motion::Keyframe& k = s.keyframes()[i];
               out.mutable_at(static_cast<py::ssize_t>(i), 0) = k.t;
               for (std::size_t c = 0; c < motion::kChannelCount; ++c) {
                 out.mutable_at(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(c + 1)) = k.value[c];
               }
             }
             return out;
           },
           "The keyframes as an (n, 15) array.")
      .def("to_csv", [](const motion::Scenario& s) { return motion::to_csv(s); }, "The scenario CSV text.")
      .def("__len__", &motion::Scenario::size)
      .def_property_readonly("start_time", &motion::Scenario::start_time, "s")
      .def_property_readonly("end_time", &motion::Scenario::end_time, "s");
  m.attr("SCENARIO_COLUMNS") = [] {
    py::list names;
    for (const std::string_view name : motion::kColumns) names.append(std::string(name));
    return names;
  }();

  m.def(
      "read_scenario",
      [](const std::string& text) {
        motion::Scenario s;
        const motion::ParseResult r = motion::parse_scenario(std::string_view(text), s);
        return parsed(r, std::move(s));
      },
      py::arg("text"),
      "Parses scenario CSV text (the format of arms_scenario). ValueError naming the line and field of bad input.");
  m.def(
      "read_scenario_file",
      [](const std::string& path) {
        std::ifstream in(path);
        if (!in) throw py::value_error("cannot read " + path);
        motion::Scenario s;
        const motion::ParseResult r = motion::parse_scenario(in, s);
        return parsed(r, std::move(s));
      },
      py::arg("path"), "Reads a scenario CSV file. ValueError naming the line and field of bad input.");

  using Sampler = motion::Sampler<double>;
  py::class_<Sampler>(m, "ScenarioSampler",
                      "Interpolates a scenario in time (monotone cubic, Arm 4 projected onto its reachable sphere).")
      .def(py::init([](const motion::Scenario& s, double initial_wheel_angle, bool project_arm4) {
             if (s.empty()) throw py::value_error("a scenario needs at least one keyframe");
             motion::SamplerOptions o;
             o.initial_wheel_angle = initial_wheel_angle;
             o.project_arm4 = project_arm4;
             return Sampler(s, o);
           }),
           py::arg("scenario"), py::arg("initial_wheel_angle") = 0.0, py::arg("project_arm4") = true,
           "initial_wheel_angle: theta_w^cmd at the first keyframe, rad")
      .def(
          "sample",
          [](const Sampler& self, const DoubleArray& t) {
            require_1d(t, "t");
            const std::size_t n = static_cast<std::size_t>(t.shape(0));
            py::array_t<double> cmd({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(kCommandSize)});
            auto wheel_rate = new_array<double>(n);
            for (std::size_t k = 0; k < n; ++k) {
              const motion::ScenarioSample<double> s = self.sample_const(t.data()[k]);
              store(s.command, cmd.mutable_data() + k * kCommandSize);
              wheel_rate.mutable_data()[k] = s.wheel_rate;
            }
            py::dict out;
            out["command"] = cmd;
            out["wheel_rate"] = wheel_rate;
            return out;
          },
          py::arg("t"),
          "The commands at the times t (s, 1-D array): a dict with command (n, 14): a1x a1y a1z a1h a2x..a4z "
          "wheel_angle, and wheel_rate (n,) rad/s.")
      .def_property_readonly("start_time", &Sampler::start_time, "s")
      .def_property_readonly("end_time", &Sampler::end_time, "s");

  using Controller = robot::RobotController<double>;
  py::class_<Controller>(m, "RobotController",
                         "The 12-motor ARMS controller (IK of the four arms + trajectory modification every T, PSMC "
                         "every Tc) with the library's ARMS defaults. ValueError for non-finite start angles.")
      .def(py::init([](const DoubleArray& measured) {
             Controller c(robot::arms_robot<double>(), angles_from(measured, "measured"));
             const robot::RobotConfigResult& r = c.config();
             if (!r.ok()) throw py::value_error(robot_config_message(r));
             return c;
           }),
           py::arg("measured"), "measured: the 12 encoder angles at start, rad (order of joints()).")
      .def(
          "update",
          [](Controller& self, const DoubleArray& command) {
            const robot::ReferenceFrame<double>& f = self.update(command_from(command));
            py::dict out;
            out["current"] = to_array(f.current);
            out["previous"] = to_array(f.previous);
            out["faults"] = to_array(f.faults);
            return out;
          },
          py::arg("command"),
          "Every T: a robot command (14,) -> IK -> the 12 references. Returns current, previous (rad) and "
          "faults (uint32 fault bits) per motor.")
      .def(
          "control",
          [](Controller& self, const DoubleArray& measured) {
            robot::ServoOutput<double> o;
            self.control(angles_from(measured, "measured"), o);
            py::dict out;
            out["tau"] = to_array(o.tau);
            out["reference"] = to_array(o.reference);
            out["faults"] = to_array(o.faults);
            out["any"] = o.any;
            return out;
          },
          py::arg("measured"),
          "Every Tc: the 12 measured angles (rad) -> the 12 torques (Nm, |tau_j| <= F_j), the held references "
          "(rad) and fault bits.");
}

}  // namespace arms_python
