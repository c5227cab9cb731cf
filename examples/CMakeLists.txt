# The numbered examples (examples/NN_<idea>.cpp): short, one idea each, every one run by CTest
# (examples.NN_<idea>, and examples.NN_<idea>.help for its --help).
file(GLOB ARMS_NUMBERED_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(source IN LISTS ARMS_NUMBERED_EXAMPLES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE arms::control arms_project_options)
  if(ARMS_BUILD_TESTS)
    add_test(NAME examples.${name} COMMAND ${name})
    add_test(NAME examples.${name}.help COMMAND ${name} --help)
    add_test(NAME examples.${name}.bad_argument COMMAND ${name} --frobnicate)
    set_tests_properties(examples.${name}.help PROPERTIES PASS_REGULAR_EXPRESSION "^usage: ${name}")
    set_tests_properties(examples.${name}.bad_argument PROPERTIES WILL_FAIL TRUE)
  endif()
endforeach()

# The tools.
add_subdirectory(replay)
add_subdirectory(exp1_joint_control)
add_subdirectory(modes)
add_subdirectory(kinematics)
add_subdirectory(scenario)
add_subdirectory(drivers)
add_subdirectory(mujoco)     # before rt_runner: its --backend mujoco is built when arms_mujoco exists
add_subdirectory(rt_runner)
add_subdirectory(firmware)
