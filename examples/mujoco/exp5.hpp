// SPDX-License-Identifier: MIT
//! @file
//! exp5 (the paper's Exp. 5, block terrain) for arms_sim: the field of blocks (blocks.hpp) and the
//! static crawl planned over it with the layout known (terrain.hpp's BasicTerrainPlanner).
//!
//! ## The crawl (BlockCrawl)
//! No contact rolls over a block's edge: the wheel (r = 6 cm) and the passive wheels (r = 5 cm) cannot
//! climb a face of 2-6 cm, and the wheel would slip on it. Every contact is set down on a flat spot of a
//! top (Blocks::rests_flat(), a margin kept for the open loop) and held there while the others move; the
//! torso's height is set by the passive wheels resting on the top under them. One cycle:
//!   1. the feet step forward, one at a time, to x_B 0.19-0.25 m (ahead of the centre of mass, x_B about
//!      0.13 m), the wheel, the passive wheels and the other foot supporting;
//!   2. Arm 1 swings its wheel forward over the blocks to a flat spot it reaches, the feet and the passive
//!      wheels supporting (the centre of mass behind the feet' line); where Arm 1 alone cannot (onto the
//!      first block from the floor, down from the last), the torso pitches about the passive wheels'
//!      axle first (nose-up with the wheel carried, nose-down with the wheel on its top);
//!   3. the feet step back to x_B 0-0.09 m (behind the centre of mass);
//!   4. Arms 1-3 lift the torso until the passive wheels clear the tops on their way by 1.5 cm (straight
//!      up, or slanted forward by kSlant: below), Arms 2 and 3 push it forward over the fixed feet and
//!      wheel (the support the wheel and the feet, the centre of mass ahead of the feet' line) and set
//!      the passive wheels down on a flat spot.
//! After 2 and 4 the torso pitches about the axle to the terrain's line between the passive wheels'
//! contact and the wheel's (settled()), so Arm 1 stays near its nominal posture on any block.
//! Every straight move of a swing takes at least the time that keeps the joints' commands within half
//! their velocity and acceleration limits (swing(), segment_time()): the paper's trajectory mode passes
//! such commands unchanged; a foot's forward move planned faster overshot there and rang.
//! Each candidate keyframe is checked by the arms' IK from the nominal branch with a margin of 0.04 rad
//! from every angle limit (and on the nominal branches: Arm 1's elbow theta12 > 0.2 rad and its theta13
//! near 0, the knees bent the nominal way), at the commanded points and at the feet raised by their radius
//! as the runner commands them, along the whole path (the wheel's swing on the sampler's own curve,
//! wheel_across()), so no choice asks for an unreachable keyframe. build_exp5 then samples the finished
//! plan every 0.5 ms as the controller's IK follows it (BasicTerrainPlanner::joint_margin()) and takes
//! it only if every joint of Arms 1-3 stays kSampledMargin from its limits on the start's branches. The choices (the wheel's landing
//! and the push's length) are searched depth first, the farthest first (cross()).
//!
//! ## The slanted lift (the step off the last block)
//! From the last block the wheel must go down to the floor, at least sqrt(2 r H - H^2) + kWheelMargin
//! past the field's edge (r = 6 cm: 4.1-6.8 cm for a last block of 1-6 cm), up to 0.5 m ahead of the
//! torso: Arm 1 is then near its full stretch, and a push lifted straight up by 1.5-3.5 cm (the clearance
//! plus the next top's step) takes the wheel out of its reach. Before the step the wheel on the last
//! block keeps Arm 1 folded to near theta12's limit, so the torso x that allows both the fold and the
//! reach is a window of a few cm, and where a block's edge leaves the passive wheels no flat spot in it
//! no straight push leads on (seed 14 at 42 mm: the torso had to be at 0.86-0.90 m, the passive wheels'
//! spots end at 0.853 m on the second block and start at 0.901 m on the third). A lift that moves the
//! torso kSlant forward as it rises keeps the reach (at the stretch the arm's line falls about 1:2, so
//! each cm up needs about 0.5 cm forward); with it the wheel plans try the nose-down pitches every
//! 0.01 rad (wheel_plan()), the wheel's swing may lift forward (swing_path()) and its keyframes are
//! checked for the stability margin (swing_margin()). The passive wheels leave their top along the slant's straight
//! line and must stay 0.8 kClearance x the fraction of it done above the blocks, checked at 5 points
//! (lift_clear()): between two points (6 mm along x at most) the corner arc of a step dh <= 2 cm within
//! the field (curvature at most r^2 / (r - dh)^3, r = 5 cm) bulges about 0.4 mm over the line, less
//! than the 2.4 mm the margin grows per point, and the line starts at least kPassiveMargin before the
//! arc (a seeded test checks accepted lifts against brute force over the profile, the first step too). These
//! options are used only where the straight ones alone find no way (build_exp5 searches with those for
//! both ends first, so a plan found so is unchanged), and then at each cycle only after every straight
//! one there has led nowhere (cross()). Static
//! stability over
//! the recorded support is checked at every 0.5 ms sample of the finished scenario
//! (BasicTerrainPlanner::check_stability); build_exp5 refuses a plan that breaks it (exit 1).
//! In the run the contacts are placed from a pose estimate of the torso and its lag behind the plan is
//! taken up while the legs carry it (crawl_feedback.hpp, add_crawl_feedback()): open loop the torso fell
//! behind by up to 2.4 cm and the contacts landed up to 5 cm off their flat spots.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "arms/detail/exact_compare.hpp"
#include "arms/kinematics.hpp"
#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "mujoco/blocks.hpp"
#include "mujoco/crawl_feedback.hpp"
#include "mujoco/experiment.hpp"
#include "mujoco/terrain.hpp"

namespace arms::mujoco {

namespace detail {

//! The crawl over a Blocks field (file comment).
class BlockCrawl {
 public:
  using Planner = BasicTerrainPlanner<Blocks>;
  using State = Planner::State;
  //! A swing's straight lift and the height of its top (swing_path()); lift NaN: none.
  struct Swing {
    double lift = std::numeric_limits<double>::quiet_NaN(), top = 0.0;
    double lift_dx = 0.0;  ///< m, the lift's way forward (swing_path()'s `forward`)
  };

  BlockCrawl(const Blocks& field, const motion::Stance& stance)
      : f_(field), p_(field, stance), body_(model_.body), masses_(robot::arms_mass_properties(model_.body)) {}

  [[nodiscard]] Planner& planner() noexcept { return p_; }
  [[nodiscard]] bool ok() const noexcept { return ok_ && p_.ok(); }
  //! The torso's nose-down yield (rad) the wheel's swings keep their clearance for (sag()); before planning.
  void set_wheel_sag(double rad) noexcept { wheel_sag_ = rad; }
  [[nodiscard]] const std::string& message() const noexcept { return message_.empty() ? p_.message() : message_; }

  //! Arms 1-3 reach `st` on their nominal branches with kMargin from every limit (file comment).
  [[nodiscard]] bool reachable(const State& st) const {
    for (int raised = 0; raised < 2; ++raised) {
      kinematics::GroundContacts<double> c = st.contacts();
      if (raised == 1) {
        c.foot2.z() += Planner::kFootRadius;
        c.foot3.z() += Planner::kFootRadius;
      }
      const auto r = body_.torso_ik(st.pose, c, motion::nominal_joints());
      for (std::size_t a = 0; a < 3; ++a) {
        if (r.arm_status[a] != kinematics::IkStatus::kOk) return false;
      }
      for (std::size_t j = 0; j < 9; ++j) {
        const robot::JointSpec& s = robot::kArmsJoints[j];
        const double q = r.q[static_cast<Eigen::Index>(j)];
        if (q < s.limits.angle_min + kMargin || q > s.limits.angle_max - kMargin) return false;
      }
      // The nominal branches: Arm 1's elbow (theta12 > 0; the other branch mirrors it to theta12 < 0) and
      // steering (theta13 near 0), the knees bent the nominal way. Without the elbow's, a push's end on
      // Arm 1's other elbow branch was accepted (theta12 -1.69 rad, inside its limits) while the push
      // itself, sampled as the controller's IK follows it from branch 0, ran theta12 into its limit.
      if (r.q[1] < 0.2 || std::fabs(r.q[2]) > 1.0 || r.q[5] < 0.2 || r.q[8] < 0.2) return false;
    }
    return true;
  }

  //! The state of cross()'s search: cycles left to try, the farthest torso x reached and why it stopped.
  struct Search {
    int budget = 400;
    double farthest = -1.0;
    std::string why;
    bool slanted = false;  ///< the slanted-lift options too (file comment), after the straight ones
  };
  //! Crawls until the torso is at x >= target (file comment): a depth-first search over the cycles, the
  //! farthest wheel landing and shift first (greedy), backtracking to the nearer options (kOptions
  //! each) when a cycle has no way on, at most `search.budget` cycles tried in all. false: no way found
  //! (c's message says how far it got).
  static bool cross(BlockCrawl& c, double target, Search& search) {
    const bool top = search.farthest < 0.0;
    const bool found = cross_from(c, target, search);
    if (!found && top) {
      c.fail("no way across found, the farthest torso x " + std::to_string(search.farthest) + " m: " + search.why,
             std::numeric_limits<double>::quiet_NaN());  // the torso's x here is the backtracked start's
    }
    return found;
  }

 private:
  static bool cross_from(BlockCrawl& c, double target, Search& search) {
    const double xt = c.p_.torso_x();
    if (xt >= target - 1e-9) return true;
    if (xt > search.farthest) search.farthest = xt, search.why.clear();
    if (--search.budget < 0) return false;
    BlockCrawl a = c;
    const auto stop = [&](const std::string& why) {
      if (xt >= search.farthest && search.why.empty()) search.why = why;
      return false;
    };
    if (!a.feet_to(0.19, 0.25, 0.21)) return stop(a.message());
    // The plain options first; with search.slanted the ones that need a slanted lift (kSlant) only when
    // none of them leads across, each generated only then (they cost a second IK scan).
    std::vector<WheelPlan> wheels = a.wheel_options(false);
    for (std::size_t i = 0, plain = wheels.size(); i <= wheels.size(); ++i) {
      if (i == wheels.size()) {
        if (i != plain || !search.slanted) break;
        for (const WheelPlan& w : a.wheel_options(true)) {
          const bool seen = std::any_of(wheels.begin(), wheels.end(),
                                        [&w](const WheelPlan& o) { return o.x == w.x && o.pitch == w.pitch; });
          if (!seen) wheels.push_back(w);
        }
        if (i == wheels.size()) break;
      }
      const WheelPlan w = wheels[i];
      BlockCrawl b = a;
      b.apply(w);
      if (!b.feet_to(0.0, 0.09, 0.08)) {
        stop(b.message());
        continue;
      }
      std::vector<Shift> shifts = b.shift_options(target, false);
      for (std::size_t k = 0, plain_shifts = shifts.size(); k <= shifts.size(); ++k) {
        if (k == shifts.size()) {
          for (const Shift& x :
               k == plain_shifts && search.slanted ? b.shift_options(target, true) : std::vector<Shift>{}) {
            const bool seen = std::any_of(shifts.begin(), shifts.end(),
                                          [&x](const Shift& o) { return o.x == x.x && o.slant == x.slant; });
            if (!seen) shifts.push_back(x);
          }
          if (k == shifts.size()) {
            if (k == 0) stop("no flat spot reachable for the passive wheels");
            break;
          }
        }
        BlockCrawl d = b;
        d.apply_shift(shifts[k].x, shifts[k].slant);
        if (!d.ok()) continue;
        if (cross_from(d, target, search)) {
          c = std::move(d);
          return true;
        }
      }
    }
    if (wheels.empty()) return stop("no flat spot ahead for the wheel");
    return false;
  }

 public:
  //! The passive wheels' axle in the ground frame relative to the torso origin at nose-up `pitch`.
  [[nodiscard]] Eigen::Vector3d axle(double pitch) const noexcept {
    kinematics::TorsoPose<double> pose;
    pose.pitch = -pitch;
    return pose.rotation() * Eigen::Vector3d(masses_.passive.axle_x, 0.0, masses_.passive.axle_z);
  }
  //! The nose-up pitch of the terrain between the passive wheels' and the wheel's contacts of `st` (the
  //! torso pitched about the axle to it: the torso parallel to that line).
  [[nodiscard]] double terrain_pitch(const State& st) const noexcept {
    const Eigen::Vector3d a = axle(-st.pose.pitch);
    const double xp = st.pose.x + a.x(), zp = st.pose.height + a.z() - masses_.passive.radius;
    const Eigen::Vector3d& w = st.wheel_contact;
    return std::atan2(w.z() - zp, w.x() - xp);
  }
  //! `st` pitched nose-up to `pitch` about the passive wheels' axle (BasicTerrainPlanner::pitch_up()).
  [[nodiscard]] State pitched(const State& st, double pitch) const noexcept {
    State s = st;
    const Eigen::Vector3d g = st.pose.translation() + axle(-st.pose.pitch);
    const Eigen::Vector3d t = g - axle(pitch);
    s.pose.pitch = -pitch;
    s.pose.x = t.x();
    s.pose.height = t.z();
    return s;
  }
  //! `st` (resting) pitched about the axle to the terrain's pitch, or 3/4 or 1/2 of the way there, the
  //! first the arms reach (else `st`): Arm 1's wheel kept near its nominal height below the torso
  //! wherever the blocks put it.
  [[nodiscard]] State settled(const State& st) const {
    const double target = terrain_pitch(st);
    for (double f : {1.0, 0.75, 0.5}) {
      const State s = pitched(st, -st.pose.pitch + f * (target + st.pose.pitch));
      if (reachable(s)) return s;
    }
    return st;
  }
  //! Pitches the torso to settled().
  void repitch() {
    const State& st = p_.state();
    const State s = settled(st);
    if (std::fabs(s.pose.pitch - st.pose.pitch) < 1e-6) return;
    const Eigen::Vector3d wheel = st.wheel_contact;
    p_.pitch_up(-s.pose.pitch, kRepitch, false, wheel);
  }

  //! Steps each foot not yet in x_B [lo, hi] (torso frame, from the torso x) to the flat spot there
  //! nearest x_B = pref (feet 3 then 2), along a swing_path(); spots flat also kLag behind first.
  bool feet_to(double lo, double hi, double pref) {
    for (int which : {3, 2}) {
      const State& st = p_.state();
      const double xt = p_.torso_x();
      const Eigen::Vector3d now = which == 2 ? st.foot2 : st.foot3;
      const double rel = now.x() - xt;
      if (rel >= lo && rel <= hi && f_.rests_flat(now.x(), Planner::kFootRadius, kFootMargin)) continue;
      double best = std::numeric_limits<double>::quiet_NaN();
      Swing best_swing;
      // Spots flat also kLag behind first (the lag, wheel_options()), then any.
      for (int pass = 0; pass < 2 && std::isnan(best); ++pass) {
        for (double x = xt + lo; x <= xt + hi + 1e-9; x += 0.002) {
          if (!f_.rests_flat(x, Planner::kFootRadius, kFootMargin)) continue;
          if (pass == 0 && !f_.rests_flat(x - kLag, Planner::kFootRadius, kFootMargin)) continue;
          if (!std::isnan(best) && std::fabs(x - xt - pref) >= std::fabs(best - xt - pref)) continue;
          const Swing w = swing_path(which, p_.foot_on_ground(x, now.y()));
          if (std::isnan(w.lift)) continue;
          best = x;
          best_swing = w;
        }
      }
      if (std::isnan(best)) return fail("no flat spot for foot " + std::to_string(which), xt);
      swing(which, p_.foot_on_ground(best, now.y()), best_swing, kFootSwing);
    }
    return true;
  }

  //! The farthest flat spot ahead of the wheel of `st` that Arm 1 reaches along a swing_path() and from
  //! which the torso can rise for the push (shift()), straight up (slant 0) or slanted forward by
  //! `slant` (lift_clear()): its x (NaN: none) and the swing.
  [[nodiscard]] double wheel_landing(const State& st, Swing& swing,
                                     double below = std::numeric_limits<double>::infinity(), bool lag_safe = false,
                                     double slant = 0.0) const {
    const double xt = st.pose.x, r = model_.body.arm1.wheel_radius;
    for (double x = std::min(xt + 0.60, below); x > st.wheel_contact.x() + 0.02; x -= 0.002) {
      if (!f_.rests_flat(x, r, kWheelMargin)) continue;
      if (lag_safe && !f_.rests_flat(x - kLag, r, kWheelMargin)) continue;
      const Eigen::Vector3d land = p_.wheel_on_ground(x);
      State raised = st;
      raised.wheel_contact = land;
      raised = settled(raised);  // as repitch() will set it
      if (slant > 0.0) {
        const double lifted = raised_height(raised.pose.x, raised.pose.x + slant + 0.04, -raised.pose.pitch);
        if (!lift_clear(raised, slant, lifted)) continue;
      } else {
        raised.pose.height = raised_height(raised.pose.x, raised.pose.x + 0.04, -raised.pose.pitch);
        if (!reachable(raised)) continue;
      }
      swing = swing_path(st, 1, land, slant > 0.0);
      if (std::isnan(swing.lift)) continue;
      // With a slanted push (the wheel reaching far down off the last block), the swing's keyframes are
      // also checked for static stability over the feet and the passive wheels, the support then: the
      // wheel held far ahead moves the centre of mass towards the feet' line.
      if (slant > 0.0) {
        const Eigen::Vector3d lift = st.wheel_contact + Eigen::Vector3d(swing.lift_dx, 0.0, swing.lift);
        const Eigen::Vector3d over(land.x(), land.y(), swing.top);
        bool stable = true;
        for (const Eigen::Vector3d& q : {lift, Eigen::Vector3d(0.5 * (lift + over)), over, land}) {
          State k = st;
          k.wheel_contact = q;
          stable = stable && swing_margin(k) >= motion::kRequiredStabilityMargin;
        }
        if (!stable) continue;
      }
      return x;
    }
    return std::numeric_limits<double>::quiet_NaN();
  }
  //! The static stability margin (m) of `st` over the feet and the passive wheels (the support while
  //! the wheel swings), as BasicTerrainPlanner::check_stability() computes it at a sample.
  [[nodiscard]] double swing_margin(const State& st) const {
    const auto r = body_.torso_ik(st.pose, st.contacts(), motion::nominal_joints());
    Eigen::Matrix<double, kinematics::kArmJointCount, 1> q = r.q;
    q.segment<2>(9) = st.q4;
    const robot::CentreOfMass com = robot::centre_of_mass(model_.body, masses_, q, Eigen::Vector3d::Zero(), 0.0);
    const robot::PassiveWheels& pw = masses_.passive;
    const auto ground = [&st](const Eigen::Vector3d& b) {
      return motion::KeyframeBuilder::to_ground(st.pose, b).head<2>().eval();
    };
    std::array<Eigen::Vector2d, 8> pts;
    pts[0] = st.foot2.head<2>();
    pts[1] = st.foot3.head<2>();
    pts[2] = ground(Eigen::Vector3d(pw.axle_x, pw.half_track, pw.axle_z - pw.radius));
    pts[3] = ground(Eigen::Vector3d(pw.axle_x, -pw.half_track, pw.axle_z - pw.radius));
    return motion::support_margin(pts, 4, ground(com.position));
  }
  //! How the wheel goes forward from a state: pitched nose-up by `pitch` > 0 about the axle first, the
  //! wheel carried up with the torso (Arm 1 alone cannot lift it onto a block of about 6 cm from the
  //! floor: theta11's limit, as in exp7), or nose-down by -pitch > 0 more than it is, the wheel on the
  //! ground (which brings the floor after the last block within Arm 1's reach below the torso), or
  //! neither (0); then swung to x. x NaN: no way.
  struct WheelPlan {
    double pitch = 0.0, x = std::numeric_limits<double>::quiet_NaN();
    Swing swing;
  };
  [[nodiscard]] WheelPlan wheel_plan(const State& st, double below = std::numeric_limits<double>::infinity(),
                                     bool lag_safe = false, double slant = 0.0) const {
    WheelPlan w;
    w.x = wheel_landing(st, w.swing, below, lag_safe, slant);
    if (!std::isnan(w.x)) return w;
    // With a slanted lift the nose-down pitches are tried every 0.01 rad: off the last block the wheel
    // on its top binds Arm 1's fold (nose-down folds it) and the floor ahead its reach (nose-down brings
    // it closer), 0.01 rad moving Arm 1's mount about 3.5 mm, and the pitch that allows both is narrow.
    static constexpr double kPlain[] = {0.06, 0.1, 0.15, -0.04, -0.07, -0.1};
    static constexpr double kFine[] = {0.06, 0.1, 0.15, -0.02, -0.03, -0.04, -0.05, -0.06, -0.07, -0.08, -0.09, -0.1};
    const bool fine = slant > 0.0;
    for (std::size_t i = 0; i < (fine ? std::size(kFine) : std::size(kPlain)); ++i) {
      const double pitch = fine ? kFine[i] : kPlain[i];
      const State sp = pitch > 0.0 ? carried_up(st, pitch) : pitched(st, -st.pose.pitch + pitch);
      if (!reachable(sp)) continue;
      w.pitch = pitch;
      w.x = wheel_landing(sp, w.swing, below, lag_safe, slant);
      if (!std::isnan(w.x)) return w;
    }
    w.x = std::numeric_limits<double>::quiet_NaN();
    return w;
  }
  //! Up to kOptions wheel plans, the farthest first, at least kOptionStep apart, whose landing is flat
  //! also kLag behind it (the open loop's torso lags its plan by 1-2.5 cm, measured, and the wheel is
  //! placed from the torso: planned within the margin of a block's rear edge, it landed on the edge and
  //! rolled off it, at mass x1.1), then up to kOptions more without that. `slanted`: the same for
  //! landings from which the torso rises for the push only along a slanted lift (kSlant).
  [[nodiscard]] std::vector<WheelPlan> wheel_options(bool slanted = false) const {
    std::vector<WheelPlan> out;
    for (const bool lag_safe : {true, false}) {
      double below = std::numeric_limits<double>::infinity();
      for (int i = 0; i < kOptions; ++i) {
        const WheelPlan w = wheel_plan(p_.state(), below, lag_safe, slanted ? kSlant : 0.0);
        if (std::isnan(w.x)) break;
        const bool seen = std::any_of(out.begin(), out.end(), [&w](const WheelPlan& o) { return o.x == w.x; });
        if (!seen) out.push_back(w);
        below = w.x - kOptionStep;
      }
    }
    return out;
  }
  //! Swings the wheel forward by `w`, then pitches the torso to settled().
  void apply(const WheelPlan& w) {
    if (w.pitch > 0.0) p_.pitch_up(w.pitch, kRepitch, true);
    if (w.pitch < 0.0) {
      const Eigen::Vector3d wheel = p_.state().wheel_contact;
      p_.pitch_up(-p_.state().pose.pitch + w.pitch, kRepitch, false, wheel);
    }
    swing(1, p_.wheel_on_ground(w.x), w.swing, kWheelSwing);
    repitch();
  }
  //! `st` pitched nose-up to `pitch` about the axle with the wheel carried (fixed in the torso frame).
  [[nodiscard]] State carried_up(const State& st, double pitch) const {
    State s = pitched(st, pitch);
    s.wheel_contact =
        motion::KeyframeBuilder::to_ground(s.pose, motion::KeyframeBuilder::to_torso(st.pose, st.wheel_contact));
    return s;
  }
  //! The farthest torso x below `below` (and at most target + 0.05 m) to which the torso can be lifted
  //! (the passive wheels kClearance over the tops on their way), moved forward, its pitch kept, and set
  //! down, the passive wheels resting flat, the arms reaching every point of the way, and from which the
  //! next cycle's wheel swing is possible (after repitch(); with the torso pitched first only if
  //! `pitched_wheel`); NaN: none. With `slant` > 0 the lift goes slanted forward by it (lift_clear());
  //! `lookahead` false: the next wheel swing is not checked (the search finds out: checking it with
  //! every slanted option costs two wheel_plan() scans per candidate).
  [[nodiscard]] double shift_target(double target, double below, bool pitched_wheel, double slant = 0.0,
                                    bool lookahead = true) const {
    const State st = p_.state();
    Swing direct;
    const double xt = p_.torso_x(), pitch = -st.pose.pitch, x0 = xt + slant;
    const robot::PassiveWheels& pw = masses_.passive;
    const Eigen::Vector3d ax = axle(pitch);
    for (double x = std::min({xt + kMaxPush, target + 0.05, below}); x > x0 + 0.01; x -= 0.002) {
      if (!f_.rests_flat(x + ax.x(), pw.radius, kPassiveMargin)) continue;
      const double lifted = raised_height(xt, x, pitch);
      if (slant > 0.0 && !lift_clear(st, slant, lifted)) continue;
      bool all = true;
      for (double w : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        State s = st;
        s.pose.x = x0 + w * (x - x0);
        s.pose.height = lifted;
        all = all && reachable(s);
      }
      State s = st;
      s.pose.x = x;
      s.pose.height = rest(x, pitch);
      if (!all || !reachable(s)) continue;
      if (lookahead &&
          (pitched_wheel ? std::isnan(wheel_plan(settled(s)).x) : std::isnan(wheel_landing(settled(s), direct))))
        continue;
      return x;
    }
    return std::numeric_limits<double>::quiet_NaN();
  }
  //! The push's lift from `st` (resting) to `lifted`, slanted forward by `slant`: the arms reach it
  //! (at 5 points) and the passive wheels, leaving their top along a straight line, stay above the
  //! blocks by at least 0.8 kClearance x the fraction of the lift done (they leave their rest no
  //! flatter than the lift's own line, so no edge ahead is touched on the way).
  [[nodiscard]] bool lift_clear(const State& st, double slant, double lifted) const {
    const robot::PassiveWheels& pw = masses_.passive;
    const Eigen::Vector3d ax = axle(-st.pose.pitch);
    for (double w : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      State s = st;
      s.pose.x = st.pose.x + w * slant;
      s.pose.height = st.pose.height + w * (lifted - st.pose.height);
      const double zc = s.pose.height + ax.z(), xc = s.pose.x + ax.x();
      if (zc < f_.sphere_centre_z(xc, pw.radius) + 0.8 * w * kClearance || !reachable(s)) return false;
    }
    return true;
  }
  //! A push (apply_shift()): to torso x, its lift slanted forward by `slant` (0: straight up).
  struct Shift {
    double x = std::numeric_limits<double>::quiet_NaN(), slant = 0.0;
  };
  //! Up to kOptions shift targets, the farthest first, at least kOptionStep apart, from which the next
  //! wheel swing needs no pitching, then up to kOptions from which it does. `slanted`: up to kOptions
  //! with the straight lift, then kOptions with the slanted one, the next wheel swing not checked.
  [[nodiscard]] std::vector<Shift> shift_options(double target, bool slanted = false) const {
    std::vector<Shift> out;
    for (const int pass : {0, 1}) {
      const bool pitched_wheel = pass == 1;
      const double slant = slanted && pass == 1 ? kSlant : 0.0;
      double below = std::numeric_limits<double>::infinity();
      for (int i = 0; i < kOptions; ++i) {
        const double x = shift_target(target, below, pitched_wheel, slant, !slanted);
        if (std::isnan(x)) break;
        const bool seen =
            std::any_of(out.begin(), out.end(), [x, slant](const Shift& o) { return o.x == x && o.slant == slant; });
        if (!seen) out.push_back(Shift{x, slant});
        below = x - kOptionStep;
      }
    }
    return out;
  }
  //! The shift to torso x (shift_target()), then repitch().
  void apply_shift(double x, double slant = 0.0) {
    const State st = p_.state();
    const double xt = p_.torso_x(), pitch = -st.pose.pitch;
    const double lifted = raised_height(xt, x, pitch);
    p_.shift_torso(xt + slant, lifted, kLift);
    p_.shift_torso(x, lifted, kPush);
    p_.shift_torso(x, rest(x, pitch), kLift);
    repitch();
  }

  //! The torso height at torso x and nose-up `pitch` with the passive wheels resting on the terrain.
  [[nodiscard]] double rest(double x, double pitch) const noexcept {
    const Eigen::Vector3d a = axle(pitch);
    return f_.sphere_centre_z(x + a.x(), masses_.passive.radius) - a.z();
  }
  //! The torso height that keeps the passive wheels kClearance over every top between torso x a and b.
  [[nodiscard]] double raised_height(double a, double b, double pitch) const noexcept {
    const robot::PassiveWheels& pw = masses_.passive;
    const Eigen::Vector3d ax = axle(pitch);
    const double top = f_.highest(std::min(a, b) + ax.x() - pw.radius, std::max(a, b) + ax.x() + pw.radius);
    return std::max({top + pw.radius - ax.z() + kClearance, rest(a, pitch) + kClearance, rest(b, pitch) + kClearance});
  }

  //! The wheel's swing from the lift to `over` at w in [0, 1] as the sampler interpolates it
  //! (scenario_sampler.hpp): its keyframes a (at rest), lift, over, land at 0, 0.2, 0.7 and 1 of the
  //! swing (swing()), each torso-frame channel (the torso still, `pose`) the cubic Hermite with the
  //! monotone (Brodlie) tangents at lift and over. Not the straight line: where the lift is straight
  //! up, x's tangent at the lift is 0 but z's is not, so the wheel rises ahead of its way forward
  //! (0.6-1.3 cm over the line for a 1-6 cm rise), which folds theta11 towards its limit.
  [[nodiscard]] static Eigen::Vector3d wheel_across(const kinematics::TorsoPose<double>& pose, const Eigen::Vector3d& a,
                                                    const Eigen::Vector3d& lift, const Eigen::Vector3d& over,
                                                    const Eigen::Vector3d& land, double w) noexcept {
    const auto tangent = [](double d0, double d1, double h0, double h1) {
      if (!(d0 * d1 > 0.0)) return 0.0;
      const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
      return (w1 + w2) / (w1 / d0 + w2 / d1);
    };
    const Eigen::Vector3d pa = motion::KeyframeBuilder::to_torso(pose, a), p0 = motion::KeyframeBuilder::to_torso(pose, lift);
    const Eigen::Vector3d p1 = motion::KeyframeBuilder::to_torso(pose, over), pl = motion::KeyframeBuilder::to_torso(pose, land);
    constexpr double h0 = 0.2, h1 = 0.5, h2 = 0.3;
    const double w2 = w * w, w3 = w2 * w;
    const double b00 = 2.0 * w3 - 3.0 * w2 + 1.0, b10 = w3 - 2.0 * w2 + w, b01 = -2.0 * w3 + 3.0 * w2, b11 = w3 - w2;
    Eigen::Vector3d out;
    for (int c = 0; c < 3; ++c) {
      const double d0 = (p0[c] - pa[c]) / h0, d1 = (p1[c] - p0[c]) / h1, d2 = (pl[c] - p1[c]) / h2;
      const double m0 = arms::detail::exactly_equal(d0, d1) ? d0 : tangent(d0, d1, h0, h1);
      const double m1 = arms::detail::exactly_equal(d1, d2) ? d1 : tangent(d1, d2, h1, h2);
      out[c] = b00 * p0[c] + b10 * h1 * m0 + b01 * p1[c] + b11 * h1 * m1;
    }
    return motion::KeyframeBuilder::to_ground(pose, out);
  }
  static constexpr double kMargin = 0.04;         ///< rad, from every angle limit
  //! rad, from every angle limit at every 0.5 ms sample of the finished plan (build_exp5): kMargin less
  //! what the joints bend between the points the search checks (measured: 0.0005 rad at most).
  static constexpr double kSampledMargin = 0.035;
  static constexpr double kFootMargin = 0.01;     ///< m, the foot's flat spot, either side
  static constexpr double kWheelMargin = 0.008;   ///< m
  static constexpr double kPassiveMargin = 0.01;  ///< m
  static constexpr double kLag = 0.015;           ///< m, wheel_options() prefers landings flat this far behind
  static constexpr double kClearance = 0.015;     ///< m, over the tops in a swing or a lift
  static constexpr double kSwingLift = 0.01;      ///< m, a swing's first lift, straight up
  static constexpr double kWheelSag = 0.035;      ///< rad, the torso's nose-down yield a wheel swing allows (sag())
  static constexpr double kFootSwing = 0.6;       ///< s
  static constexpr double kWheelSwing = 0.9;      ///< s
  static constexpr double kLift = 0.5;            ///< s
  static constexpr double kPush = 1.0;            ///< s
  static constexpr double kMaxPush = 0.12;        ///< m, the longest push
  static constexpr double kRepitch = 0.5;         ///< s
  static constexpr int kOptions = 3;              ///< wheel landings and shifts tried per cycle
  static constexpr double kOptionStep = 0.02;     ///< m, between two options
  static constexpr double kSlant = 0.03;          ///< m, a slanted lift's way forward (lift_clear())
  //! Of the joints' velocity and acceleration limits, what a swing's planned commands use at most
  //! (segment_time()): the rest is left to the feedback's aim (crawl_feedback.hpp) and the torso's moves.
  static constexpr double kRateShare = 0.5;
  static constexpr int kRateSamples = 32;  ///< segment_time()'s IK points along a move
  static constexpr double kOverHold = 0.1;  ///< s, a foot held over its landing before it goes down

 private:
  //! A swing of `which` (1: the wheel, 2, 3: the feet) from its present point to `land`: straight up by
  //! `lift`, straight to `top` over `land`, straight down onto it (Swing). The lowest lift, then the
  //! lowest top (5 mm steps from kSwingLift, from 5 mm over the higher end) at which the contact (a
  //! sphere) stays 0.8 kSwingLift (the wheel: plus sag()) off the blocks along the slanted part and
  //! Arms 1-3 reach every point of the path (9 on the slanted part); lift NaN when none.
  [[nodiscard]] Swing swing_path(int which, const Eigen::Vector3d& land) const {
    return swing_path(p_.state(), which, land);
  }
  //! `forward` (the wheel's swings with a slanted push): where no straight lift is found, lifts slanted
  //! forward by 1 or 2 cm are tried (the wheel near the last block's edge with Arm 1 folded near
  //! theta12's limit: lifting straight up folds it further, forward unfolds it), the sphere kept off the
  //! blocks along the lift too.
  [[nodiscard]] Swing swing_path(const State& st, int which, const Eigen::Vector3d& land, bool forward = false) const {
    for (const double dx : {0.0, 0.01, 0.02}) {
      if (dx > 0.0 && !forward) break;
      const Swing w = lifted_swing(st, which, land, dx);
      if (!std::isnan(w.lift)) return w;
    }
    return {};
  }
  //! swing_path() with its lift slanted forward by dx.
  [[nodiscard]] Swing lifted_swing(const State& st, int which, const Eigen::Vector3d& land, double dx) const {
    const Eigen::Vector3d a = which == 1 ? st.wheel_contact : which == 2 ? st.foot2 : st.foot3;
    const double r = which == 1 ? model_.body.arm1.wheel_radius : Planner::kFootRadius;
    State s = st;
    Eigen::Vector3d& p = which == 1 ? s.wheel_contact : which == 2 ? s.foot2 : s.foot3;
    p = land;
    if (!reachable(s)) return {};
    const double xa = st.pose.x + axle(-st.pose.pitch).x();  // the passive wheels' axle, ground x
    for (double l = kSwingLift; l < 0.08; l += 0.005) {
      const Eigen::Vector3d lift = a + Eigen::Vector3d(dx, 0.0, l);
      bool off = true;  // the slanted lift itself clear of the blocks (rising from a rest)
      for (double w = 0.1; w <= 1.0 + 1e-9 && dx > 0.0; w += 0.1) {
        const Eigen::Vector3d c = a + w * (lift - a);
        off = off && c.z() + r >= f_.sphere_centre_z(c.x(), r) + 0.5 * w * kSwingLift;
      }
      if (!off) continue;
      p = lift;
      if (!reachable(s)) return {};  // higher lifts reach no better
      for (double top = std::max(land.z(), lift.z()) + 0.005; top < land.z() + 0.12; top += 0.005) {
        const Eigen::Vector3d over(land.x(), land.y(), top);
        // The way from the lift to `over` as the sampler moves it: the feet's a straight line (their
        // swing holds at both ends, swing()), the wheel's wheel_across().
        const auto way = [&](double w) {
          return which == 1 ? wheel_across(st.pose, a, lift, over, land, w) : Eigen::Vector3d(lift + w * (over - lift));
        };
        bool clear = true, reach = true;
        for (double w = 0.0; w <= 1.0 + 1e-9 && clear; w += 0.05) {
          const Eigen::Vector3d c = way(w);
          clear = c.z() + r >= f_.sphere_centre_z(c.x(), r) + 0.8 * kSwingLift + sag(which, c.x() - xa);
        }
        if (!clear) continue;
        // 8 points: at 4, on the straight line, the wheel's way bent Arm 1's theta11 to within
        // 0.015-0.024 rad of its limit between them (seeds 2, 6, 12 at 50-55 mm, 13 at 60 mm).
        for (double w : {0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0}) {
          p = way(w);
          reach = reach && reachable(s);
        }
        if (reach) return {l, top, dx};
      }
    }
    return {};
  }
  //! How far (m) the wheel (`which` 1; the feet: 0) at `ahead` m ahead of the passive wheels' axle may
  //! sink below its plan while it swings (docs/simulation.md, "The wheel's swing at the corner of the
  //! ranges"): the torso then rests on the feet and the passive wheels, the centre of mass a little
  //! behind the feet, so the feet carry about 0.83 of the weight and the hips hold it with the feet
  //! 0.16 m ahead of them: 0.9 F quasi-statically at mass x1.2, F with the swing's dynamics. There the
  //! legs yield and the torso pitches nose-down about the passive wheels' contact, by up to 0.026 rad
  //! (measured); the wheel, carried by the torso, sinks by that pitch times its way ahead of the axle.
  //! The pitch allowed is kWheelSag unless set_wheel_sag() set another (build_exp5's fallbacks).
  [[nodiscard]] double sag(int which, double ahead) const noexcept {
    return which == 1 ? wheel_sag_ * std::max(ahead, 0.0) : 0.0;
  }
  //! The shortest time (s) in which contact `which` of `st` goes straight from `a` to `b`, at rest at
  //! both ends (the sampler's segment between two keyframes at which the contact is still: its monotone
  //! tangents are 0 there, so the segment is the smoothstep s(u) = 3 u^2 - 2 u^3 of u = t / h along the
  //! line), with the joint commands of Arms 1-3 within kRateShare of their velocity and acceleration
  //! limits. With q(s) the IK along the line, theta(t) = q(s(u)), so theta' = q'(s) s'(u) / h and
  //! theta'' = (q''(s) s'(u)^2 + q'(s) s''(u)) / h^2: for V and A, the largest |q' s'| and
  //! |q'' s'^2 + q' s''| over the segment (q' and q'' by central differences on kRateSamples + 1
  //! points, u = 1/2 - sin(asin(1 - 2 s) / 3), the inverse of the smoothstep),
  //! h = max over the joints of V / (kRateShare vmax) and sqrt(A / (kRateShare amax)). A foot's moves
  //! each start and end at a hold; the wheel's follow one another (lift, across, down), where the
  //! tangents are not 0 and the bound is approximate, within the margin kRateShare leaves (the test
  //! BlockLayout.Exp5SwingCommandsStayWithinTheJointRates checks the sampled commands against the limits).
  [[nodiscard]] double segment_time(const State& st, int which, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b) const {
    std::array<Eigen::Matrix<double, 9, 1>, kRateSamples + 1> q;
    State s = st;
    Eigen::Vector3d& p = which == 1 ? s.wheel_contact : which == 2 ? s.foot2 : s.foot3;
    for (int i = 0; i <= kRateSamples; ++i) {
      p = a + (b - a) * (static_cast<double>(i) / kRateSamples);
      kinematics::GroundContacts<double> c = s.contacts();
      c.foot2.z() += Planner::kFootRadius;  // the runner's command (reachable())
      c.foot3.z() += Planner::kFootRadius;
      q[static_cast<std::size_t>(i)] = body_.torso_ik(s.pose, c, motion::nominal_joints()).q.head<9>();
    }
    const double ds = 1.0 / kRateSamples;
    double h = 0.0;
    for (int i = 0; i <= kRateSamples; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const std::size_t lo = i == 0 ? k : k - 1, hi = i == kRateSamples ? k : k + 1;
      const Eigen::Matrix<double, 9, 1> d1 = (q[hi] - q[lo]) / (static_cast<double>(hi - lo) * ds);
      const Eigen::Matrix<double, 9, 1> d2 =
          lo < k && k < hi ? Eigen::Matrix<double, 9, 1>((q[hi] - 2.0 * q[k] + q[lo]) / (ds * ds))
                           : Eigen::Matrix<double, 9, 1>::Zero();  // s' = 0 at the ends
      const double sv = static_cast<double>(i) * ds;
      const double u = 0.5 - std::sin(std::asin(std::clamp(1.0 - 2.0 * sv, -1.0, 1.0)) / 3.0);
      const double s1 = 6.0 * u * (1.0 - u), s2 = 6.0 - 12.0 * u;
      for (std::size_t j = 0; j < 9; ++j) {
        const JointLimits<double>& l = robot::kArmsJoints[j].limits;
        const auto jj = static_cast<Eigen::Index>(j);
        const double v = std::fabs(d1[jj] * s1), acc = std::fabs(d2[jj] * s1 * s1 + d1[jj] * s2);
        h = std::max({h, v / (kRateShare * l.velocity_max), std::sqrt(acc / (kRateShare * l.acceleration_max))});
      }
    }
    return h;
  }
  //! The swing of swing_path(), nominally in `duration`: the wheel 0.2 of it up, 0.5 across, 0.3 down (the
  //! three stretched together, so that the sampler's curve keeps its shape, wheel_across()); a foot 0.06 up and held there to 0.2, 0.24 slanted to the top over the landing, held there kOverHold,
  //! 0.24 down. Each move takes at least segment_time(): the joint commands within kRateShare of their
  //! limits, so that the paper's trajectory modification, which passes commands inside the limits
  //! unchanged, follows them (docs/simulation.md, "exp5's results"). The lift (with its hold) takes at
  //! least a quarter of the rest, so that the feedback's aim is blended in before the contact moves on
  //! (crawl_feedback.hpp: over the swing's first kLiftShare = 0.2).
  void swing(int which, const Eigen::Vector3d& land, const Swing& w, double duration) {
    const State st = p_.state();
    const Eigen::Vector3d a = which == 1 ? st.wheel_contact : which == 2 ? st.foot2 : st.foot3;
    const Eigen::Vector3d lift = a + Eigen::Vector3d(w.lift_dx, 0.0, w.lift), over(land.x(), land.y(), w.top);
    const auto move_time = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, double share) {
      return std::max(share * duration, segment_time(st, which, from, to));
    };
    if (which == 1) {
      // One scale for the three moves: the monotone cubic's tangents depend only on the ratios of the
      // segments' durations, so the path is wheel_across()'s whatever the scale (and the lift takes a
      // quarter of the rest, as the feedback's blend needs).
      const double scale = std::max({duration, segment_time(st, which, a, lift) / 0.2,
                                     segment_time(st, which, lift, over) / 0.5, segment_time(st, which, over, land) / 0.3});
      p_.wheel_to(lift, 0.2 * scale);
      p_.wheel_to(over, 0.5 * scale);
      p_.wheel_to(land, 0.3 * scale);
      return;
    }
    const double up = move_time(a, lift, 0.06), across = move_time(lift, over, 0.24),
                 down = move_time(over, land, 0.24);
    const double hold = std::max(0.2 * duration, 0.25 * (across + kOverHold + down)) - up;
    p_.foot_to(which, lift, up);
    if (hold > 1e-6) p_.foot_to(which, lift, hold);
    p_.foot_to(which, over, across);
    p_.foot_to(which, over, kOverHold);
    p_.foot_to(which, land, down);
  }
  //! Marks the plan failed with `what`, followed by the torso's x (m) unless x is NaN.
  bool fail(const std::string& what, double x) {
    char buf[64] = "";
    if (!std::isnan(x)) std::snprintf(buf, sizeof(buf), " (torso at x = %.3f m)", x);
    message_ = what + buf;
    ok_ = false;
    return false;
  }

  Blocks f_;
  double wheel_sag_ = kWheelSag;
  Planner p_;
  motion::RobotModel model_{};
  kinematics::WholeBody<double> body_;
  robot::MassProperties masses_;
  bool ok_ = true;
  std::string message_;
};

}  // namespace detail

//! exp5's feedback (crawl_feedback.hpp) on the plan of `p`, its estimate's noise from --seed.
inline void add_crawl_feedback(const detail::BlockCrawl::Planner& p, const RunOptions& o, Experiment& e) {
  std::vector<detail::CrawlFeedback::Key> keys;
  keys.reserve(p.keys().size());
  for (const auto& k : p.keys()) keys.push_back({k.t, k.pose, k.support});
  auto fb = std::make_shared<detail::CrawlFeedback>(std::move(keys), e.lead_in);
  fb->seed(o.seed);
  e.feedback = [fb](World& w, double t, robot::RobotCommand<double>& c) { fb->apply(w, t, c); };
}

//! exp5 (the paper's Exp. 5): across a field of blocks (--block-seed N, --block-height-mm H, 20-60,
//! default 50; blocks.hpp) by the static crawl of exp5.hpp, every contact set down on a flat spot of a
//! top, the torso lifted and pushed forward by Arms 2 and 3 (and Arm 1) with the passive wheels off.
//! The field starts 2 cm ahead of Arm 1's wheel (8 cm ahead of its contact). Passing adds: the torso
//! gets past the far edge of the field (x_end + 0.02 m).
inline bool build_exp5(const RunOptions& o, Experiment& e, std::string& error) {
  e.name = "exp5";
  const double tallest = (std::isnan(o.block_height_mm) ? 50.0 : o.block_height_mm) * 1e-3;
  const std::uint64_t seed = o.block_seed < 0 ? 1 : static_cast<std::uint64_t>(o.block_seed);
  const motion::Stance stance;
  const double r = robot::arms_arm1<double>().wheel_radius;
  const Blocks field = make_blocks(seed, tallest, stance.wheel_x + r + 0.02);
  // Past the far edge with the passive wheels too, down on the floor behind it; where no way to that is
  // found, the torso 5 cm past the edge, the passive wheels still on the last block.
  detail::BlockCrawl crawl(field, stance);
  // The straight options alone first, for both ends (a plan found so stays as it is), then with the
  // slanted lift's options (exp5.hpp's file comment), each search at most 400 cycles.
  // A plan is taken only if its sampled commands, as the controller's IK follows them, keep every joint
  // of Arms 1-3 kSampledMargin from its limits on the start's branches (joint_margin(), every 0.5 ms):
  // the search checks kMargin at the keyframes and at points along the paths, this checks between them.
  bool found = false;
  double joint_margin = 0.0;
  std::string why;
  // Each with the wheel's clearance for the torso's yield (BlockCrawl::sag()) first, then half of it,
  // then none (where the higher swings take Arm 1 within kSampledMargin of a limit).
  for (int pass = 0; pass < 12 && !found; ++pass) {
    crawl = detail::BlockCrawl(field, stance);
    crawl.set_wheel_sag(detail::BlockCrawl::kWheelSag * (pass < 4 ? 1.0 : pass < 8 ? 0.5 : 0.0));
    detail::BlockCrawl::Search search;
    search.slanted = pass % 4 >= 2;
    found = detail::BlockCrawl::cross(crawl, field.x_end() + (pass % 2 == 0 ? 0.15 + 0.06 : 0.05), search);
    if (!found) continue;
    detail::BlockCrawl trial = crawl;  // finish() is called once: on a copy here
    const motion::Generated gen = trial.planner().finish();
    if (!gen.ok()) continue;
    const auto m = trial.planner().joint_margin(gen.scenario);
    joint_margin = m.margin;
    if (!(m.margin >= detail::BlockCrawl::kSampledMargin)) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "the plan's joints come within %.4f rad of a limit or change branch at t = %.2f s",
                    m.margin, m.when);
      why = buf;
      found = false;
    }
  }
  auto& p = crawl.planner();
  if (!crawl.ok() || !found) {
    error = "exp5 scenario: " + (crawl.ok() ? why : crawl.message());
    return false;
  }
  double margin = 0.0;
  if (!finish_terrain_plan(p, "exp5", stance, field.mjcf(o.friction), e, margin, error)) return false;
  char buf[240];
  std::snprintf(buf, sizeof(buf),
                "blocks: seed %llu, tallest %g mm, %d blocks over %.2f m from x = %.2f m (stability margin %.3f m, "
                "joint margin %.3f rad)",
                static_cast<unsigned long long>(seed), tallest * 1e3, Blocks::kCount, field.x_end() - field.x_start(),
                field.x_start(), margin, joint_margin);
  e.terrain = buf;
  e.reach_x = field.x_end() + 0.02;
  add_crawl_feedback(p, o, e);
  return true;
}

}  // namespace arms::mujoco
