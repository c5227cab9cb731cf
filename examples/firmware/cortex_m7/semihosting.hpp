// SPDX-License-Identifier: MIT
//! @file
//! Arm semihosting (the debugger, here QEMU's -semihosting, services the call): text output and
//! the program's exit status, plus a few formatting helpers that need neither printf nor a heap
//! (newlib's printf of floating-point numbers allocates).
#pragma once

#include <cstdint>

namespace firmware {

//! One semihosting call: operation `op` with parameter block `arg` (Thumb: bkpt 0xAB).
inline std::uintptr_t semihost(std::uintptr_t op, std::uintptr_t arg) noexcept {
  register std::uintptr_t r0 __asm__("r0") = op;
  register std::uintptr_t r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

inline constexpr std::uintptr_t kSysWrite0 = 0x04;  // write a NUL-terminated string to the host's console
inline constexpr std::uintptr_t kSysExit = 0x18;    // report an exception to the host: ends the run
inline constexpr std::uintptr_t kApplicationExit = 0x20026;   // ADP_Stopped_ApplicationExit: QEMU exits 0
inline constexpr std::uintptr_t kRunTimeErrorUnknown = 0x20023;  // ADP_Stopped_RunTimeErrorUnknown: exits 1

//! Bytes of the main stack used so far (its painted part overwritten; startup.cpp).
unsigned long stack_used() noexcept;

[[noreturn]] inline void exit(bool success) noexcept {
  for (;;) semihost(kSysExit, success ? kApplicationExit : kRunTimeErrorUnknown);
}

//! A line of text, built in a fixed buffer and written with one semihosting call.
class Line {
 public:
  Line& operator<<(const char* s) noexcept {
    while (*s != '\0' && n_ + 1 < kSize) buf_[n_++] = *s++;
    return *this;
  }
  Line& operator<<(char c) noexcept {
    if (n_ + 1 < kSize) buf_[n_++] = c;
    return *this;
  }
  Line& operator<<(long v) noexcept {
    if (v < 0) *this << '-';
    return put_unsigned(v < 0 ? 0UL - static_cast<unsigned long>(v) : static_cast<unsigned long>(v), 1);
  }
  Line& operator<<(int v) noexcept { return *this << static_cast<long>(v); }
  //! `v` with `decimals` digits after the point (|v| < 1e9; "nan", "inf" otherwise named).
  Line& fixed(double v, int decimals) noexcept {
    if (v != v) return *this << "nan";
    if (v < 0) {
      *this << '-';
      v = -v;
    }
    if (v >= 1e9) return *this << "inf";
    unsigned long scale = 1;
    for (int i = 0; i < decimals; ++i) scale *= 10;
    const auto total = static_cast<unsigned long long>(v * static_cast<double>(scale) + 0.5);
    put_unsigned(static_cast<unsigned long>(total / scale), 1);
    if (decimals > 0) {
      *this << '.';
      put_unsigned(static_cast<unsigned long>(total % scale), decimals);
    }
    return *this;
  }
  //! Writes the line (with a newline) to the host and starts a new one.
  void flush() noexcept {
    buf_[n_++] = '\n';
    buf_[n_] = '\0';
    semihost(kSysWrite0, reinterpret_cast<std::uintptr_t>(buf_));
    n_ = 0;
  }

 private:
  static constexpr unsigned kSize = 160;
  Line& put_unsigned(unsigned long v, int min_digits) noexcept {
    char digits[24];
    int d = 0;
    do {
      digits[d++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 || d < min_digits);
    while (d > 0) *this << digits[--d];
    return *this;
  }
  char buf_[kSize + 1] = {};
  unsigned n_ = 0;
};

}  // namespace firmware
