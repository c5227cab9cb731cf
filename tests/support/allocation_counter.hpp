// SPDX-License-Identifier: MIT
//! @file
//! "No heap" proved by counting: support/allocation_counter.cpp replaces the
//! global operator new/delete and counts the allocations made while a
//! counting window is open. Only the executables that count link that file
//! (tests/CMakeLists.txt), so each holds the replacement exactly once.
#pragma once

namespace arms::test {

//! Resets the count and opens the counting window.
void begin_counting_allocations() noexcept;

//! Closes the counting window and returns how many allocations it saw.
long end_counting_allocations() noexcept;

//! Runs `body` with allocation counting on and returns how many allocations it made.
template <typename Body>
long count_allocations(Body&& body) {
  begin_counting_allocations();
  body();
  return end_counting_allocations();
}

}  // namespace arms::test
