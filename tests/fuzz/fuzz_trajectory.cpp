// SPDX-License-Identifier: MIT
// Fuzz target: the per-joint trajectory modifier, float and double, both modes, every kind of
// limits (two-sided, one-sided, unlimited, asymmetric, tiny, huge, extreme T and rates) and any
// command stream (raw bit patterns, NaN/inf, every magnitude). The promise checked: a
// configuration either validates or is reported (and then the output holds, finite); from a
// start inside the limits every reference is finite, the status is never "infeasible" nor
// "outside", and (I1)-(I3) hold to 16 ulps of the per-sample scale S_k
// (joint_trajectory_modifier.hpp); a clamp is reported only for a command beyond the range.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "arms/trajectory.hpp"
#include "fuzz_input.hpp"

namespace {

using arms::fuzz::finite_abs;
using arms::fuzz::Input;

template <typename Scalar>
void run(Input& in) {
  // --- the joint
  const std::uint8_t kind = in.byte();
  const bool extreme_rates = kind & 0x10;
  double t = (kind & 0x20) ? 0.0005 : in.decade(extreme_rates ? -7 : -4, extreme_rates ? 1 : -2);
  double amin = -in.decade(extreme_rates ? -4 : 0, extreme_rates ? 10 : 3.5);
  double amax = (kind & 0x40) ? -amin : in.decade(extreme_rates ? -4 : 0, extreme_rates ? 10 : 3.5);
  const double a = std::min(-amin, amax);
  double vmin = -a * t * in.decade(-3, 6);
  double vmax = (kind & 0x80) ? -vmin : a * t * in.decade(-3, 6);
  double centre = 0;
  double width = 0;
  switch ((kind >> 2) & 3) {
    case 0: centre = in.uniform(-3, 3); width = in.uniform(0.01, 6); break;                  // ordinary
    case 1: centre = in.uniform(-1, 1); width = in.decade(-7, -2); break;                    // tiny
    case 2: centre = (in.byte() & 1 ? 1 : -1) * in.decade(3, 14); width = in.decade(0, 14); break;  // huge
    default: centre = in.uniform(-10, 10); width = in.decade(-2, 3); break;                  // asymmetric about 0
  }
  double lo = centre - 0.5 * width;
  double hi = centre + 0.5 * width;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (kind & 3) {
    case 1: hi = kInf; break;       // [lo, inf)
    case 2: lo = -kInf; break;      // (-inf, hi]
    case 3: lo = -kInf; hi = kInf; break;  // unlimited
    default: break;                 // two-sided
  }
  const std::uint8_t weights = in.byte();
  const double w1 = (weights & 1) ? 1.0 : in.decade(-7, 7);
  const double w2 = (weights & 2) ? 1.0 : in.decade(-7, 7);
  const arms::TrajectoryMode mode = (weights & 4) ? arms::TrajectoryMode::kNoOvershoot : arms::TrajectoryMode::kPaper;
  const arms::JointLimits<Scalar> lim{static_cast<Scalar>(lo),   static_cast<Scalar>(hi),   static_cast<Scalar>(vmin),
                                      static_cast<Scalar>(vmax), static_cast<Scalar>(amin), static_cast<Scalar>(amax),
                                      Scalar(10)};
  const arms::TrajectorySettings<Scalar> settings{static_cast<Scalar>(t), static_cast<Scalar>(w1),
                                                  static_cast<Scalar>(w2), mode};
  const Scalar range = settings.range(lim);
  // --- the start, inside the limits and the range
  Scalar start = Scalar(0);
  {
    const double u = in.unit();
    const double r = static_cast<double>(range);
    const double s_lo = std::isfinite(lo) ? lo : (std::isfinite(hi) ? hi - std::min(r, 1e3) : -std::min(r, 1e3));
    const double s_hi = std::isfinite(hi) ? hi : s_lo + std::min(r, 1e3);
    start = static_cast<Scalar>(std::clamp(s_lo + u * (s_hi - s_lo), -r, r));
    start = std::clamp(start, lim.angle_min, lim.angle_max);
  }
  arms::JointTrajectoryModifier<Scalar> m(lim, settings, start);
  if (m.config_error() != arms::ConfigError::kNone) {
    ARMS_FUZZ_CHECK(settings.validate(lim) == m.config_error());
    const arms::TrajectorySample<Scalar> s = m.step(in.any<Scalar>(Scalar(1)));
    ARMS_FUZZ_CHECK(s.status == arms::TrajectoryStatus::kInvalidConfiguration);
    ARMS_FUZZ_CHECK(std::isfinite(s.theta_ref));
    return;
  }
  // The range covers every finite limit (so a command beyond a limit still reaches it).
  ARMS_FUZZ_CHECK(std::isfinite(range) && range > Scalar(0));
  if (lim.has_angle_limits()) {
    ARMS_FUZZ_CHECK(static_cast<double>(range) >=
                    (1 - 1e-5) * std::max({1.0, finite_abs(lim.angle_min), finite_abs(lim.angle_max)}));
  }
  // --- the stream
  const double eps = static_cast<double>(std::numeric_limits<Scalar>::epsilon());
  const double td = static_cast<double>(settings.period);
  const double row_scale = std::max({td * -static_cast<double>(lim.velocity_min), td * static_cast<double>(lim.velocity_max),
                                     td * td * -static_cast<double>(lim.acceleration_min),
                                     td * td * static_cast<double>(lim.acceleration_max)});
  const double base =
      std::max({1.0, finite_abs(lim.angle_min), finite_abs(lim.angle_max), finite_abs(start), row_scale});
  double r1 = static_cast<double>(start);
  double r2 = r1;
  Scalar command = start;
  const double span = std::isfinite(lo) && std::isfinite(hi) ? hi - lo : 4.0;
  const double mid = std::isfinite(lo) ? (std::isfinite(hi) ? 0.5 * (lo + hi) : lo) : (std::isfinite(hi) ? hi : 0.0);
  const auto check = [&](const arms::TrajectorySample<Scalar>& s) {
    const double r = static_cast<double>(s.theta_ref);
    ARMS_FUZZ_CHECK(std::isfinite(r));
    ARMS_FUZZ_CHECK(s.status != arms::TrajectoryStatus::kInfeasibleState);
    ARMS_FUZZ_CHECK(s.status != arms::TrajectoryStatus::kOutsideAngleLimits);
    ARMS_FUZZ_CHECK(s.status != arms::TrajectoryStatus::kInvalidConfiguration);
    if (s.status == arms::TrajectoryStatus::kCommandOutOfRange) ARMS_FUZZ_CHECK(!(std::fabs(command) <= range));
    if (s.status == arms::TrajectoryStatus::kNonFiniteCommand) ARMS_FUZZ_CHECK(s.braking);
    const double ulp = eps * std::max({base, std::fabs(r), std::fabs(r1), std::fabs(r2)});
    const double tol = 16 * ulp;
    ARMS_FUZZ_CHECK(r >= static_cast<double>(lim.angle_min) - tol && r <= static_cast<double>(lim.angle_max) + tol);
    ARMS_FUZZ_CHECK(r - r1 >= td * static_cast<double>(lim.velocity_min) - tol);
    ARMS_FUZZ_CHECK(r - r1 <= td * static_cast<double>(lim.velocity_max) + tol);
    ARMS_FUZZ_CHECK((r - r1) - (r1 - r2) >= td * td * static_cast<double>(lim.acceleration_min) - tol);
    ARMS_FUZZ_CHECK((r - r1) - (r1 - r2) <= td * td * static_cast<double>(lim.acceleration_max) + tol);
    r2 = r1;
    r1 = r;
  };
  int tail = 0;
  for (int k = 0; k < 6000; ++k) {
    if (in.empty()) {
      if (++tail > 800) break;  // after the input: hold the last command a while
    } else {
      const std::uint8_t tag = in.byte();
      switch (tag % 8) {
        case 0: case 1: command = in.any<Scalar>(static_cast<Scalar>(mid + span)); break;
        case 2: break;  // hold
        case 3: {       // at or just beyond a limit
          const double edge = (tag & 0x80) ? hi : lo;
          const double off = (tag & 0x40 ? 1 : -1) * in.decade(-15, 1);
          command = static_cast<Scalar>(std::isfinite(edge) ? edge + off : mid + off);
          break;
        }
        default: command = static_cast<Scalar>(mid + in.uniform(-2, 2) * span); break;
      }
      if (tag & 0x08) {  // repeat this command for a run of samples
        const int run = in.byte();
        for (int i = 0; i < run && k < 6000; ++i, ++k) {
          check(m.step(command));
        }
      }
    }
    check(m.step(command));
  }
}

}  // namespace

ARMS_FUZZ_FLOAT_OR_DOUBLE(run)
