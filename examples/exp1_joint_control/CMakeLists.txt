# exp1_joint_control: the paper's Exp. 1 (joint theta32: limits, ground contact,
# release, sine) on the mock plant, with a PID comparison and the hold choice.
add_executable(exp1_joint_control exp1_joint_control.cpp)
target_link_libraries(exp1_joint_control PRIVATE arms::control arms_project_options)
# The figure script, found from the source tree (or --plot-script PATH).
target_compile_definitions(exp1_joint_control PRIVATE
  ARMS_EXP1_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_exp1.py")
