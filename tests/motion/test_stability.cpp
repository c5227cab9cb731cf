// SPDX-License-Identifier: MIT
// Static stability (motion/stability.hpp): the support margin against a brute-force oracle, and every
// generator's default scenario statically stable with the stated margin at every 0.5 ms sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "arms/motion.hpp"
#include "support/test_config.hpp"

namespace {

using arms::motion::check_stability;
using arms::motion::kRequiredStabilityMargin;
using arms::motion::support_margin;

// Oracle: the hull's edges by brute force (a pair (i, j) is an edge when every other point is on its
// left or on its line, strictly inside the segment's span for collinear ones), the margin = the smallest
// signed distance to those edge lines when all are >= 0, else the distance to the nearest edge segment, negated.
double oracle(const std::array<Eigen::Vector2d, 8>& p, std::size_t n, const Eigen::Vector2d& q) {
  double inside = std::numeric_limits<double>::infinity(), nearest = std::numeric_limits<double>::infinity();
  bool all_in = true;
  int edges = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || (p[i] - p[j]).norm() == 0.0) continue;
      bool edge = true;
      for (std::size_t k = 0; k < n && edge; ++k) {
        const Eigen::Vector2d a = p[j] - p[i], b = p[k] - p[i];
        const double c = a.x() * b.y() - a.y() * b.x();
        if (c < -1e-12) edge = false;
        if (std::fabs(c) <= 1e-12 && k != i && k != j) {
          const double s = a.dot(b) / a.squaredNorm();
          if (s < 0.0 || s > 1.0) edge = false;  // a collinear point beyond: (i, j) is not the whole edge
        }
      }
      if (!edge) continue;
      ++edges;
      const Eigen::Vector2d a = p[j] - p[i], b = q - p[i];
      const double d = (a.x() * b.y() - a.y() * b.x()) / a.norm();
      inside = std::min(inside, d);
      if (d < 0.0) all_in = false;
      const double s = std::clamp(a.dot(b) / a.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (p[i] + s * a - q).norm());
    }
  }
  if (edges < 3) return -std::numeric_limits<double>::infinity();
  return all_in ? inside : -nearest;
}

TEST(Stability, SupportMarginMatchesBruteForceHull) {
  std::mt19937_64 rng(arms::test::kSeed + 501);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> count(3, 8);
  const long n = arms::test::scaled(20000);
  for (long i = 0; i < n; ++i) {
    std::array<Eigen::Vector2d, 8> p;
    const auto m = static_cast<std::size_t>(count(rng));
    for (std::size_t k = 0; k < m; ++k) p[k] = Eigen::Vector2d(u(rng), u(rng));
    const Eigen::Vector2d q(u(rng), u(rng));
    const double got = support_margin(p, m, q), want = oracle(p, m, q);
    if (want >= 0.0) {
      ASSERT_NEAR(got, want, 1e-12) << "sample " << i;
    } else {
      // Outside: the sign is exact; the magnitude is a lower bound of the distance (the header).
      ASSERT_LT(got, 0.0) << "sample " << i;
      ASSERT_LE(-got, -want + 1e-12) << "sample " << i;
    }
  }
  std::array<Eigen::Vector2d, 8> line;
  for (std::size_t k = 0; k < 3; ++k) line[k] = Eigen::Vector2d(0.1 * static_cast<double>(k), 0.0);
  EXPECT_EQ(support_margin(line, 3, Eigen::Vector2d(0.1, 0.0)), -std::numeric_limits<double>::infinity());
}

void expect_stable(const char* name, const arms::motion::Generated& g, const arms::motion::StabilityOptions& o = {}) {
  ASSERT_TRUE(g.ok()) << name << ": " << g.message;
  const arms::motion::RobotModel model;
  const auto masses = arms::robot::arms_mass_properties(model.body);
  const auto r = check_stability(g.scenario, model, masses, o);
  std::printf("%-28s worst margin %.4f m at t = %.3f s (%ld samples), com (%.3f, %.3f, %.3f)\n", name, r.worst_margin,
              r.worst_time, r.samples, r.worst_com.x(), r.worst_com.y(), r.worst_com.z());
  EXPECT_TRUE(r.ok()) << name << ": margin " << r.worst_margin << " m at t = " << r.worst_time << " s";
  // Every link mass scaled by 1.2 (--mass-scale): without a carried object the centre of mass does not move.
  if (o.carried_mass == 0.0) {
    EXPECT_NEAR(check_stability(g.scenario, model, masses.scaled(1.2), o).worst_margin, r.worst_margin, 1e-12);
  }
}

TEST(Stability, EveryGeneratorsDefaultScenarioIsStaticallyStable) {
  using namespace arms::motion;
  expect_stable("stand_up", stand_up());
  expect_stable("stand_down", stand_down());
  expect_stable("walk", walk());
  WalkParameters turn;
  turn.omega = -0.25;
  expect_stable("walk turning right", walk(turn));
  expect_stable("drive", drive());
  expect_stable("drive_grasp", drive_grasp());
  StabilityOptions bag;
  bag.carried_mass = 1.5;  // the 0.5 kg bag plus a 1 kg payload, from the grasp on
  bag.carried_from = 0.0;
  expect_stable("pick_bag (1.5 kg carried)", pick_bag(), bag);
  expect_stable("demo", demo());
}

// The scenarios of arms_sim's experiments (examples/mujoco/experiments.hpp), with their objects at the
// heaviest payload the simulation is run with (1 kg).
TEST(Stability, TheSimulatedExperimentsAreStaticallyStable) {
  using namespace arms::motion;
  WalkParameters turn;
  turn.omega = -0.25;
  DriveParameters d;
  d.cruise_time = 2.0;
  expect_stable("exp2", sequence({walk(), walk(turn), drive(d)}, 0.0));
  DriveGraspParameters g;
  g.object = Eigen::Vector3d(0.20, 0.0, -0.14);
  g.half_width = 0.10;
  StabilityOptions box;
  box.carried_mass = 1.3;  // 0.3 kg + 1 kg, between the feet from the start (conservative)
  box.carried_from = 0.0;
  box.carried_point = g.object;
  expect_stable("exp3 (1.3 kg held)", drive_grasp(g), box);
  constexpr double kHalfPi = 1.5707963267948966;
  PickBagParameters p;
  p.approach = Eigen::Vector2d(kHalfPi, 0.2);
  p.grasp = Eigen::Vector2d(kHalfPi, 0.4);
  p.lifted = Eigen::Vector2d(kHalfPi - 0.6, 0.15);
  WalkParameters w;
  w.stance.arm4_yaw = p.lifted[0];
  w.stance.arm4_pitch = p.lifted[1];
  StabilityOptions bag;
  bag.carried_mass = 1.5;  // 0.5 kg + 1 kg hanging 0.13 m below the handle, from the start (conservative)
  bag.carried_from = 0.0;
  bag.carried_offset = Eigen::Vector3d(0.0, 0.0, -0.13);
  expect_stable("exp6 (1.5 kg carried)", sequence({pick_bag(p), walk(w)}, 0.0), bag);
}

TEST(Stability, DetectsACentreOfMassBehindTheFeet) {
  using namespace arms::motion;
  StandParameters p;
  p.stance.foot_x = 0.20;  // feet ahead of the centre of mass (x_B about 0.13 m): it is behind them
  p.raised_height = 0.27;
  const Generated g = stand_up(p);
  ASSERT_TRUE(g.ok()) << g.message;
  const RobotModel model;
  const auto r = check_stability(g.scenario, model, arms::robot::arms_mass_properties(model.body));
  EXPECT_LT(r.worst_margin, 0.0);
  EXPECT_FALSE(r.ok());
}

}  // namespace

// On an incline (stability.hpp's "On an incline"): the weight's line meets the ground plane where a
// vertical line through the centre of mass does in a world where the incline is turned by its slope.
// Oracle: the incline rises along x at theta (world from incline: R_y(-theta)); the point found must lie
// straight below the centre of mass in the world (world x and y of the difference zero) and on the plane.
TEST(Stability, WeightLineOnAnInclineIsVerticalInTheWorld) {
  std::mt19937_64 rng(arms::test::kSeed + 1703);
  std::uniform_real_distribution<double> slope(0.0, 0.35), c(-0.3, 0.3), height(0.1, 0.4);
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const double th = slope(rng);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(-th, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d com(c(rng), c(rng), 0.3 * c(rng));
    const double h = height(rng);
    const Eigen::Vector3d g = r.transpose() * Eigen::Vector3d(0.0, 0.0, -1.0);
    const Eigen::Vector2d p = arms::motion::weight_line_on_ground(com, h, g);
    const Eigen::Vector3d d = r * (Eigen::Vector3d(p.x(), p.y(), -h) - com);
    ASSERT_NEAR(d.x(), 0.0, 1e-12) << "sample " << i;
    ASSERT_NEAR(d.y(), 0.0, 1e-12) << "sample " << i;
    ASSERT_LT(d.z(), 0.0) << "sample " << i;
  }
  // Level ground: straight down, exactly the centre's xy.
  const Eigen::Vector2d level = arms::motion::weight_line_on_ground(Eigen::Vector3d(0.1, -0.2, 0.05), 0.25,
                                                                    Eigen::Vector3d(0.0, 0.0, -1.0));
  EXPECT_EQ(level.x(), 0.1);
  EXPECT_EQ(level.y(), -0.2);
}

// arms_sim's exp4 (examples/mujoco/experiments.hpp): 5 walking cycles up the incline, back down by driving
// backwards, gravity turned by the slope: statically stable over its whole slope range 0-15 deg, and
// the check does see a slope the robot would tip back on.
TEST(Stability, Exp4IsStaticallyStableOnItsSlopes) {
  using namespace arms::motion;
  WalkParameters up;
  up.cycles = 5;
  DriveParameters down;
  down.v = -0.15;
  down.cruise_time = 0.6 / 0.15 - down.ramp_time;  // about the walked 0.56 m (the margin does not depend on it)
  const Generated g = sequence({walk(up), drive(down)}, 0.0);
  for (const double deg : {0.0, 5.0, 10.0, 15.0}) {
    const double th = deg * 3.14159265358979323846 / 180.0;
    StabilityOptions o;
    o.gravity = Eigen::Vector3d(-std::sin(th), 0.0, -std::cos(th));
    char name[40];
    std::snprintf(name, sizeof(name), "exp4 at %.0f deg", deg);
    expect_stable(name, g, o);
  }
  StabilityOptions steep;
  steep.gravity = Eigen::Vector3d(-std::sin(0.9), 0.0, -std::cos(0.9));  // 52 deg
  const RobotModel model;
  EXPECT_FALSE(check_stability(g.scenario, model, arms::robot::arms_mass_properties(model.body), steep).ok());
}
