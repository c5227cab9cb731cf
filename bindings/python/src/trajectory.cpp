// SPDX-License-Identifier: MIT
//! @file
//! The trajectory modification of one joint (steps 1 + 2, paper eq. (1)-(3))
//! in double and float, and the step-1 rate QP on its own.
//!
//! run() is the whole array in one C++ loop with the GIL released: the
//! output arrays are allocated first (with the GIL), then the loop touches
//! only raw memory and the modifier, exactly the calls step() makes, so
//! run() equals the sample-by-sample step() loop bit for bit.
#include "arms/config.hpp"

#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "arms/qp/rate_qp.hpp"
#include "arms/trajectory/joint_limits.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "common.hpp"

namespace arms_python {
namespace {

template <typename Scalar>
arms::TrajectorySettings<Scalar> cast_settings(const arms::TrajectorySettings<double>& s) {
  return {static_cast<Scalar>(s.period), static_cast<Scalar>(s.w1), static_cast<Scalar>(s.w2), s.mode};
}

template <typename Scalar>
void bind_modifier(py::module_& m, const char* name, const char* sample_name) {
  using Sample = arms::TrajectorySample<Scalar>;
  using Modifier = arms::JointTrajectoryModifier<Scalar>;
  using Array = py::array_t<Scalar, py::array::c_style | py::array::forcecast>;
  const std::string scalar = sizeof(Scalar) == 4 ? "float32" : "float64";

  py::class_<Sample>(m, sample_name, "One sample of the trajectory modifier (rad, rad/s, rad/s^2).")
      .def_readonly("phi_ref", &Sample::phi_ref, "step-1 output phi_ref[k], rad")
      .def_readonly("theta_ref", &Sample::theta_ref, "final reference theta_ref[k], rad")
      .def_readonly("velocity", &Sample::velocity, "(theta_ref[k] - theta_ref[k-1]) / T, rad/s")
      .def_readonly("acceleration", &Sample::acceleration,
                    "(theta_ref[k] - 2 theta_ref[k-1] + theta_ref[k-2]) / T^2, rad/s^2")
      .def_readonly("status", &Sample::status, "TrajectoryStatus")
      .def_readonly("active_rows", &Sample::active_rows, "QP rows active: bit 4 h + RowKind")
      .def_readonly("modified", &Sample::modified, "step 1 changed the command")
      .def_readonly("braking", &Sample::braking, "the reference braked (step 2's second branch, or a non-finite command)")
      .def_readonly("target", &Sample::target, "NoOvershoot mode: the TargetKind the lookahead used")
      .def_readonly("target_limited", &Sample::target_limited, "NoOvershoot mode: the lookahead changed step 1's output")
      .def("__repr__", [sample_name](const Sample& s) {
        return std::string(sample_name) + "(theta_ref=" + py::repr(py::float_(s.theta_ref)).cast<std::string>() +
               ", status=" + arms::to_string(s.status) + ")";
      });

  py::class_<Modifier>(m, name,
                       ("Steps 1 and 2 of the trajectory modification for one joint (" + scalar +
                        "). The reference lags the command by two samples; (I1)-(I3) hold for any command.\n"
                        "Raises ValueError (with the library's text) for invalid limits or settings.\n"
                        "Not thread-safe: one object per thread (run() releases the GIL).")
                           .c_str())
      .def(py::init([](const arms::JointLimits<double>& limits, const arms::TrajectorySettings<double>& settings,
                       double angle) {
             const arms::JointLimits<Scalar> l = limits.template cast<Scalar>();
             const arms::TrajectorySettings<Scalar> s = cast_settings<Scalar>(settings);
             raise_if_invalid(s.validate(l), "invalid joint limits or trajectory settings");
             return Modifier(l, s, static_cast<Scalar>(angle));
           }),
           py::arg("limits"), py::arg("settings") = arms::TrajectorySettings<double>{}, py::arg("angle") = 0.0,
           "limits: JointLimits; settings: TrajectorySettings; angle: initial angle at rest, rad.")
      .def("step", &Modifier::step, py::arg("cmd"),
           "One sample: theta_cmd[k] (rad) in, the sample with theta_ref[k] (two samples late) out.")
      .def(
          "run",
          [](Modifier& self, const Array& cmd) {
            require_1d(cmd, "cmd");
            const std::size_t n = static_cast<std::size_t>(cmd.shape(0));
            auto theta_ref = new_array<Scalar>(n);
            auto phi_ref = new_array<Scalar>(n);
            auto velocity = new_array<Scalar>(n);
            auto acceleration = new_array<Scalar>(n);
            auto active_rows = new_array<std::uint32_t>(n);
            auto modified = new_array<bool>(n);
            auto braking = new_array<bool>(n);
            auto status = new_array<std::uint8_t>(n);
            const Scalar* in = cmd.data();
            Scalar* o_theta = theta_ref.mutable_data();
            Scalar* o_phi = phi_ref.mutable_data();
            Scalar* o_vel = velocity.mutable_data();
            Scalar* o_acc = acceleration.mutable_data();
            std::uint32_t* o_rows = active_rows.mutable_data();
            bool* o_mod = modified.mutable_data();
            bool* o_brk = braking.mutable_data();
            std::uint8_t* o_status = status.mutable_data();
            {
              py::gil_scoped_release release;
              // A local copy: the output pointers cannot alias it, so its state stays in registers
              // (through `self` every store to an output array would force a reload).
              Modifier joint = self;
              for (std::size_t k = 0; k < n; ++k) {
                const Sample s = joint.step(in[k]);
                o_theta[k] = s.theta_ref;
                o_phi[k] = s.phi_ref;
                o_vel[k] = s.velocity;
                o_acc[k] = s.acceleration;
                o_rows[k] = s.active_rows;
                o_mod[k] = s.modified;
                o_brk[k] = s.braking;
                o_status[k] = static_cast<std::uint8_t>(s.status);
              }
              self = joint;
            }
            py::dict out;
            out["theta_ref"] = theta_ref;
            out["phi_ref"] = phi_ref;
            out["velocity"] = velocity;
            out["acceleration"] = acceleration;
            out["active_rows"] = active_rows;
            out["modified"] = modified;
            out["braking"] = braking;
            out["status"] = status;
            return out;
          },
          py::arg("cmd"),
          ("The whole command array (rad, one sample per T) in one C++ loop without the GIL; continues from the "
           "current state. Returns a dict of numpy arrays: theta_ref, phi_ref (rad), velocity (rad/s), "
           "acceleration (rad/s^2) as " +
           scalar +
           ", active_rows (uint32), modified, braking (bool), status (uint8: TrajectoryStatus values). "
           "Equal bit for bit to calling step() on each element.")
              .c_str())
      .def("reset", &Modifier::reset, py::arg("angle"),
           "Puts the joint at rest at `angle` (rad); returns a TrajectoryStatus (a refused angle leaves the state).")
      .def_property_readonly("reference", &Modifier::reference, "theta_ref[k], rad")
      .def_property_readonly("velocity", &Modifier::velocity, "rad/s")
      .def_property_readonly("range", &Modifier::range, "the joint's range R, rad")
      .def_property_readonly("mode", &Modifier::mode, "the TrajectoryMode in effect");
}

}  // namespace

void bind_trajectory(py::module_& m) {
  bind_modifier<double>(m, "JointTrajectoryModifier", "TrajectorySample");
  bind_modifier<float>(m, "JointTrajectoryModifierFloat", "TrajectorySampleFloat");

  using Solution = arms::qp::RateQpSolution<double, 3>;
  py::class_<Solution>(m, "RateQpSolution", "The exact optimum of one rate QP.")
      .def_property_readonly("phi", [](const Solution& s) { return s.phi; }, "(phi_0, phi_1, phi_2), rad")
      .def_readonly("active_rows", &Solution::active_rows, "bit 4 h + RowKind set where row (h, kind) is active")
      .def_readonly("status", &Solution::status, "RateQpStatus");

  m.def(
      "solve_rate_qp",
      [](const std::array<double, 3>& command, double ref1, double ref2, double step_min, double step_max,
         double curvature_min, double curvature_max, const std::array<double, 3>& weight) {
        const auto finite = [](double x) { return std::isfinite(x); };
        for (double c : command) {
          if (!finite(c)) throw py::value_error("command must be finite");
        }
        for (double w : weight) {
          if (!(w >= arms::kMinWeight && w <= arms::kMaxWeight)) {
            throw py::value_error("weights must lie in [1e-6, 1e6] (kMinWeight, kMaxWeight)");
          }
        }
        if (!finite(ref1) || !finite(ref2)) throw py::value_error("ref1 and ref2 must be finite");
        if (!(finite(step_min) && finite(step_max) && step_min < 0.0 && step_max > 0.0)) {
          throw py::value_error("step bounds must be finite with step_min < 0 < step_max");
        }
        if (!(finite(curvature_min) && finite(curvature_max) && curvature_min < 0.0 && curvature_max > 0.0)) {
          throw py::value_error("curvature bounds must be finite with curvature_min < 0 < curvature_max");
        }
        arms::qp::RateQpProblem<double, 3> p;
        p.command = command;
        p.ref1 = ref1;
        p.ref2 = ref2;
        p.weight = weight;
        p.step_min = step_min;
        p.step_max = step_max;
        p.curvature_min = curvature_min;
        p.curvature_max = curvature_max;
        return arms::qp::solve(p);
      },
      py::arg("command"), py::arg("ref1"), py::arg("ref2"), py::arg("step_min"), py::arg("step_max"),
      py::arg("curvature_min"), py::arg("curvature_max"), py::arg("weight") = std::array<double, 3>{1.0, 1.0, 1.0},
      "Step 1's QP alone (eq. (2)), solved exactly in closed form. command: (theta_cmd[k-2], theta_cmd[k-1], "
      "theta_cmd[k]) rad; ref1, ref2: theta_ref[k-1], theta_ref[k-2] rad; step bounds T vmin < 0 < T vmax "
      "(rad); curvature bounds T^2 amin < 0 < T^2 amax (rad); weight: (1, w1, w2). Minimises e0^2 + w1 (e1-e0)^2 + "
      "w2 (e2-e1)^2 with phi_h = command[h] + e_h, weights in [1e-6, 1e6]. ValueError on non-finite input, weights "
      "outside that range or bounds of the wrong sign.");
}

}  // namespace arms_python
