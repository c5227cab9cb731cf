# The ARMS joint pipeline on a Cortex-M7 (bare metal, float), for QEMU's mps2-an500.
# Cross project: configure with the toolchain file cmake/toolchains/arm-none-eabi-cortex-m7.cmake
# (the main build does it itself when ARMS_WITH_CORTEX_M7 finds the toolchain).
cmake_minimum_required(VERSION 3.21)
project(arms_cortex_m7 LANGUAGES CXX)

set(ARMS_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../.. CACHE PATH "The arms_control source tree")
option(ARMS_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)

add_executable(arms_cortex_m7 startup.cpp main.cpp)
set_target_properties(arms_cortex_m7 PROPERTIES SUFFIX .elf CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
# The library needs nothing but its headers here (no Eigen: the joint pipeline does not use it).
target_include_directories(arms_cortex_m7 PRIVATE ${ARMS_SOURCE_DIR}/include)
target_compile_options(arms_cortex_m7 PRIVATE
  -O2 -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -ffunction-sections -fdata-sections
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion -Wold-style-cast
  $<$<BOOL:${ARMS_WARNINGS_AS_ERRORS}>:-Werror>)
# No C library start-up files (startup.cpp has the vector table and the reset handler) and no
# system-call stubs: an image that reached malloc (_sbrk) or file I/O would not link. newlib
# (nano) for memcpy-style helpers and libm, libgcc for the compiler's helpers.
target_link_options(arms_cortex_m7 PRIVATE
  -nostartfiles -specs=nano.specs -Wl,--gc-sections -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/arms_cortex_m7.map
  -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
set_property(TARGET arms_cortex_m7 APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
target_link_libraries(arms_cortex_m7 PRIVATE m)

# Flash and RAM after every build (arm-none-eabi-size: text+data in flash, data+bss in RAM).
find_program(ARMS_ARM_SIZE NAMES arm-none-eabi-size)
if(ARMS_ARM_SIZE)
  add_custom_command(TARGET arms_cortex_m7 POST_BUILD COMMAND ${ARMS_ARM_SIZE} $<TARGET_FILE:arms_cortex_m7>)
endif()
