// SPDX-License-Identifier: MIT
//! @file
//! The filmstrip of a run: six frames rendered offscreen (OSMesa: a software
//! OpenGL context, no display needed), side by side in one PNG, the way the
//! paper shows its experiments. Built only with ARMS_SIM_OSMESA (Debian
//! libosmesa6-dev); without it init() reports why and arms_sim skips the strip.
//! The PNG is written by a minimal encoder (stored deflate blocks: no zlib).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#ifdef ARMS_SIM_OSMESA
#include <GL/osmesa.h>
#endif

#include "mujoco/world.hpp"

namespace arms::mujoco {

namespace detail {
inline std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}
inline void put32(std::vector<unsigned char>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<unsigned char>(x >> s));
}
inline void chunk(std::vector<unsigned char>& png, const char* type, const std::vector<unsigned char>& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  std::vector<unsigned char> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  put32(png, crc32(body.data(), body.size()));
}
}  // namespace detail

//! Writes an 8-bit RGB image (rows top to bottom) as PNG. false when the file cannot be written.
inline bool write_png(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
  std::vector<unsigned char> raw;  // filter byte 0 + row
  raw.reserve(static_cast<std::size_t>(height) * (3 * static_cast<std::size_t>(width) + 1));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    const auto row = rgb.begin() + static_cast<std::ptrdiff_t>(3 * width * y);
    raw.insert(raw.end(), row, row + 3 * width);
  }
  std::vector<unsigned char> z = {0x78, 0x01};
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521u;
    b = (b + a) % 65521u;
  }
  for (std::size_t off = 0; off < raw.size() || off == 0; off += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - off);
    const bool last = off + n >= raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<unsigned char>(n & 0xFF));
    z.push_back(static_cast<unsigned char>(n >> 8));
    z.push_back(static_cast<unsigned char>(~n & 0xFF));
    z.push_back(static_cast<unsigned char>((~n >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(off), raw.begin() + static_cast<std::ptrdiff_t>(off + n));
    if (last) break;
  }
  detail::put32(z, (b << 16) | a);
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<unsigned char> ihdr;
  detail::put32(ihdr, static_cast<std::uint32_t>(width));
  detail::put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  detail::chunk(png, "IHDR", ihdr);
  detail::chunk(png, "IDAT", z);
  detail::chunk(png, "IEND", {});
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(png.data(), 1, png.size(), f) == png.size();
  return std::fclose(f) == 0 && ok;
}

//! Six (or more) frames of a run, then one PNG strip (two rows of three).
class Filmstrip {
 public:
  static constexpr int kWidth = 480, kHeight = 360;

  Filmstrip() = default;
  Filmstrip(const Filmstrip&) = delete;
  Filmstrip& operator=(const Filmstrip&) = delete;
  ~Filmstrip() {
#ifdef ARMS_SIM_OSMESA
    if (ready_) {
      mjr_freeContext(&con_);
      mjv_freeScene(&scn_);
      OSMesaDestroyContext(ctx_);
    }
#endif
  }

  bool init(World& world, std::string& error, double azimuth_deg = 135.0) {
#ifdef ARMS_SIM_OSMESA
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
    if (ctx_ == nullptr) {
      error = "OSMesa context creation failed";
      return false;
    }
    buffer_.assign(static_cast<std::size_t>(kWidth) * kHeight * 4, 0);
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, kWidth, kHeight)) {
      error = "OSMesa make-current failed";
      OSMesaDestroyContext(ctx_);
      return false;
    }
    mjv_defaultCamera(&cam_);
    mjv_defaultOption(&opt_);
    mjv_defaultScene(&scn_);
    mjr_defaultContext(&con_);
    mjv_makeScene(world.model(), &scn_, 2000);
    mjr_makeContext(world.model(), &con_, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    if (con_.currentBuffer != mjFB_OFFSCREEN) {
      error = "no offscreen buffer";
      return false;
    }
    // A free camera aimed at the torso at every capture (capture()): MuJoCo's tracking camera moves its
    // look-at point towards the body by a filtered step per scene update, and six updates in a run
    // leave it behind a robot that has travelled a metre (exp5, exp7).
    cam_.type = mjCAMERA_FREE;
    cam_.distance = 1.4;
    cam_.azimuth = azimuth_deg;
    cam_.elevation = -20.0;
    ready_ = true;
    return true;
#else
    (void)world;
    (void)azimuth_deg;
    error = "built without OSMesa (Debian libosmesa6-dev)";
    return false;
#endif
  }

  //! Renders the current state of `world` at time t (s) into the next frame.
  void capture(World& world, double t) {
#ifdef ARMS_SIM_OSMESA
    if (!ready_ || frames_.size() >= 6) return;
    mjrRect viewport = {0, 0, kWidth, kHeight};
    const Eigen::Vector3d look = world.torso_position();
    for (int i = 0; i < 3; ++i) cam_.lookat[i] = look[i];
    mjv_updateScene(world.model(), world.data(), &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
    mjr_render(viewport, &scn_, &con_);
    char label[32];
    std::snprintf(label, sizeof(label), "t = %.1f s", t);
    mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, viewport, label, nullptr, &con_);
    std::vector<unsigned char> rgb(static_cast<std::size_t>(kWidth) * kHeight * 3);
    mjr_readPixels(rgb.data(), nullptr, viewport, &con_);
    frames_.push_back(std::move(rgb));
#else
    (void)world;
    (void)t;
#endif
  }

  //! Writes the frames (two rows of three, OpenGL's bottom-up rows flipped). false if none or unwritable.
  bool write(const std::string& path, std::string& error) const {
    if (frames_.empty()) {
      error = "no frames";
      return false;
    }
    const int cols = 3, rows = 2, w = cols * kWidth, h = rows * kHeight;
    std::vector<unsigned char> out(static_cast<std::size_t>(w) * h * 3, 255);
    for (std::size_t f = 0; f < frames_.size() && f < 6; ++f) {
      const int cx = static_cast<int>(f) % cols, cy = static_cast<int>(f) / cols;
      for (int y = 0; y < kHeight; ++y) {
        const unsigned char* src = frames_[f].data() + static_cast<std::size_t>(3 * kWidth * (kHeight - 1 - y));
        unsigned char* dst = out.data() + static_cast<std::size_t>(3 * (w * (cy * kHeight + y) + cx * kWidth));
        std::copy(src, src + 3 * kWidth, dst);
      }
    }
    if (!write_png(path, w, h, out)) {
      error = "cannot write " + path;
      return false;
    }
    return true;
  }

 private:
  std::vector<std::vector<unsigned char>> frames_;
#ifdef ARMS_SIM_OSMESA
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
  mjvCamera cam_{};
  mjvOption opt_{};
  mjvScene scn_{};
  mjrContext con_{};
  bool ready_ = false;
#endif
};

}  // namespace arms::mujoco
