# A consumer of an installed reachcast: find_package, link, run (tests/packaging/packaging_test.sh).
cmake_minimum_required(VERSION 3.25)
project(reachcast_consumer LANGUAGES CXX)
find_package(reachcast 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE reachcast::reachcast)
