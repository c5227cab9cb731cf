// SPDX-License-Identifier: MIT
// The generated MuJoCo model against the library: MuJoCo's forward kinematics (its own body-tree
// composition of the MJCF's positions, quaternions and joint axes) must equal the arms' closed-form
// fk() for random in-limit joint angles, and MuJoCo's centre of mass the library's centre_of_mass().
// The oracle is MuJoCo's, written independently of this library. Also: an inclined floor is where
// ModelOptions::floor_rotation puts it, CourseTracker's progress along out-and-back courses, exp3's and exp4's
// slip compensation on a plant that slips, exp4's friction check's load share against MuJoCo's contact
// forces, and the load its legs carry where that friction is not there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <random>
#include <string>

#include "arms/kinematics.hpp"
#include "arms/robot.hpp"
#include "mujoco/arms_model.hpp"
#include "mujoco/experiment.hpp"
#include "mujoco/experiments.hpp"
#include "mujoco/world.hpp"
#include "support/test_config.hpp"

namespace {

using arms::kinematics::WholeBodyParameters;

// A tilted, sign-flipped, offset geometry: the generator must follow every parameter.
WholeBodyParameters<double> odd_geometry() {
  WholeBodyParameters<double> b = arms::robot::arms_whole_body<double>();
  b.arm1.mount_rotation = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                          Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  b.arm1.axis_sign = {-1.0, 1.0, -1.0};
  b.arm1.zero_offset = {0.1, -0.2, 0.3};
  b.arm1.lateral_offset = 0.02;
  b.arm2.mount_rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  b.arm2.axis_sign = {1.0, -1.0, -1.0};
  b.arm2.zero_offset = {-0.05, 0.15, 0.2};
  b.arm3 = arms::kinematics::mirrored(b.arm2);
  b.arm4.mount_rotation = Eigen::AngleAxisd(-0.25, Eigen::Vector3d::UnitX()).toRotationMatrix();
  b.arm4.axis_sign = {-1.0, -1.0};
  b.arm4.zero_offset = {0.4, -0.3};
  return b;
}

void check_geometry(const WholeBodyParameters<double>& body, std::uint64_t seed) {
  const arms::robot::MassProperties masses = arms::robot::arms_mass_properties(body);
  arms::mujoco::ModelOptions options;
  arms::mujoco::World world;
  std::string error;
  ASSERT_TRUE(world.load(arms::mujoco::arms_mjcf(body, masses, options, 0.0), error)) << error;
  const arms::kinematics::WheelArmd arm1(body.arm1);
  const arms::kinematics::LegArmd arm2(body.arm2), arm3(body.arm3);
  const arms::kinematics::PanTiltArmd arm4(body.arm4);
  std::mt19937_64 rng(seed);
  double worst = 0.0, worst_com = 0.0;
  const long n = arms::test::scaled(2000);
  for (long i = 0; i < n; ++i) {
    Eigen::Matrix<double, 11, 1> q;
    for (std::size_t j = 0; j < 11; ++j) {
      const auto& l = arms::robot::kArmsJoints[j].limits;
      q[static_cast<Eigen::Index>(j)] = std::uniform_real_distribution<double>(l.angle_min, l.angle_max)(rng);
      world.set_motor_angle(j, q[static_cast<Eigen::Index>(j)]);
    }
    world.set_motor_angle(11, std::uniform_real_distribution<double>(-10.0, 10.0)(rng));
    world.set_torso(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    mj_kinematics(world.model(), world.data());
    mj_comPos(world.model(), world.data());
    const Eigen::Vector3d expected[4] = {arm1.fk(q.segment<3>(0)).position, arm2.fk(q.segment<3>(3)),
                                         arm3.fk(q.segment<3>(6)), arm4.fk(q.segment<2>(9))};
    for (std::size_t s = 0; s < 4; ++s) {
      const double e = (world.site(s) - expected[s]).norm();
      worst = std::fmax(worst, e);
      ASSERT_LT(e, 1e-9) << "site " << s << " sample " << i;
    }
    const arms::robot::CentreOfMass com = arms::robot::centre_of_mass(body, masses, q);
    const double* sc = world.data()->subtree_com + 3 * mj_name2id(world.model(), mjOBJ_BODY, "torso");
    const double e_com = (Eigen::Vector3d(sc[0], sc[1], sc[2]) - com.position).norm();
    worst_com = std::fmax(worst_com, e_com);
    ASSERT_LT(e_com, 1e-9) << "sample " << i;
  }
  EXPECT_NEAR(arms::robot::centre_of_mass(body, masses, Eigen::Matrix<double, 11, 1>::Zero()).mass,
              masses.total(), 1e-12);
  ::testing::Test::RecordProperty("worst_site_error_m", std::to_string(worst));
  ::testing::Test::RecordProperty("worst_com_error_m", std::to_string(worst_com));
  std::printf("worst site error %.3g m, centre of mass %.3g m\n", worst, worst_com);
}

TEST(MujocoModel, ForwardKinematicsEqualsLibraryFkArmsDefaults) { check_geometry(arms::robot::arms_whole_body<double>(), arms::test::kSeed + 401); }

TEST(MujocoModel, ForwardKinematicsEqualsLibraryFkOddGeometry) { check_geometry(odd_geometry(), arms::test::kSeed + 402); }

TEST(MujocoModel, TotalMassAndActuatorRanges) {
  const auto body = arms::robot::arms_whole_body<double>();
  const auto masses = arms::robot::arms_mass_properties(body);
  arms::mujoco::World world;
  std::string error;
  arms::mujoco::ModelOptions options;
  options.mass_scale = 1.2;
  ASSERT_TRUE(world.load(arms::mujoco::arms_mjcf(body, masses, options), error)) << error;
  double total = 0.0;
  for (int b = 1; b < world.model()->nbody; ++b) total += world.model()->body_mass[b];
  EXPECT_NEAR(total, 1.2 * masses.total(), 1e-9);
  for (std::size_t j = 0; j < arms::robot::kJointCount; ++j) {
    const int a = mj_name2id(world.model(), mjOBJ_ACTUATOR, arms::mujoco::kMotorJointNames[j]);
    ASSERT_GE(a, 0);
    EXPECT_EQ(world.model()->actuator_ctrllimited[a], 1);
    EXPECT_DOUBLE_EQ(world.model()->actuator_ctrlrange[2 * a + 1], arms::robot::kArmsJoints[j].limits.torque_max);
  }
}

// The floor turned by floor_rotation (exp4's incline): MuJoCo's floor normal is the rotation's z column.
TEST(MujocoModel, InclinedFloorNormal) {
  const auto body = arms::robot::arms_whole_body<double>();
  const auto masses = arms::robot::arms_mass_properties(body);
  for (const double deg : {0.0, 5.0, 15.0}) {
    arms::mujoco::ModelOptions options;
    options.floor_rotation = Eigen::AngleAxisd(-deg * 3.14159265358979323846 / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    arms::mujoco::World world;
    std::string error;
    ASSERT_TRUE(world.load(arms::mujoco::arms_mjcf(body, masses, options), error)) << error;
    world.forward();
    const int floor = mj_name2id(world.model(), mjOBJ_GEOM, "floor");
    const double* r = world.data()->geom_xmat + 9 * floor;  // row-major: column 2 = (r[2], r[5], r[8])
    const Eigen::Vector3d normal(r[2], r[5], r[8]);
    // Oracle: the incline rising along +x at deg has the normal (-sin, 0, cos).
    const double th = deg * 3.14159265358979323846 / 180.0;
    EXPECT_NEAR(normal.x(), -std::sin(th), 1e-12) << deg;
    EXPECT_NEAR(normal.y(), 0.0, 1e-12) << deg;
    EXPECT_NEAR(normal.z(), std::cos(th), 1e-12) << deg;
  }
}

// Runs exp4's experiment `e` (options `o`) to the end of its drive down's cruise, which ends 3 s before the
// scenario (the ramp-down, the steer-out and the hold or lowering, 1 s each), and sums MuJoCo's normal
// contact forces over the cruise's last 1 s: of every contact into total_n, of those whose robot body
// `counts(m, body)` picks into part_n.
template <class Counts>
void sum_cruise_contact_forces(const arms::mujoco::RunOptions& o, arms::mujoco::Experiment& e, const Counts& counts,
                               double& total_n, double& part_n) {
  const double t_end_cruise = e.lead_in + (e.scenario.end_time() - e.scenario.start_time()) - 3.0;
  e.hook = [&](arms::mujoco::World& w, double t) {
    if (t < t_end_cruise - 1.0 || t > t_end_cruise) return;
    const mjModel* m = w.model();
    const mjData* d = w.data();
    for (int i = 0; i < d->ncon; ++i) {
      double f[6];
      mj_contactForce(m, d, i, f);
      const int g = d->contact[i].geom1 == 0 ? d->contact[i].geom2 : d->contact[i].geom1;
      total_n += f[0];
      if (counts(m, m->geom_bodyid[g])) part_n += f[0];
    }
  };
  arms::mujoco::RunOptions run = o;
  run.duration = t_end_cruise + 0.01;
  arms::mujoco::Runner runner(run, e);
  std::string error;
  const bool ok = runner.setup(error);
  EXPECT_TRUE(ok) << error;
  if (ok) (void)runner.run(nullptr, 1);
  e.hook = {};  // it refers to this call's locals
}

// The ground's friction is the option's, whatever the other geom's: a box (MuJoCo's default friction 1)
// (flat: it would tip over only beyond mu 5) pushed across the floor at v0 slides v0^2 / (2 mu g) before it stops. Oracle: Coulomb's law. Before
// the floor had priority, MuJoCo took the larger of the two coefficients and every mu < 1 slid as 1.
TEST(MujocoModel, GroundFrictionIsTheOption) {
  const auto body = arms::robot::arms_whole_body<double>();
  const auto masses = arms::robot::arms_mass_properties(body);
  const double v0 = 1.0, g = 9.81;
  for (const double mu : {0.3, 0.5, 0.8, 1.0, 1.2}) {
    arms::mujoco::ModelOptions options;
    options.friction = mu;
    options.extra_worldbody =
        "<body name=\"slider\" pos=\"5 0 0.02\"><freejoint name=\"slider\"/><inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"0.002 0.002 0.002\"/>"
        "<geom type=\"box\" size=\"0.1 0.1 0.02\" contype=\"1\" conaffinity=\"3\" condim=\"3\"/></body>\n";
    arms::mujoco::World world;
    std::string error;
    ASSERT_TRUE(world.load(arms::mujoco::arms_mjcf(body, masses, options), error)) << error;
    mjModel* m = world.model();
    mjData* d = world.data();
    const int slider = mj_name2id(m, mjOBJ_BODY, "slider");
    const int qadr = m->jnt_qposadr[m->body_jntadr[slider]], vadr = m->jnt_dofadr[m->body_jntadr[slider]];
    for (int i = 0; i < 2000; ++i) mj_step(m, d);  // settle on the floor (0.5 s)
    const double x0 = d->qpos[qadr];
    d->qvel[vadr] = v0;
    for (int i = 0; i < 8000 && (i < 10 || std::fabs(d->qvel[vadr]) > 1e-4); ++i) mj_step(m, d);
    const double slid = d->qpos[qadr] - x0, expected = v0 * v0 / (2.0 * mu * g);
    EXPECT_NEAR(slid, expected, 0.05 * expected) << "mu " << mu;
  }
}

// CourseTracker: random out-and-back courses (out L along a random heading, a stop, back a fraction of it),
// the torso following the plan with +-2 mm noise, stopping short, or turning back up to 9 cm before the
// plan's turn (an open-loop lag). Oracle: the torso's arc length along its own path, known in closed form,
// which is the course's away from the turn. Within 5 mm (the resampling) plus the noise everywhere, plus
// the 0.2 m window within 0.11 m of the turn (half the window, the spacing and the noise) (there the legs out and back pass the same points).
TEST(CourseTracker, FollowsOutAndBackCourses) {
  std::mt19937_64 rng(arms::test::kSeed + 1707);
  std::uniform_real_distribution<double> length(0.2, 1.5), angle(-3.1, 3.1), back(0.0, 1.0), noise(-0.002, 0.002);
  for (long trial = 0; trial < arms::test::scaled(200); ++trial) {
    const double l = length(rng), h = angle(rng), f = back(rng);
    const Eigen::Vector2d dir(std::cos(h), std::sin(h));
    // Arc length s -> place; the plan every 2 mm of arc, with 100 repeated points at the turn (a stop).
    const auto place = [&](double s) -> Eigen::Vector2d { return (s <= l ? s : 2.0 * l - s) * dir; };
    const double total = l * (1.0 + f);
    std::vector<arms::mujoco::PlannedPose> plan;
    bool tipped = false;
    for (double s = 0.0;; s = std::min(s + 0.002, total)) {
      if (s > l && !tipped) {  // the turn point itself, then a stop there
        tipped = true;
        const Eigen::Vector2d tip = place(l);
        for (int k = 0; k < 100; ++k) plan.push_back(arms::mujoco::PlannedPose{0.0, tip.x(), tip.y(), 0.0});
      }
      const Eigen::Vector2d p = place(s);
      plan.push_back(arms::mujoco::PlannedPose{0.0, p.x(), p.y(), 0.0});
      if (s >= total) break;
    }
    arms::mujoco::CourseTracker tracker(plan);
    const bool stop_short = trial % 4 == 3;
    const double end = stop_short ? total * back(rng) : total;
    // A lagging torso (every other trial) turns back `lag` short of the plan's turn: it goes out to
    // l - lag and back, and reaches the same places of the way back as the plan.
    const double lag = trial % 2 == 1 ? std::min(0.09, 0.5 * l) * back(rng) : 0.0;
    const auto torso = [&](double s) -> Eigen::Vector2d {  // s: the plan's arc length of the place
      return (s <= l - lag ? s : s < l + lag ? l - lag : 2.0 * l - s) * dir;
    };
    for (double s = 0.0; s <= end; s += 0.001) {
      const Eigen::Vector2d p = torso(s) + Eigen::Vector2d(noise(rng), noise(rng));
      tracker.update(p.x(), p.y());
      // The documented bound: the 5 mm spacing plus the noise, plus the window near the turn.
      const double tolerance = std::fabs(s - l) < 0.11 ? 0.2105 : 0.0085;  // window / 2 + spacing + noise
      ASSERT_NEAR(tracker.progress(), s, tolerance) << "trial " << trial << " at s = " << s << " of " << total
                                                    << " (lag " << lag << ", l " << l << ")";
    }
    EXPECT_NEAR(tracker.length(), total, 1e-9);
  }
}

}  // namespace

// SlipCompensation on a plant whose wheel tracks its corrected command exactly and slips by random amounts
// at random times (steps and ramps, up to 2.5 cm in all, during the first 4 s of the drive): the torso is at
// x = x0 + r (theta - theta0) - s(t). Oracle: the plan's course position x0 + r (theta_plan - theta0) and the
// injected slip. Asserted: no correction before the fade-in; the correction's speed and acceleration within
// their bounds at every period; at the freeze (6 s after the last slip) the torso within 20 um of its plan
// without noise, 1.2 mm with the 2 mm estimate noise (6 sigma of the integrator's 0.2 mm); after the
// freeze the correction moves by at most max_speed^2 / (2 max_acceleration).
TEST(SlipCompensation, TakesUpRandomSlipsWithinItsBounds) {
  std::mt19937_64 rng(arms::test::kSeed + 1811);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double T = 0.0005, r = 0.06;
  for (long trial = 0; trial < arms::test::scaled(60); ++trial) {
    arms::mujoco::detail::SlipCompensation c;
    const bool flat = trial % 2 == 1;  // exp3's bounds, else exp4's
    c.max_speed = flat ? 0.075 : 0.01;
    c.max_acceleration = flat ? 0.15 : 0.05;
    c.fade_start = 1.0;
    c.fade_time = 1.0 + u01(rng);
    c.freeze = 11.0;
    c.wheel_radius = r;
    const bool noisy = trial % 3 == 0;
    c.seed(noisy ? static_cast<std::uint64_t>(trial + 1) : 0);
    // Wheel plan: rate w (rad/s) from t = 1 s, random sign; slips: 1-4 events in [1, 5] s, each a step or a ramp.
    const double w = (u01(rng) < 0.5 ? -1.0 : 1.0) * 2.5 * u01(rng);
    struct Event {
      double t0, t1, amount;
    };
    std::vector<Event> events;
    const int n = 1 + static_cast<int>(4.0 * u01(rng));
    for (int k = 0; k < n; ++k) {
      const double t0 = 1.0 + 4.0 * u01(rng);
      const double t1 = std::min(5.0, t0 + (u01(rng) < 0.5 ? 0.0 : 0.5 * u01(rng)));  // a step or a ramp
      events.push_back({t0, t1, (u01(rng) - 0.5) * 0.05 / n});  // |sum| <= 2.5 cm
    }
    const auto slip = [&](double t) {
      double s = 0.0;
      for (const Event& e : events) {
        s += t >= e.t1 ? e.amount : t > e.t0 ? e.amount * (t - e.t0) / (e.t1 - e.t0) : 0.0;
      }
      return s;
    };
    double prev_corr = 0.0, prev_speed = 0.0, corr_at_freeze = 0.0, x_err_at_freeze = 0.0;
    double offset = 0.0;
    const double x0 = 0.3, theta0 = 0.7;
    for (long k = 0; k <= 26000; ++k) {
      const double t = static_cast<double>(k) * T;
      const double theta_plan = theta0 + (t > 1.0 ? w * (t - 1.0) : 0.0);
      const double x = x0 + r * (theta_plan + offset - theta0) - slip(t);  // the wheel tracks plan + offset
      offset = c.update(t, x, theta_plan);
      const double corr = offset * r;
      if (t < c.fade_start) {
        ASSERT_EQ(corr, 0.0) << "trial " << trial;
      }
      if (k > 0) {
        const double speed = (corr - prev_corr) / T;
        ASSERT_LE(std::fabs(speed), c.max_speed * (1.0 + 1e-9)) << "trial " << trial << " t " << t;
        ASSERT_LE(std::fabs(speed - prev_speed), c.max_acceleration * T * (1.0 + 1e-6) + 1e-12)
            << "trial " << trial << " t " << t;
        prev_speed = speed;
      }
      prev_corr = corr;
      if (std::fabs(t - c.freeze) < 0.5 * T) {
        corr_at_freeze = corr;
        x_err_at_freeze = x - (x0 + r * (theta_plan - theta0));
      }
    }
    EXPECT_NEAR(x_err_at_freeze, 0.0, noisy ? 0.0012 : 2e-5) << "trial " << trial << " slip " << slip(6.0);
    EXPECT_LE(std::fabs(prev_corr - corr_at_freeze), c.max_speed * c.max_speed / (2.0 * c.max_acceleration) + 1e-9)
        << "trial " << trial;
  }
}

// exp4's friction check: the wheel's share of the normal load driving down with the feet lifted, from the mass
// model (detail::drive_friction_needed), against MuJoCo's contact forces in the closed-loop run, averaged over
// 1 s mid-cruise (the wheel's torque ripple moves them by a few newtons), at two random slopes in 3-15 deg
// (friction 1: no slip). Within 2 % of the load.
TEST(MujocoModel, Exp4WheelShareEqualsContactForces) {
#ifdef ARMS_SANITIZED_BUILD
  GTEST_SKIP() << "two closed-loop exp4 runs (5 s in Release): not in the sanitizer build";
#endif
  std::mt19937_64 rng(arms::test::kSeed + 1812);
  std::uniform_real_distribution<double> slope(3.0, 15.0);
  for (int trial = 0; trial < 2; ++trial) {
    arms::mujoco::RunOptions o;
    o.experiment = "exp4";
    o.friction = 1.0;
    o.slope_deg = slope(rng);
    o.render = false;
    arms::mujoco::Experiment e;
    std::string error;
    ASSERT_TRUE(arms::mujoco::build_experiment(o, e, error)) << error;
    // The drive down's cruise in run time: the last 1 s of the 3.8 s before the ramp-down (lead-in 1 s, walk,
    // lift 1 s, steer 1 s, ramp 1 s, cruise, ramp 1 s, steer 1 s, lower 1 s; the scenario ends at the lowering).
    double wheel_n = 0.0, total_n = 0.0;
    sum_cruise_contact_forces(
        o, e, [](const mjModel* m, int body) { return body == mj_name2id(m, mjOBJ_BODY, "wheel"); }, total_n, wheel_n);
    ASSERT_GT(total_n, 0.0);
    const double th = o.slope_deg * 3.14159265358979323846 / 180.0;
    // The model's share at mid-cruise (the share is constant along the cruise: the posture is).
    double share = 0.0;
    const double t_mid = e.scenario.end_time() - 3.5;  // scenario time, mid-way through the last second of the cruise
    (void)arms::mujoco::detail::drive_friction_needed(e.scenario, t_mid, th, 0.225, &share);
    EXPECT_NEAR(wheel_n / total_n, share, 0.02) << "slope " << o.slope_deg;
  }
}

// PressControl (exp4's legs mode: the feet's press closed on the wheel's torque) on 40 random torque histories
// (a random mean braking or pushing, noise, now and then NaN) and random periods: at every period the extra press
// within +-max_extra and its change within max_rate dt, none before the cruise, after it only back up towards the
// planned press (never lower, at least 0 once max_extra / max_rate has passed). And against the closed form: a
// constant torque tau through a cruise of length T leaves min(max_extra, min(gain tau, max_rate) T).
TEST(PressControl, StaysWithinItsBoundsAndIntegratesTheWheelTorque) {
  std::mt19937_64 rng(arms::test::kSeed + 2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    arms::mujoco::detail::PressControl p;
    p.start = 1.0 + 4.0 * u01(rng);
    p.stop = p.start + 1.0 + 3.0 * u01(rng);
    const bool constant = trial % 4 == 0;
    const double mean = 6.0 * u01(rng) - 3.0, noise = constant ? 0.0 : 2.0 * u01(rng);
    std::normal_distribution<double> n(mean, noise > 0.0 ? noise : 1e-12);
    double t = 0.0, previous = 0.0, at_stop = 0.0;
    bool stopped = false;
    while (t < p.stop + 2.0) {
      const double dt = 0.0005 + 0.002 * u01(rng);
      t += dt;
      const double tau = constant ? mean : (u01(rng) < 0.001 ? std::numeric_limits<double>::quiet_NaN() : n(rng));
      const double d = p.update(t, tau);
      ASSERT_TRUE(std::isfinite(d)) << "trial " << trial << " t " << t;
      EXPECT_LE(std::fabs(d), p.max_extra + 1e-15);
      EXPECT_LE(std::fabs(d - previous), p.max_rate * dt + 1e-15) << "trial " << trial << " t " << t;
      if (t <= p.start) {
        EXPECT_EQ(d, 0.0);
      }
      if (t >= p.stop) {
        if (!stopped) at_stop = previous;
        stopped = true;
        EXPECT_GE(d, previous - 1e-18);                // only back up
        EXPECT_LE(d, std::max(at_stop, 0.0) + 1e-18);  // never past the planned press from below, a harder one held
        if (t >= p.stop + p.max_extra / p.max_rate + 0.01) {
          EXPECT_GE(d, 0.0);
        }
      }
      previous = d;
    }
    if (constant) {
      // The cruise's first and last periods are partial: within two periods' change of the closed form.
      const double rate = std::min(p.gain * std::fabs(mean), p.max_rate);
      const double expected = std::copysign(std::min(p.max_extra, rate * (p.stop - p.start)), mean);
      EXPECT_NEAR(at_stop, expected, p.max_rate * 0.005 + 1e-12) << "trial " << trial << " tau " << mean;
    }
  }
}

// exp4 below the friction the drive with the feet lifted needs: the legs carry the torso, so the passive wheels
// (rolling freely) carry little of the normal load and the contacts that grip along the slope (the braked wheel and
// the pressed feet) enough that their friction cone holds the robot with the check's margin: mu (N_wheel + N_feet) / N
// >= 1.1 tan(theta). MuJoCo's contact forces, averaged over the last 1 s of the drive down's cruise, at a random
// incline in 12-15 deg and a friction in 0.5-0.55 (the legs mode there: the drive with the feet lifted needs
// 0.57-0.75 with its margin). With the feet lifted the passive wheels carry 54-57 %, standing unpressed 47 % at 15
// deg: both fail the first bound. Also: nothing in exp4's stated ranges (0-15 deg, friction 0.5-1.2) is refused (40
// random builds). 5 s.
TEST(MujocoModel, Exp4LegsCarryTheTorsoOnSteepSlipperyInclines) {
#ifdef ARMS_SANITIZED_BUILD
  GTEST_SKIP() << "a closed-loop exp4 run (5 s in Release): not in the sanitizer build";
#endif
  std::mt19937_64 rng(arms::test::kSeed + 1913);
  std::uniform_real_distribution<double> any_slope(0.0, 15.0), any_friction(0.5, 1.2);
  for (int trial = 0; trial < 40; ++trial) {
    arms::mujoco::RunOptions o;
    o.experiment = "exp4";
    o.slope_deg = trial == 0 ? 15.0 : any_slope(rng);
    o.friction = trial == 0 ? 0.5 : any_friction(rng);
    arms::mujoco::Experiment e;
    std::string error;
    EXPECT_TRUE(arms::mujoco::build_experiment(o, e, error))
        << o.slope_deg << " deg, friction " << o.friction << ": " << error;
  }
  arms::mujoco::RunOptions o;
  o.experiment = "exp4";
  o.slope_deg = std::uniform_real_distribution<double>(12.0, 15.0)(rng);
  o.friction = std::uniform_real_distribution<double>(0.5, 0.55)(rng);
  o.render = false;
  arms::mujoco::Experiment e;
  std::string error;
  ASSERT_TRUE(arms::mujoco::build_experiment(o, e, error)) << error;
  ASSERT_NE(e.terrain.find("feet on the ground"), std::string::npos) << e.terrain;
  // The drive's cruise in run time (after the lead-in): it ends 3 s before the scenario (the ramp-down, the steer-out
  // and the hold, 1 s each); the last 1 s of it.
  double grip_n = 0.0, total_n = 0.0;
  sum_cruise_contact_forces(
      o, e,
      [](const mjModel* m, int body) { return std::string(mj_id2name(m, mjOBJ_BODY, body)).rfind("passive_wheel", 0) != 0; },
      total_n, grip_n);
  ASSERT_GT(total_n, 0.0);
  const double th = o.slope_deg * 3.14159265358979323846 / 180.0;
  EXPECT_LE(1.0 - grip_n / total_n, 0.3) << "slope " << o.slope_deg << ", friction " << o.friction;
  EXPECT_GE(o.friction * grip_n / total_n, 1.1 * std::tan(th)) << "slope " << o.slope_deg << ", friction " << o.friction
                                                               << ": the wheel and the feet carry " << grip_n / total_n;
}
