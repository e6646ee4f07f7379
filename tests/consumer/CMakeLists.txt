# A program that uses an installed fdaqc through its CMake package, as another project would
# (docs/python.md, "Using fdaqc from C++"). Built and run by the ctest test install_consumer
# (tests/consumer/run.cmake) against a fresh install in the build tree.
cmake_minimum_required(VERSION 3.22)
project(fdaqc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fdaqc 0.1 REQUIRED)
add_executable(fdaqc_consumer main.cpp)
target_link_libraries(fdaqc_consumer PRIVATE fdaqc::plugins)
