// SPDX-License-Identifier: MIT
// Tests of whole-body coordination. Valid configurations are built FROM random
// in-limit joint angles: per-arm FK gives the feet and the wheel centre in the
// torso frame, the ground plane is the plane through both feet a wheel radius
// below the centre (closed form), the torso pose maps it to z = 0 (Eigen's
// FromTwoVectors, a random yaw and planar offset). Oracles: per-arm FK mapped to
// the ground frame with that rotation, Eigen::AngleAxis for the Euler convention.
#include "arms/kinematics/whole_body.hpp"
#include "arms/robot/arms_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>

#include <Eigen/Geometry>

#include "support/test_config.hpp"

namespace {

namespace kin = arms::kinematics;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Joints = Eigen::Matrix<double, kin::kArmJointCount, 1>;

struct Config {
  kin::TorsoPosed pose;
  Matrix3d rotation;  // from FromTwoVectors and the yaw, not from pose.rotation()
  Vector3d translation;
  kin::GroundContactsd contacts;
  Joints q;
};

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Joints random_joints(const kin::WholeBodyParametersd& p, std::mt19937_64& rng) {
  Joints q;
  for (std::size_t j = 0; j < 3; ++j) {
    const int i = static_cast<int>(j);
    q[i] = std::uniform_real_distribution<double>(p.arm1.angle_min[j], p.arm1.angle_max[j])(rng);
    q[3 + i] = std::uniform_real_distribution<double>(p.arm2.angle_min[j], p.arm2.angle_max[j])(rng);
    q[6 + i] = std::uniform_real_distribution<double>(p.arm3.angle_min[j], p.arm3.angle_max[j])(rng);
  }
  for (std::size_t j = 0; j < 2; ++j) {
    q[9 + static_cast<int>(j)] = std::uniform_real_distribution<double>(p.arm4.angle_min[j], p.arm4.angle_max[j])(rng);
  }
  return q;
}

bool inside_limits(const kin::WholeBodyParametersd& p, const Joints& q) {
  for (std::size_t j = 0; j < 3; ++j) {
    const int i = static_cast<int>(j);
    if (!(q[i] >= p.arm1.angle_min[j] && q[i] <= p.arm1.angle_max[j])) return false;
    if (!(q[3 + i] >= p.arm2.angle_min[j] && q[3 + i] <= p.arm2.angle_max[j])) return false;
    if (!(q[6 + i] >= p.arm3.angle_min[j] && q[6 + i] <= p.arm3.angle_max[j])) return false;
  }
  for (std::size_t j = 0; j < 2; ++j) {
    const int i = 9 + static_cast<int>(j);
    if (!(q[i] >= p.arm4.angle_min[j] && q[i] <= p.arm4.angle_max[j])) return false;
  }
  return true;
}

// A torso pose and contacts that the random angles `q` realise exactly; nullopt when the
// torso would be tilted more than 60 deg or the geometry admits no such plane.
std::optional<Config> config_from_joints(const kin::WholeBodyd& body, const Joints& q, std::mt19937_64& rng) {
  const double r = body.parameters().arm1.wheel_radius;
  const Vector3d c = body.arm1().fk(q.segment<3>(0)).position;
  const Vector3d f2 = body.arm2().fk(q.segment<3>(3));
  const Vector3d f3 = body.arm3().fk(q.segment<3>(6));
  if ((f3 - f2).norm() < 0.05) return std::nullopt;
  const Vector3d e = (f3 - f2).normalized();
  const Vector3d d = c - f2;
  const Vector3d v = d - d.dot(e) * e;
  const double dist = v.norm();
  if (dist < 1.5 * r) return std::nullopt;
  const Vector3d a = v / dist, b = e.cross(a);
  const double ca = r / dist, sa = std::sqrt(1 - ca * ca);
  const Vector3d n1 = ca * a + sa * b, n2 = ca * a - sa * b;
  const Vector3d n = n1.z() > n2.z() ? n1 : n2;  // ground normal in the torso frame, the centre above
  if (n.z() < 0.5) return std::nullopt;
  const double yaw = uniform(rng, -3.0, 3.0);
  Config out;
  out.rotation = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix() *
                 Eigen::Quaterniond::FromTwoVectors(n, Vector3d::UnitZ()).toRotationMatrix();
  out.translation = Vector3d(uniform(rng, -2, 2), uniform(rng, -2, 2), 0);
  out.translation.z() = -(out.rotation * f2).z();
  const Matrix3d& rot = out.rotation;
  out.pose.x = out.translation.x();
  out.pose.y = out.translation.y();
  out.pose.height = out.translation.z();
  out.pose.pitch = -std::asin(rot(2, 0));
  out.pose.yaw = std::atan2(rot(1, 0), rot(0, 0));
  out.pose.roll = std::atan2(rot(2, 1), rot(2, 2));
  out.contacts.foot2 = rot * f2 + out.translation;
  out.contacts.foot3 = rot * f3 + out.translation;
  out.contacts.wheel = rot * c + out.translation - r * Vector3d::UnitZ();
  const Vector3d roll_dir = rot * body.arm1().fk_pose(q.segment<3>(0)).rolling;
  if (std::hypot(roll_dir.x(), roll_dir.y()) < 0.1) return std::nullopt;
  out.contacts.wheel_heading = std::atan2(roll_dir.y(), roll_dir.x());
  out.q = q;
  return out;
}

// Contact errors of `q` at the torso pose, by per-arm FK in the ground frame: {worst position m, heading rad}.
std::pair<double, double> contact_errors(const kin::WholeBodyd& body, const kin::TorsoPosed& pose,
                                         const kin::GroundContactsd& contacts, const Joints& q) {
  const Matrix3d rot = pose.rotation();
  const Vector3d t = pose.translation();
  const double r = body.parameters().arm1.wheel_radius;
  const auto wheel = body.arm1().fk_pose(q.segment<3>(0));
  const double e1 = (rot * wheel.centre + t - (contacts.wheel + r * Vector3d::UnitZ())).norm();
  const double e2 = (rot * body.arm2().fk(q.segment<3>(3)) + t - contacts.foot2).norm();
  const double e3 = (rot * body.arm3().fk(q.segment<3>(6)) + t - contacts.foot3).norm();
  const Vector3d f = rot * wheel.rolling;
  const double heading = std::remainder(std::atan2(f.y(), f.x()) - contacts.wheel_heading, 2 * 3.14159265358979323846);
  return {std::max({e1, e2, e3}), std::fabs(heading)};
}

// Arm 4's end-effector in the ground frame by the per-arm FK.
std::pair<Vector3d, Vector3d> end_effector(const kin::WholeBodyd& body, const kin::TorsoPosed& pose, const Joints& q) {
  const Matrix3d rot = pose.rotation();
  const auto ee = body.arm4().fk_pose(q.segment<2>(9));
  return {rot * ee.position + pose.translation(), rot * ee.rotation.col(0)};
}

TEST(WholeBody, TorsoRotationIsZyxEuler) {
  std::mt19937_64 rng(arms::test::kSeed + 400);
  for (long i = 0; i < arms::test::scaled(1000); ++i) {
    kin::TorsoPosed pose;
    pose.yaw = uniform(rng, -3, 3);
    pose.pitch = uniform(rng, -1.5, 1.5);
    pose.roll = uniform(rng, -3, 3);
    const Matrix3d oracle = (Eigen::AngleAxisd(pose.yaw, Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pose.pitch, Vector3d::UnitY()) *
                             Eigen::AngleAxisd(pose.roll, Vector3d::UnitX()))
                                .toRotationMatrix();
    ASSERT_LT((pose.rotation() - oracle).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(WholeBody, DirectProblemReproducesContactsOfRandomConfigurations) {
  const kin::WholeBodyd body(arms::robot::arms_whole_body());
  ASSERT_EQ(body.parameters().validate(), kin::GeometryError::kNone);
  std::mt19937_64 rng(arms::test::kSeed + 401);
  long tested = 0, ok_random_start = 0;
  double worst = 0, worst_heading = 0;
  for (long i = 0; i < arms::test::scaled(20000); ++i) {
    const auto config = config_from_joints(body, random_joints(body.parameters(), rng), rng);
    if (!config) continue;
    ++tested;
    ASSERT_LT((config->pose.rotation() - config->rotation).cwiseAbs().maxCoeff(), 1e-12);
    // From the true angles (same branches): every arm reaches.
    const auto posture = body.torso_ik(config->pose, config->contacts, config->q);
    ASSERT_EQ(posture.status, kin::IkStatus::kOk) << i;
    ASSERT_TRUE(inside_limits(body.parameters(), posture.q));
    const auto [err, herr] = contact_errors(body, config->pose, config->contacts, posture.q);
    worst = std::max(worst, err);
    worst_heading = std::max(worst_heading, herr);
    ASSERT_LT(err, 1e-9) << i;
    ASSERT_LT(herr, 1e-9) << i;
    ASSERT_LT(posture.contact_error, 1e-9);
    ASSERT_EQ(posture.q.segment<2>(9), config->q.segment<2>(9));
    // From random angles: another branch may be taken; whatever is returned is in the limits and,
    // when it says ok, reaches.
    const Joints start = random_joints(body.parameters(), rng);
    const auto other = body.torso_ik(config->pose, config->contacts, start);
    ASSERT_TRUE(inside_limits(body.parameters(), other.q));
    const auto [err2, herr2] = contact_errors(body, config->pose, config->contacts, other.q);
    if (other.status == kin::IkStatus::kOk) {
      ++ok_random_start;
      ASSERT_LT(err2, 1e-9);
      ASSERT_LT(herr2, 1e-9);
    } else {
      ASSERT_GT(std::max(other.contact_error, other.heading_error), 0.0);
    }
  }
  std::printf("[ direct ] %ld configurations, worst contact error %.2e m, heading %.2e rad, ok from a random "
              "start %ld\n",
              tested, worst, worst_heading, ok_random_start);
  EXPECT_GT(tested, arms::test::scaled(20000) / 10);
}

TEST(WholeBody, DirectProblemUnreachableTorsoPoseStaysInLimits) {
  const kin::WholeBodyd body(arms::robot::arms_whole_body());
  std::mt19937_64 rng(arms::test::kSeed + 402);
  for (long i = 0; i < arms::test::scaled(2000); ++i) {
    const auto config = config_from_joints(body, random_joints(body.parameters(), rng), rng);
    if (!config) continue;
    kin::TorsoPosed high = config->pose;
    high.height += 1.0 + uniform(rng, 0, 1);  // feet >= 0.6 m from mounts that reach 0.4 m
    const auto posture = body.torso_ik(high, config->contacts, config->q);
    ASSERT_NE(posture.status, kin::IkStatus::kOk);
    ASSERT_TRUE(inside_limits(body.parameters(), posture.q));
    ASSERT_TRUE(posture.q.allFinite());
    ASSERT_GT(posture.contact_error, 0.1);
  }
  kin::TorsoPosed bad;
  bad.roll = std::numeric_limits<double>::quiet_NaN();
  const auto posture = body.torso_ik(bad, kin::GroundContactsd{}, Joints::Zero());
  EXPECT_EQ(posture.status, kin::IkStatus::kInvalidTarget);
  EXPECT_TRUE(posture.q.allFinite());
}

// Warm starts `spread` x (2 cm, 0.05 rad torso; 0.3 rad Arm 4) from a pose that reaches; returns the
// fraction reached. Every answer, reached or not, is checked against the per-arm FK.
double inverse_reaches(double spread, std::uint64_t seed) {
  const kin::WholeBodyd body(arms::robot::arms_whole_body());
  EXPECT_EQ(body.settings().validate(), kin::WholeBodySettingsError::kNone);
  std::mt19937_64 rng(seed);
  long tested = 0, reached = 0, iterations = 0, max_iterations = 0;
  double worst_pos = 0, worst_ang = 0, worst_contact = 0;
  for (long i = 0; i < arms::test::scaled(5000); ++i) {
    const auto config = config_from_joints(body, random_joints(body.parameters(), rng), rng);
    if (!config) continue;
    const auto [p_des, u_des] = end_effector(body, config->pose, config->q);
    // Warm start: the torso moved 2 cm / 0.05 rad inside the set the contacts allow (in Arm 1's plane:
    // along x_B, z_B and about y_B), Arm 4 0.3 rad away from angles that reach.
    const Matrix3d rs = config->rotation * Eigen::AngleAxisd(uniform(rng, -0.05 * spread, 0.05 * spread), Vector3d::UnitY()).toRotationMatrix();
    const Vector3d ts = config->translation + config->rotation * Vector3d(uniform(rng, -0.02 * spread, 0.02 * spread), 0, uniform(rng, -0.02 * spread, 0.02 * spread));
    kin::TorsoPosed start;
    start.x = ts.x();
    start.y = ts.y();
    start.height = ts.z();
    start.pitch = -std::asin(rs(2, 0));
    start.yaw = std::atan2(rs(1, 0), rs(0, 0));
    start.roll = std::atan2(rs(2, 1), rs(2, 2));
    Joints start_q = config->q;
    start_q[9] += uniform(rng, -0.3 * spread, 0.3 * spread);
    start_q[10] += uniform(rng, -0.3 * spread, 0.3 * spread);
    {
      const auto st = body.torso_ik(start, config->contacts, start_q);
      if (st.status != kin::IkStatus::kOk) continue;
    }
    ++tested;
    const auto result = body.solve(config->contacts, {p_des, 2.0 * u_des}, start, start_q);
    EXPECT_TRUE(inside_limits(body.parameters(), result.q));
    EXPECT_TRUE(result.q.allFinite());
    EXPECT_NE(result.status, kin::WholeBodyStatus::kContactsUnreachable);
    EXPECT_NE(result.status, kin::WholeBodyStatus::kInvalidInput);
    // Contacts always held (per-arm FK oracle), to the per-arm IK's kOk tolerance (sqrt(eps) x arm length,
    // 5.4e-9 m: Arm 1's centre may sit that far off its plane when the solver stops early), to 1e-9 when reached.
    const auto [cerr, herr] = contact_errors(body, result.pose, config->contacts, result.q);
    EXPECT_LT(cerr, 1e-8) << i;
    EXPECT_LT(herr, 1e-9) << i;
    if (result.status == kin::WholeBodyStatus::kOk) {
      EXPECT_LT(cerr, 1e-9) << i;
    }
    worst_contact = std::max(worst_contact, cerr);
    const auto [p, u] = end_effector(body, result.pose, result.q);
    const double pos = (p - p_des).norm();
    const double ang = std::atan2(u.cross(u_des).norm(), u.dot(u_des));
    EXPECT_NEAR(pos, result.position_error, 1e-12);
    if (result.status == kin::WholeBodyStatus::kOk) {
      ++reached;
      EXPECT_LT(pos, 1e-6) << i;
      EXPECT_LT(ang, 1e-6) << i;
      worst_pos = std::max(worst_pos, pos);
      worst_ang = std::max(worst_ang, ang);
      iterations += result.iterations;
      max_iterations = std::max<long>(max_iterations, result.iterations);
    }
  }
  std::printf("[ inverse ] spread %.2f: %ld warm-started cases, reached %ld (%.2f %%), worst %.2e m, %.2e rad, contacts %.2e m, "
              "iterations mean %.2f max %ld\n",
              spread, tested, reached, 100.0 * static_cast<double>(reached) / static_cast<double>(tested), worst_pos,
              worst_ang, worst_contact, static_cast<double>(iterations) / static_cast<double>(reached ? reached : 1),
              max_iterations);
  EXPECT_GT(tested, 100);
  return static_cast<double>(reached) / static_cast<double>(tested ? tested : 1);
}

TEST(WholeBody, InverseProblemReachesRandomReachablePoses) {
  // Observed (ARMS defaults, CI count): 98.0 % from the full spread, 99.7 % from a tenth of it (a motion
  // generator's next sample); 89.5 % and 97.6 % before the step projection onto the arms' reach and joint
  // limits. The rest stop at a leg's workspace or joint-limit boundary: kClosest. Thresholds leave about 3x
  // the failures seen, for other seeds and --arms-scale counts.
  EXPECT_GE(inverse_reaches(1.0, arms::test::kSeed + 403), 0.94);
  EXPECT_GE(inverse_reaches(0.1, arms::test::kSeed + 405), 0.99);
}

TEST(WholeBody, InverseProblemUnreachableGivesClosestInsideLimits) {
  const kin::WholeBodyd body(arms::robot::arms_whole_body());
  std::mt19937_64 rng(arms::test::kSeed + 404);
  long tested = 0;
  for (long i = 0; i < arms::test::scaled(2000); ++i) {
    const auto config = config_from_joints(body, random_joints(body.parameters(), rng), rng);
    if (!config) continue;
    if (body.torso_ik(config->pose, config->contacts, config->q).status != kin::IkStatus::kOk) continue;
    ++tested;
    const auto [p0, u0] = end_effector(body, config->pose, config->q);
    const Vector3d dir = Vector3d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
    const Vector3d far = p0 + (2.0 + uniform(rng, 0, 2)) * dir;  // arms of 0.36 m and 0.3 m: out of reach
    const auto result = body.solve(config->contacts, {far, u0}, config->pose, config->q);
    ASSERT_EQ(result.status, kin::WholeBodyStatus::kClosest) << i;
    ASSERT_TRUE(inside_limits(body.parameters(), result.q));
    ASSERT_TRUE(result.q.allFinite());
    const auto [cerr, herr] = contact_errors(body, result.pose, config->contacts, result.q);
    ASSERT_LT(cerr, 1e-8);
    ASSERT_LT(herr, 1e-9);
    const auto [p, u] = end_effector(body, result.pose, result.q);
    ASSERT_NEAR((p - far).norm(), result.position_error, 1e-12);
    // Never worse than the start.
    ASSERT_LE(result.position_error, (p0 - far).norm() + 1e-12);
    ASSERT_LE(result.iterations, body.settings().max_iterations);
  }
  EXPECT_GT(tested, 50);
  // Invalid input: the start, clamped, and a status.
  const auto config = [&] {
    for (;;) {
      if (auto c = config_from_joints(body, random_joints(body.parameters(), rng), rng)) return *c;
    }
  }();
  const auto nan = body.solve(config.contacts, {Vector3d(std::nan(""), 0, 0), Vector3d::UnitX()}, config.pose, config.q);
  EXPECT_EQ(nan.status, kin::WholeBodyStatus::kInvalidInput);
  EXPECT_TRUE(inside_limits(body.parameters(), nan.q));
  const auto zero = body.solve(config.contacts, {Vector3d::Zero(), Vector3d::Zero()}, config.pose, config.q);
  EXPECT_EQ(zero.status, kin::WholeBodyStatus::kInvalidInput);
}

TEST(WholeBody, SettingsValidate) {
  kin::WholeBodySettingsd s;
  EXPECT_EQ(s.validate(), kin::WholeBodySettingsError::kNone);
  s.max_iterations = 0;
  EXPECT_EQ(s.validate(), kin::WholeBodySettingsError::kIterationsInvalid);
  s = {};
  s.weights[3] = -1;
  EXPECT_EQ(s.validate(), kin::WholeBodySettingsError::kNegative);
  s = {};
  s.damping = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.validate(), kin::WholeBodySettingsError::kNotFinite);
}

TEST(WholeBody, EveryStatusAndErrorHasAName) {
  using E = kin::WholeBodySettingsError;
  const E errors[] = {E::kNone, E::kIterationsInvalid, E::kNotFinite, E::kNegative};
  std::set<std::string> names;
  for (const E e : errors) names.insert(kin::to_string(e));
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(names.count("unknown error"), 0u);
  EXPECT_STREQ(kin::to_string(static_cast<E>(200)), "unknown error");
  using S = kin::WholeBodyStatus;
  const S statuses[] = {S::kOk, S::kClosest, S::kContactsUnreachable, S::kInvalidInput};
  std::set<std::string> status_names;
  for (const S st : statuses) status_names.insert(kin::to_string(st));
  EXPECT_EQ(status_names.size(), 4u);
}

}  // namespace
