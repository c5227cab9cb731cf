# Firmware examples, cross-built by the main build.
#   cortex_m7/: the joint pipeline of the 12 ARMS motors, bare metal, in float, on a Cortex-M7
#   (QEMU's mps2-an500), built with Debian's gcc-arm-none-eabi + libstdc++-arm-none-eabi-newlib
#   and run by CTest under qemu-system-arm (Debian qemu-system-arm).
#   ARMS_WITH_CORTEX_M7=AUTO (default): built when the toolchain is found, run when QEMU is too;
#   ON: both required;  OFF: never built.
set(ARMS_WITH_CORTEX_M7 AUTO CACHE STRING "Cross-build (and run under QEMU) the Cortex-M7 example: AUTO, ON or OFF")
set_property(CACHE ARMS_WITH_CORTEX_M7 PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${ARMS_WITH_CORTEX_M7}" _arms_with_m7)
if(NOT _arms_with_m7 MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "ARMS_WITH_CORTEX_M7 must be AUTO, ON or OFF (is '${ARMS_WITH_CORTEX_M7}')")
endif()
if(_arms_with_m7 STREQUAL "OFF")
  return()
endif()

# The toolchain counts as found when it compiles a C++ header of newlib's libstdc++ for the M7
# (gcc-arm-none-eabi alone has no C++ library).
find_program(ARMS_ARM_NONE_EABI_GXX arm-none-eabi-g++)
find_program(ARMS_ARM_NONE_EABI_NM arm-none-eabi-nm)
find_program(ARMS_QEMU_SYSTEM_ARM qemu-system-arm)
set(_arms_m7_ok FALSE)
if(ARMS_ARM_NONE_EABI_GXX AND ARMS_ARM_NONE_EABI_NM)
  execute_process(COMMAND ${ARMS_ARM_NONE_EABI_GXX} -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
                          -std=c++17 -fsyntax-only -x c++ -
                  INPUT_FILE ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7/toolchain_probe.hpp
                  RESULT_VARIABLE _arms_m7_probe OUTPUT_QUIET ERROR_QUIET)
  if(_arms_m7_probe EQUAL 0)
    set(_arms_m7_ok TRUE)
  endif()
endif()
if(NOT _arms_m7_ok OR (_arms_with_m7 STREQUAL "ON" AND NOT ARMS_QEMU_SYSTEM_ARM))
  set(_arms_m7_why "arm-none-eabi-g++ with newlib's libstdc++ (Debian: gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib) and qemu-system-arm")
  if(_arms_with_m7 STREQUAL "ON")
    message(FATAL_ERROR "ARMS_WITH_CORTEX_M7=ON needs ${_arms_m7_why}")
  endif()
  message(STATUS "arms cortex-m7: toolchain not found, example not built (needs ${_arms_m7_why})")
  return()
endif()
message(STATUS "arms cortex-m7: ${ARMS_ARM_NONE_EABI_GXX}, building examples/firmware/cortex_m7")

include(ExternalProject)
set(_arms_m7_binary ${CMAKE_CURRENT_BINARY_DIR}/cortex_m7)
ExternalProject_Add(arms_cortex_m7
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7
  BINARY_DIR ${_arms_m7_binary}
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchains/arm-none-eabi-cortex-m7.cmake
             -DCMAKE_BUILD_TYPE=Release -DARMS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
             -DARMS_WARNINGS_AS_ERRORS=${ARMS_WARNINGS_AS_ERRORS}
  BUILD_ALWAYS ON  # the inner build tracks the library's headers itself
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${_arms_m7_binary}/arms_cortex_m7.elf)
set(ARMS_CORTEX_M7_ELF ${_arms_m7_binary}/arms_cortex_m7.elf)

if(NOT ARMS_BUILD_TESTS)
  return()
endif()
# No heap in the image: no allocator, no sbrk, no operator new, no exception throwing.
add_test(NAME firmware.cortex_m7.no_heap
         COMMAND ${CMAKE_COMMAND} -DNM=${ARMS_ARM_NONE_EABI_NM} -DFILE=${ARMS_CORTEX_M7_ELF}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap.cmake)
# The check itself must fail on a file that has them: newlib's C library.
execute_process(COMMAND ${ARMS_ARM_NONE_EABI_GXX} -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
                        -print-file-name=libc_nano.a
                OUTPUT_VARIABLE _arms_m7_libc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(EXISTS "${_arms_m7_libc}")
  add_test(NAME firmware.cortex_m7.no_heap_check_fails_on_libc
           COMMAND ${CMAKE_COMMAND} -DNM=${ARMS_ARM_NONE_EABI_NM} -DFILE=${_arms_m7_libc}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap.cmake)
  set_tests_properties(firmware.cortex_m7.no_heap_check_fails_on_libc PROPERTIES
    PASS_REGULAR_EXPRESSION "heap symbols in.*malloc")
endif()
if(ARMS_QEMU_SYSTEM_ARM)
  add_test(NAME firmware.cortex_m7.qemu
           COMMAND ${CMAKE_COMMAND} -DQEMU=${ARMS_QEMU_SYSTEM_ARM} -DELF=${ARMS_CORTEX_M7_ELF}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu.cmake)
  set_tests_properties(firmware.cortex_m7.qemu PROPERTIES TIMEOUT 180)
endif()
