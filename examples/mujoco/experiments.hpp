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

inline constexpr std::array<std::string_view, 1> kExperimentNames = {{"stand"}};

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

//! Builds experiment `o.experiment`; false and `error` when unknown or its scenario fails.
inline bool build_experiment(const RunOptions& o, Experiment& e, std::string& error) {
  if (o.experiment == "stand") return build_stand(o, e, error);
  error = "unknown experiment '" + o.experiment + "'";
  return false;
}

}  // namespace arms::mujoco
