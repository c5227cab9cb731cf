find_package(GTest REQUIRED)
include(GoogleTest)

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

add_subdirectory(fuzz)
add_subdirectory(property)
add_subdirectory(package)
if(ARMS_BUILD_EXAMPLES)
  add_subdirectory(cli)
  # Every shell command of README.md, as written (tests/readme/readme_commands.sh).
  add_test(NAME readme.commands
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme/readme_commands.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/readme)
  set_tests_properties(readme.commands PROPERTIES TIMEOUT 600)
endif()
