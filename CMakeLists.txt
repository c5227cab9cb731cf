cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
project(arms_control VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only joint control for the ARMS quad-arm robot: rate QP, angle-limit lookahead, PSMC")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(ARMS_BUILD_TESTS "Build the arms_control tests" ${PROJECT_IS_TOP_LEVEL})
option(ARMS_BUILD_EXAMPLES "Build the arms_control examples and command-line tools" ${PROJECT_IS_TOP_LEVEL})
option(ARMS_BUILD_BENCHMARKS "Build the arms_control benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(ARMS_INSTALL "Install the headers and the CMake package (off when arms_control is a subproject, so that a
       consumer's own cmake --install does not install them)" ${PROJECT_IS_TOP_LEVEL})
option(ARMS_WARNINGS_AS_ERRORS "Treat warnings as errors on the project's own targets" ${PROJECT_IS_TOP_LEVEL})
option(ARMS_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only; needs ARMS_BUILD_TESTS)" OFF)
# Default AUTO at the top level, OFF as a subproject (a consumer's build does not build the module).
if(PROJECT_IS_TOP_LEVEL)
  set(ARMS_PYTHON_DEFAULT AUTO)
else()
  set(ARMS_PYTHON_DEFAULT OFF)
endif()
set(ARMS_BUILD_PYTHON ${ARMS_PYTHON_DEFAULT} CACHE STRING "Build the Python module arms_control (bindings/python): AUTO
    (when pybind11 and the Python headers are found), ON, OFF; never with ARMS_SANITIZE")
set_property(CACHE ARMS_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(ARMS_SANITIZE "" CACHE STRING "Sanitizers for the project's own targets, e.g. address,undefined")

if(ARMS_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ARMS_BUILD_FUZZERS needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)

# The library: header-only.
add_library(arms_control INTERFACE)
add_library(arms::control ALIAS arms_control)
set_target_properties(arms_control PROPERTIES EXPORT_NAME control)  # installed as arms::control too
target_compile_features(arms_control INTERFACE cxx_std_17)
target_include_directories(arms_control INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(arms_control INTERFACE Eigen3::Eigen)

# Warnings and sanitizers for the project's own targets only (never global flags).
add_library(arms_project_options INTERFACE)
target_compile_options(arms_project_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  $<$<BOOL:${ARMS_WARNINGS_AS_ERRORS}>:-Werror>)
if(ARMS_SANITIZE)
  target_compile_options(arms_project_options INTERFACE -fsanitize=${ARMS_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(arms_project_options INTERFACE -fsanitize=${ARMS_SANITIZE})
endif()

# Install + export (ARMS_INSTALL: by default only when this is the top-level project).
if(ARMS_INSTALL)
  install(TARGETS arms_control EXPORT arms_controlTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(ARMS_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/arms_control)
  install(EXPORT arms_controlTargets NAMESPACE arms:: DESTINATION ${ARMS_CMAKE_DIR})
  configure_package_config_file(cmake/arms_controlConfig.cmake.in
    ${PROJECT_BINARY_DIR}/arms_controlConfig.cmake INSTALL_DESTINATION ${ARMS_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/arms_controlConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/arms_controlConfig.cmake ${PROJECT_BINARY_DIR}/arms_controlConfigVersion.cmake
    DESTINATION ${ARMS_CMAKE_DIR})
endif()

if(ARMS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARMS_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ARMS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(NOT ARMS_BUILD_PYTHON STREQUAL "OFF")
  add_subdirectory(bindings/python)
endif()
