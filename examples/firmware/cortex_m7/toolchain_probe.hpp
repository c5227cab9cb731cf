// Compiled by examples/firmware/CMakeLists.txt at configure time: the cross toolchain counts as
// found when it has the C++ headers the library uses.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
