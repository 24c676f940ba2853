# A tiny downstream project: finds an installed mgcd and links mgcd::core, mgcd::formats,
# mgcd::dem and mgcd::io. Built by .ci/run
# against the install tree, so a broken export shows up in CI.
cmake_minimum_required(VERSION 3.25)
project(mgcd_downstream LANGUAGES CXX)
find_package(mgcd CONFIG REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE mgcd::core mgcd::formats mgcd::dem mgcd::io)
