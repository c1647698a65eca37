# The controller example, built against an installed dbm (tests/CMakeLists.txt's
# example_controller_loop does exactly this):
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<dbm prefix> && cmake --build build/examples
cmake_minimum_required(VERSION 3.22)
project(dbm_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)  # the loop prints tick times
endif()
find_package(dbm REQUIRED)
add_executable(controller_loop controller_loop.cpp)
target_link_libraries(controller_loop PRIVATE dbm::dbm)
