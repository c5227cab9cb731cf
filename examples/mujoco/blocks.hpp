// SPDX-License-Identifier: MIT
//! @file
//! The block terrain of arms_sim's exp5 (exp5.hpp): a field of fixed blocks of random heights across the
//! course, laid out from a seed, and the height functions the planner uses on it.
//!
//! ## The layout (Blocks, course frame: x along the course, z up, the floor z = 0)
//! `count` blocks side by side along x from `x_start`, each a box across the course (2 m wide, so the
//! profile does not depend on y), block i over [x_i, x_i + w_i] with height h_i. make_blocks() draws the
//! widths uniform in [kMinWidth, kMaxWidth] and the heights uniform in [tallest - span, tallest] with
//! span = min(kMaxSpan, tallest / 2), from std::mt19937_64 seeded with the seed; the uniform draws are made
//! from the engine's raw 64-bit output (the top 53 bits / 2^53), so a seed gives the same layout with
//! every standard library (std::uniform_real_distribution's algorithm is not specified).
//! Why these bounds: a sphere of radius r resting on a top next to a block higher by dh touches that
//! block's edge unless its centre is sqrt(2 r dh - dh^2) from the face (dh < r); for Arm 1's wheel
//! (r = 0.06 m) and dh <= kMaxSpan = 20 mm that is 4.5 cm, so every top of at least kMinWidth = 12 cm keeps
//! a flat spot of 3 cm for every contact (the passive wheels, r = 0.05 m: 4.0 cm from a face; the feet,
//! r = 0.015 m: 1.5 cm) whatever its neighbours, and the plan never has to set a contact on an edge.
//! The first block is a step of up to `tallest` from the floor, the last one down to the floor.
//!
//! ## The height functions
//! ground(x): the top under x (0 off the blocks). sphere_centre_z(x, r): the centre height of a sphere of
//! radius r resting on the profile at x, the upper envelope of the floor (r) and each block's box
//! (h_i + sqrt(r^2 - d^2), d the distance from x to the block's [x_i, x_i + w_i], d < r): exact for a
//! profile of boxes. rests_flat(x, r, m): the sphere rests on the top under x (no other block touches it)
//! for every centre in [x - m, x + m] and that interval lies on one top; as each block's term falls off
//! with the distance from it, checking the two ends suffices.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace arms::mujoco {

//! One block: along x over [x0, x1], height h (m).
struct Block {
  double x0 = 0.0, x1 = 0.0, h = 0.0;
};

//! The block field (file comment).
struct Blocks {
  static constexpr double kMinWidth = 0.12;  ///< m, a block's length along x (at least)
  static constexpr double kMaxWidth = 0.15;  ///< m
  static constexpr double kMaxSpan = 0.02;   ///< m, the largest height difference between blocks
  static constexpr int kCount = 6;           ///< blocks in the field
  std::vector<Block> blocks;
  std::uint64_t seed = 1;
  double tallest = 0.05;  ///< m, H: the upper bound of the heights

  [[nodiscard]] double x_start() const noexcept { return blocks.empty() ? 0.0 : blocks.front().x0; }
  [[nodiscard]] double x_end() const noexcept { return blocks.empty() ? 0.0 : blocks.back().x1; }
  //! The lower bound of the heights, m.
  [[nodiscard]] double lowest_allowed() const noexcept { return tallest - std::min(kMaxSpan, 0.5 * tallest); }

  [[nodiscard]] double ground(double x) const noexcept {
    for (const Block& b : blocks) {
      if (x >= b.x0 && x < b.x1) return b.h;
    }
    return 0.0;
  }
  //! The highest top over [a, b] (the floor's 0 included), m.
  [[nodiscard]] double highest(double a, double b) const noexcept {
    double z = 0.0;
    for (const Block& k : blocks) {
      if (k.x1 > a && k.x0 < b) z = std::max(z, k.h);
    }
    return z;
  }
  //! The centre height of a sphere of radius r resting on the profile at x (file comment).
  [[nodiscard]] double sphere_centre_z(double x, double r) const noexcept {
    double z = r;
    for (const Block& b : blocks) {
      const double d = std::max({b.x0 - x, 0.0, x - b.x1});
      if (d < r) z = std::max(z, b.h + std::sqrt(r * r - d * d));
    }
    return z;
  }
  //! The incline (rad, rising along +x positive) of the plane a sphere of radius r resting on the profile
  //! at x touches (the planner's friction statics): 0 on a top or the floor; on a block's edge, the
  //! normal runs from the edge to the centre, (-sin t, cos t) = (x - x_edge, z - h) / r.
  [[nodiscard]] double contact_slope(double x, double r) const noexcept {
    double z = r, t = 0.0;
    for (const Block& b : blocks) {
      const double d = std::max({b.x0 - x, 0.0, x - b.x1});
      if (d < r && b.h + std::sqrt(r * r - d * d) > z) {
        z = b.h + std::sqrt(r * r - d * d);
        t = std::asin((std::clamp(x, b.x0, b.x1) - x) / r);
      }
    }
    return t;
  }
  //! The top [a, b] under x (the floor before and after the field: +-infinity on its open side).
  void top_at(double x, double& a, double& b) const noexcept {
    const double inf = std::numeric_limits<double>::infinity();
    if (blocks.empty()) {
      a = -inf, b = inf;
      return;
    }
    if (x < x_start()) {
      a = -inf, b = x_start();
      return;
    }
    if (x >= x_end()) {
      a = x_end(), b = inf;
      return;
    }
    for (const Block& k : blocks) {
      if (x >= k.x0 && x < k.x1) {
        a = k.x0, b = k.x1;
        return;
      }
    }
    a = b = x;
  }
  //! A sphere of radius r centred over any point of [x - m, x + m] rests on the top under x alone (file comment).
  [[nodiscard]] bool rests_flat(double x, double r, double m) const noexcept {
    double a = 0.0, b = 0.0;
    top_at(x, a, b);
    if (!(x - m >= a && x + m < b)) return false;
    const double top = ground(x) + r + 1e-9;
    return sphere_centre_z(x - m, r) <= top && sphere_centre_z(x + m, r) <= top;
  }
  //! The MJCF of the blocks (world geoms, the floor's friction and priority).
  [[nodiscard]] std::string mjcf(double friction) const {
    std::string xml;
    char buf[400];
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const Block& b = blocks[i];
      const double shade = 0.45 + 0.08 * static_cast<double>(i % 3);
      std::snprintf(
          buf, sizeof(buf),
          "<geom name=\"block%zu\" type=\"box\" pos=\"%.6f 0 %.6f\" size=\"%.6f 1 %.6f\" rgba=\"%.2f %.2f 0.4 1\" "
          "contype=\"1\" conaffinity=\"3\" condim=\"3\" priority=\"1\" friction=\"%.6g 0.005 0.0001\"/>\n",
          i, 0.5 * (b.x0 + b.x1), 0.5 * b.h, 0.5 * (b.x1 - b.x0), 0.5 * b.h, shade + 0.1, shade, friction);
      xml += buf;
    }
    return xml;
  }
};

namespace detail {
//! A uniform draw in [0, 1) from the engine's raw output: its top 53 bits / 2^53 (portable, file comment).
inline double uniform01(std::mt19937_64& rng) noexcept {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}
}  // namespace detail

//! The field of `seed` with the tallest block at most `tallest` m (file comment), from x_start.
inline Blocks make_blocks(std::uint64_t seed, double tallest, double x_start) {
  Blocks f;
  f.seed = seed;
  f.tallest = tallest;
  std::mt19937_64 rng(seed);
  const double lo = f.lowest_allowed();
  double x = x_start;
  for (int i = 0; i < Blocks::kCount; ++i) {
    Block b;
    b.x0 = x;
    b.x1 = x + Blocks::kMinWidth + (Blocks::kMaxWidth - Blocks::kMinWidth) * detail::uniform01(rng);
    b.h = lo + (tallest - lo) * detail::uniform01(rng);
    f.blocks.push_back(b);
    x = b.x1;
  }
  return f;
}

}  // namespace arms::mujoco
