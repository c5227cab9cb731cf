// SPDX-License-Identifier: MIT
//! @file
//! The experiments of arms_sim (docs/simulation.md): each a scenario of the
//! motion generator (motion/generators.hpp) plus what the physics needs.
//! Adding one (the terrain experiments exp4, exp5, exp7) = one more builder here
//! and its name in kExperimentNames; the runner, the summary, the log and the
//! figures are shared.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <string_view>

#include "arms/motion.hpp"
#include "mujoco/experiment.hpp"

namespace arms::mujoco {

inline constexpr std::array<std::string_view, 3> kExperimentNames = {{"stand", "exp2", "exp3"}};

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

//! exp3 (the paper's Exp. 3): Arms 2, 3 and 4 take a bucket-sized free body (0.3 kg + --payload-kg,
//! 0.2 x 0.2 x 0.15 m) by squeezing it, contact friction only (no weld), then the robot drives forward
//! 0.15 m/s holding it. The feet (Arms 2 and 3) are commanded 1.5 cm inside the object's sides, so PSMC
//! presses until its torque saturates at F: the torque-bounded grasp. The object rests on a 3 cm block
//! (the generator's grasp height 11 cm above the ground is the object's centre plus 5 mm: the grasp lifts
//! it off the block), in front of the torso and behind the wheel. Carried: from the closed grasp (3 s)
//! to the release (10 s), the object's centre above 2 cm and within 0.15 m of the feet's midpoint.
inline bool build_exp3(const RunOptions& o, Experiment& e, std::string& error) {
  e.name = "exp3";
  motion::DriveGraspParameters p;
  const double half = 0.10, height = 0.15, block = 0.03;
  p.object = Eigen::Vector3d(0.20, 0.0, -0.14);
  p.half_width = half + e.model.foot_radius - 0.015;  // the foot spheres' centres 1.5 cm inside the sides
  p.opening = 0.04;
  const motion::Generated g = motion::drive_grasp(p);
  if (!g.ok()) {
    error = "exp3 scenario: " + g.message;
    return false;
  }
  e.scenario = g.scenario;
  e.stance = p.stance;
  e.planned_min_height = p.stance.height;
  const double mass = 0.3 + o.payload_kg;
  const double cz = block + 0.5 * height;  // resting on the block
  const double gx = p.object.x();          // ground frame = torso frame shifted by the home height at start
  char xml[1600];
  std::snprintf(xml, sizeof(xml),
                "<geom name=\"block\" type=\"box\" pos=\"%.6f 0 %.6f\" size=\"0.06 0.06 %.6f\" rgba=\"0.5 0.5 0.5 1\" "
                "contype=\"1\" conaffinity=\"3\"/>\n"
                "<body name=\"object\" pos=\"%.6f 0 %.6f\">\n<freejoint name=\"object\"/>\n"
                "<inertial pos=\"0 0 0\" mass=\"%.6f\" diaginertia=\"%.6g %.6g %.6g\"/>\n"
                "<geom name=\"object\" type=\"box\" size=\"%.6f %.6f %.6f\" rgba=\"0.2 0.6 0.3 1\" friction=\"0.8 0.005 0.0001\" "
                "contype=\"1\" conaffinity=\"3\" condim=\"4\"/>\n</body>\n",
                gx, 0.5 * block, 0.5 * block, gx, cz, mass, mass * (4 * half * half + height * height) / 12.0,
                mass * (4 * half * half + height * height) / 12.0, mass * 8 * half * half / 12.0, half, half, 0.5 * height);
  e.model.extra_worldbody = xml;
  e.has_object = true;
  e.object_body = "object";
  e.pickup_time = 1.0 + p.reach_time + p.grasp_time;  // lead-in + lift + close
  e.release_time = e.pickup_time + 2.0 * p.steer_time + 2.0 * p.ramp_time + p.cruise_time;
  e.holder_distance = [](World& w) { return (w.body_position("object") - 0.5 * (w.site(1) + w.site(2))).norm(); };
  return true;
}

//! Builds experiment `o.experiment`; false and `error` when unknown or its scenario fails.
inline bool build_experiment(const RunOptions& o, Experiment& e, std::string& error) {
  if (o.experiment == "stand") return build_stand(o, e, error);
  if (o.experiment == "exp2") return build_exp2(o, e, error);
  if (o.experiment == "exp3") return build_exp3(o, e, error);
  error = "unknown experiment '" + o.experiment + "'";
  return false;
}

}  // namespace arms::mujoco
