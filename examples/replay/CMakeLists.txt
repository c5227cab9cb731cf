# arms_replay: replays a CSV command stream through arms::JointTrajectoryModifier.
add_executable(arms_replay arms_replay.cpp)
target_link_libraries(arms_replay PRIVATE arms::control arms_project_options)
