# A downstream project that gets arms_control with FetchContent, as the README shows. Offline
# (the test): SOURCE_DIR names the local tree, -DARMS_SOURCE_DIR=<the arms_control tree>;
# online a project would give GIT_REPOSITORY + GIT_TAG, or URL, instead.
cmake_minimum_required(VERSION 3.21)
project(arms_consumer_fetchcontent LANGUAGES CXX)
include(FetchContent)
FetchContent_Declare(arms_control SOURCE_DIR ${ARMS_SOURCE_DIR})
FetchContent_MakeAvailable(arms_control)
add_executable(arms_consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/main.cpp)
target_link_libraries(arms_consumer PRIVATE arms::control)
install(TARGETS arms_consumer)
