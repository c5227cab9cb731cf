# Cross build for a Cortex-M7 with the double-precision FPU (fpv5-d16, hard-float ABI), bare
# metal, with Debian's gcc-arm-none-eabi and libstdc++-arm-none-eabi-newlib. Used by
# examples/firmware/cortex_m7 (driven by the main build when ARMS_WITH_CORTEX_M7 finds the
# toolchain, or on its own:
#   cmake -S examples/firmware/cortex_m7 -B build-m7 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m7.cmake).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# No operating system to link a test program for: try-compiles build static libraries.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# The target: compile and link options, kept apart from CMAKE_CXX_FLAGS so that a user's own
# flags (-DCMAKE_CXX_FLAGS=...) add to them instead of replacing them.
add_compile_options(-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard)
add_link_options(-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard)

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
