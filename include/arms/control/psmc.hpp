// SPDX-License-Identifier: MIT
//! @file
//! Proxy-based sliding mode control (PSMC), paper eq. (4), in a discrete
//! closed form (backward differences at Tc, docs/design.md): one saturation per sample, no iteration, allocation-free, noexcept.
//!
//! ## The law
//! Continuous (eq. (4)): tau = M p'' - B alpha'' - K alpha' - L alpha,
//! tau in sgn_F(-J beta'' - H beta' - beta), alpha' = theta - p, beta = p - theta_ref.
//! Backward differences at Tc give, at sample k:
//! @code
//!   G = M/Tc^2 + B/Tc + K + L Tc          Q = J/Tc^2 + H/Tc + 1
//!   tau = G p - g                          (PID part, g from the state and theta)
//!   sigma = -J beta'' - H beta' - beta = Q (p_s - p)
//!   p_s = r + (J (2 b1 - b2)/Tc^2 + H b1/Tc) / Q   (sigma = 0 there)
//!   tau = sat_F(G p_s - g),  p = (tau + g) / G
//! @endcode
//! Why one saturation is exact: substituting p = (tau + g)/G into sigma gives
//! sigma = (Q/G) (tau* - tau) with tau* = G p_s - g, and Q/G > 0, so
//! tau in sgn_F(sigma) <=> tau in sgn_F(tau* - tau) <=> tau = sat_F(tau*).
//!
//! ## How it is evaluated (same law, better rounding)
//! The textbook form `G p - g` forms two products of about G |angle| each and
//! subtracts them (G ~ M/Tc^2, 4e5 Nm/rad for the ARMS joints): the torque's
//! rounding would be eps G |angle| instead of eps G |angle difference|, and
//! G |angle| overflows long before the torque does.
//! This header evaluates the identical expressions relative to the previous
//! proxy p1 and divided by G:
//! @code
//!   e  = theta - p1,  v1 = p1 - p2
//!   hn = (g - G p1)/G = cm v1 + cb (e - da1) + ck e + cl (A1 + e)
//!        cm = M/(Tc^2 G), cb = B/(Tc G), ck = K/G, cl = L Tc/G  (all in [0, 1], sum 1)
//!   beta_s = p_s - r = cs1 b1 + cs2 (b1 - b2),  cs1 = (J/Tc^2 + H/Tc)/Q, cs2 = (J/Tc^2)/Q
//!   tau* = G ((r - p1) + beta_s - hn)
//!   p = r + beta_s            if |tau*| <= F  (exactly p_s above; no G round trip)  
//!   p = p1 + tau/G + hn       otherwise       ((tau + g)/G above)
//! @endcode
//! A1 = alpha/Tc is the running sum of (theta - p) in rad (a1 = Tc A1 is alpha[k-1]).
//! Consequence used by the tests: with beta[k-1] = beta[k-2] = 0 and no
//! saturation, beta_s == 0 exactly, so p == r bit for bit and the controller is
//! exactly the discrete PID with inertia feed-forward M r'' for any J, H.
//!
//! ## Guarantees
//! * |tau| <= F at every sample, and tau is finite, whatever the inputs (NaN,
//!   inf, 1e300): an accepted sample's torque is sat_F of a non-NaN number; a
//!   rejected sample repeats the previous output, which was bounded (induction
//!   from tau = 0 after reset). With F = +inf a torque that overflows is rejected.
//! * The internal state is always finite: a sample is committed only if every
//!   new state value and output is finite.
//! * Unsaturated, sigma = 0 to rounding (the proxy sits on the sliding surface).
//! * After saturation the proxy returns to the reference along
//!   J beta'' + H beta' + beta = 0, whose discrete characteristic polynomial
//!   (J + H Tc + Tc^2) z^2 - (2 J + H Tc) z + J has discriminant Tc^2 (H^2 - 4 J):
//!   real roots in [0, 1) for J <= H^2/4 (no oscillation; a double root
//!   z = H/(H + 2 Tc) at J = H^2/4, critically damped), stable for every J, H >= 0.
//!   No integral wind-up: during saturation the PID acts on the proxy, not on
//!   the reference.
//!
//! ## Stability is a tuning matter (not checked by validate())
//! During saturation the proxy obeys the PID law with tau = +-F fixed, i.e.
//! M p''' + B p'' + K p' + L p = (terms in theta), the same polynomial as the
//! rigid-joint error M e''' + B e'' + K e' + L e = 0. If M s^3 + B s^2 + K s + L
//! is not Hurwitz (all gains > 0 and B K > M L; tune_psmc() gives B K = 9 M L)
//! the saturated proxy can diverge, e.g. B = K = 0 with L > 0. The bound
//! |tau| <= F and the finite state still hold (overflow is caught), but such
//! gains are of no use. With M = 0 or L = 0 the lower-order conditions apply.
//!
//! ## Bad input policy (the paper is silent on it)
//! * Non-finite reference, finite measurement: the last finite reference is
//!   held (zero-order hold) and control continues; status kNonFiniteReference.
//! * Non-finite measurement: nothing is known about the joint, so the previous
//!   output (torque, proxy, sigma, saturated) is repeated and the state is
//!   frozen; status kNonFiniteMeasurement. The caller decides how many such
//!   samples it tolerates (e.g. an encoder glitch) before stopping the motor.
//! * A finite sample whose arithmetic overflows (only for absurd values, about
//!   1e300 in double or 1e30 in float times the gains): treated like a
//!   non-finite measurement, status kNumericalOverflow. If it persists, reset().
//! * Resuming after such a held sample is bumpless: the proxy, the integral
//!   (e.g. a gravity-holding torque) and the beta history are kept, and the
//!   derivative memory alpha'[k-1] is re-anchored to the new measurement
//!   (da1 = theta - p1), so a joint that moved during the gap causes no
//!   derivative kick B dtheta/Tc. A gap during which the joint did not move is
//!   invisible: the outputs after it equal those of a controller that never saw it.
//!
//! ## The moving frame (shift(), for an unlimited joint such as the wheel)
//! shift(s) subtracts s from the stored angles, the proxies p[k-1], p[k-2] and
//! the held reference, and refuses (state unchanged) unless all are exact
//! (detail/exact_shift.hpp; the robot's s = +-2^q at |theta_ref| >= 2^q is).
//! The rest of the state is differences (alpha'[k-1] = theta - p, the sum
//! A1 of theta - p, beta[k-1], beta[k-2] = p - r) and stays. The law depends
//! on differences only (tau = M p'' - B alpha'' - K alpha' - L alpha,
//! beta = p - theta_ref): with theta and theta_ref given in the new frame
//! (theta - s, r - s exactly), e = theta - p1, v1 = p1 - p2 and r - p1 are the
//! old ones bit for bit, so the first torque after a shift is the un-shifted
//! one bit for bit, |tau| <= F and the finite-state argument are untouched;
//! only the new proxy p = r + beta_s (or p1 + tau/G + hn) is rounded on the
//! new frame's grid (the same bits when both frames' angles share one grid,
//! finer otherwise).
//!
//! ## No heap
//! The state is a fixed set of Scalars; no per-sample call allocates, throws
//! or uses virtual dispatch (the allocation-counting test relies on this).
//!
//! @code
//! const auto gains = arms::tune_psmc(/*M, kg m^2=*/0.025, /*w, rad/s=*/50.0, /*H, s=*/0.0, /*F, Nm=*/6.36);
//! arms::Psmc<double> psmc(gains, /*Tc, s=*/0.00025, /*measured angle, rad=*/theta0);
//! if (psmc.config_error() != arms::PsmcConfigError::kNone) { /* report arms::to_string(...) */ }
//! for (;;) {  // every Tc = 0.25 ms; theta_ref is held from the 0.5 ms loop
//!   const auto out = psmc.step(read_encoder(), theta_ref);
//!   command_torque(out.tau);  // |out.tau| <= F always
//! }
//! @endcode
#pragma once

#include "arms/config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "arms/detail/exact_shift.hpp"

namespace arms {

//! Why a PSMC configuration was rejected. `kNone` means valid.
enum class PsmcConfigError : std::uint8_t {
  kNone = 0,                     ///< valid
  kNotANumber,                   ///< a gain, F or Tc is NaN
  kInfiniteGain,                 ///< M, B, K, L, J or H is infinite (F may be +inf)
  kNegativeGain,                 ///< M, B, K, L, J or H is negative
  kTorqueLimitNotPositive,       ///< F <= 0
  kSamplePeriodNotPositive,      ///< Tc <= 0
  kSamplePeriodInfinite,         ///< Tc = +inf
  kPidCoefficientNotPositive,    ///< G = M/Tc^2 + B/Tc + K + L Tc <= 0 (M = B = K = L = 0, or underflow)
  kPidCoefficientInfinite,       ///< G overflows (e.g. M/Tc^2 for a tiny Tc)
  kSwitchingCoefficientInvalid,  ///< Q = J/Tc^2 + H/Tc + 1 is not finite and > 0 (with J, H >= 0 only overflow)
  kNotConfigured,                ///< a default-constructed Psmc: no gains were given
};

//! A short English description of `error`, for logs and command-line tools.
[[nodiscard]] constexpr const char* to_string(PsmcConfigError error) noexcept {
  switch (error) {
    case PsmcConfigError::kNone: return "valid";
    case PsmcConfigError::kNotANumber: return "a gain, the torque limit or the sample period is NaN";
    case PsmcConfigError::kInfiniteGain: return "the gains M, B, K, L, J, H must be finite";
    case PsmcConfigError::kNegativeGain: return "the gains M, B, K, L, J, H must not be negative";
    case PsmcConfigError::kTorqueLimitNotPositive: return "the torque limit F must be positive (+inf: no limit)";
    case PsmcConfigError::kSamplePeriodNotPositive: return "the sample period Tc must be positive";
    case PsmcConfigError::kSamplePeriodInfinite: return "the sample period Tc must be finite";
    case PsmcConfigError::kPidCoefficientNotPositive:
      return "G = M/Tc^2 + B/Tc + K + L Tc must be positive (at least one of M, B, K, L > 0)";
    case PsmcConfigError::kPidCoefficientInfinite: return "G = M/Tc^2 + B/Tc + K + L Tc overflows";
    case PsmcConfigError::kSwitchingCoefficientInvalid: return "Q = J/Tc^2 + H/Tc + 1 overflows";
    case PsmcConfigError::kNotConfigured: return "not configured (default-constructed)";
  }
  return "unknown error";
}

//! Gains of eq. (4). An aggregate: `PsmcGains<double>{M, B, K, L, J, H, F}`.
//! Member names follow the paper. Units follow from tau = M p'' - B alpha'' -
//! K alpha' - L alpha with alpha' = theta - p (rad), and from the switching
//! function -J beta'' - H beta' - beta, which is an angle (rad).
//! @note The defaults are deliberately invalid (G = 0): set the gains, e.g. with tune_psmc().
template <typename Scalar = double>
struct PsmcGains {
  Scalar M = Scalar(0);  ///< inertia fed forward along the proxy (motor inertia), kg m^2 = Nm s^2/rad, >= 0
  Scalar B = Scalar(0);  ///< gain on alpha'' = (theta - p)', the "D" gain, Nm s/rad, >= 0
  Scalar K = Scalar(0);  ///< gain on alpha' = theta - p, the "P" gain, Nm/rad, >= 0
  Scalar L = Scalar(0);  ///< gain on alpha = integral of (theta - p), the "I" gain, Nm/(rad s), >= 0
  Scalar J = Scalar(0);  ///< switching-function gain on beta'', s^2, >= 0 (critically damped at J = H^2/4)
  Scalar H = Scalar(0);  ///< switching-function gain on beta', s: the recovery time constant after saturation, >= 0
  Scalar F = std::numeric_limits<Scalar>::infinity();  ///< torque limit, Nm, > 0 (|tau| <= F; +inf: no limit)

  //! Checks the gains together with the control period `period` (Tc, s).
  //! Never throws or allocates. Does not judge the tuning (H >> Tc, H > 1/w,
  //! M s^3 + B s^2 + K s + L Hurwitz; see the file comment): any valid
  //! configuration keeps |tau| <= F and a finite state.
  [[nodiscard]] PsmcConfigError validate(Scalar period) const noexcept {
    using std::isfinite;
    using std::isnan;
    if (isnan(M) || isnan(B) || isnan(K) || isnan(L) || isnan(J) || isnan(H) || isnan(F) || isnan(period)) {
      return PsmcConfigError::kNotANumber;
    }
    if (!isfinite(M) || !isfinite(B) || !isfinite(K) || !isfinite(L) || !isfinite(J) || !isfinite(H)) {
      return PsmcConfigError::kInfiniteGain;
    }
    const Scalar zero(0);
    if (M < zero || B < zero || K < zero || L < zero || J < zero || H < zero) return PsmcConfigError::kNegativeGain;
    if (!(F > zero)) return PsmcConfigError::kTorqueLimitNotPositive;
    if (!(period > zero)) return PsmcConfigError::kSamplePeriodNotPositive;
    if (!isfinite(period)) return PsmcConfigError::kSamplePeriodInfinite;
    const Scalar g = pid_coefficient(period);
    if (!(g > zero)) return PsmcConfigError::kPidCoefficientNotPositive;
    if (!isfinite(g)) return PsmcConfigError::kPidCoefficientInfinite;
    const Scalar q = switching_coefficient(period);
    if (!(q > zero) || !isfinite(q)) return PsmcConfigError::kSwitchingCoefficientInvalid;
    return PsmcConfigError::kNone;
  }

  //! G = M/Tc^2 + B/Tc + K + L Tc, Nm/rad: tau = G p - g (file comment).
  [[nodiscard]] Scalar pid_coefficient(Scalar period) const noexcept {
    return M / period / period + B / period + K + L * period;
  }

  //! Q = J/Tc^2 + H/Tc + 1, dimensionless: sigma = Q (p_s - p) (file comment).
  [[nodiscard]] Scalar switching_coefficient(Scalar period) const noexcept {
    return J / period / period + H / period + Scalar(1);
  }

  //! The same gains in another scalar type.
  template <typename Other>
  [[nodiscard]] constexpr PsmcGains<Other> cast() const noexcept {
    return {static_cast<Other>(M), static_cast<Other>(B), static_cast<Other>(K), static_cast<Other>(L),
            static_cast<Other>(J), static_cast<Other>(H), static_cast<Other>(F)};
  }
};

//! A starting point for the gains (one tuning rule, docs/design.md).
//! B = 3 M w, K = 3 M w^2, L = M w^3: the tracking error of a rigid joint of
//! inertia M, M e''' + B e'' + K e' + L e = 0, then has a triple pole at -w.
//! H = recovery_time, J = H^2/4: critically damped return after saturation.
//! @param inertia       M, kg m^2 (the joint's inertia seen by the motor)
//! @param bandwidth     w, rad/s, > 0
//! @param recovery_time H, s. Must be many times Tc and larger than the PID's
//!        time constant 1/w: a check at w = 50 rad/s showed overshoot
//!        for H <= 1/w and none from H = 2.5/w. A value <= 0 selects the
//!        default H = 3/w (20 % above that threshold; 60 ms at w = 50 rad/s,
//!        240 Tc at Tc = 0.25 ms). NaN is passed through, so validate() reports it.
//! @param torque_limit  F, Nm, > 0 (+inf: no limit)
//! @note The threshold also depends on the torque budget: returning along the
//!       surface from an offset beta0 asks for a proxy acceleration of up to
//!       beta0 / J = 4 beta0 / H^2, i.e. a torque of about 4 M beta0 / H^2. When
//!       that is far above F the return is torque-limited and can overshoot
//!       even at H = 3/w (blocked-joint check, M = 0.025 kg m^2, F = 6.36 Nm:
//!       no overshoot at w = 50 rad/s for beta0 up to 2.7 rad, but 0.13 rad at
//!       w = 150 rad/s, beta0 = 0.7 rad; none there from H = 5/w).
//!       H >= 2 sqrt(M beta0 / F) keeps the whole return unsaturated (conservative).
//! @note Validate the result: tune_psmc() does not check its arguments.
template <typename Scalar>
[[nodiscard]] constexpr PsmcGains<Scalar> tune_psmc(Scalar inertia, Scalar bandwidth, Scalar recovery_time,
                                                    Scalar torque_limit) noexcept {
  const Scalar m = inertia;
  const Scalar w = bandwidth;
  const Scalar h = recovery_time <= Scalar(0) ? Scalar(3) / w : recovery_time;
  PsmcGains<Scalar> g{};
  g.M = m;
  g.B = Scalar(3) * m * w;
  g.K = Scalar(3) * m * w * w;
  g.L = m * w * w * w;
  g.J = h * h / Scalar(4);
  g.H = h;
  g.F = torque_limit;
  return g;
}

//! `gains` with F = min(F, torque_max), Nm: the one place a joint's torque limit (Table I's
//! "max. abs. torque", JointLimits::torque_max) is applied to PSMC's F, so that it holds even
//! for gains whose F is +inf. A NaN F stays NaN (PsmcGains::validate() rejects it); a NaN
//! torque_max leaves F as it is (JointLimits::validate() rejects it).
template <typename Scalar>
[[nodiscard]] constexpr PsmcGains<Scalar> limit_torque(PsmcGains<Scalar> gains, Scalar torque_max) noexcept {
  if (torque_max < gains.F) gains.F = torque_max;
  return gains;
}

//! What happened to one sample, worst first when several apply.
enum class PsmcStatus : std::uint8_t {
  kOk = 0,                ///< normal operation (the torque may be saturated: see PsmcSample::saturated)
  kNonFiniteReference,    ///< theta_ref is NaN/inf: the last finite reference is held, control continues
  kNonFiniteMeasurement,  ///< theta is NaN/inf: the previous output is repeated, the state is frozen
  kNumericalOverflow,     ///< a finite but absurd input overflowed: the previous output is repeated, state frozen
  kInvalidConfiguration,  ///< the gains or Tc failed validation: tau = 0
};

//! A short English description of `status`.
[[nodiscard]] constexpr const char* to_string(PsmcStatus status) noexcept {
  switch (status) {
    case PsmcStatus::kOk: return "ok";
    case PsmcStatus::kNonFiniteReference: return "non-finite reference, holding the last one";
    case PsmcStatus::kNonFiniteMeasurement: return "non-finite measurement, holding the last torque";
    case PsmcStatus::kNumericalOverflow: return "numerical overflow, holding the last torque";
    case PsmcStatus::kInvalidConfiguration: return "invalid configuration";
  }
  return "unknown";
}

//! One sample of the PSMC, with diagnostics for a firmware log.
template <typename Scalar>
struct PsmcSample {
  Scalar tau = Scalar(0);    ///< torque command, Nm, |tau| <= F, always finite
  Scalar proxy = Scalar(0);  ///< proxy angle p[k], rad
  Scalar sigma = Scalar(0);  ///< switching function -J beta'' - H beta' - beta at p[k], rad: 0 to rounding when
                             ///< unsaturated, the sign of tau when saturated
  PsmcStatus status = PsmcStatus::kOk;
  bool saturated = false;  ///< |tau*| > F: the torque was clamped and the proxy left the sliding surface
};

//! Discrete PSMC of one joint. Allocation-free, O(1) per sample, noexcept.
template <typename Scalar = double>
class Psmc {
 public:
  //! An unconfigured controller: every step reports kInvalidConfiguration with tau = 0.
  Psmc() noexcept : error_(PsmcConfigError::kNotConfigured) {}

  //! @param gains  eq. (4) gains (validated here; see config_error())
  //! @param period Tc, the control period, s (ARMS: 0.25 ms)
  //! @param measured_angle theta at start, rad (the proxy starts there; see reset())
  Psmc(const PsmcGains<Scalar>& gains, Scalar period, Scalar measured_angle = Scalar(0)) noexcept {
    (void)configure(gains, period, measured_angle);
  }

  //! Re-configures and resets at `measured_angle`. Returns config_error().
  //! A non-finite `measured_angle` is replaced by 0.
  [[nodiscard]] PsmcConfigError configure(const PsmcGains<Scalar>& gains, Scalar period,
                                          Scalar measured_angle = Scalar(0)) noexcept {
    gains_ = gains;
    period_ = period;
    error_ = gains.validate(period);
    if (error_ == PsmcConfigError::kNone) {
      const Scalar jt = gains.J / period / period;
      const Scalar ht = gains.H / period;
      g_ = gains.pid_coefficient(period);
      q_ = gains.switching_coefficient(period);
      cm_ = gains.M / period / period / g_;
      cb_ = gains.B / period / g_;
      ck_ = gains.K / g_;
      cl_ = gains.L * period / g_;
      cs1_ = (jt + ht) / q_;
      cs2_ = jt / q_;
      jt_ = jt;
      ht_ = ht;
    }
    (void)reset(std::isfinite(measured_angle) ? measured_angle : Scalar(0));
    return error_;
  }

  //! kNone when the gains and Tc are valid.
  [[nodiscard]] PsmcConfigError config_error() const noexcept { return error_; }

  //! Bumpless start with the reference on the measured angle: proxy at
  //! `measured_angle`, every difference and the integral zero, beta = 0.
  //! With theta == theta_ref == measured_angle the next torque is 0.
  //! A non-finite angle is refused (kNonFiniteMeasurement, state unchanged).
  [[nodiscard]] PsmcStatus reset(Scalar measured_angle) noexcept { return reset(measured_angle, measured_angle); }

  //! Bumpless start off the reference: proxy at `measured_angle`, proxy and
  //! measurement at rest, integral zero, beta[k-1] = beta[k-2] = measured_angle - reference.
  //! The proxy then returns to the reference along the sliding surface; with
  //! theta and theta_ref unchanged the next torque is -(G/Q) (measured_angle - reference)
  //! (about -(M/J) beta for Tc << H), not a PID step.
  //! Non-finite arguments are refused (kNonFiniteMeasurement / kNonFiniteReference, state unchanged).
  [[nodiscard]] PsmcStatus reset(Scalar measured_angle, Scalar reference) noexcept {
    if (!std::isfinite(measured_angle)) return PsmcStatus::kNonFiniteMeasurement;
    if (!std::isfinite(reference)) return PsmcStatus::kNonFiniteReference;
    const Scalar beta = measured_angle - reference;
    if (!std::isfinite(beta)) return PsmcStatus::kNumericalOverflow;
    p1_ = p2_ = measured_angle;
    da1_ = Scalar(0);
    alpha_sum_ = Scalar(0);
    b1_ = b2_ = beta;
    ref_ = reference;
    resync_ = false;
    last_ = PsmcSample<Scalar>{};
    last_.proxy = measured_angle;
    if (error_ != PsmcConfigError::kNone) {
      last_.status = PsmcStatus::kInvalidConfiguration;
      return PsmcStatus::kInvalidConfiguration;
    }
    return PsmcStatus::kOk;
  }

  //! One control sample.
  //! @param theta     measured angle theta[k], rad
  //! @param reference theta_ref[k], rad (held at the Tc rate by the caller)
  //! @return torque (Nm, |tau| <= F), proxy, sigma, saturation and status
  //! @note The discrete form of eq. (4): see the file comment.
  [[nodiscard]] PsmcSample<Scalar> step(Scalar theta, Scalar reference) noexcept {
    using std::isfinite;
    if (error_ != PsmcConfigError::kNone) {
      PsmcSample<Scalar> out;
      out.proxy = p1_;
      out.status = PsmcStatus::kInvalidConfiguration;
      return out;
    }
    if (!isfinite(theta)) return hold(PsmcStatus::kNonFiniteMeasurement);
    PsmcStatus status = PsmcStatus::kOk;
    Scalar r = reference;
    if (!isfinite(r)) {
      r = ref_;
      status = PsmcStatus::kNonFiniteReference;
    }
    const Scalar e = theta - p1_;               // theta[k] - p[k-1]
    const Scalar da_prev = resync_ ? e : da1_;  // alpha'[k-1], re-anchored after a held sample
    const Scalar v1 = p1_ - p2_;                // p[k-1] - p[k-2]
    // hn = (g - G p1) / G: the PID part, tau = G (p - p1 - hn).
    const Scalar hn = cm_ * v1 + cb_ * (e - da_prev) + ck_ * e + cl_ * (alpha_sum_ + e);
    // beta_s = p_s - r: where the sliding surface puts the proxy.
    const Scalar beta_s = cs1_ * b1_ + cs2_ * (b1_ - b2_);
    const Scalar tau_star = g_ * (((r - p1_) + beta_s) - hn);
    const Scalar f = gains_.F;
    const bool saturated = tau_star > f || tau_star < -f;
    const Scalar tau = tau_star > f ? f : (tau_star < -f ? -f : tau_star);  // NaN stays NaN: rejected below
    const Scalar p = saturated ? p1_ + (tau / g_ + hn) : r + beta_s;
    const Scalar da = theta - p;
    const Scalar a = alpha_sum_ + da;
    const Scalar beta = p - r;
    const Scalar db = beta - b1_;
    const Scalar sigma = -(jt_ * (db - (b1_ - b2_)) + ht_ * db + beta);
    if (!isfinite(tau) || !isfinite(p) || !isfinite(da) || !isfinite(a) || !isfinite(beta) || !isfinite(db) ||
        !isfinite(sigma)) {
      return hold(PsmcStatus::kNumericalOverflow);
    }
    p2_ = p1_;
    p1_ = p;
    da1_ = da;
    alpha_sum_ = a;
    b2_ = b1_;
    b1_ = beta;
    ref_ = r;
    resync_ = false;
    last_.tau = tau;
    last_.proxy = p;
    last_.sigma = sigma;
    last_.saturated = saturated;
    last_.status = status;
    return last_;
  }

  //! Whether shift(offset) would be taken: p[k-1], p[k-2], the held reference and the last
  //! output's proxy all shift exactly by `offset` (finite).
  [[nodiscard]] bool can_shift(Scalar offset) const noexcept {
    Scalar x = Scalar(0);
    return arms::detail::shifted_exactly(p1_, offset, x) && arms::detail::shifted_exactly(p2_, offset, x) &&
           arms::detail::shifted_exactly(ref_, offset, x) && arms::detail::shifted_exactly(last_.proxy, offset, x);
  }

  //! The moving frame (file comment): subtracts `offset` (rad) from the stored angles; later
  //! measurements and references are given relative to the old frame's `offset`. Returns false
  //! and changes nothing unless can_shift(offset). O(1), noexcept.
  [[nodiscard]] bool shift(Scalar offset) noexcept {
    if (!can_shift(offset)) return false;
    p1_ -= offset;
    p2_ -= offset;
    ref_ -= offset;
    last_.proxy -= offset;
    return true;
  }

  [[nodiscard]] const PsmcGains<Scalar>& gains() const noexcept { return gains_; }
  [[nodiscard]] Scalar period() const noexcept { return period_; }                 ///< Tc, s
  [[nodiscard]] Scalar proxy() const noexcept { return p1_; }                      ///< p[k-1], rad
  [[nodiscard]] Scalar torque() const noexcept { return last_.tau; }               ///< last torque, Nm
  [[nodiscard]] Scalar reference() const noexcept { return ref_; }                 ///< last finite reference used, rad
  [[nodiscard]] Scalar integral() const noexcept { return alpha_sum_ * period_; }  ///< alpha[k-1], rad s
  [[nodiscard]] Scalar pid_coefficient() const noexcept { return g_; }             ///< G, Nm/rad
  [[nodiscard]] Scalar switching_coefficient() const noexcept { return q_; }       ///< Q, dimensionless

 private:
  //! Repeats the previous output with `status`; the state stays frozen and
  //! the derivative memory is re-anchored on the next accepted sample.
  [[nodiscard]] PsmcSample<Scalar> hold(PsmcStatus status) noexcept {
    resync_ = true;
    PsmcSample<Scalar> out = last_;
    out.status = status;
    return out;
  }

  PsmcGains<Scalar> gains_{};
  Scalar period_ = Scalar(0);
  PsmcConfigError error_ = PsmcConfigError::kNone;
  // Coefficients (see the file comment).
  Scalar g_ = Scalar(1), q_ = Scalar(1);
  Scalar cm_ = Scalar(0), cb_ = Scalar(0), ck_ = Scalar(0), cl_ = Scalar(0);
  Scalar cs1_ = Scalar(0), cs2_ = Scalar(0), jt_ = Scalar(0), ht_ = Scalar(0);
  // State after sample k-1 (the file comment's names, except alpha_sum_ = a1 / Tc).
  Scalar p1_ = Scalar(0), p2_ = Scalar(0);  // proxy p[k-1], p[k-2], rad
  Scalar da1_ = Scalar(0);                  // alpha'[k-1] = theta[k-1] - p[k-1], rad
  Scalar alpha_sum_ = Scalar(0);            // A1 = alpha[k-1] / Tc = sum of (theta - p), rad
  Scalar b1_ = Scalar(0), b2_ = Scalar(0);  // beta[k-1], beta[k-2], rad
  Scalar ref_ = Scalar(0);                  // last finite reference, rad
  bool resync_ = false;                     // the previous sample was held
  PsmcSample<Scalar> last_{};               // the previous output
};

using Psmcd = Psmc<double>;
using Psmcf = Psmc<float>;
using PsmcGainsd = PsmcGains<double>;
using PsmcGainsf = PsmcGains<float>;

}  // namespace arms
