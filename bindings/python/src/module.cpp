// SPDX-License-Identifier: MIT
//! @file
//! The Python module `arms_control`: the joint control of ARMS (trajectory
//! modification, rate QP, PSMC, the whole joint, the mock plant, per-arm
//! kinematics) with numpy arrays in and out. Each part is registered by its
//! own translation unit (common.hpp).
#include "common.hpp"

PYBIND11_MODULE(arms_control, m) {
  m.doc() =
      "arms_control: the joint control of the ARMS quad-arm robot (trajectory modification with a rate QP and an "
      "angle-limit lookahead, PSMC, per-arm kinematics), from the header-only C++ library of the same name. "
      "Angles in rad, velocities in rad/s, accelerations in rad/s^2, torques in Nm, times in s.";
  m.attr("__version__") = "0.1.0";
  arms_python::bind_enums(m);
  arms_python::bind_joints(m);
  arms_python::bind_trajectory(m);
  arms_python::bind_control(m);
  arms_python::bind_kinematics(m);
  arms_python::bind_robot(m);
}
