// SPDX-License-Identifier: MIT
// 02: step 1's rate QP alone (arms::qp::solve): three samples of command, the two previous
// references, box limits on the first and second differences; the exact optimum in closed form.
#include <arms/qp/rate_qp.hpp>

#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc > 1) {
    std::puts("usage: 02_rate_qp  (no options): one rate QP, a 1 rad step from rest");
    return std::strcmp(argv[1], "--help") == 0 ? 0 : 2;
  }
  const double T = 0.0005, vmax = 14.97, amax = 200.0;  // s, rad/s, rad/s^2 (theta32)
  // A 1 rad step from rest: the command window, the two previous references, weights {1, w1, w2}, then
  // the bounds on u_h = phi_h - phi_{h-1} (T vmin, T vmax) and on u_h - u_{h-1} (T^2 amin, T^2 amax).
  const arms::qp::RateQpProblem<double, 3> p{/*command=*/{1.0, 1.0, 1.0}, /*ref1=*/0.0, /*ref2=*/0.0,
                                             /*weight=*/{1.0, 1.0, 1.0}, -T * vmax, T * vmax,
                                             -T * T * amax, T * T * amax};
  const arms::qp::RateQpSolution<double, 3> x = arms::qp::solve(p);
  std::printf("phi = %.3e %.3e %.3e rad\n", x.phi[0], x.phi[1], x.phi[2]);
  // From rest, phi_0 may move by at most T^2 amax: acceleration rows are active (the bits of
  // active_rows: arms::qp::row_bit(h, kind) in rate_qp.hpp).
  const bool modified = x.status == arms::qp::RateQpStatus::kModified;  // kUnmodified: phi == command bit for bit
  std::printf("active rows 0x%03x, %s\n", static_cast<unsigned>(x.active_rows), modified ? "modified" : "not modified");
  return modified && x.phi[0] <= T * T * amax * (1 + 1e-12) ? 0 : 1;
}
