add_subdirectory(replay)
add_subdirectory(exp1_joint_control)
add_subdirectory(modes)
add_subdirectory(kinematics)
