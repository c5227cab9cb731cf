# A downstream project that uses the installed package, as a user would.
cmake_minimum_required(VERSION 3.21)
project(arms_consumer LANGUAGES CXX)
find_package(arms_control 0.1 REQUIRED CONFIG)
add_executable(arms_consumer main.cpp)
target_link_libraries(arms_consumer PRIVATE arms::control)
