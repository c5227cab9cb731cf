// SPDX-License-Identifier: MIT
// The replaced global operator new/delete of support/allocation_counter.hpp:
// malloc/free based, counting while the window is open. Replacement
// functions must not be inline, hence a source file, linked only into the
// test executables that count (tests/CMakeLists.txt).
#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

namespace arms::test {

void begin_counting_allocations() noexcept {
  g_allocations = 0;
  g_counting = true;
}

long end_counting_allocations() noexcept {
  g_counting = false;
  return g_allocations.load();
}

}  // namespace arms::test

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return ::operator new(size, tag); }
// The replacements pair malloc with free on purpose; GCC's
// -Wmismatched-new-delete cannot see that they replace the global pair (a
// known false positive once vector code is inlined around them).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
