// SPDX-License-Identifier: MIT
// Fuzz target: PSMC (control/psmc.hpp), float and double, with gains from tune_psmc() or raw
// (every magnitude), any period, any measured and reference sequences (raw bit patterns,
// NaN/inf, every magnitude). The promise checked: gains that fail validate() give tau = 0 and
// kInvalidConfiguration; valid ones give a finite torque with |tau| <= F on every sample.
#include <cmath>
#include <cstdint>

#include "arms/control.hpp"
#include "fuzz_input.hpp"

namespace {

using arms::fuzz::Input;

template <typename Scalar>
void run(Input& in) {
  arms::PsmcGains<Scalar> g;
  Scalar period;
  const std::uint8_t how = in.byte();
  if (how & 1) {
    period = static_cast<Scalar>((how & 2) ? 0.00025 : in.decade(-7, 0));
    g = arms::tune_psmc(static_cast<Scalar>(in.decade(-4, 2)), static_cast<Scalar>(in.decade(-1, 4)),
                        static_cast<Scalar>((how & 4) ? 0.0 : in.decade(-5, 1)), static_cast<Scalar>(in.decade(-3, 4)));
  } else {
    period = in.any<Scalar>(Scalar(0.00025));
    g.M = in.any<Scalar>(Scalar(0.025));
    g.B = in.any<Scalar>(Scalar(3.75));
    g.K = in.any<Scalar>(Scalar(187.5));
    g.L = in.any<Scalar>(Scalar(3125));
    g.J = in.any<Scalar>(Scalar(1e-4));
    g.H = in.any<Scalar>(Scalar(0.02));
    g.F = in.any<Scalar>(Scalar(6.36));
  }
  const Scalar start = in.any<Scalar>(Scalar(1));
  arms::Psmc<Scalar> c(g, period, start);
  const bool valid = g.validate(period) == arms::PsmcConfigError::kNone;
  ARMS_FUZZ_CHECK(valid == (c.config_error() == arms::PsmcConfigError::kNone));
  Scalar theta = std::isfinite(start) ? start : Scalar(0);
  Scalar ref = theta;
  for (int k = 0; k < 4000 && !in.empty(); ++k) {
    const std::uint8_t tag = in.byte();
    if (tag & 1) theta = in.any<Scalar>(Scalar(1));
    if (tag & 2) ref = in.any<Scalar>(Scalar(1));
    if (tag & 4) theta = static_cast<Scalar>(static_cast<double>(theta) + in.uniform(-0.01, 0.01));
    if (tag & 8) (void)c.reset(in.any<Scalar>(Scalar(1)));
    const int run = (tag & 0x10) ? in.byte() : 1;
    for (int i = 0; i < run; ++i) {
      const arms::PsmcSample<Scalar> s = c.step(theta, ref);
      ARMS_FUZZ_CHECK(std::isfinite(s.tau));
      if (!valid) {
        ARMS_FUZZ_CHECK(s.tau == Scalar(0));
        ARMS_FUZZ_CHECK(s.status == arms::PsmcStatus::kInvalidConfiguration);
      } else {
        ARMS_FUZZ_CHECK(std::fabs(s.tau) <= g.F);
      }
    }
  }
}

}  // namespace

ARMS_FUZZ_FLOAT_OR_DOUBLE(run)
