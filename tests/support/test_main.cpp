// SPDX-License-Identifier: MIT
// Test main: parses --arms-scale=N before GoogleTest sees the arguments.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "support/test_config.hpp"

namespace arms::test {
long& scale_storage() noexcept {
  static long scale = 1;
  return scale;
}
}  // namespace arms::test

int main(int argc, char** argv) {
  if (const char* env = std::getenv("ARMS_TEST_SCALE")) {
    arms::test::scale_storage() = std::max(1L, std::strtol(env, nullptr, 10));
  }
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--arms-scale=", 13) == 0) {
      arms::test::scale_storage() = std::max(1L, std::strtol(argv[i] + 13, nullptr, 10));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
