# arms_kinematics: per-arm FK and closed-form IK of the ARMS arms over CSV (kinematics/ area).
add_executable(arms_kinematics arms_kinematics.cpp)
target_link_libraries(arms_kinematics PRIVATE arms::control arms_project_options)
