# examples/controller: a computed-torque tracking controller at 1 kHz on a three-link leg,
# closing the loop through exodyn's simulator. A downstream project of an *installed*
# exodyn (README.md here says how to build it; the ctest test install.controller does).
#
#   cmake -S examples/controller -B build-controller -DCMAKE_PREFIX_PATH=/opt/exodyn
#   cmake --build build-controller && build-controller/exodyn_controller
cmake_minimum_required(VERSION 3.16)
project(exodyn_controller LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
endif()

find_package(exodyn REQUIRED COMPONENTS sim)  # exodyn::sim: the library and SUNDIALS CVODE

add_executable(exodyn_controller main.cpp)
target_link_libraries(exodyn_controller PRIVATE exodyn::sim)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(exodyn_controller PRIVATE -Wall -Wextra)
endif()
