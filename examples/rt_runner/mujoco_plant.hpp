// SPDX-License-Identifier: MIT
//! @file
//! arms_rt_runner's `--backend mujoco`: the whole robot of arms_sim (examples/mujoco) behind the
//! drivers' Board, driven by the runner's real-time threads instead of arms_sim's loop.
//!
//! The same model, start and robot parameters as arms_sim's runs (mujoco::Runner::setup and
//! mujoco::Experiment's defaults): the MJCF generated from the library's parameters, the
//! scenario's first command through the arms' IK from the nominal branch, the torso level, the
//! feet's commands raised by their sphere radius, Arm 1's PSMC gains for the load it carries
//! (docs/simulation.md). What differs is the pacing: MujocoBackend advances the physics by
//! Tc = 0.25 ms in every torque write, so the simulation advances exactly one Tc per servo
//! sample that runs, inside the servo thread's board I/O; the servo thread runs on the wall
//! clock. A skipped servo deadline (an overrun) is a Tc the physics does not advance while the
//! trajectory thread goes on: the reference gets ahead of the robot, as on the mock.
//!
//! No lead-in: the run starts at the scenario's first sample, with the torso placed so that its
//! lowest contact (a foot, Arm 1's wheel or the passive wheels, torso level) touches the ground.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "mujoco/experiment.hpp"
#include "mujoco/mujoco_backend.hpp"

namespace arms_rt {

//! The MuJoCo plant of run<Plant>() (see MockPlant in arms_rt_runner.cpp for what a plant is).
class MujocoPlant {
 public:
  using Board = arms::mujoco::MujocoBoard<double>;
  using Command = arms::robot::RobotCommand<double>;

  explicit MujocoPlant(const arms::motion::Scenario& scenario)
      : runner_(arms::mujoco::RunOptions{}, experiment(scenario)),
        board_(arms::drivers::arms_default_channels<double>(), arms::mujoco::BackendConfig{&runner_.world(), 1}) {
    if (!runner_.setup(error_)) {
      if (error_.empty()) error_ = "the model could not be set up";
      return;
    }
    for (std::size_t j = 0; j < arms::robot::kJointCount; ++j) home_[j] = runner_.world().motor_angle(j);
    start_height_ = runner_.world().torso_position().z();
    min_height_ = start_height_;
    // A watchdog trip from its own thread writes the zero-torque words itself, which here steps
    // the physics: a race on MuJoCo's data if the servo thread is inside a step at the same time.
    // Board lets the stopping thread go ahead without the I/O token after stop_wait_ns (1 ms by
    // default, for motors that must stop); with nothing physical to protect, wait long enough
    // that the servo thread always finishes its step first (a step takes well under 1 ms).
    board_.set_stop_wait_ns(100'000'000);
  }

  //! nullptr, or why the model or the start posture could not be set up.
  [[nodiscard]] const char* setup_error() const noexcept { return error_.empty() ? nullptr : error_.c_str(); }
  [[nodiscard]] Board& board() noexcept { return board_; }
  //! The motor angles the model starts in (the counters are homed to them).
  [[nodiscard]] const std::array<double, arms::robot::kJointCount>& home() const noexcept { return home_; }

  //! arms_sim's robot parameters: the library's, with the PSMC gains of the motors whose
  //! feed-forward inertia Experiment::psmc_inertia sets re-tuned (tune_psmc at the default
  //! bandwidth, F unchanged), as mujoco::Runner::run does.
  [[nodiscard]] arms::robot::RobotParameters<double> parameters() const {
    arms::robot::RobotParameters<double> p = arms::robot::arms_robot<double>();
    const arms::mujoco::Experiment defaults;
    for (std::size_t j = 0; j < arms::robot::kJointCount; ++j) {
      if (defaults.psmc_inertia[j] > 0.0) {
        p.joints[j].gains = arms::tune_psmc(defaults.psmc_inertia[j], arms::robot::kDefaultBandwidth, 0.0,
                                            p.joints[j].gains.F);
      }
    }
    return p;
  }

  //! The scenario's command as the model needs it: the feet raised by their sphere radius
  //! (trajectory thread; a copy, no allocation).
  [[nodiscard]] Command command(const Command& c) const noexcept { return runner_.adjust(c); }

  //! After each torque write (servo thread, the only one touching the model then): the torso's
  //! tilt, height and contact with the ground. Bounded: a loop over MuJoCo's contacts.
  void observe() noexcept {
    const arms::mujoco::World& w = runner_.world();
    const Eigen::Vector3d p = w.torso_position();
    const double tilt = arms::mujoco::detail::tilt_of(w.torso_orientation()) * 180.0 / arms::mujoco::Runner::kPi;
    if (!std::isfinite(p.z()) || !std::isfinite(tilt)) {
      diverged_ = true;
    } else {
      max_tilt_deg_ = std::max(max_tilt_deg_, tilt);
      min_height_ = std::min(min_height_, p.z());
      max_height_ = std::max(max_height_, p.z());
    }
    if (w.torso_on_ground()) on_ground_ = true;
    sim_time_ = w.time();
  }

  //! arms_sim's fall criterion: tilt over 20 deg, the torso below half its start height or
  //! touching the ground, or the simulation diverged.
  [[nodiscard]] bool fell() const noexcept {
    return diverged_ || on_ground_ || max_tilt_deg_ > 20.0 || min_height_ < 0.5 * start_height_;
  }

  //! The summary line: "robot: standing (...)" or "robot: fell (...)".
  void print() const {
    std::printf("robot: %s (largest tilt %.2f deg, torso height %.3f to %.3f m, %.3f m at the start, %s; %.4f s "
                "simulated)\n",
                fell() ? "fell" : "standing", max_tilt_deg_, min_height_, std::max(max_height_, min_height_),
                start_height_,
                diverged_ ? "the simulation diverged" : on_ground_ ? "the torso touched the ground"
                                                                   : "the torso never touched the ground",
                sim_time_);
  }

 private:
  static arms::mujoco::Experiment experiment(const arms::motion::Scenario& scenario) {
    arms::mujoco::Experiment e;
    e.name = "arms_rt_runner";
    e.scenario = scenario;
    e.lead_in = 0.0;
    // The torso level at the height where its lowest contact touches the ground: the feet (their
    // spheres' bottoms at the kinematic foot points once raised), Arm 1's wheel (a wheel radius
    // below its centre), the passive wheels (their axle and radius).
    arms::motion::Samplerd sampler(scenario);
    const Command c = sampler.sample(scenario.start_time()).command;
    const double wheel_radius = arms::robot::arms_whole_body<double>().arm1.wheel_radius;
    const arms::robot::PassiveWheels passive = arms::robot::arms_mass_properties().passive;
    e.stance.height = std::max({-c.arm2.z(), -c.arm3.z(), wheel_radius - c.arm1.position.z(), passive.radius - passive.axle_z});
    e.planned_min_height = e.stance.height;
    return e;
  }

  arms::mujoco::Runner runner_;
  Board board_;
  std::string error_;
  std::array<double, arms::robot::kJointCount> home_{};
  double start_height_ = 0.0, min_height_ = 0.0, max_height_ = 0.0, max_tilt_deg_ = 0.0, sim_time_ = 0.0;
  bool on_ground_ = false, diverged_ = false;
};

}  // namespace arms_rt
