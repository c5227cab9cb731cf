// SPDX-License-Identifier: MIT
// Test main: parses --arms-scale=N before GoogleTest sees the arguments (N may be a fraction:
// 0.05 runs a twentieth of the random instances, at least one each; not below 1e-3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "support/test_config.hpp"

namespace arms::test {
double& scale_storage() noexcept {
  static double scale = 1;
  return scale;
}
}  // namespace arms::test

namespace {
// A scale from text: a positive finite number, at least 1e-3 (anything else: 1).
double parse_scale(const char* text) {
  const double s = std::strtod(text, nullptr);
  return std::isfinite(s) && s > 0 ? std::max(1e-3, s) : 1.0;
}
}  // namespace

int main(int argc, char** argv) {
  if (const char* env = std::getenv("ARMS_TEST_SCALE")) {
    arms::test::scale_storage() = parse_scale(env);
  }
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--arms-scale=", 13) == 0) {
      arms::test::scale_storage() = parse_scale(argv[i] + 13);
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
