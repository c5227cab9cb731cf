// SPDX-License-Identifier: MIT
//! @file
//! PSMC (paper eq. (4)), its tuning rule, the whole joint (trajectory + hold +
//! PSMC, arms::JointController) and the mock joint plant. run() methods loop
//! in C++ over whole arrays with the GIL released, making exactly the calls
//! the sample-by-sample methods make (bit-identical results).
#include "arms/config.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "arms/control/joint_config.hpp"
#include "arms/control/joint_controller.hpp"
#include "arms/control/psmc.hpp"
#include "arms/sim/joint_plant.hpp"
#include "common.hpp"

namespace arms_python {
namespace {

using Gains = arms::PsmcGains<double>;
using Config = arms::JointControllerConfig<double>;
using Controller = arms::JointController<double>;
using PlantParams = arms::sim::JointPlantParams<double>;
using Plant = arms::sim::JointPlant<double>;

std::string num(double x) { return py::repr(py::float_(x)).cast<std::string>(); }

//! ValueError for an invalid joint configuration: the top-level reason and the component's own.
void raise_if_invalid_config(const Config& c) {
  const arms::JointConfigError e = c.validate();
  if (e == arms::JointConfigError::kNone) return;
  std::string text = std::string("invalid joint controller configuration: ") + arms::to_string(e);
  if (e == arms::JointConfigError::kTrajectoryInvalid) {
    text += std::string(": ") + arms::to_string(c.trajectory.validate(c.limits));
  } else if (e == arms::JointConfigError::kControllerInvalid) {
    text += std::string(": ") + arms::to_string(c.applied_gains().validate(c.controller_period()));
  }
  throw py::value_error(text);
}

template <typename S>
void bind_psmc_class(py::module_& m, const char* name, const char* sample_name) {
  using Psmc = arms::Psmc<S>;
  using PsmcSample = arms::PsmcSample<S>;
  using Array = py::array_t<S, py::array::c_style | py::array::forcecast>;
  const char* scalar = sizeof(S) == 4 ? "float32" : "float64";
  py::class_<PsmcSample>(m, sample_name, "One PSMC sample.")
      .def_readonly("tau", &PsmcSample::tau, "torque command, Nm, |tau| <= F")
      .def_readonly("proxy", &PsmcSample::proxy, "proxy angle p[k], rad")
      .def_readonly("sigma", &PsmcSample::sigma, "switching function at p[k], rad")
      .def_readonly("status", &PsmcSample::status, "PsmcStatus")
      .def_readonly("saturated", &PsmcSample::saturated, "the torque was clamped to +-F")
      .def("__repr__", [sample_name](const PsmcSample& s) {
        return std::string(sample_name) + "(tau=" + num(static_cast<double>(s.tau)) +
               ", proxy=" + num(static_cast<double>(s.proxy)) + ", status=" + arms::to_string(s.status) + ")";
      });

  py::class_<Psmc>(m, name,
                   (std::string("Discrete proxy-based sliding mode control of one joint (eq. (4)), ") + scalar +
                    ". |tau| <= F and finite for any input. Raises ValueError (the library's text) for invalid gains "
                    "or period.\nNot thread-safe: one object per thread (run() releases the GIL).")
                       .c_str())
      .def(py::init([](const Gains& gains, double period, double measured_angle) {
             const arms::PsmcGains<S> g = gains.template cast<S>();
             const S tc = static_cast<S>(period);
             raise_if_invalid(g.validate(tc), "invalid PSMC gains or period");
             return Psmc(g, tc, static_cast<S>(measured_angle));
           }),
           py::arg("gains"), py::arg("period") = 0.00025, py::arg("measured_angle") = 0.0,
           "gains: PsmcGains; period: Tc, s; measured_angle: theta at start, rad (bumpless).")
      .def("step", &Psmc::step, py::arg("theta"), py::arg("reference"),
           "One control sample: measured angle theta[k] (rad) and reference (rad) in, PsmcSample out.")
      .def(
          "run",
          [](Psmc& self, const Array& theta, const Array& reference) {
            require_1d(theta, "theta");
            require_1d(reference, "reference");
            if (theta.shape(0) != reference.shape(0)) throw py::value_error("theta and reference differ in length");
            const std::size_t n = static_cast<std::size_t>(theta.shape(0));
            auto tau = new_array<S>(n);
            auto proxy = new_array<S>(n);
            auto sigma = new_array<S>(n);
            auto saturated = new_array<bool>(n);
            auto status = new_array<std::uint8_t>(n);
            const S* th = theta.data();
            const S* r = reference.data();
            S* o_tau = tau.mutable_data();
            S* o_proxy = proxy.mutable_data();
            S* o_sigma = sigma.mutable_data();
            bool* o_sat = saturated.mutable_data();
            std::uint8_t* o_status = status.mutable_data();
            {
              py::gil_scoped_release release;
              Psmc psmc = self;  // a local copy the output pointers cannot alias (see trajectory.cpp)
              for (std::size_t k = 0; k < n; ++k) {
                const PsmcSample s = psmc.step(th[k], r[k]);
                o_tau[k] = s.tau;
                o_proxy[k] = s.proxy;
                o_sigma[k] = s.sigma;
                o_sat[k] = s.saturated;
                o_status[k] = static_cast<std::uint8_t>(s.status);
              }
              self = psmc;
            }
            py::dict out;
            out["tau"] = tau;
            out["proxy"] = proxy;
            out["sigma"] = sigma;
            out["saturated"] = saturated;
            out["status"] = status;
            return out;
          },
          py::arg("theta"), py::arg("reference"),
          "step() over two equal-length arrays (rad) in one C++ loop without the GIL. Returns a dict of arrays: "
          "tau (Nm), proxy, sigma (rad), saturated (bool), status (uint8: PsmcStatus values).")
      .def("reset", py::overload_cast<S>(&Psmc::reset), py::arg("measured_angle"),
           "Bumpless restart at measured_angle (rad), reference on it.")
      .def("reset", py::overload_cast<S, S>(&Psmc::reset), py::arg("measured_angle"), py::arg("reference"),
           "Bumpless restart off the reference (rad).")
      .def_property_readonly("gains", &Psmc::gains)
      .def_property_readonly("period", &Psmc::period, "Tc, s")
      .def_property_readonly("proxy", &Psmc::proxy, "p[k-1], rad")
      .def_property_readonly("torque", &Psmc::torque, "last torque, Nm")
      .def_property_readonly("integral", &Psmc::integral, "alpha[k-1], rad s")
      .def_property_readonly("pid_coefficient", py::overload_cast<>(&Psmc::pid_coefficient, py::const_), "G, Nm/rad")
      .def_property_readonly("switching_coefficient", py::overload_cast<>(&Psmc::switching_coefficient, py::const_),
                             "Q");
}

void bind_psmc(py::module_& m) {
  py::class_<Gains>(m, "PsmcGains",
                    "Gains of eq. (4): M (kg m^2), B (Nm s/rad), K (Nm/rad), L (Nm/(rad s)), J (s^2), H (s), "
                    "F (torque limit, Nm; inf: none). A plain record: validate(period) says what is wrong.")
      .def(py::init([](double M, double B, double K, double L, double J, double H, double F) {
             return Gains{M, B, K, L, J, H, F};
           }),
           py::arg("M") = 0.0, py::arg("B") = 0.0, py::arg("K") = 0.0, py::arg("L") = 0.0, py::arg("J") = 0.0,
           py::arg("H") = 0.0, py::arg("F") = std::numeric_limits<double>::infinity())
      .def_readwrite("M", &Gains::M, "inertia fed forward along the proxy, kg m^2, >= 0")
      .def_readwrite("B", &Gains::B, "the D gain, Nm s/rad, >= 0")
      .def_readwrite("K", &Gains::K, "the P gain, Nm/rad, >= 0")
      .def_readwrite("L", &Gains::L, "the I gain, Nm/(rad s), >= 0")
      .def_readwrite("J", &Gains::J, "switching-function gain on beta'', s^2, >= 0")
      .def_readwrite("H", &Gains::H, "switching-function gain on beta', s (recovery time constant), >= 0")
      .def_readwrite("F", &Gains::F, "torque limit, Nm, > 0 (inf: no limit)")
      .def("validate", &Gains::validate, py::arg("period"), "PsmcConfigError.None_ when valid at Tc = period (s).")
      .def("pid_coefficient", &Gains::pid_coefficient, py::arg("period"), "G = M/Tc^2 + B/Tc + K + L Tc, Nm/rad")
      .def("switching_coefficient", &Gains::switching_coefficient, py::arg("period"), "Q = J/Tc^2 + H/Tc + 1")
      .def("__repr__", [](const Gains& g) {
        return "PsmcGains(M=" + num(g.M) + ", B=" + num(g.B) + ", K=" + num(g.K) + ", L=" + num(g.L) +
               ", J=" + num(g.J) + ", H=" + num(g.H) + ", F=" + num(g.F) + ")";
      });

  m.def("tune_psmc", &arms::tune_psmc<double>, py::arg("inertia"), py::arg("bandwidth"), py::arg("recovery_time") = 0.0,
        py::arg("torque_limit") = std::numeric_limits<double>::infinity(),
        "The library's tuning rule: B = 3 M w, K = 3 M w^2, L = M w^3 (triple pole at -w), H = recovery_time "
        "(<= 0: 3/w), J = H^2/4. inertia kg m^2, bandwidth rad/s, recovery_time s, torque_limit Nm. Does not "
        "validate: PsmcGains.validate(period) or the Psmc constructor does.");

  bind_psmc_class<double>(m, "Psmc", "PsmcSample");
  bind_psmc_class<float>(m, "PsmcFloat", "PsmcSampleFloat");
}

void bind_plant(py::module_& m) {
  py::class_<PlantParams>(m, "JointPlantParams",
                          "The mock joint's physical parameters (SI units at the joint): inertia (kg m^2), viscous "
                          "(Nm s/rad), coulomb (Nm), gravity (m g l, Nm), gravity_offset (rad), wall_stiffness "
                          "(Nm/rad), wall_damping (Nm s/rad), wall_angle (rad), wall_side, dt (s), substeps.")
      .def(py::init<>())
      .def_readwrite("inertia", &PlantParams::inertia)
      .def_readwrite("viscous", &PlantParams::viscous)
      .def_readwrite("coulomb", &PlantParams::coulomb)
      .def_readwrite("gravity", &PlantParams::gravity)
      .def_readwrite("gravity_offset", &PlantParams::gravity_offset)
      .def_readwrite("wall_stiffness", &PlantParams::wall_stiffness)
      .def_readwrite("wall_damping", &PlantParams::wall_damping)
      .def_readwrite("wall_angle", &PlantParams::wall_angle)
      .def_readwrite("wall_side", &PlantParams::wall_side)
      .def_readwrite("dt", &PlantParams::dt)
      .def_readwrite("substeps", &PlantParams::substeps)
      .def("validate", &PlantParams::validate, "PlantError.None_ when valid.");

  py::class_<Plant>(m, "JointPlant",
                    "The mock joint (rigid inertia, viscous + Coulomb friction with stiction, gravity, a wall). "
                    "Raises ValueError for invalid parameters.")
      .def(py::init([](const PlantParams& params, double angle, double velocity) {
             raise_if_invalid(params.validate(), "invalid plant parameters");
             return Plant(params, angle, velocity);
           }),
           py::arg("params") = PlantParams{}, py::arg("angle") = 0.0, py::arg("velocity") = 0.0,
           "angle rad, velocity rad/s")
      .def("step", &Plant::step, py::arg("tau"), "Advances by dt with the torque tau (Nm) held.")
      .def("set_wall", &Plant::set_wall, py::arg("active"))
      .def_property_readonly("wall_active", &Plant::wall_active)
      .def_property_readonly("angle", &Plant::angle, "rad")
      .def_property_readonly("velocity", &Plant::velocity, "rad/s")
      .def_property_readonly("time", &Plant::time, "s since construction")
      .def_property_readonly("wall_torque", &Plant::wall_torque, "Nm");
}

void bind_joint_controller(py::module_& m) {
  py::class_<Config>(m, "JointControllerConfig",
                     "Everything one joint needs: limits, trajectory settings, PSMC gains (the torque is limited to "
                     "min(gains.F, limits.torque_max)), decimation N = T / Tc, hold.")
      .def(py::init([](const arms::JointLimits<double>& limits, const arms::TrajectorySettings<double>& trajectory,
                       const Gains& gains, int decimation, arms::ReferenceHold hold) {
             return Config{limits, trajectory, gains, decimation, hold};
           }),
           py::arg("limits"), py::arg("trajectory"), py::arg("gains"),
           py::arg("decimation") = 2, py::arg("hold") = arms::ReferenceHold::kLinear)
      .def_readwrite("limits", &Config::limits)
      .def_readwrite("trajectory", &Config::trajectory)
      .def_readwrite("gains", &Config::gains)
      .def_readwrite("decimation", &Config::decimation)
      .def_readwrite("hold", &Config::hold)
      .def("controller_period", &Config::controller_period, "Tc = T / N, s")
      .def("applied_gains", &Config::applied_gains, "the gains with F = min(F, limits.torque_max)")
      .def("validate", &Config::validate, "JointConfigError.None_ when valid.");

  py::class_<Controller>(m, "JointController",
                         "One joint of Fig. 3: trajectory modification every T, hold, PSMC every Tc = T / N. Raises "
                         "ValueError (the library's texts) for an invalid configuration.\n"
                         "Not thread-safe: one object per thread (run() releases the GIL).")
      .def(py::init([](const Config& config, double measured_angle) {
             raise_if_invalid_config(config);
             return Controller(config, measured_angle);
           }),
           py::arg("config"), py::arg("measured_angle") = 0.0, "measured_angle: the encoder angle at start, rad")
      .def("update_reference", &Controller::update_reference, py::arg("cmd"),
           "Every T: theta_cmd[k] (rad) in, TrajectorySample out. Starts a new hold period.")
      .def("control", &Controller::control, py::arg("theta"), "Every Tc: the measured angle (rad) in, arms::PsmcSample<double> out.")
      .def_property_readonly("held_reference", &Controller::held_reference, "the reference the next control() uses, rad")
      .def(
          "run",
          [](Controller& self, const DoubleArray& cmd, std::optional<DoubleArray> theta, Plant* plant,
             std::optional<py::array_t<bool, py::array::c_style | py::array::forcecast>> wall) {
            require_1d(cmd, "cmd");
            const std::size_t n = static_cast<std::size_t>(cmd.shape(0));
            const int nd = self.config().decimation;
            const std::size_t N = static_cast<std::size_t>(nd);
            if ((theta.has_value()) == (plant != nullptr)) {
              throw py::value_error("give exactly one of theta (open loop) and plant (closed loop)");
            }
            bool theta_per_row = true;
            if (theta) {
              const bool rows = theta->ndim() == 1 && static_cast<std::size_t>(theta->shape(0)) == n;
              const bool samples = theta->ndim() == 2 && static_cast<std::size_t>(theta->shape(0)) == n &&
                                   static_cast<std::size_t>(theta->shape(1)) == N;
              if (!rows && !samples) throw py::value_error("theta must have shape (len(cmd),) or (len(cmd), decimation)");
              theta_per_row = rows;
            }
            if (wall) {
              if (plant == nullptr) throw py::value_error("wall needs a plant");
              require_1d(*wall, "wall");
              if (static_cast<std::size_t>(wall->shape(0)) != n) throw py::value_error("wall must have len(cmd) elements");
            }
            auto theta_ref = new_array<double>(n);
            auto phi_ref = new_array<double>(n);
            auto velocity = new_array<double>(n);
            auto acceleration = new_array<double>(n);
            auto active_rows = new_array<std::uint32_t>(n);
            auto modified = new_array<bool>(n);
            auto braking = new_array<bool>(n);
            auto status = new_array<std::uint8_t>(n);
            auto tau = new_array<double>(n);
            auto proxy = new_array<double>(n);
            auto measured = new_array<double>(n);
            auto saturated = new_array<bool>(n);
            auto psmc_status = new_array<std::uint8_t>(n);
            py::array_t<double> tau_c({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(N)});
            py::array_t<double> theta_c({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(N)});
            py::array_t<double> ref_c({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(N)});
            const double* in = cmd.data();
            const double* th = theta ? theta->data() : nullptr;
            const bool* w = wall ? wall->data() : nullptr;
            double* o[] = {theta_ref.mutable_data(), phi_ref.mutable_data(), velocity.mutable_data(),
                           acceleration.mutable_data(), tau.mutable_data(), proxy.mutable_data(),
                           measured.mutable_data(), tau_c.mutable_data(), theta_c.mutable_data(),
                           ref_c.mutable_data()};
            std::uint32_t* o_rows = active_rows.mutable_data();
            bool* o_mod = modified.mutable_data();
            bool* o_brk = braking.mutable_data();
            bool* o_sat = saturated.mutable_data();
            std::uint8_t* o_status = status.mutable_data();
            std::uint8_t* o_pstatus = psmc_status.mutable_data();
            {
              py::gil_scoped_release release;
              Controller joint = self;  // local copies the output pointers cannot alias (see trajectory.cpp)
              std::optional<Plant> local_plant;
              if (plant != nullptr) local_plant = *plant;
              Plant* const sim = local_plant ? &*local_plant : nullptr;
              for (std::size_t k = 0; k < n; ++k) {
                if (w != nullptr) sim->set_wall(w[k]);
                const arms::TrajectorySample<double> s = joint.update_reference(in[k]);
                o[0][k] = s.theta_ref;
                o[1][k] = s.phi_ref;
                o[2][k] = s.velocity;
                o[3][k] = s.acceleration;
                o_rows[k] = s.active_rows;
                o_mod[k] = s.modified;
                o_brk[k] = s.braking;
                o_status[k] = static_cast<std::uint8_t>(s.status);
                bool any_saturated = false;
                arms::PsmcSample<double> out{};
                double angle = 0.0;
                for (std::size_t i = 0; i < N; ++i) {
                  angle = sim != nullptr ? sim->angle() : (theta_per_row ? th[k] : th[k * N + i]);
                  o[9][k * N + i] = joint.held_reference();
                  out = joint.control(angle);
                  if (sim != nullptr) sim->step(out.tau);
                  o[7][k * N + i] = out.tau;
                  o[8][k * N + i] = angle;
                  any_saturated = any_saturated || out.saturated;
                }
                o[4][k] = out.tau;
                o[5][k] = out.proxy;
                o[6][k] = angle;
                o_sat[k] = any_saturated;
                o_pstatus[k] = static_cast<std::uint8_t>(out.status);
              }
              self = joint;
              if (plant != nullptr) *plant = *local_plant;
            }
            py::dict d;
            d["theta_ref"] = theta_ref;
            d["phi_ref"] = phi_ref;
            d["velocity"] = velocity;
            d["acceleration"] = acceleration;
            d["active_rows"] = active_rows;
            d["modified"] = modified;
            d["braking"] = braking;
            d["status"] = status;
            d["tau"] = tau;
            d["proxy"] = proxy;
            d["theta"] = measured;
            d["saturated"] = saturated;
            d["psmc_status"] = psmc_status;
            d["tau_c"] = tau_c;
            d["theta_c"] = theta_c;
            d["reference_c"] = ref_c;
            return d;
          },
          py::arg("cmd"), py::arg("theta") = py::none(), py::arg("plant") = py::none(), py::arg("wall") = py::none(),
          "The whole joint over a command array (rad, one per T) in one C++ loop without the GIL: per row "
          "update_reference(cmd[k]) then N control() calls. Open loop: theta (rad), shape (n,) (the same angle "
          "for the N samples of a row) or (n, N). Closed loop: plant (a JointPlant, stepped with each torque; its dt "
          "should be Tc) and optionally wall (bool per row: plant.set_wall before the row). Returns a dict: the "
          "trajectory arrays of JointTrajectoryModifier.run, per row the last controller sample's tau (Nm), proxy "
          "(rad), theta (the last measured angle, rad), psmc_status (uint8), saturated (any of the row's samples), "
          "and per controller sample (n, N) arrays tau_c (Nm), theta_c and reference_c (the held reference, rad).")
      .def_property_readonly("config", &Controller::config)
      .def_property_readonly("trajectory", &Controller::trajectory, py::return_value_policy::copy,
                             "a copy of the trajectory modifier's state")
      .def_property_readonly("psmc", &Controller::psmc, py::return_value_policy::copy, "a copy of the PSMC state");
}

}  // namespace

void bind_control(py::module_& m) {
  bind_psmc(m);
  bind_plant(m);
  bind_joint_controller(m);
}

}  // namespace arms_python
