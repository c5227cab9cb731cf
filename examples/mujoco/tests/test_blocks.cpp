// SPDX-License-Identifier: MIT
// exp5's block field (examples/mujoco/blocks.hpp): the layout generator (deterministic per seed, every
// block within its documented bounds, side by side without overlaps or gaps, the draws uniform over
// them and portable: taken from the engine's raw output, whose values the C++ standard fixes), and the
// height functions the planner uses, against brute force over the profile's surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mujoco/blocks.hpp"
#include "mujoco/exp5.hpp"
#include "support/test_config.hpp"

namespace {

// Random fields planned by a test that draws them: 3, and 1 under the sanitizers (they look for memory
// and undefined-behaviour faults, not for more plans).
#ifdef ARMS_SANITIZED_BUILD
constexpr int kRandomPlans = 1;
#else
constexpr int kRandomPlans = 3;
#endif

using arms::mujoco::Block;
using arms::mujoco::Blocks;
using arms::mujoco::make_blocks;

// The surface of the profile: the floor and the tops every 0.1 mm and every block's two top corners
// exactly (a face's points lie below its corner, which dominates them for a sphere above).
std::vector<Eigen::Vector2d> surface(const Blocks& f) {
  std::vector<Eigen::Vector2d> pts;
  for (double x = f.x_start() - 0.5; x < f.x_end() + 0.5; x += 1e-4) pts.emplace_back(x, f.ground(x));
  for (const Block& b : f.blocks) pts.emplace_back(b.x0, b.h), pts.emplace_back(b.x1, b.h);
  return pts;
}

// The centre height of a sphere of radius r resting on the surface at x: the highest centre at x whose
// sphere touches a surface point, z_p + sqrt(r^2 - dx^2) over the points within r (brute force).
double brute_centre_z(const std::vector<Eigen::Vector2d>& pts, double x, double r) {
  double z = -1.0;
  for (const Eigen::Vector2d& p : pts) {
    const double dx = p.x() - x;
    if (std::fabs(dx) <= r) z = std::max(z, p.y() + std::sqrt(r * r - dx * dx));
  }
  return z;
}

TEST(BlockLayout, DeterministicPerSeedAndWithinBounds) {
  std::mt19937_64 pick(arms::test::kSeed + 501);
  for (int trial = 0; trial < 400; ++trial) {
    const std::uint64_t seed = trial < 3 ? static_cast<std::uint64_t>(trial) : pick();
    const double tallest = 0.02 + 0.04 * std::uniform_real_distribution<double>(0.0, 1.0)(pick);
    const double x0 = 0.48;
    const Blocks a = make_blocks(seed, tallest, x0), b = make_blocks(seed, tallest, x0);
    ASSERT_EQ(a.blocks.size(), static_cast<std::size_t>(Blocks::kCount));
    ASSERT_EQ(b.blocks.size(), a.blocks.size());
    // The documented bounds, written out here: heights in [H - min(20 mm, H / 2), H], widths 12-15 cm.
    const double lo = tallest - std::min(0.02, 0.5 * tallest);
    double x = x0;
    for (std::size_t i = 0; i < a.blocks.size(); ++i) {
      const Block& k = a.blocks[i];
      EXPECT_EQ(k.x0, b.blocks[i].x0);
      EXPECT_EQ(k.x1, b.blocks[i].x1);
      EXPECT_EQ(k.h, b.blocks[i].h);
      EXPECT_EQ(k.x0, x) << "side by side: no gap, no overlap";
      EXPECT_GE(k.x1 - k.x0, 0.12 - 1e-12);
      EXPECT_LE(k.x1 - k.x0, 0.15 + 1e-12);
      EXPECT_GE(k.h, lo - 1e-12);
      EXPECT_LE(k.h, tallest + 1e-12);
      x = k.x1;
    }
  }
  // Different seeds give different layouts.
  EXPECT_NE(make_blocks(1, 0.05, 0.0).blocks[0].h, make_blocks(2, 0.05, 0.0).blocks[0].h);
}

TEST(BlockLayout, DrawsAreUniformAndPortable) {
  // The standard fixes std::mt19937_64's output: the 10000th value of a default-constructed engine is
  // 9981545732273789042 ([rand.predef]); the draws use nothing else (no distribution object).
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
  // A draw is the top 53 bits / 2^53, exactly.
  std::mt19937_64 r1(7), r2(7);
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t raw = r2();
    EXPECT_EQ(arms::mujoco::detail::uniform01(r1), std::ldexp(static_cast<double>(raw >> 11), -53));
  }
  // Over many seeds the normalised heights and widths fill [0, 1) evenly: every tenth of it gets
  // 10 % +- 1.5 % of the draws (a wrong bound or span would empty or overfill the end bins).
  std::vector<int> hb(10, 0), wb(10, 0);
  int n = 0;
  for (std::uint64_t seed = 0; seed < 3000; ++seed) {
    const double tallest = 0.035;
    const double lo = tallest - std::min(0.02, 0.5 * tallest);
    for (const Block& k : make_blocks(seed, tallest, 0.0).blocks) {
      ++hb[static_cast<std::size_t>(std::min(9, static_cast<int>(10.0 * (k.h - lo) / (tallest - lo))))];
      ++wb[static_cast<std::size_t>(std::min(9, static_cast<int>(10.0 * (k.x1 - k.x0 - 0.12) / 0.03)))];
      ++n;
    }
  }
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(hb[static_cast<std::size_t>(i)] / static_cast<double>(n), 0.1, 0.015) << "height bin " << i;
    EXPECT_NEAR(wb[static_cast<std::size_t>(i)] / static_cast<double>(n), 0.1, 0.015) << "width bin " << i;
  }
}

TEST(BlockLayout, HeightFunctionsAgainstBruteForce) {
  std::mt19937_64 pick(arms::test::kSeed + 502);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const Blocks f = make_blocks(pick(), 0.02 + 0.04 * u(pick), 0.48);
    const std::vector<Eigen::Vector2d> pts = surface(f);
    for (int k = 0; k < 150; ++k) {
      const double x = f.x_start() - 0.1 + (f.x_end() - f.x_start() + 0.2) * u(pick);
      for (const double r : {0.015, 0.05, 0.06}) {
        const double z = f.sphere_centre_z(x, r);
        ASSERT_NEAR(z, brute_centre_z(pts, x, r), 1e-6) << "x " << x << " r " << r;
        // rests_flat: every centre within m of x rests at the top under x, the sphere touching no face
        // and no other top (brute force: its centre at ground + r at each, and x -+ m on the same top).
        const double m = 0.01;
        bool flat = true;
        for (double c = x - m; c <= x + m + 1e-12; c += 5e-4) {
          flat = flat && f.ground(c) == f.ground(x) && brute_centre_z(pts, c, r) <= f.ground(x) + r + 1e-6;
        }
        if (f.rests_flat(x, r, m)) {
          EXPECT_TRUE(flat) << "x " << x << " r " << r;
        } else if (flat) {
          // Refused though flat by brute force (which samples the centres every 0.5 mm): only at the
          // limit, so a margin 1 mm smaller is accepted.
          EXPECT_TRUE(f.rests_flat(x, r, m - 1e-3)) << "x " << x << " r " << r;
        }
      }
    }
  }
}

// contact_slope (the planner's friction statics): a sphere resting on a profile touches it where the
// plane along the centre's locus is tangent, so tan(slope) is the slope of the brute-force centre height
// (a central difference over +-10 um; within 5e-3, the scallops of the surface sampled every 0.1 mm under
// a 15 mm sphere reach dx / r = 0.0033), wherever the centre rests on one point (the locus is smooth there:
// away from its kinks, where two points are touched and the difference's two sides disagree).
TEST(BlockLayout, ContactSlopeIsTheCentreLocusSlope) {
  std::mt19937_64 pick(arms::test::kSeed + 503);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0, on_edges = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Blocks f = make_blocks(pick(), 0.02 + 0.04 * u(pick), 0.48);
    const std::vector<Eigen::Vector2d> pts = surface(f);
    for (int k = 0; k < 150; ++k) {
      const double x = f.x_start() - 0.1 + (f.x_end() - f.x_start() + 0.2) * u(pick);
      for (const double r : {0.015, 0.06}) {
        const double h = 1e-5;
        const double zl = brute_centre_z(pts, x - h, r), z0 = brute_centre_z(pts, x, r), zr = brute_centre_z(pts, x + h, r);
        const double left = (z0 - zl) / h, right = (zr - z0) / h;
        if (std::fabs(left - right) > 1e-2) continue;  // a kink of the locus
        ++checked;
        const double t = f.contact_slope(x, r);
        if (t != 0.0) ++on_edges;
        EXPECT_NEAR(std::tan(t), 0.5 * (left + right), 5e-3) << "x " << x << " r " << r;
      }
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(on_edges, 20);  // the edges were reached, not only the flat tops
}

// The push's slanted lift (BlockCrawl::lift_clear()): wherever it is accepted, the passive wheels (a
// sphere of 5 cm) keep clear of the blocks along the whole straight path, checked every 1/100 of it
// against brute force over the profile's surface; lifts too flat for the edge ahead are met and refused.
TEST(BlockLayout, SlantedLiftKeepsThePassiveWheelsClear) {
  using arms::mujoco::detail::BlockCrawl;
  std::mt19937_64 pick(arms::test::kSeed + 504);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const arms::motion::Stance stance;
  int accepted = 0, refused_penetrating = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const Blocks f = make_blocks(pick(), 0.02 + 0.04 * u(pick), 0.48);
    const std::vector<Eigen::Vector2d> pts = surface(f);
    BlockCrawl crawl(f, stance);
    const BlockCrawl::State home = crawl.planner().state();
    const double ax = -0.15, az = -0.20, r = 0.05;  // the passive wheels' axle, torso frame (level)
    for (int k = 0; k < 60; ++k) {
      // A level torso resting with its passive wheels on a top, the wheel and the feet where they stand
      // at home relative to it (Arm 1 and the legs near their nominal postures, so the reach rarely binds).
      BlockCrawl::State st = home;
      st.pose.x = f.x_start() - ax - 0.1 + (f.x_end() - f.x_start() + 0.08) * u(pick);
      st.pose.height = crawl.rest(st.pose.x, 0.0);
      const double dx = st.pose.x - home.pose.x, dz = st.pose.height - home.pose.height;
      for (Eigen::Vector3d* c : {&st.wheel_contact, &st.foot2, &st.foot3}) c->x() += dx, c->z() += dz;
      const double slant = 0.01 + 0.04 * u(pick), lifted = st.pose.height + 0.002 + 0.03 * u(pick);
      bool clear = true;  // brute force: the sphere's centre never below the surface's centre height
      for (int i = 1; i <= 100; ++i) {
        const double w = i / 100.0;
        const double x = st.pose.x + w * slant + ax, z = st.pose.height + w * (lifted - st.pose.height) + az;
        clear = clear && z >= brute_centre_z(pts, x, r) - 1e-6;
      }
      if (crawl.lift_clear(st, slant, lifted)) {
        ++accepted;
        EXPECT_TRUE(clear) << "x " << st.pose.x << " slant " << slant << " lift " << lifted - st.pose.height;
      } else if (!clear) {
        ++refused_penetrating;
      }
    }
  }
  EXPECT_GT(accepted, 20);
  EXPECT_GT(refused_penetrating, 5);  // the lifts that would hit an edge were among the tries
}

TEST(BlockLayout, Exp5PlansAcrossRandomFields) {
  // The planner finds a statically stable way across random fields (build_exp5 fails otherwise: the
  // margin is checked at every 0.5 ms sample), and the torso ends past the far edge.
  std::mt19937_64 pick(arms::test::kSeed + 503);
  const int trials = kRandomPlans;
  for (int trial = 0; trial < trials; ++trial) {
    arms::mujoco::RunOptions o;
    o.experiment = "exp5";
    o.block_seed = static_cast<std::int64_t>(pick() >> 1);
    o.block_height_mm = 20.0 + 40.0 * std::uniform_real_distribution<double>(0.0, 1.0)(pick);
    arms::mujoco::Experiment e;
    std::string error;
    ASSERT_TRUE(arms::mujoco::build_exp5(o, e, error))
        << "seed " << o.block_seed << " H " << o.block_height_mm << ": " << error;
    ASSERT_FALSE(e.planned.empty());
    EXPECT_GT(e.planned.back().x, e.reach_x);
  }
}

TEST(BlockLayout, Exp5SlantedSearchPlansTheFormerlyImpassableFields) {
  // The layouts on which the straight search finds no way across (the wheel cannot step off the last
  // block with the push lifted straight up, or lift off its edge straight up; seed 75's way had a swing
  // 2.8 cm from the support's edge): every one measured, one height per seed where the layout repeats
  // (a seed's heights differ by a constant within the field), 14 and 19 at both ends. The search with
  // the slanted lift's options (build_exp5's last passes; its straight passes, the search before them,
  // exhaust their 400 cycles here first, 5-7 s) finds a way, statically stable with the 3 cm margin at
  // every 0.5 ms sample, to the floor past the field or to 5 cm past its edge.
  //
  // Where the time goes (Release, two compiles alongside: 61 s for the nine): the first pass (the full
  // clearance, the far end) crosses six of them in 0.2-0.4 s each; 14 at 60 and 19 at 55 mm need half
  // the clearance (12 s and 11 s, nearly all of it in the two failing passes before it, each spending
  // its 400 cycles) and 19 at 60 mm none and the near end (31 s). CI leaves out 19 at 55 mm: the same
  // pass as 14 at 60 mm's finds its way, half the clearance at the far end, after the same failing
  // passes. A scale above 1 plans all nine (full_case_lists(): `ARMS_TEST_SCALE=3 ctest -R
  // Exp5SlantedSearch`).
  using arms::mujoco::detail::BlockCrawl;
  std::vector<std::pair<std::uint64_t, double>> fixed = {
      {14, 42.0}, {14, 60.0}, {75, 50.0}, {14, 50.0}, {19, 60.0}, {20, 50.0}, {31, 45.0}, {131, 55.0}};
  if (arms::test::full_case_lists()) fixed.emplace_back(19, 55.0);
  // The clearance (a fraction of BlockCrawl::kWheelSag) each layout's search starts from: the full
  // clearance, as build_exp5, except as below.
  std::vector<double> first_sag(fixed.size(), 1.0);
#ifdef ARMS_SANITIZED_BUILD
  // Under the sanitizers (they look for memory and undefined-behaviour faults, not for more layouts) the
  // first three take the search through each of its slanted options: the slanted push, the wheel's
  // forward lift and the swing's stability check. 14 at 60 mm starts from half the clearance, the pass
  // that crosses it: each pass plans from a fresh crawl, so its way is the one the whole sequence finds;
  // the full clearance's passes before it fail after their 400 cycles each, most of the layout's time
  // (the Release build runs them). The Release build plans all the layouts from the full clearance.
  fixed.resize(3);
  first_sag[1] = 0.5;
#endif
  const arms::motion::Stance stance;
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    const auto [seed, h] = fixed[i];
    const Blocks field = make_blocks(seed, h * 1e-3, stance.wheel_x + 0.06 + 0.02);
    bool found = false;
    BlockCrawl crawl(field, stance);
    for (const double sag : {1.0, 0.5, 0.0}) {  // the wheel's clearance for the torso's yield, as build_exp5
      if (sag > first_sag[i]) continue;
      for (const double end : {0.21, 0.05}) {
        if (found) break;
        crawl = BlockCrawl(field, stance);
        crawl.set_wheel_sag(sag * BlockCrawl::kWheelSag);
        BlockCrawl::Search search;
        search.slanted = true;
        found = BlockCrawl::cross(crawl, field.x_end() + end, search);
      }
    }
    ASSERT_TRUE(found) << "seed " << seed << " H " << h << ": " << crawl.message();
    arms::mujoco::Experiment e;
    std::string error;
    double margin = 0.0;
    ASSERT_TRUE(arms::mujoco::finish_terrain_plan(crawl.planner(), "exp5", stance, field.mjcf(1.0), e, margin, error))
        << "seed " << seed << " H " << h << ": " << error;
    EXPECT_GE(margin, arms::motion::kRequiredStabilityMargin);
    EXPECT_GT(e.planned.back().x, field.x_end() + 0.02);
  }
}

// The plans' joint margin (build_exp5's acceptance, BasicTerrainPlanner::joint_margin()) against brute
// force over the interpolated segments: the finished scenario sampled every 0.2 ms (2.5x finer than
// the check), each arm's IK followed from the nominal joints sample to sample, each sample's Arms 1-3
// angles checked for their distance from Table I's limits and for the nominal branches by the angles
// themselves (Arm 1's elbow theta12 > 0, the knees theta23, theta33 > 0: the mirrored elbow that
// made seeds 0 @ 50 mm, 9 @ 60 and 99 @ 40 fall). The layouts: those three and a random one.
TEST(BlockLayout, Exp5PlansKeepTheirJointsOffTheLimitsBetweenKeyframes) {
  std::vector<std::pair<std::int64_t, double>> layouts = {{0, 50.0}, {9, 60.0}, {99, 40.0}};
  std::mt19937_64 pick(arms::test::kSeed + 811);
  for (int i = 0; i < 1; ++i) {
    const auto seed = static_cast<std::int64_t>(pick() >> 1);
    layouts.emplace_back(seed, 20.0 + 40.0 * std::uniform_real_distribution<double>(0.0, 1.0)(pick));
  }
#ifdef ARMS_SANITIZED_BUILD
  // Under the sanitizers (they look for memory and undefined-behaviour faults, not for more layouts):
  // the first layout only (255 s for the four there). The Release build checks all four.
  layouts.resize(1);
#endif
  const arms::motion::RobotModel model;
  const arms::kinematics::WheelArmd a1(model.body.arm1);
  const arms::kinematics::LegArmd a2(model.body.arm2), a3(model.body.arm3);
  for (const auto& [seed, h] : layouts) {
    arms::mujoco::RunOptions o;
    o.experiment = "exp5";
    o.block_seed = seed;
    o.block_height_mm = h;
    arms::mujoco::Experiment e;
    std::string error;
    ASSERT_TRUE(arms::mujoco::build_exp5(o, e, error)) << "seed " << seed << " H " << h << ": " << error;
    arms::motion::Samplerd sampler(e.scenario);
    Eigen::Matrix<double, arms::kinematics::kArmJointCount, 1> q = arms::motion::nominal_joints();
    double worst = std::numeric_limits<double>::infinity();
    bool nominal = true;
    for (double t = e.scenario.start_time(); t <= e.scenario.end_time(); t += 2e-4) {
      const auto c = sampler.sample(t).command;
      q.segment<3>(0) = a1.ik(c.arm1, q.segment<3>(0)).q;
      q.segment<3>(3) = a2.ik(c.arm2, q.segment<3>(3)).q;
      q.segment<3>(6) = a3.ik(c.arm3, q.segment<3>(6)).q;
      nominal = nominal && q[1] > 0.0 && q[5] > 0.0 && q[8] > 0.0;
      for (std::size_t j = 0; j < 9; ++j) {
        const auto& lim = arms::robot::kArmsJoints[j].limits;
        const double x = q[static_cast<Eigen::Index>(j)];
        worst = std::min({worst, x - lim.angle_min, lim.angle_max - x});
      }
    }
    EXPECT_TRUE(nominal) << "seed " << seed << " H " << h;
    EXPECT_GE(worst, arms::mujoco::detail::BlockCrawl::kSampledMargin) << "seed " << seed << " H " << h;
  }
}

// BlockCrawl::wheel_across() (the wheel's swing between its lift and the point over its landing, the
// way the search checks) against the sampler itself: random swings (lifts straight up or 1-2 cm
// forward, 1-5 cm high, 4-14 cm forward, tops 0.5-4 cm over the higher end, the torso pitched
// 0-0.1 rad nose-down or up first) planned with the wheel_to() keyframes the crawl uses (0.2, 0.5 and
// 0.3 of the swing), the finished scenario sampled along the swing's slanted part: the wheel's contact
// (the commanded centre taken back to the ground frame, a radius below it) is wheel_across()'s point to
// 1e-9 m. The straight line between the keyframes is 0.5 cm or more off it in some swings.
TEST(BlockLayout, WheelAcrossIsTheSampledSwing) {
  using arms::mujoco::detail::BlockCrawl;
  std::mt19937_64 rng(arms::test::kSeed + 907);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const arms::motion::Stance stance;
  const double r = arms::robot::arms_arm1<double>().wheel_radius;
  int checked = 0;
  double off_line = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const Blocks field = make_blocks(rng() >> 1, 0.02, stance.wheel_x + r + 0.3);  // the blocks far ahead
    BlockCrawl crawl(field, stance);
    auto& p = crawl.planner();
    const double pitch = 0.1 * (2.0 * u(rng) - 1.0);
    const Eigen::Vector3d wheel = p.state().wheel_contact;
    if (pitch != 0.0) p.pitch_up(std::fabs(pitch), 0.5, pitch > 0.0, wheel);
    const auto pose = p.state().pose;
    const Eigen::Vector3d a = p.state().wheel_contact;
    const double dx = 0.01 * static_cast<double>(rng() % 3);
    const Eigen::Vector3d lift = a + Eigen::Vector3d(dx, 0.0, 0.01 + 0.04 * u(rng));
    const Eigen::Vector3d land = p.wheel_on_ground(a.x() + 0.04 + 0.10 * u(rng));
    const Eigen::Vector3d over(land.x(), land.y(), std::max(land.z(), lift.z()) + 0.005 + 0.035 * u(rng));
    const double t0 = p.time(), d = 0.9;
    p.wheel_to(lift, 0.2 * d);
    p.wheel_to(over, 0.5 * d);
    p.wheel_to(land, 0.3 * d);
    if (!p.ok()) continue;  // out of Arm 1's reach
    const arms::motion::Generated gen = p.finish();
    ASSERT_TRUE(gen.ok());
    arms::motion::Samplerd sampler(gen.scenario);
    for (double w = 0.0; w <= 1.0 + 1e-12; w += 0.05) {
      const double t = gen.scenario.start_time() + t0 + 0.2 * d + w * 0.5 * d;
      const Eigen::Vector3d centre = arms::motion::KeyframeBuilder::to_ground(pose, sampler.sample(t).command.arm1.position);
      const Eigen::Vector3d contact = centre - Eigen::Vector3d(0.0, 0.0, r);
      const Eigen::Vector3d expected = BlockCrawl::wheel_across(pose, a, lift, over, land, w);
      ASSERT_LT((contact - expected).norm(), 1e-9) << "trial " << trial << " w " << w;
      off_line = std::max(off_line, (contact - (lift + w * (over - lift))).norm());
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(off_line, 0.005);
}

}  // namespace

TEST(BlockLayout, Exp5SwingCommandsStayWithinTheJointRates) {
  // While a contact swings (from its lift to its set-down, its support bit clear in the plan's keyframe
  // table), the planned commands (the sampler's, the feet raised by their radius as the runner commands
  // them) through the controller's own IK (RobotTrajectory in the paper's trajectory mode) stay within
  // every joint's velocity and acceleration limits, by finite differences of the IK's joint commands at
  // the trajectory period T: the condition under which the paper's step 1 passes a command unchanged. A
  // foot's swing planned in its nominal 0.6 s moved its knee at up to 380 rad/s^2 (the limit 200), and
  // the paper's mode overshot each by up to 0.3 rad and rang. Random fields over the stated ranges,
  // planned as build_exp5 plans them. (Outside the swings a push can start with Arm 1 near its full
  // stretch, where a 0.1 mm kink of its IK's elbow angle reads as 300 rad/s^2 for one sample: not
  // checked here.)
  using arms::mujoco::detail::BlockCrawl;
  const arms::motion::Stance stance;
  std::mt19937_64 pick(arms::test::kSeed + 811);
  const int trials = kRandomPlans;
  for (int trial = 0; trial < trials; ++trial) {
    const auto seed = static_cast<std::uint64_t>(pick() >> 1);
    const double h = 20.0 + 40.0 * std::uniform_real_distribution<double>(0.0, 1.0)(pick);
    const Blocks field = make_blocks(seed, h * 1e-3, stance.wheel_x + 0.06 + 0.02);
    BlockCrawl crawl(field, stance);
    bool found = false;
    for (int pass = 0; pass < 4 && !found; ++pass) {  // build_exp5's searches
      crawl = BlockCrawl(field, stance);
      BlockCrawl::Search search;
      search.slanted = pass >= 2;
      found = BlockCrawl::cross(crawl, field.x_end() + (pass % 2 == 0 ? 0.21 : 0.05), search);
    }
    ASSERT_TRUE(found) << "seed " << seed << " H " << h << ": " << crawl.message();
    arms::mujoco::Experiment e;
    std::string error;
    double margin = 0.0;
    ASSERT_TRUE(arms::mujoco::finish_terrain_plan(crawl.planner(), "exp5", stance, field.mjcf(1.0), e, margin, error))
        << error;
    const auto& keys = crawl.planner().keys();
    arms::robot::RobotParameters<double> p = arms::robot::arms_robot<double>();
    for (auto& j : p.joints) j.mode = arms::TrajectoryMode::kPaper;
    const Eigen::Matrix<double, arms::kinematics::kArmJointCount, 1> q0 = arms::motion::nominal_joints();
    std::array<double, arms::robot::kJointCount> start{};
    for (std::size_t j = 0; j < arms::kinematics::kArmJointCount; ++j) start[j] = q0[static_cast<Eigen::Index>(j)];
    arms::robot::RobotTrajectory<double> traj(p, start);
    ASSERT_TRUE(traj.config().ok());
    arms::motion::SamplerOptions so;
    so.initial_wheel_angle = 0.0;
    arms::motion::Samplerd sampler(e.scenario, so);
    const double T = p.trajectory_period();
    const long n = static_cast<long>((e.scenario.end_time() - e.scenario.start_time()) / T);
    const std::uint8_t contacts = arms::mujoco::kWheel | arms::mujoco::kFoot2 | arms::mujoco::kFoot3;
    std::array<double, 9> prev{}, prev_v{}, worst_a{};
    std::size_t key = 0;
    bool swung[3] = {false, false, false};  // the segments of samples k, k - 1, k - 2
    long checked = 0;
    for (long k = 0; k < n; ++k) {
      const double tp = static_cast<double>(k) * T;
      while (key + 1 < keys.size() && keys[key].t < tp) ++key;
      swung[2] = swung[1], swung[1] = swung[0];
      swung[0] = k > 0 && (keys[key].support & contacts) != contacts;
      arms::robot::RobotCommand<double> c = sampler.sample(e.scenario.start_time() + tp).command;
      c.arm2.z() += e.model.foot_radius;
      c.arm3.z() += e.model.foot_radius;
      (void)traj.step(c);
      const bool check = swung[0] || swung[1] || swung[2];
      checked += check ? 1 : 0;
      for (std::size_t j = 0; j < 9; ++j) {
        const double q = traj.joint_command()[j];
        const arms::JointLimits<double>& l = arms::robot::kArmsJoints[j].limits;
        if (k >= 1) {
          const double v = (q - prev[j]) / T;
          if (check) {
            ASSERT_LE(std::fabs(v), l.velocity_max) << "joint " << j << " at " << tp << " s";
          }
          if (k >= 2 && check) {
            const double a = (v - prev_v[j]) / T;
            worst_a[j] = std::max(worst_a[j], std::fabs(a));
            ASSERT_LE(std::fabs(a), l.acceleration_max)
                << "joint " << j << " at " << tp << " s, seed " << seed << " H " << h;
          }
          prev_v[j] = v;
        }
        prev[j] = q;
      }
    }
    EXPECT_GT(checked, n / 5);  // the swings are a good share of the crawl
    for (std::size_t j = 0; j < 9; ++j) std::printf("%.0f ", worst_a[j]);
    std::printf("rad/s^2: the largest |acceleration| of each joint's command in the swings, seed %llu\n",
                static_cast<unsigned long long>(seed));
  }
}

TEST(BlockLayout, Exp5NoWayMessageStatesTheFarthestTorsoX) {
  // A search cut short (its cycle budget spent) fails with the farthest torso x it reached, not with the
  // x it backtracked to (the start's, 0.000 m here): the message once ended with "(torso at x = 0.000 m)".
  using arms::mujoco::detail::BlockCrawl;
  const arms::motion::Stance stance;
  const Blocks field = make_blocks(1, 0.05, stance.wheel_x + 0.06 + 0.02);
  for (const int budget : {2, 3}) {
    BlockCrawl crawl(field, stance);
    const double start = crawl.planner().torso_x();
    BlockCrawl::Search search;
    search.budget = budget;
    ASSERT_FALSE(BlockCrawl::cross(crawl, field.x_end() + 0.21, search));
    EXPECT_GT(search.farthest, start + 0.02);
    const std::string& m = crawl.message();
    EXPECT_EQ(m.rfind("no way across found, the farthest torso x " + std::to_string(search.farthest) + " m", 0), 0u)
        << m;
    char at_start[64];
    std::snprintf(at_start, sizeof(at_start), "(torso at x = %.3f m)", start);
    EXPECT_EQ(m.find(at_start), std::string::npos) << m;
  }
}
