// SPDX-License-Identifier: MIT
// Tests of the tricycle kinematics of ARMS's wheeled driving (arms/robot/tricycle.hpp).
// Oracles: the torso pose integrated from the commanded twist against the pose
// reconstructed from the wheel motion alone (contact point rolling at r w along
// the steered direction, axle midpoint dragged along its heading at a fixed
// distance: the no-slip constraints, without the header's formulas); the ICR as
// the intersection of the active wheel's axle line with the passive axle;
// rigid-body point velocities for the passive wheels.
#include "arms/robot/tricycle.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "support/test_config.hpp"

namespace {

using arms::robot::Tricycle;
using arms::robot::TricycleError;
using arms::robot::TricycleGeometry;
using arms::robot::TricycleStatus;

constexpr double kPi = 3.14159265358979323846;

template <typename Scalar>
struct Tol;
template <>
struct Tol<double> {
  static constexpr double kTwist = 1e-12;  // relative to 1 + |v| + |omega|
  static constexpr double kAngle = 1e-12;
  static constexpr double kPose = 1e-10;  // m, rad after a 10-20 s path
};
template <>
struct Tol<float> {
  static constexpr double kTwist = 2e-5;
  static constexpr double kAngle = 2e-5;
  static constexpr double kPose = 2e-5;
};

template <typename Scalar>
class TricycleTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(TricycleTest, Scalars);

template <typename Scalar>
TricycleGeometry<Scalar> random_geometry(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TricycleGeometry<double> g;
  g.wheel_radius = 0.04 + 0.06 * u(rng);
  g.contact_x = (u(rng) < 0.8 ? 1.0 : -1.0) * (0.2 + 0.4 * u(rng));  // some reverse tricycles
  g.contact_y = -0.1 + 0.2 * u(rng);
  g.track_width = 0.2 + 0.3 * u(rng);
  g.steering_sign = u(rng) < 0.5 ? 1.0 : -1.0;
  g.steering_offset = -kPi + 2.0 * kPi * u(rng);
  return g.template cast<Scalar>();
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TYPED_TEST(TricycleTest, DefaultsAreTableIAndValid) {
  using S = TypeParam;
  const TricycleGeometry<S> g;
  EXPECT_EQ(g.validate(), TricycleError::kNone);
  EXPECT_EQ(g.wheel_radius, S(0.06));
  EXPECT_NEAR(double(g.steering_min), -kPi, 1e-6);
  EXPECT_NEAR(double(g.steering_max), kPi, 1e-6);
  EXPECT_NEAR(double(g.wheel_rate_max), 62.83, 1e-5);
}

TYPED_TEST(TricycleTest, ValidateRejectsEachBadField) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const auto check = [](TricycleGeometry<S> g, TricycleError expected) {
    EXPECT_EQ(g.validate(), expected) << arms::robot::to_string(expected);
    EXPECT_NE(std::string(arms::robot::to_string(g.validate())), "unknown error");
  };
  TricycleGeometry<S> g;
  g.contact_y = nan;
  check(g, TricycleError::kNotFinite);
  g = {};
  g.wheel_rate_max = nan;
  check(g, TricycleError::kNotFinite);
  g = {};
  g.wheel_rate_max = std::numeric_limits<S>::infinity();
  check(g, TricycleError::kNone);
  g = {};
  g.wheel_radius = S(0);
  check(g, TricycleError::kRadiusNotPositive);
  g = {};
  g.contact_x = S(0);
  check(g, TricycleError::kContactOnAxle);
  g = {};
  g.track_width = S(-0.1);
  check(g, TricycleError::kTrackNotPositive);
  g = {};
  g.steering_sign = S(0.5);
  check(g, TricycleError::kSignNotUnit);
  g = {};
  g.steering_offset = S(3.2);
  check(g, TricycleError::kOffsetTooLarge);
  g = {};
  g.steering_min = S(1);
  g.steering_max = S(1);
  check(g, TricycleError::kSteeringRangeEmpty);
  g = {};
  g.steering_max = S(7);
  check(g, TricycleError::kSteeringRangeTooWide);
  g = {};
  g.wheel_rate_max = S(0);
  check(g, TricycleError::kRateMaxNotPositive);
}

// forward(inverse(x)) == x inside the limits, with theta13 inside its range and the
// wheel speed equal to the rigid-body contact speed over r.
TYPED_TEST(TricycleTest, ForwardOfInverseIsIdentity) {
  using S = TypeParam;
  std::mt19937_64 rng(arms::test::kSeed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const long n = arms::test::scaled(20000);
  long checked = 0;
  for (long i = 0; i < n; ++i) {
    const TricycleGeometry<S> g = random_geometry<S>(rng);
    ASSERT_EQ(g.validate(), TricycleError::kNone);
    const Tricycle<S> tri(g);
    const S v = S(1.5 * u(rng));
    const S omega = S(4.0 * u(rng));
    const S previous = S(kPi * u(rng));
    // Contact velocity from the rigid-body formula v_C = v_A + omega x (C - A).
    const double cx = double(v) - double(omega) * double(g.contact_y);
    const double cy = double(omega) * double(g.contact_x);
    const double rate = std::hypot(cx, cy) / double(g.wheel_radius);
    const auto cmd = tri.inverse(v, omega, previous);
    EXPECT_GE(cmd.theta13, g.steering_min);
    EXPECT_LE(cmd.theta13, g.steering_max);
    if (rate > 0.999 * double(g.wheel_rate_max)) {  // near the limit: rounding decides, skip
      if (rate > 1.001 * double(g.wheel_rate_max)) {
        EXPECT_EQ(cmd.status, TricycleStatus::kWheelSpeedLimit);
      }
      continue;
    }
    ++checked;
    ASSERT_EQ(cmd.status, TricycleStatus::kOk) << i;
    const double scale = 1.0 + std::fabs(double(v)) + std::fabs(double(omega));
    EXPECT_NEAR(std::fabs(double(cmd.wheel_rate)), rate, Tol<S>::kTwist * (1.0 + rate));
    const auto twist = tri.forward(cmd.steering, cmd.wheel_rate);
    EXPECT_NEAR(double(twist.v), double(v), Tol<S>::kTwist * scale);
    EXPECT_NEAR(double(twist.omega), double(omega), Tol<S>::kTwist * scale);
    const auto twist_joint = tri.forward_joint(cmd.theta13, cmd.wheel_rate);
    EXPECT_NEAR(double(twist_joint.v), double(v), 10 * Tol<S>::kTwist * scale);
    EXPECT_NEAR(double(twist_joint.omega), double(omega), 10 * Tol<S>::kTwist * scale);
    EXPECT_EQ(cmd.v, v);
    EXPECT_EQ(cmd.omega, omega);
    // Passive wheels: rigid-body velocity of (0, +-track/2), which has no lateral component.
    const double half = 0.5 * double(g.track_width);
    EXPECT_NEAR(double(cmd.passive_left), double(v) - double(omega) * half, Tol<S>::kTwist * scale);
    EXPECT_NEAR(double(cmd.passive_right), double(v) + double(omega) * half, Tol<S>::kTwist * scale);
  }
  EXPECT_GT(checked, n / 2);
}

// inverse(forward(delta, w)) == (delta, w) for |delta| < 90 deg with previous = delta.
TYPED_TEST(TricycleTest, InverseOfForwardIsIdentity) {
  using S = TypeParam;
  std::mt19937_64 rng(arms::test::kSeed + 2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Tricycle<S> tri;
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const S delta = S(1.55 * u(rng));
    S rate = S(60.0 * u(rng));
    if (std::fabs(rate) < S(0.5)) rate = S(0.5);
    const auto twist = tri.forward(delta, rate);
    const auto cmd = tri.inverse(twist.v, twist.omega, delta);
    ASSERT_EQ(cmd.status, TricycleStatus::kOk);
    EXPECT_NEAR(double(cmd.steering), double(delta), 10 * Tol<S>::kAngle);
    EXPECT_NEAR(double(cmd.wheel_rate), double(rate), 10 * Tol<S>::kTwist * 60.0);
    EXPECT_FALSE(cmd.reversed);
  }
}

// The ICR (0, v / omega) lies on the active wheel's axle line: intersect that line with x_A = 0.
TYPED_TEST(TricycleTest, IcrIsWhereTheWheelAxesMeet) {
  using S = TypeParam;
  std::mt19937_64 rng(arms::test::kSeed + 3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long checked = 0;
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const TricycleGeometry<S> g = random_geometry<S>(rng);
    const Tricycle<S> tri(g);
    const S v = S(1.0 * u(rng));
    const S omega = S(3.0 * u(rng));
    if (std::fabs(omega) < S(0.05)) continue;
    const auto cmd = tri.inverse(v, omega, S(0));
    ASSERT_EQ(cmd.status, TricycleStatus::kOk);
    const double d = double(cmd.steering);
    // Axle line of the active wheel: C + t (-sin d, cos d).
    if (std::fabs(std::sin(d)) < 0.02) continue;
    const double t = double(g.contact_x) / std::sin(d);
    const double y_icr = double(g.contact_y) + t * std::cos(d);
    const double expected = double(v) / double(omega);
    EXPECT_NEAR(y_icr, expected, 1e3 * Tol<S>::kAngle * (1.0 + std::fabs(expected)));
    ++checked;
  }
  EXPECT_GT(checked, arms::test::scaled(10000));
  // Pure rotation about the axle midpoint, wheel in the mid-plane: steered +-90 deg.
  const Tricycle<S> tri;
  const auto spin = tri.inverse(S(0), S(2), S(0));
  EXPECT_EQ(spin.status, TricycleStatus::kOk);
  EXPECT_NEAR(std::fabs(double(spin.steering)), kPi / 2, Tol<S>::kAngle);
  EXPECT_NEAR(std::fabs(double(spin.wheel_rate)), 2.0 * 0.40 / 0.06, 1e-4);
  EXPECT_NEAR(double(spin.passive_left), -0.30, 1e-6);
  EXPECT_NEAR(double(spin.passive_right), 0.30, 1e-6);
}

// A commanded twist profile: straight line, circle, figure eight, pure rotation, or a random mix.
struct Path {
  int kind = 0;
  double v0 = 0, v1 = 0, w0 = 0, w1 = 0, period = 1, duration = 10;
  [[nodiscard]] std::array<double, 2> twist(double t) const {
    switch (kind) {
      case 0: return {v0, 0.0};                                     // straight line
      case 1: return {v0, w0};                                      // circle
      case 2: {                                                     // figure eight: heading 0 -> 2 pi -> 0
        const double amplitude = 2.0 * kPi * kPi / period;          // integral over half a period = 2 pi
        return {v0, amplitude * std::sin(2.0 * kPi * t / period)};
      }
      case 3: return {0.0, w0};                                     // pure rotation
      default:                                                      // backing up and turning, v changes sign
        return {v0 + v1 * std::sin(2.0 * kPi * t / period), w0 + w1 * std::cos(2.0 * kPi * t / (1.7 * period))};
    }
  }
};

template <typename State, typename F>
State rk4(const State& x, double t, double h, F&& f) {
  const State k1 = f(t, x);
  State y;
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + 0.5 * h * k1[i];
  const State k2 = f(t + 0.5 * h, y);
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + 0.5 * h * k2[i];
  const State k3 = f(t + 0.5 * h, y);
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + h * k3[i];
  const State k4 = f(t + h, y);
  State out;
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return out;
}

// The torso pose integrated from the commanded twist equals the pose reconstructed from
// the wheel motion: the contact point P rolls at r w along yaw + delta; the axle midpoint M
// moves along its heading only, at the speed that keeps |P - M| constant (rigid torso).
TYPED_TEST(TricycleTest, IntegratedPoseMatchesWheelMotion) {
  using S = TypeParam;
  std::mt19937_64 rng(arms::test::kSeed + 4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const long paths = arms::test::scaled(25);
  for (long p = 0; p < paths; ++p) {
    const TricycleGeometry<S> g = random_geometry<S>(rng);
    const Tricycle<S> tri(g);
    Path path;
    path.kind = static_cast<int>(p % 5);
    path.v0 = 0.8 * u(rng);
    if (path.kind == 2 && std::fabs(path.v0) < 0.2) path.v0 = 0.3;
    path.v1 = 0.6 * u(rng);
    path.w0 = 1.5 * u(rng);
    path.w1 = 1.0 * u(rng);
    // Figure eights peak at omega = 2 pi^2 / period: keep every path inside the wheel speed limit.
    path.period = path.kind == 2 ? 10.0 + 2.0 * u(rng) : 9.0 + 3.0 * u(rng);
    path.duration = path.kind == 2 ? 2.0 * path.period : 10.0;
    const double a = double(g.contact_x), b = double(g.contact_y), r = double(g.wheel_radius);
    const double c_len = std::hypot(a, b), c_angle = std::atan2(b, a);

    // The commands as the robot would see them: the Scalar twist in, the Scalar wheel command out.
    S previous = S(0);
    const auto command = [&](double t) {
      const auto tw = path.twist(t);
      return tri.inverse(S(tw[0]), S(tw[1]), previous);
    };
    // (x, y, yaw) of the axle midpoint from the commanded twist.
    using Pose = std::array<double, 3>;
    const auto pose_rate = [&](double t, const Pose& x) -> Pose {
      const auto tw = path.twist(t);
      const double v = double(S(tw[0])), w = double(S(tw[1]));
      return {v * std::cos(x[2]), v * std::sin(x[2]), w};
    };
    // (P_x, P_y, M_x, M_y) from the wheel motion; yaw = direction of P - M minus the body angle of C.
    using Points = std::array<double, 4>;
    const auto points_rate = [&](double t, const Points& x) -> Points {
      const auto cmd = command(t);
      EXPECT_EQ(cmd.status, TricycleStatus::kOk);
      const double dx = x[0] - x[2], dy = x[1] - x[3];
      const double yaw = std::atan2(dy, dx) - c_angle;
      const double speed = r * double(cmd.wheel_rate);
      const double heading = yaw + double(cmd.steering);
      const double pdx = speed * std::cos(heading), pdy = speed * std::sin(heading);
      const double hx = std::cos(yaw), hy = std::sin(yaw);
      const double s = (dx * pdx + dy * pdy) / (dx * hx + dy * hy);  // d/dt |P - M|^2 = 0
      return {pdx, pdy, s * hx, s * hy};
    };
    Pose pose{0.0, 0.0, 0.0};
    Points pts{a, b, 0.0, 0.0};
    double worst = 0.0;
    const long steps = static_cast<long>(std::lround(path.duration / 1e-3));
    const double h = path.duration / static_cast<double>(steps);  // about 1 ms, ending exactly at the duration
    for (long k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * h;
      pose = rk4(pose, t, h, pose_rate);
      pts = rk4(pts, t, h, points_rate);
      previous = command(t + h).steering;
      const double yaw = std::atan2(pts[1] - pts[3], pts[0] - pts[2]) - c_angle;
      worst = std::fmax(worst, std::hypot(pose[0] - pts[2], pose[1] - pts[3]));
      worst = std::fmax(worst, std::fabs(wrap(pose[2] - yaw)));
    }
    EXPECT_LT(worst, Tol<S>::kPose) << "path kind " << path.kind;
    EXPECT_NEAR(std::hypot(pts[0] - pts[2], pts[1] - pts[3]), c_len, Tol<S>::kPose);
    if (path.kind == 2) {  // a figure eight closes: back at the start with the start heading
      EXPECT_NEAR(pose[2], 0.0, 1e-9);
    }
  }
}

TYPED_TEST(TricycleTest, ZeroTwistKeepsThePreviousSteering) {
  using S = TypeParam;
  const Tricycle<S> tri;
  const auto cmd = tri.inverse(S(0), S(0), S(0.7));
  EXPECT_EQ(cmd.status, TricycleStatus::kOk);
  EXPECT_TRUE(cmd.steering_held);
  EXPECT_EQ(cmd.steering, S(0.7));
  EXPECT_EQ(cmd.theta13, S(0.7));
  EXPECT_EQ(cmd.wheel_rate, S(0));
  EXPECT_EQ(cmd.passive_left, S(0));
  // A held angle outside the limits is clamped into them.
  TricycleGeometry<S> g;
  g.steering_min = S(-0.5);
  g.steering_max = S(0.5);
  const auto held = Tricycle<S>(g).inverse(S(0), S(0), S(1));
  EXPECT_EQ(held.status, TricycleStatus::kSteeringLimit);
  EXPECT_EQ(held.theta13, S(0.5));
  EXPECT_EQ(held.wheel_rate, S(0));
}

TYPED_TEST(TricycleTest, BackingUpReversesTheWheelOrKeepsATurnedWheel) {
  using S = TypeParam;
  const Tricycle<S> tri;
  const auto back = tri.inverse(S(-1), S(0), S(0));
  EXPECT_EQ(back.status, TricycleStatus::kOk);
  EXPECT_EQ(back.steering, S(0));
  EXPECT_NEAR(double(back.wheel_rate), -1.0 / 0.06, 1e-4);
  EXPECT_FALSE(back.reversed);
  // The wheel already turned around (previous near pi): keep it there, roll forward.
  const auto turned = tri.inverse(S(-1), S(0), S(3));
  EXPECT_EQ(turned.status, TricycleStatus::kOk);
  EXPECT_NEAR(double(turned.steering), kPi, 1e-6);
  EXPECT_NEAR(double(turned.wheel_rate), 1.0 / 0.06, 1e-4);
  EXPECT_TRUE(turned.reversed);
  const auto twist = tri.forward(turned.steering, turned.wheel_rate);
  EXPECT_NEAR(double(twist.v), -1.0, 1e-5);
  EXPECT_NEAR(double(twist.omega), 0.0, 1e-5);
  // Steering past 90 deg towards the previous angle: omega > 0, v < 0 needs delta in (90, 180) deg.
  const auto past = tri.inverse(S(-0.5), S(1), S(2));
  EXPECT_GT(double(past.steering), kPi / 2);
  EXPECT_GT(past.wheel_rate, S(0));
  const auto same = tri.inverse(S(-0.5), S(1), S(0));
  EXPECT_LT(double(same.steering), 0.0);
  EXPECT_LT(same.wheel_rate, S(0));
  EXPECT_NEAR(double(past.steering - same.steering), kPi, 1e-5);
}

// With a steering offset the canonical angle can map outside theta13's range: the equivalent
// angle with reversed rotation is used, and the twist is still exact.
TYPED_TEST(TricycleTest, OffsetPicksTheEquivalentAngleInsideTheLimits) {
  using S = TypeParam;
  TricycleGeometry<S> g;
  g.steering_offset = S(2.5);
  const Tricycle<S> tri(g);
  // delta_0 = 1.2 rad: theta13 = 3.7 is beyond 180 deg.
  const double delta0 = 1.2;
  const double omega = 1.0, v = omega * 0.40 / std::tan(delta0);
  const auto cmd = tri.inverse(S(v), S(omega), S(0));
  EXPECT_EQ(cmd.status, TricycleStatus::kOk);
  EXPECT_NEAR(double(cmd.steering), delta0 - kPi, 1e-5);
  EXPECT_NEAR(double(cmd.theta13), 2.5 + delta0 - kPi, 1e-5);
  EXPECT_LT(cmd.wheel_rate, S(0));
  EXPECT_TRUE(cmd.reversed);
  const auto twist = tri.forward_joint(cmd.theta13, cmd.wheel_rate);
  EXPECT_NEAR(double(twist.v), v, 1e-5);
  EXPECT_NEAR(double(twist.omega), omega, 1e-5);
}

TYPED_TEST(TricycleTest, SteeringLimitClampsAndReportsTheRealisedTwist) {
  using S = TypeParam;
  TricycleGeometry<S> g;
  g.steering_min = S(-0.5);
  g.steering_max = S(0.5);
  const Tricycle<S> tri(g);
  const auto spin = tri.inverse(S(0), S(1), S(0));
  EXPECT_EQ(spin.status, TricycleStatus::kSteeringLimit);
  EXPECT_TRUE(spin.steering_limited);
  EXPECT_NEAR(double(spin.theta13), 0.5, 1e-7);
  // Requested contact velocity (0, omega a) projected on (cos 0.5, sin 0.5).
  EXPECT_NEAR(double(spin.wheel_rate), 0.40 * std::sin(0.5) / 0.06, 1e-5);
  // Random twists: always inside the limits, and the reported twist is what the wheel does.
  std::mt19937_64 rng(arms::test::kSeed + 5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long limited = 0;
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    TricycleGeometry<S> gi = random_geometry<S>(rng);
    gi.steering_min = S(-0.2 - 1.2 * std::fabs(u(rng)));
    gi.steering_max = S(0.2 + 1.2 * std::fabs(u(rng)));
    const Tricycle<S> t(gi);
    const auto cmd = t.inverse(S(3 * u(rng)), S(6 * u(rng)), S(u(rng)));
    ASSERT_NE(cmd.status, TricycleStatus::kInvalidInput);
    EXPECT_GE(cmd.theta13, gi.steering_min);
    EXPECT_LE(cmd.theta13, gi.steering_max);
    EXPECT_LE(std::fabs(cmd.wheel_rate), gi.wheel_rate_max);
    const auto tw = t.forward(cmd.steering, cmd.wheel_rate);
    const double scale = 1.0 + std::fabs(double(cmd.v)) + std::fabs(double(cmd.omega));
    EXPECT_NEAR(double(tw.v), double(cmd.v), 10 * Tol<S>::kTwist * scale);
    EXPECT_NEAR(double(tw.omega), double(cmd.omega), 10 * Tol<S>::kTwist * scale);
    if (cmd.steering_limited) ++limited;
  }
  EXPECT_GT(limited, 0);
}

TYPED_TEST(TricycleTest, WheelSpeedLimitScalesTheTwistAndKeepsTheCurvature) {
  using S = TypeParam;
  const Tricycle<S> tri;
  const auto fast = tri.inverse(S(10), S(0), S(0));
  EXPECT_EQ(fast.status, TricycleStatus::kWheelSpeedLimit);
  EXPECT_TRUE(fast.speed_limited);
  EXPECT_NEAR(double(fast.wheel_rate), 62.83, 1e-5);
  EXPECT_NEAR(double(fast.v), 62.83 * 0.06, 1e-5);
  EXPECT_NEAR(double(fast.speed_scale), 62.83 * 0.06 / 10.0, 1e-6);
  const auto turn = tri.inverse(S(-5), S(8), S(0));
  EXPECT_EQ(turn.status, TricycleStatus::kWheelSpeedLimit);
  EXPECT_NEAR(std::fabs(double(turn.wheel_rate)), 62.83, 1e-4);
  EXPECT_NEAR(double(turn.omega / turn.v), 8.0 / -5.0, 1e-5);
  const auto tw = tri.forward(turn.steering, turn.wheel_rate);
  EXPECT_NEAR(double(tw.v), double(turn.v), 1e-5);
  EXPECT_NEAR(double(tw.omega), double(turn.omega), 1e-5);
  EXPECT_NEAR(double(turn.passive_left), double(turn.v - turn.omega * S(0.15)), 1e-5);
}

TYPED_TEST(TricycleTest, InvalidInputStopsTheWheel) {
  using S = TypeParam;
  const Tricycle<S> tri;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  for (const auto& in : {std::array<S, 3>{nan, S(0), S(0.3)}, std::array<S, 3>{S(1), inf, S(0.3)},
                         std::array<S, 3>{S(1), S(1), nan}}) {
    const auto cmd = tri.inverse(in[0], in[1], in[2]);
    EXPECT_EQ(cmd.status, TricycleStatus::kInvalidInput);
    EXPECT_EQ(cmd.wheel_rate, S(0));
    EXPECT_TRUE(std::isfinite(cmd.theta13));
    EXPECT_TRUE(std::isfinite(cmd.steering));
    EXPECT_EQ(cmd.v, S(0));
  }
  EXPECT_EQ(tri.inverse(nan, S(0), S(0.3)).steering, S(0.3));
  EXPECT_STREQ(arms::robot::to_string(TricycleStatus::kSteeringLimit), "steering limited");
}

}  // namespace
