// SPDX-License-Identifier: MIT
//! @file
//! A wait-free single-producer single-consumer "latest value" channel (a
//! triple buffer): how the 2 kHz trajectory thread hands ReferenceFrames to
//! the 4 kHz servo thread without a mutex.
//!
//! Three slots: the producer owns one (back), the consumer one (front), the
//! third (middle) is exchanged through one atomic byte holding its index and a
//! "fresh" bit. publish() writes the back slot, then swaps it with the middle
//! (release), marking it fresh; read() swaps the front with the middle only if
//! it is fresh (acquire). Each side touches only its own slot outside the
//! exchange, so a reader never sees a half-written value, neither side ever
//! waits (one atomic exchange each), and the reader always gets the newest
//! complete value (older ones are overwritten, which is what a reference is for).
//! T must be trivially copyable.
#pragma once

#include "arms/config.hpp"

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace arms::robot {

template <typename T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue<T> copies T between threads by value");

 public:
  LatestValue() noexcept = default;
  explicit LatestValue(const T& initial) noexcept : slots_{initial, initial, initial} {}

  //! Producer thread: make `value` the latest. Wait-free.
  void publish(const T& value) noexcept {
    slots_[back_] = value;
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(old & kIndex);
  }

  //! Consumer thread: the latest value if one was published since the last read (true), else
  //! leaves `out` untouched (false). Wait-free.
  bool read(T& out) noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = static_cast<std::uint8_t>(old & kIndex);
    out = slots_[front_];
    return true;
  }

  //! Whether the atomic is lock-free on this platform (it is a byte: true on every mainstream one).
  [[nodiscard]] static constexpr bool is_lock_free() noexcept { return std::atomic<std::uint8_t>::is_always_lock_free; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  T slots_[3]{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;   // producer's slot
  std::uint8_t front_ = 2;  // consumer's slot
};

}  // namespace arms::robot
