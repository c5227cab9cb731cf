// SPDX-License-Identifier: MIT
//! @file
//! The closed loop of arms_sim: a scenario of the motion generator -> the
//! library's RobotController (IK, trajectory modification, PSMC) -> the drivers'
//! Board -> the MuJoCo backend -> the whole robot's physics, and the measures
//! of a run (summary.json's keys, docs/simulation.md).
//!
//! Timing: one trajectory period T = 0.5 ms per RobotController::update(), two
//! servo periods Tc = 0.25 ms per update (Board::read -> control -> Board::write,
//! one physics advance of Tc per write).
//!
//! An experiment (experiments.hpp) is a scenario plus what the physics needs
//! beyond it: objects in the world, the planned torso path, what counts as
//! carrying the object, and a hook called every trajectory period (a gripper
//! that closes at the grasp instant).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "arms/io.hpp"
#include "arms/kinematics.hpp"
#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "drivers/board.hpp"
#include "mujoco/arms_model.hpp"
#include "mujoco/mujoco_backend.hpp"
#include "mujoco/world.hpp"

namespace arms::mujoco {

//! The options of one run (arms_sim's command line).
struct RunOptions {
  std::string experiment = "stand";
  std::string output_dir;
  double duration = -1.0;  ///< s; < 0: the whole scenario
  double mass_scale = 1.0;
  double payload_kg = 0.0;
  double friction = 0.8;
  bool paper_mode = false;  ///< --trajectory-mode paper (default no-overshoot)
  std::uint64_t seed = 1;
  bool render = true;
  //! exp4's incline, deg (NaN: its default, 10; arms_sim refuses it for the other experiments).
  double slope_deg = std::numeric_limits<double>::quiet_NaN();
  //! exp7's step height, mm (NaN: its default, 80; arms_sim refuses it for the other experiments).
  double step_mm = std::numeric_limits<double>::quiet_NaN();
  //! exp5's block layout seed (< 0: its default, 1) and tallest block, mm (NaN: its default, 50).
  std::int64_t block_seed = -1;
  double block_height_mm = std::numeric_limits<double>::quiet_NaN();
};

//! A planned torso pose in the ground plane at time t.
struct PlannedPose {
  double t = 0.0, x = 0.0, y = 0.0, yaw = 0.0;
};

//! What one experiment is (experiments.hpp builds it).
struct Experiment {
  std::string name;
  motion::Scenario scenario;
  motion::Stance stance{};          ///< the home posture the scenario starts from
  double planned_min_height = 0.25;  ///< the lowest planned torso height, m (a fall: below half of it)
  Eigen::Vector3d start_offset = Eigen::Vector3d::Zero();  ///< the torso's start position off the plan, m (--seed)
  double camera_azimuth = 135.0;     ///< deg, the filmstrip's view (135: from the front right)
  double lead_in = 1.0;              ///< s at rest in the first keyframe before the scenario (settling on the contacts)
  ModelOptions model{};              ///< objects, gripper, ...
  std::vector<PlannedPose> planned;  ///< the planned torso path (filled by plan_path() when empty)
  bool has_object = false;
  double pickup_time = 0.0;          ///< s (run time, lead-in included): from here on the object must be carried
  double release_time = 1e9;         ///< s (run time): the scenario puts the object down here (not judged after)
  std::string object_body;           ///< the object's body name
  //! Called every trajectory period before the update (t in s): e.g. a weld switched on.
  std::function<void(World&, double)> hook;
  //! Feedback from simulated sensors onto the sampled command (t in s, run time), called every trajectory
  //! period after the scenario is sampled and before the controller's update: e.g. exp3's and exp4's wheel
  //! angle closed on a pose estimate (experiments.hpp). The controller's trajectory modification keeps
  //! the corrected reference within the joints' limits, as for any command.
  std::function<void(World&, double, robot::RobotCommand<double>&)> feedback;
  //! The object's distance to the arms that hold it is within reach (m): the carried criterion.
  double reach_tolerance = 0.15;
  std::function<double(World&)> holder_distance;  ///< distance from the object to its holder(s), m
  //! PSMC's feed-forward inertia M per motor, kg m^2 (0: the library default robot::kArmsJoints[j].inertia);
  //! the gains are re-tuned with tune_psmc() at the default bandwidth, F unchanged (docs/simulation.md).
  //! Default: Arm 1's theta11 and theta12 at 0.2 kg m^2 instead of the library's 0.05 (what the physics
  //! showed: Arm 1 carries the front of the torso, the wheel's share of the weight, about 6 kg at a
  //! 0.18 m lever = 0.2 kg m^2; with M = 0.05 the loop's damping is too low for that load and Arm 1
  //! rings in a +-30 mrad, 3 Hz limit cycle while driving, theta11 up to 92 % of F).
  std::array<double, robot::kJointCount> psmc_inertia{{0.2, 0.2}};
  //! The terrain (summary.json's `terrain`): "flat", or what the terrain experiments build, with their options.
  std::string terrain = "flat";
  //! Terrain criteria in the course frame (x along the course from the torso's start, m; NaN: none):
  //! the torso must get to x >= reach_x at some time (the top of a slope) and end at x <= end_x_max
  //! (back at the bottom).
  double reach_x = std::numeric_limits<double>::quiet_NaN();
  double end_x_max = std::numeric_limits<double>::quiet_NaN();
};

//! Everything summary.json reports (the keys of docs/simulation.md, in order).
struct Summary {
  std::string experiment;
  double sim_time_s = 0.0, real_time_factor = 0.0;
  bool passed = false, fell = false;
  double planned_distance_m = 0.0, distance_m = 0.0, planned_heading_change_deg = 0.0, heading_change_deg = 0.0;
  double max_tilt_deg = 0.0, min_torso_height_m = 0.0;
  std::optional<bool> object_carried;
  std::optional<double> object_min_height_m;
  double rms_tracking_error_rad = 0.0, max_tracking_error_rad = 0.0, torque_saturation_fraction = 0.0;
  long reference_limit_violations = 0, torque_limit_violations = 0;
  std::uint32_t fault_bits = 0;
  double controller_ns_median = 0.0;
  std::string terrain = "flat";  ///< Experiment::terrain
  //! How far along the planned course the torso got, m: the arc length of the planned torso path up to
  //! the planned point the torso was last matched to (CourseTracker).
  double progress_m = 0.0;
  // Not in summary.json (the log and the docs use them).
  double max_torque_fraction[robot::kJointCount] = {};
  bool torso_touched_ground = false;
  bool setup_failed = false;  ///< the board or the controller could not be set up (arms_sim exits 1)
  std::string why_failed;
  std::vector<std::pair<double, std::size_t>> saturations;  ///< the first 64 (time, motor) at |tau| = F
};

//! The planned torso path of a scenario: the tricycle (robot/tricycle.hpp) integrated from the sampled
//! steering (a1h, level torso) and wheel rate, starting at the origin heading along x.
inline std::vector<PlannedPose> plan_path(const motion::Scenario& scenario, const motion::RobotModel& model,
                                          const motion::Stance& stance, double dt = 0.005) {
  const robot::Tricycle<double> tricycle(model.tricycle_for(stance.wheel_x, 0.0));
  motion::Samplerd sampler(scenario);
  std::vector<PlannedPose> out;
  double ax = model.passive_axle_x, ay = 0.0, yaw = 0.0;  // the axle midpoint A, ground frame
  const double t0 = scenario.start_time(), t1 = scenario.end_time();
  for (double t = t0;; t += dt) {
    const auto s = sampler.sample(t);
    PlannedPose p;
    p.t = t - t0;
    p.x = ax - model.passive_axle_x * std::cos(yaw);
    p.y = ay - model.passive_axle_x * std::sin(yaw);
    p.yaw = yaw;
    out.push_back(p);
    if (t >= t1) break;
    // Midpoint rule on the twist of the passive axle.
    const auto s2 = sampler.sample_const(t + 0.5 * dt);
    const robot::BodyTwist<double> tw = tricycle.forward(s2.command.arm1.heading, s2.wheel_rate);
    const double ym = yaw + 0.5 * dt * tw.omega;
    ax += dt * tw.v * std::cos(ym);
    ay += dt * tw.v * std::sin(ym);
    yaw += dt * tw.omega;
    (void)s;
  }
  return out;
}

//! Progress along a planned path: the path resampled every `spacing` m of arc length (the plan's stops
//! collapse to one point), and the torso matched, forwards only, to the nearest point at most `window` m
//! of arc ahead of its last match (ties: the nearer in arc length). So a course that comes back on itself
//! (up a slope and down again) is followed leg by leg: the far leg is out of the window until the torso
//! gets near the turn. A torso that turns back short of the plan's turn by d is still followed onto the
//! way back when 2 d < window (the way back's points level with it are 2 d of arc ahead); the default
//! 0.2 m window takes a turn-back up to 10 cm short (open-loop runs lag their plan by a few cm at a turn:
//! a 3 cm window lost them there for good). The progress is exact to within the spacing, and to within
//! the window near a turn-back (within window / 2 + spacing of it the torso may be matched to the way
//! back early).
class CourseTracker {
 public:
  explicit CourseTracker(const std::vector<PlannedPose>& planned, double spacing = 0.005, double window = 0.2)
      : window_(window) {
    double s = 0.0;
    for (std::size_t i = 0; i < planned.size(); ++i) {
      if (i > 0) s += std::hypot(planned[i].x - planned[i - 1].x, planned[i].y - planned[i - 1].y);
      if (points_.empty() || s - points_.back().s >= spacing) points_.push_back({planned[i].x, planned[i].y, s});
    }
    if (!planned.empty() && s > points_.back().s) points_.push_back({planned.back().x, planned.back().y, s});
    if (points_.empty()) points_.push_back({0.0, 0.0, 0.0});
  }
  void update(double x, double y) noexcept {
    std::size_t best = i_;
    double d_best = std::hypot(x - points_[i_].x, y - points_[i_].y);
    for (std::size_t j = i_ + 1; j < points_.size() && points_[j].s <= points_[i_].s + window_; ++j) {
      const double d = std::hypot(x - points_[j].x, y - points_[j].y);
      if (d < d_best) {
        d_best = d;
        best = j;
      }
    }
    i_ = best;
  }
  [[nodiscard]] double progress() const noexcept { return points_[i_].s; }
  [[nodiscard]] double length() const noexcept { return points_.back().s; }

 private:
  struct Point {
    double x, y, s;
  };
  std::vector<Point> points_;
  std::size_t i_ = 0;
  double window_;
};

namespace detail {
inline double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}
inline double tilt_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}
inline double wrap(double a) { return std::remainder(a, 2.0 * 3.14159265358979323846); }
}  // namespace detail

//! One closed-loop run. Returns false (and `error`) when the model or the controller cannot be set up.
//! `log` receives one CSV row every `log_every` trajectory periods (the header first).
class Runner {
 public:
  static constexpr double kPi = 3.14159265358979323846;

  Runner(const RunOptions& options, Experiment experiment) : o_(options), e_(std::move(experiment)) {}

  //! The MJCF of this run (also written to DIR/arms.xml by arms_sim).
  [[nodiscard]] std::string mjcf() const {
    ModelOptions m = e_.model;
    m.friction = o_.friction;
    m.mass_scale = o_.mass_scale;
    return arms_mjcf(body_, robot::arms_mass_properties(body_), m, e_.stance.height);
  }

  bool setup(std::string& error) {
    if (!world_.load(mjcf(), error)) return false;
    if (e_.planned.empty()) e_.planned = plan_path(e_.scenario, motion::RobotModel{}, e_.stance);
    for (PlannedPose& pp : e_.planned) pp.t += e_.lead_in;
    if (e_.lead_in > 0.0) e_.planned.insert(e_.planned.begin(), PlannedPose{0.0, e_.planned.front().x, e_.planned.front().y, e_.planned.front().yaw});
    // Start: the scenario's first command through the arms' IK from the nominal branch, the torso level
    // at the home height, the springs relaxed.
    motion::Samplerd sampler(e_.scenario);
    const robot::RobotCommand<double> c0 = adjust(sampler.sample(e_.scenario.start_time()).command);
    const auto nominal = motion::nominal_joints();
    const kinematics::WheelArmd a1(body_.arm1);
    const kinematics::LegArmd a2(body_.arm2), a3(body_.arm3);
    const kinematics::PanTiltArmd a4(body_.arm4);
    const auto q1 = a1.ik(c0.arm1, nominal.segment<3>(0));
    const auto q2 = a2.ik(c0.arm2, nominal.segment<3>(3));
    const auto q3 = a3.ik(c0.arm3, nominal.segment<3>(6));
    const auto q4 = a4.ik(c0.arm4, nominal.segment<2>(9));
    if (q1.status != kinematics::IkStatus::kOk || q2.status != kinematics::IkStatus::kOk ||
        q3.status != kinematics::IkStatus::kOk || q4.status != kinematics::IkStatus::kOk) {
      error = "the scenario's first command is not reachable";
      return false;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      world_.set_motor_angle(i, q1.q[static_cast<Eigen::Index>(i)]);
      world_.set_motor_angle(3 + i, q2.q[static_cast<Eigen::Index>(i)]);
      world_.set_motor_angle(6 + i, q3.q[static_cast<Eigen::Index>(i)]);
    }
    world_.set_motor_angle(9, q4.q[0]);
    world_.set_motor_angle(10, q4.q[1]);
    world_.set_motor_angle(11, c0.wheel_angle);
    // On the floor (course frame = the floor's frame: an incline's start pose is the level one turned with it).
    const Eigen::Matrix3d& rg = e_.model.floor_rotation;
    world_.set_torso(rg * (Eigen::Vector3d(0.0, 0.0, e_.stance.height) + e_.start_offset), Eigen::Quaterniond(rg));
    world_.forward();
    start_height_ = e_.stance.height;
    return true;
  }

  [[nodiscard]] World& world() noexcept { return world_; }
  [[nodiscard]] const Experiment& experiment() const noexcept { return e_; }

  //! The feet are spheres centred on the kinematic foot point (arms_model.hpp): raise their commands
  //! by the radius so that the sphere, not its centre, touches the planned ground point.
  [[nodiscard]] robot::RobotCommand<double> adjust(robot::RobotCommand<double> c) const noexcept {
    c.arm2.z() += e_.model.foot_radius;
    c.arm3.z() += e_.model.foot_radius;
    return c;
  }

  //! Runs the loop. `frame` (optional) is called every `frame_every` trajectory periods (rendering).
  Summary run(std::FILE* log, int log_every, const std::function<void(World&, double)>& frame = {},
              double frame_every_s = 1e9) {
    Summary s;
    s.experiment = e_.name;
    s.saturations.reserve(64);  // the loop does not allocate
    drivers::ChannelArray<double> channels = drivers::arms_default_channels<double>();
    MujocoBoard<double> board(channels, BackendConfig{&world_, 1});
    if (board.open() != drivers::BoardStatus::kOk) {
      s.why_failed = "the MuJoCo board could not be opened";
      s.setup_failed = true;
      return s;
    }
    drivers::JointReading<double> reading;
    (void)board.read(reading);
    robot::RobotParameters<double> p = robot::arms_robot<double>();
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      if (e_.psmc_inertia[j] > 0.0) {
        p.joints[j].gains = tune_psmc(e_.psmc_inertia[j], robot::kDefaultBandwidth, 0.0, p.joints[j].gains.F);
      }
    }
    if (o_.paper_mode) {
      for (auto& j : p.joints) j.mode = TrajectoryMode::kPaper;
    }
    robot::RobotController<double> controller(p, reading.angle);
    if (!controller.config().ok()) {
      s.why_failed = std::string("controller: ") + robot::to_string(controller.config().error);
      s.setup_failed = true;
      return s;
    }
    (void)board.enable();
    motion::SamplerOptions so;
    so.initial_wheel_angle = 0.0;
    motion::Samplerd sampler(e_.scenario, so);
    const double t_start = e_.scenario.start_time() - e_.lead_in;
    double t_end = e_.scenario.end_time() - t_start;
    if (o_.duration >= 0.0) t_end = std::min(t_end, o_.duration);
    const double T = p.trajectory_period();
    const long periods = static_cast<long>(std::llround(t_end / T));
    std::vector<std::int64_t> cost;
    cost.reserve(static_cast<std::size_t>(periods));
    // Every torso measure is taken in the course frame (the floor's: on an incline, height above it, tilt
    // from its normal, distance along it).
    const Eigen::Matrix3d rg_t = e_.model.floor_rotation.transpose();
    const Eigen::Quaterniond qg_t(rg_t);
    const Eigen::Vector3d p0 = rg_t * world_.torso_position();
    const double yaw0 = detail::yaw_of(qg_t * world_.torso_orientation());
    CourseTracker course(e_.planned);
    double max_x = -1e9;
    double yaw_prev = yaw0, yaw_unwrapped = 0.0;
    double err2 = 0.0;
    long err_n = 0, sat = 0, sat_n = 0;
    double object_min = 1e9;
    bool carried = true;
    std::array<double, robot::kJointCount> prev_ref{}, prev_vel{};
    bool have_prev = false, have_vel = false;
    s.min_torso_height_m = 1e9;
    if (log != nullptr) write_header(log);
    robot::ServoOutput<double> out;
    const auto wall0 = std::chrono::steady_clock::now();
    double next_frame = 0.0;
    double render_s = 0.0;  // rendering is not part of the real-time factor
    for (long k = 0; k < periods; ++k) {
      const double t = static_cast<double>(k) * T;
      if (e_.hook) e_.hook(world_, t);
      if (frame && t >= next_frame) {
        const auto r0 = std::chrono::steady_clock::now();
        frame(world_, t);
        render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
        next_frame += frame_every_s;
      }
      robot::RobotCommand<double> command = adjust(sampler.sample(t_start + t).command);
      if (e_.feedback) e_.feedback(world_, t, command);
      const auto c0 = std::chrono::steady_clock::now();
      const robot::ReferenceFrame<double>& ref = controller.update(command);
      std::int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - c0).count();
      // (I1)-(I3) on the trajectory-rate reference: angle limits, velocity and acceleration limits.
      bool violated = false;
      for (std::size_t j = 0; j < robot::kJointCount; ++j) {
        const JointLimits<double>& l = p.joints[j].limits;
        const double r = ref.current[j];
        const double tol = 1e-9;
        if (r < l.angle_min - tol || r > l.angle_max + tol) violated = true;
        if (have_prev) {
          const double v = (r - prev_ref[j]) / T;
          if (v < l.velocity_min * (1 + tol) - tol || v > l.velocity_max * (1 + tol) + tol) violated = true;
          if (have_vel) {
            const double a = (v - prev_vel[j]) / T;
            if (a < l.acceleration_min * (1 + 1e-6) - 1e-6 || a > l.acceleration_max * (1 + 1e-6) + 1e-6) violated = true;
          }
          prev_vel[j] = v;
        }
        prev_ref[j] = r;
      }
      have_vel = have_prev;
      have_prev = true;
      if (violated) ++s.reference_limit_violations;
      for (int n = 0; n < p.decimation; ++n) {
        (void)board.read(reading);
        const auto c1 = std::chrono::steady_clock::now();
        controller.control(reading.angle, out);
        ns += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - c1).count();
        (void)board.write(out.tau);
        s.fault_bits |= out.any;
        bool tl = false;
        for (std::size_t j = 0; j < robot::kJointCount; ++j) {
          const double f = p.joints[j].gains.F;
          const double a = std::fabs(out.tau[j]);
          if (a > f * (1 + 1e-12)) tl = true;
          if (a >= f * (1 - 1e-9)) {
            ++sat;
            if (s.saturations.size() < 64) s.saturations.push_back({t, j});
          }
          ++sat_n;
          s.max_torque_fraction[j] = std::max(s.max_torque_fraction[j], a / robot::kArmsJoints[j].limits.torque_max);
          const double e = world_.motor_angle(j) - out.reference[j];
          err2 += e * e;
          ++err_n;
          s.max_tracking_error_rad = std::max(s.max_tracking_error_rad, std::fabs(e));
        }
        if (tl) ++s.torque_limit_violations;
      }
      cost.push_back(ns);
      // Torso measures.
      const Eigen::Quaterniond q = qg_t * world_.torso_orientation();
      const Eigen::Vector3d pos = rg_t * world_.torso_position();
      course.update(pos.x() - p0.x(), pos.y() - p0.y());
      max_x = std::max(max_x, pos.x() - p0.x());
      const double yaw = detail::yaw_of(q);
      yaw_unwrapped += detail::wrap(yaw - yaw_prev);
      yaw_prev = yaw;
      const double tilt = detail::tilt_of(q) * 180.0 / kPi;
      s.max_tilt_deg = std::max(s.max_tilt_deg, tilt);
      s.min_torso_height_m = std::min(s.min_torso_height_m, pos.z());
      if (world_.torso_on_ground()) s.torso_touched_ground = true;
      if (e_.has_object && t >= e_.pickup_time && t <= e_.release_time) {
        const double z = world_.body_position(e_.object_body.c_str()).z();
        object_min = std::min(object_min, z);
        if (z < 0.02) carried = false;
        if (e_.holder_distance && e_.holder_distance(world_) > e_.reach_tolerance) carried = false;
      }
      if (log != nullptr && k % log_every == 0) write_row(log, t, pos, q, ref, out);
      if (!std::isfinite(pos.z()) || pos.z() < -1.0) {
        s.why_failed = "the simulation diverged";
        break;
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() - render_s;
    (void)board.disable();
    s.sim_time_s = static_cast<double>(cost.size()) * T;
    s.real_time_factor = wall > 0.0 ? s.sim_time_s / wall : 0.0;
    if (!cost.empty()) {
      std::vector<std::int64_t> c = cost;
      std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
      s.controller_ns_median = static_cast<double>(c[c.size() / 2]);
    }
    s.rms_tracking_error_rad = err_n > 0 ? std::sqrt(err2 / static_cast<double>(err_n)) : 0.0;
    s.torque_saturation_fraction = sat_n > 0 ? static_cast<double>(sat) / static_cast<double>(sat_n) : 0.0;
    const Eigen::Vector3d p1 = rg_t * world_.torso_position();
    s.terrain = e_.terrain;
    s.progress_m = course.progress();
    s.distance_m = std::hypot(p1.x() - p0.x(), p1.y() - p0.y());
    s.heading_change_deg = yaw_unwrapped * 180.0 / kPi;
    // The plan at the same time (the run may be cut short).
    const PlannedPose* end = &e_.planned.front();
    double planned_max_x = -1e9;  // course criteria only for what the plan does within the simulated time
    for (const PlannedPose& pp : e_.planned) {
      if (pp.t <= s.sim_time_s + 1e-9) {
        end = &pp;
        planned_max_x = std::max(planned_max_x, pp.x - e_.planned.front().x);
      }
    }
    s.planned_distance_m = std::hypot(end->x - e_.planned.front().x, end->y - e_.planned.front().y);
    s.planned_heading_change_deg = (end->yaw - e_.planned.front().yaw) * 180.0 / kPi;
    if (e_.has_object) {
      s.object_carried = carried && s.sim_time_s >= e_.pickup_time;
      s.object_min_height_m = object_min < 1e8 ? object_min : 0.0;
    }
    s.fell = s.max_tilt_deg > 20.0 || s.min_torso_height_m < 0.5 * e_.planned_min_height || s.torso_touched_ground ||
             !s.why_failed.empty();
    const double distance_tolerance = std::max(0.15 * s.planned_distance_m, 0.02);
    std::string why;
    if (s.fell) why += "fell; ";
    if (std::fabs(s.distance_m - s.planned_distance_m) > distance_tolerance) why += "distance off the plan; ";
    if (std::fabs(s.heading_change_deg - s.planned_heading_change_deg) > 10.0) why += "heading off the plan; ";
    if (e_.has_object && !s.object_carried.value_or(false)) why += "object not carried; ";
    if (s.reference_limit_violations != 0) why += "reference limit violations; ";
    if (s.torque_limit_violations != 0) why += "torque limit violations; ";
    const bool reach_planned = std::isfinite(e_.reach_x) && planned_max_x >= e_.reach_x;
    const bool end_planned = std::isfinite(e_.end_x_max) && end->x - e_.planned.front().x <= e_.end_x_max;
    if (reach_planned && !(max_x >= e_.reach_x)) why += "did not reach the far point of the course; ";
    if (reach_planned && end_planned && !(p1.x() - p0.x() <= e_.end_x_max)) why += "did not come back; ";
    s.passed = why.empty();
    if (s.why_failed.empty()) s.why_failed = why;
    return s;
  }

 private:
  static void write_header(std::FILE* f) {
    std::fprintf(f, "t,x,y,z,roll,pitch,yaw,planned_x,planned_y,object_x,object_y,object_z");
    for (const char* n : kMotorJointNames) std::fprintf(f, ",ref_%s,angle_%s,tau_%s", n, n, n);
    std::fprintf(f, "\n");
  }
  void write_row(std::FILE* f, double t, const Eigen::Vector3d& pos, const Eigen::Quaterniond& q,
                 const robot::ReferenceFrame<double>& ref, const robot::ServoOutput<double>& out) {
    const Eigen::Matrix3d r = q.toRotationMatrix();
    const double roll = std::atan2(r(2, 1), r(2, 2)), pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
    const double yaw = std::atan2(r(1, 0), r(0, 0));
    while (plan_i_ + 1 < e_.planned.size() && e_.planned[plan_i_ + 1].t <= t) ++plan_i_;
    const Eigen::Vector3d obj = e_.has_object ? world_.body_position(e_.object_body.c_str()) : Eigen::Vector3d::Zero();
    std::fprintf(f, "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", t, pos.x(), pos.y(), pos.z(), roll,
                 pitch, yaw, e_.planned[plan_i_].x, e_.planned[plan_i_].y, obj.x(), obj.y(), obj.z());
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      std::fprintf(f, ",%.6f,%.6f,%.4f", ref.current[j], world_.motor_angle(j), out.tau[j]);
    }
    std::fprintf(f, "\n");
  }

  RunOptions o_;
  Experiment e_;
  kinematics::WholeBodyParameters<double> body_ = robot::arms_whole_body<double>();
  World world_;
  double start_height_ = 0.25;
  std::size_t plan_i_ = 0;
};

}  // namespace arms::mujoco
