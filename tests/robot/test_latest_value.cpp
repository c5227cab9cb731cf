// SPDX-License-Identifier: MIT
// robot/latest_value.hpp: the lock-free hand-off of reference frames between two threads.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>

#include "arms/robot/latest_value.hpp"
#include "arms/robot/reference_frame.hpp"
#include "support/test_config.hpp"

namespace {

using arms::robot::kJointCount;

// The hand-off under two threads: every value read is one that was published whole (all fields
// agree with its sequence number), sequences never go back, and the last one arrives.
TEST(LatestValue, ReaderSeesWholeValuesInOrder) {
  static_assert(arms::robot::LatestValue<arms::robot::ReferenceFrame<double>>::is_lock_free());
  arms::robot::LatestValue<arms::robot::ReferenceFrame<double>> channel;
  const std::uint64_t count = static_cast<std::uint64_t>(arms::test::scaled(200000));
  std::atomic<bool> done{false};
  std::thread producer([&] {
    arms::robot::ReferenceFrame<double> f;
    for (std::uint64_t s = 1; s <= count; ++s) {
      f.sequence = s;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        f.previous[j] = static_cast<double>(s) + static_cast<double>(j);
        f.current[j] = -static_cast<double>(s) * static_cast<double>(j + 1);
        f.faults[j] = static_cast<arms::robot::FaultMask>(s + j);
      }
      channel.publish(f);
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0, reads = 0;
  arms::robot::ReferenceFrame<double> f;
  bool torn = false, backwards = false;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    while (channel.read(f)) {  // after `finished`, this drains the last value
      ++reads;
      backwards = backwards || f.sequence <= last;
      last = f.sequence;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        torn = torn || f.previous[j] != static_cast<double>(f.sequence) + static_cast<double>(j) ||
               f.current[j] != -static_cast<double>(f.sequence) * static_cast<double>(j + 1) ||
               f.faults[j] != static_cast<arms::robot::FaultMask>(f.sequence + j);
      }
    }
    if (finished) break;
  }
  producer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, count);
  EXPECT_GT(reads, 0u);
}

}  // namespace
