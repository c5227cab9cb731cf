// SPDX-License-Identifier: MIT
//! @file
//! The closed-form planar two-link solution shared by Arm 1 (its two placing
//! joints) and Arms 2 and 3 (their two pitch joints).
//!
//! Convention (both pitch axes parallel, angles about the same axis y):
//! @code
//!   X = -l1 sin(a) - l2 sin(a + b)      Z = -l1 cos(a) - l2 cos(a + b)
//! @endcode
//! so a = b = 0 is the stretched link pointing along -Z (down), positive a
//! swings the end towards -X.
//!
//! Proof sketch of the inverse: |(X, Z)|^2 = l1^2 + l2^2 + 2 l1 l2 cos b gives
//! cos b; the two signs of sin b = +-sqrt(1 - cos^2 b) are the two branches.
//! (-X, -Z) = rho (sin psi, cos psi) and l1 sin a + l2 sin(a + b) =
//! rho' sin(a + beta) with beta = atan2(l2 sin b, l1 + l2 cos b), rho' = rho,
//! so a = psi - beta. Outside the annulus |l1 - l2| <= rho <= l1 + l2 the
//! point is scaled radially onto it: the nearest point of the annulus.
#pragma once

#include <cmath>
#include <limits>

#include "arms/kinematics/ik_result.hpp"

namespace arms::kinematics::detail {

//! Both branches of the planar two-link inverse for one target.
template <typename Scalar>
struct PlanarTwoLink {
  Scalar a[2];            ///< first joint, rad: [0] for b >= 0, [1] for b <= 0
  Scalar b[2];            ///< second joint, rad
  Scalar x;               ///< the reached X (the target projected onto the annulus), m
  Scalar z;               ///< the reached Z, m
  bool projected;         ///< the target was moved onto the annulus (by more than rounding)
  bool singular;          ///< the first joint was undetermined (folded onto the axis): kept at `current_a`
  Scalar cos_b, sin_b;    ///< of b[0] (b[1] = -b[0])
  Scalar cos_psi, sin_psi;    ///< psi = angle of (-x, -z) measured as atan2(-x, -z)
  Scalar cos_beta, sin_beta;  ///< beta = atan2(l2 sin b, l1 + l2 cos b); a[0] = psi - beta, a[1] = psi + beta
};

//! @param x,z the target, m  @param l1,l2 link lengths, m (> 0)
//! @param current_a the first joint's current geometric angle, rad (used only where it is undetermined)
template <typename Scalar>
[[nodiscard]] inline PlanarTwoLink<Scalar> planar_two_link(Scalar x, Scalar z, Scalar l1, Scalar l2,
                                                           Scalar current_a) noexcept {
  using std::atan2;
  using std::sqrt;
  PlanarTwoLink<Scalar> out{};
  const Scalar lo = std::fabs(l1 - l2);
  const Scalar hi = l1 + l2;
  const Scalar rho = sqrt(x * x + z * z);  // no hypot: lengths of a robot arm cannot overflow
  const Scalar tolerance = sqrt(std::numeric_limits<Scalar>::epsilon()) * hi;
  Scalar rho_c = clamp(rho, lo, hi);
  out.projected = std::fabs(rho_c - rho) > tolerance;
  if (rho > Scalar(0)) {
    const Scalar scale = rho_c / rho;
    x *= scale;
    z *= scale;
  } else if (rho_c > Scalar(0)) {  // the target is the pivot but the arm cannot fold onto it
    x = -rho_c * std::sin(current_a);
    z = -rho_c * std::cos(current_a);
  }
  out.x = x;
  out.z = z;
  if (!(rho_c > Scalar(0))) {  // l1 == l2 folded onto the pivot: the first joint is free
    out.singular = true;
    out.a[0] = out.a[1] = current_a;
    out.b[0] = kPi<Scalar>;
    out.b[1] = -kPi<Scalar>;
    out.cos_b = Scalar(-1);
    out.sin_b = Scalar(0);
    out.cos_psi = std::cos(current_a);
    out.sin_psi = std::sin(current_a);
    out.cos_beta = Scalar(1);
    out.sin_beta = Scalar(0);
    return out;
  }
  const Scalar cb = clamp((rho_c * rho_c - l1 * l1 - l2 * l2) / (Scalar(2) * l1 * l2), Scalar(-1), Scalar(1));
  const Scalar sb = sqrt(Scalar(1) - cb * cb);
  const Scalar b = atan2(sb, cb);
  const Scalar psi = atan2(-x, -z);
  const Scalar beta = atan2(l2 * sb, l1 + l2 * cb);
  out.b[0] = b;
  out.b[1] = -b;
  out.cos_b = cb;
  out.sin_b = sb;
  // (-x, -z) / rho_c = (sin psi, cos psi); (l1 + l2 cos b, l2 sin b) has length rho_c too.
  out.sin_psi = -x / rho_c;
  out.cos_psi = -z / rho_c;
  out.cos_beta = (l1 + l2 * cb) / rho_c;
  out.sin_beta = l2 * sb / rho_c;
  out.a[0] = psi - beta;
  out.a[1] = psi + beta;
  return out;
}

}  // namespace arms::kinematics::detail
