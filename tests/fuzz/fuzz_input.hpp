// SPDX-License-Identifier: MIT
//! @file
//! What every fuzz target shares: a reader that turns the fuzzer's bytes into
//! numbers of every kind (raw bit patterns, NaN/inf, values spread over every
//! decade, small offsets), and the check that traps on a broken promise.
//! Past the end of the input every read returns 0 (a fixed, valid choice).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

//! Traps (libFuzzer records the input; the CTest replay fails) when `condition` is false.
#define ARMS_FUZZ_CHECK(condition)                                                                   \
  do {                                                                                               \
    if (!(condition)) {                                                                              \
      std::fprintf(stderr, "promise broken: %s (%s:%d)\n", #condition, __FILE__, __LINE__);         \
      __builtin_trap();                                                                              \
    }                                                                                                \
  } while (false)

namespace arms::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const noexcept { return pos_ >= size_; }
  [[nodiscard]] std::size_t remaining() const noexcept { return pos_ < size_ ? size_ - pos_ : 0; }

  [[nodiscard]] std::uint8_t byte() noexcept { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }

  [[nodiscard]] std::uint16_t u16() noexcept {
    const std::uint16_t hi = byte();
    return static_cast<std::uint16_t>((hi << 8) | byte());
  }

  //! Uniform in [0, 1] from 16 bits.
  [[nodiscard]] double unit() noexcept { return static_cast<double>(u16()) / 65535.0; }

  //! Uniform in [lo, hi].
  [[nodiscard]] double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * unit(); }

  //! 10^x, x uniform in [lo_exp, hi_exp].
  [[nodiscard]] double decade(double lo_exp, double hi_exp) noexcept { return std::pow(10.0, uniform(lo_exp, hi_exp)); }

  //! A raw bit pattern of `Scalar` (any value: NaN, inf, subnormal, huge).
  template <typename Scalar>
  [[nodiscard]] Scalar raw() noexcept {
    static_assert(sizeof(Scalar) == 4 || sizeof(Scalar) == 8, "float or double");
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < sizeof(Scalar); ++i) bits |= static_cast<std::uint64_t>(byte()) << (8 * i);
    Scalar value;
    if constexpr (sizeof(Scalar) == 4) {
      const auto narrow = static_cast<std::uint32_t>(bits);
      std::memcpy(&value, &narrow, sizeof value);
    } else {
      std::memcpy(&value, &bits, sizeof value);
    }
    return value;
  }

  //! Any value of `Scalar`, weighted towards the interesting ones: a raw bit
  //! pattern, NaN, +-inf, +-max, +-10^x over every decade, 0, or `typical`
  //! scaled by a factor in [-2, 2].
  template <typename Scalar>
  [[nodiscard]] Scalar any(Scalar typical) noexcept {
    constexpr double kTop = static_cast<double>(std::numeric_limits<Scalar>::max());
    switch (byte() % 8) {
      case 0: return raw<Scalar>();
      case 1: {
        const std::uint8_t k = byte() % 4;
        if (k == 0) return std::numeric_limits<Scalar>::quiet_NaN();
        if (k == 1) return std::numeric_limits<Scalar>::infinity();
        if (k == 2) return -std::numeric_limits<Scalar>::infinity();
        return Scalar(0);
      }
      case 2: return (byte() & 1) ? std::numeric_limits<Scalar>::max() : std::numeric_limits<Scalar>::lowest();
      case 3: {
        const double top = std::log10(kTop);
        const double v = std::fmin(decade(-300.0, top), kTop);
        return static_cast<Scalar>((byte() & 1) ? v : -v);
      }
      default: return static_cast<Scalar>(static_cast<double>(typical) * uniform(-2.0, 2.0));
    }
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

//! |x| as double, 0 for a non-finite x.
template <typename Scalar>
[[nodiscard]] inline double finite_abs(Scalar x) noexcept {
  return std::isfinite(x) ? std::fabs(static_cast<double>(x)) : 0.0;
}

}  // namespace arms::fuzz

//! Defines LLVMFuzzerTestOneInput for a harness `template <typename Scalar> void run(Input&)`: the
//! first byte picks the scalar type (odd: float, even: double), the rest feeds run<Scalar>.
#define ARMS_FUZZ_FLOAT_OR_DOUBLE(run)                                                \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    ::arms::fuzz::Input in(data, size);                                               \
    if (in.byte() & 1) {                                                              \
      run<float>(in);                                                                 \
    } else {                                                                          \
      run<double>(in);                                                                \
    }                                                                                 \
    return 0;                                                                         \
  }
