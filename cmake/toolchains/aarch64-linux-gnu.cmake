# Cross build for 64-bit ARM Linux (aarch64) with Debian's g++-aarch64-linux-gnu; the test
# executables run under qemu-aarch64 (Debian qemu-user) through ctest.
# Used by scripts/test-aarch64.sh:
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake ...
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# GCC notes (not warnings) that std::pair<float, float> is passed differently since GCC 10.1:
# nothing here links code built by an older GCC.
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")

# The target's libraries and headers: Debian's cross sysroot.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Eigen is header-only and architecture-independent: the host's package serves the target.
# GoogleTest is built from Debian's sources (/usr/src/googletest) by tests/CMakeLists.txt.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake package (header-only, host copy)")

# ctest (and gtest_discover_tests) run every target executable through the emulator, with the
# target's dynamic loader and libraries from the sysroot.
find_program(ARMS_QEMU_AARCH64 qemu-aarch64)
if(ARMS_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${ARMS_QEMU_AARCH64} -L /usr/aarch64-linux-gnu)
endif()
