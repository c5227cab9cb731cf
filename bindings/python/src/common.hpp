// SPDX-License-Identifier: MIT
//! @file
//! Shared by the translation units of the Python module `arms_control`: the
//! registration functions each unit defines, and the helpers that turn the
//! library's validation results into Python exceptions and numpy arrays.
//! Split into several units so that changing one part recompiles only it
//! (pybind11 + Eigen make every unit cost several seconds).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>

namespace arms_python {

namespace py = pybind11;

void bind_enums(py::module_& m);       // enums.cpp: every status and error enum, to_string
void bind_joints(py::module_& m);      // joints.cpp: JointLimits, TrajectorySettings, Table I
void bind_trajectory(py::module_& m);  // trajectory.cpp: JointTrajectoryModifier (double, float), solve_rate_qp
void bind_control(py::module_& m);     // control.cpp: PsmcGains, Psmc, tune_psmc, JointController, JointPlant
void bind_kinematics(py::module_& m);  // kinematics.cpp: per-arm fk/ik/jacobian over arrays
void bind_robot(py::module_& m);       // robot.cpp: scenario reader and sampler, RobotController

//! Raises ValueError with the library's text for `error` (to_string) when it is not kNone:
//! the constructors call it before building anything, so no half-built object reaches Python.
//! The Python name of an enum value registered in enums.cpp, "ParseStatus.NotNumeric"
//! (str() of the Python enum value, so it always matches what Python prints).
template <typename E>
std::string enum_name(E value) {
  return py::str(py::cast(value));
}

template <typename Error>
void raise_if_invalid(Error error, const char* what) {
  if (error != Error::kNone) {
    throw py::value_error(std::string(what) + ": " + to_string(error));
  }
}

//! A C-contiguous 1-D float64 view of `a` (converted when it is not one already).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

//! A new 1-D numpy array of n elements of T.
template <typename T>
py::array_t<T> new_array(std::size_t n) {
  return py::array_t<T>(static_cast<py::ssize_t>(n));
}

//! Checks that `a` is one-dimensional; ValueError otherwise.
inline void require_1d(const py::array& a, const char* name) {
  if (a.ndim() != 1) throw py::value_error(std::string(name) + " must be a one-dimensional array");
}

}  // namespace arms_python
