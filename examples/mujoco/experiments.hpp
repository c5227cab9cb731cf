// SPDX-License-Identifier: MIT
//! @file
//! The experiments of arms_sim (docs/simulation.md): each a scenario of the
//! motion generator (motion/generators.hpp) plus what the physics needs.
//! Adding one (the terrain experiments exp4, exp5, exp7) = one more builder here
//! and its name in kExperimentNames; the runner, the summary, the log and the
//! figures are shared.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "arms/motion.hpp"
#include "mujoco/experiment.hpp"

namespace arms::mujoco {

inline constexpr std::array<std::string_view, 2> kExperimentNames = {{"stand", "exp2"}};

//! stand: stand up on Arms 1-3 from the resting pose, hold 2 s, stand down.
inline bool build_stand(const RunOptions&, Experiment& e, std::string& error) {
  e.name = "stand";
  motion::StandParameters p;
  const motion::Generated g = motion::sequence({motion::stand_up(p), motion::stand_down(p)}, 2.0);
  if (!g.ok()) {
    error = "stand scenario: " + g.message;
    return false;
  }
  e.scenario = g.scenario;
  e.stance = p.stance;
  e.planned_min_height = p.stance.height;
  return true;
}

//! exp2 (the paper's Exp. 2): wheeled-legged walking forward (3 cycles), walking while turning right
//! (theta13 steered with the gait of Arms 2 and 3, 3 cycles at -0.25 rad/s), then wheeled driving on
//! the active and passive wheels with Arms 2 and 3 lifted (0.3 m/s, 2 s cruise). The parts join at
//! rest in the home posture (sequence() with no gap: the walk's last keyframe is the drive's first).
inline bool build_exp2(const RunOptions&, Experiment& e, std::string& error) {
  e.name = "exp2";
  motion::WalkParameters forward;
  motion::WalkParameters turn;
  turn.omega = -0.25;
  motion::DriveParameters drive;
  drive.v = 0.3;
  drive.cruise_time = 2.0;
  const motion::Generated g = motion::sequence({motion::walk(forward), motion::walk(turn), motion::drive(drive)}, 0.0);
  if (!g.ok()) {
    error = "exp2 scenario: " + g.message;
    return false;
  }
  e.scenario = g.scenario;
  e.stance = forward.stance;
  e.planned_min_height = forward.stance.height;
  return true;
}

//! Builds experiment `o.experiment`; false and `error` when unknown or its scenario fails.
inline bool build_experiment(const RunOptions& o, Experiment& e, std::string& error) {
  if (o.experiment == "stand") return build_stand(o, e, error);
  if (o.experiment == "exp2") return build_exp2(o, e, error);
  error = "unknown experiment '" + o.experiment + "'";
  return false;
}

}  // namespace arms::mujoco
