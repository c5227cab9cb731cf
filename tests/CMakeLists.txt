# GoogleTest: Debian's libgtest-dev. A cross build (cmake/toolchains/aarch64-linux-gnu.cmake)
# cannot link the host's libraries: it builds GoogleTest for the target from the sources the
# same package ships in /usr/src/googletest.
if(CMAKE_CROSSCOMPILING)
  set(ARMS_GOOGLETEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest sources built for the target when cross-compiling")
  if(NOT TARGET GTest::gtest)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    add_subdirectory(${ARMS_GOOGLETEST_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
    get_target_property(_arms_gtest_include gtest INTERFACE_INCLUDE_DIRECTORIES)
    set_property(TARGET gtest APPEND PROPERTY INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${_arms_gtest_include})
    if(NOT TARGET GTest::gtest)  # GoogleTest >= 1.11 defines it itself
      add_library(GTest::gtest ALIAS gtest)
    endif()
  endif()
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

# ARMS_TEST_AREAS: the tests/<area>/ folders whose unit tests are built (empty: all of them, and
# the tool, package, layer, property and fuzz checks too). A list such as
# "trajectory;qp;control;kinematics;robot" builds only those areas' test executables and
# nothing else (scripts/test-aarch64.sh: the per-sample suites under qemu-aarch64).
# ARMS_TEST_EXECUTABLES: only these test executables (<area>_test_<component>) of those areas
# (empty: all); ARMS_TEST_SKIP: test executables left out.
set(ARMS_TEST_AREAS "" CACHE STRING "Test areas to build (empty: all, with every other check)")
set(ARMS_TEST_EXECUTABLES "" CACHE STRING "Only these test executables of ARMS_TEST_AREAS (empty: all)")
set(ARMS_TEST_SKIP "" CACHE STRING "Test executables to leave out, e.g. kinematics_test_kdl_crosscheck")

# Shared test support: a main that takes --arms-scale=N (multiplies the
# random-instance counts; env ARMS_TEST_SCALE does the same) and helpers.
add_library(arms_test_support STATIC support/test_main.cpp)
target_include_directories(arms_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arms_test_support PUBLIC arms::control GTest::gtest arms_project_options)

# One executable per tests/<area>/test_<component>.cpp, mirroring include/arms/<area>/.
file(GLOB ARMS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(source IN LISTS ARMS_TEST_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(area ${dir} NAME)
  if(area STREQUAL "package" OR area STREQUAL "cli" OR area STREQUAL "support" OR area STREQUAL "readme")
    continue()
  endif()
  set(target ${area}_${name})
  if((ARMS_TEST_AREAS AND NOT area IN_LIST ARMS_TEST_AREAS) OR target IN_LIST ARMS_TEST_SKIP OR
     (ARMS_TEST_EXECUTABLES AND NOT target IN_LIST ARMS_TEST_EXECUTABLES))
    continue()
  endif()
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE arms_test_support)
  gtest_discover_tests(${target} TEST_PREFIX "${area}." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endforeach()

# The executables that count heap allocations (support/allocation_counter.hpp)
# replace the global operator new/delete: each links the replacement once.
# A test links it when its source includes support/allocation_counter.hpp.
foreach(source IN LISTS ARMS_TEST_SOURCES)
  file(STRINGS ${source} uses_counter REGEX "#include \"support/allocation_counter.hpp\"")
  if(uses_counter)
    get_filename_component(name ${source} NAME_WE)
    get_filename_component(dir ${source} DIRECTORY)
    get_filename_component(area ${dir} NAME)
    if(NOT TARGET ${area}_${name})
      continue()
    endif()
    target_sources(${area}_${name} PRIVATE support/allocation_counter.cpp)
  endif()
endforeach()

# The kinematics cross-check links orocos-kdl (a test-only dependency, Debian
# liborocos-kdl-dev). Its CMake config defines orocos_kdl_LIBRARIES (a plain
# library name) and orocos_kdl_INCLUDE_DIRS, no imported target.
if(TARGET kinematics_test_kdl_crosscheck)
  find_package(orocos_kdl CONFIG REQUIRED)
  target_include_directories(kinematics_test_kdl_crosscheck SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(kinematics_test_kdl_crosscheck PRIVATE ${orocos_kdl_LIBRARIES})
endif()

if(ARMS_TEST_AREAS)
  return()  # only the areas' unit tests: no tools, packages, layers, property run or fuzzers
endif()

add_subdirectory(fuzz)
add_subdirectory(property)
# The packaging checks (every header compiled alone, the install and the consumer projects) and the
# C++17 checks below compile and install; none runs code of this build (the consumers are built with
# the compiler's own defaults), so a sanitizer build (ARMS_SANITIZE) would repeat the Release build's
# checks exactly: it leaves them out.
if(NOT ARMS_SANITIZE)
  add_subdirectory(package)
endif()
if(ARMS_BUILD_EXAMPLES)
  add_subdirectory(cli)
  # Every shell command of README.md, as written (tests/readme/readme_commands.sh).
  add_test(NAME readme.commands
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme/readme_commands.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/readme)
  set_tests_properties(readme.commands PROPERTIES TIMEOUT 600)
endif()

# The layer order of include/arms/ (cmake/layers.cmake): no header includes one from a higher
# layer, every header includes arms/config.hpp, the servo's closure holds no solver. The
# fixture is a tree with one broken include and one servo that reaches a solver: the check
# must name both (an oracle for the check itself).
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DARMS_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
         -P ${PROJECT_SOURCE_DIR}/cmake/layers.cmake)
add_test(NAME layers.check_fails_on_a_broken_tree COMMAND ${CMAKE_COMMAND}
         -DARMS_INCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layers/fixture/include
         -P ${PROJECT_SOURCE_DIR}/cmake/layers.cmake)
set_tests_properties(layers.check_fails_on_a_broken_tree PROPERTIES PASS_REGULAR_EXPRESSION
  "arms/kinematics/solver.hpp: includes \"arms/robot/high.hpp\" from a higher layer.*arms/robot/robot_servo.hpp: its include closure holds \"arms/kinematics/solver.hpp\"")

# Below C++17 a header stops at arms/config.hpp's #error, not at raw template errors. A compile check,
# as the packaging checks above: not repeated by a sanitizer build.
if(NOT ARMS_SANITIZE)
  get_target_property(ARMS_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  foreach(header arms/control/psmc.hpp arms/robot/robot_servo.hpp arms/arms.hpp)
    string(REPLACE "/" "." name "${header}")
    set(check_cxx17 OFF)
    if(header STREQUAL "arms/control/psmc.hpp")
      set(check_cxx17 ON)  # and compiles at C++17: the message is what stops C++14
    endif()
    add_test(NAME cxx17_error.${name} COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
             -DARMS_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include -DEIGEN_INCLUDE_DIR=${ARMS_EIGEN_INCLUDE}
             -DHEADER=${header} -DCHECK_CXX17=${check_cxx17} -P ${PROJECT_SOURCE_DIR}/cmake/check_cxx17_error.cmake)
  endforeach()
endif()
