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

#include "arms/config.hpp"

#include <cmath>
#include <limits>

#include "arms/detail/exact_compare.hpp"
#include "arms/kinematics/arctan2.hpp"
#include "arms/kinematics/detail/joint_angles.hpp"
#include "arms/kinematics/detail/joint_range.hpp"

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
  Scalar cos_shank[2];    ///< cos(a[k] + b[k]), without trig (see planar_two_link())
};

//! @param x,z the target, m  @param rho2 x^2 + z^2, m^2 (from the caller, who may know it sooner)
//! @param l1,l2 link lengths, m (> 0)
//! @param current_a the first joint's current geometric angle, rad (used only where it is undetermined)
//! @note Cost: three arctan2, two sqrt. The angles depend on the target only through rho^2 (no sqrt
//!       on their path) and the direction of (x, z) (the radial projection does not change it), so
//!       the projection runs beside them instead of before them.
//!       cos_shank: with g = b - beta, cos g = (l1 cos b + l2)/rho and sin g = l1 sin b/rho (the
//!       angle-difference identities with cos beta = (l1 + l2 cos b)/rho, sin beta = l2 sin b/rho),
//!       and a[0] + b[0] = psi + g, a[1] + b[1] = psi - g with (sin psi, cos psi) = (-x, -z)/rho:
//!       cos(psi +- g) = (-z (l1 cos b + l2) +- x l1 sin b)/rho^2.
template <typename Scalar>
[[nodiscard]] inline PlanarTwoLink<Scalar> planar_two_link(Scalar x, Scalar z, Scalar rho2, Scalar l1, Scalar l2,
                                                           Scalar current_a) noexcept {
  using std::sqrt;
  PlanarTwoLink<Scalar> out{};
  const Scalar lo = std::fabs(l1 - l2);
  const Scalar hi = l1 + l2;
  const Scalar rho = sqrt(rho2);  // no hypot: lengths of a robot arm cannot overflow
  const Scalar tolerance = sqrt(std::numeric_limits<Scalar>::epsilon()) * hi;
  const Scalar rho_c = clamp(rho, lo, hi);
  out.projected = std::fabs(rho_c - rho) > tolerance;
  // The squared distance the angles use: rho2 itself inside the annulus (one rounding fewer than
  // rho_c^2), the boundary's square outside it.
  const Scalar rho2_c = arms::detail::exactly_equal(rho_c, rho) ? rho2 : rho_c * rho_c;  // the clamp did not act
  Scalar dx = x, dz = z;  // a vector along the reached point's direction (its length does not matter)
  if (rho > Scalar(0)) {
    const Scalar scale = rho_c / rho;
    x *= scale;
    z *= scale;
  } else if (rho_c > Scalar(0)) {  // the target is the pivot but the arm cannot fold onto it
    dx = -std::sin(current_a);
    dz = -std::cos(current_a);
    x = rho_c * dx;
    z = rho_c * dz;
  }
  out.x = x;
  out.z = z;
  if (!(rho_c > Scalar(0))) {  // l1 == l2 folded onto the pivot: the first joint is free
    out.singular = true;
    out.a[0] = out.a[1] = current_a;
    out.b[0] = kPi<Scalar>;
    out.b[1] = -kPi<Scalar>;
    out.cos_shank[0] = out.cos_shank[1] = -std::cos(current_a);  // a + b = current_a + pi
    return out;
  }
  const Scalar cb = clamp((rho2_c - l1 * l1 - l2 * l2) / (Scalar(2) * l1 * l2), Scalar(-1), Scalar(1));
  const Scalar sb = sqrt(Scalar(1) - cb * cb);
  const Scalar b = arctan2(sb, cb);
  const Scalar psi = arctan2(-dx, -dz);
  const Scalar beta = arctan2(l2 * sb, l1 + l2 * cb);
  out.b[0] = b;
  out.b[1] = -b;
  out.a[0] = psi - beta;
  out.a[1] = psi + beta;
  const Scalar inv_rho2 = Scalar(1) / rho2_c;
  const Scalar along = -z * (l1 * cb + l2), across = x * l1 * sb;
  out.cos_shank[0] = (along + across) * inv_rho2;
  out.cos_shank[1] = (along - across) * inv_rho2;
  return out;
}

//! planar_two_link() with rho2 = x^2 + z^2.
template <typename Scalar>
[[nodiscard]] inline PlanarTwoLink<Scalar> planar_two_link(Scalar x, Scalar z, Scalar l1, Scalar l2,
                                                           Scalar current_a) noexcept {
  return planar_two_link(x, z, x * x + z * z, l1, l2, current_a);
}

}  // namespace arms::kinematics::detail
