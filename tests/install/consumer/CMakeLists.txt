# A downstream project of an installed exodyn (the install test builds it; see README.md).
cmake_minimum_required(VERSION 3.16)
project(exodyn_consumer LANGUAGES CXX)

find_package(exodyn REQUIRED)

add_executable(exodyn_consumer main.cpp)
target_link_libraries(exodyn_consumer PRIVATE exodyn::exodyn)

# The optional component: exodyn::sim, with SUNDIALS CVODE.
option(CONSUMER_WITH_SIM "Also build against exodyn::sim" OFF)
if(CONSUMER_WITH_SIM)
  find_package(exodyn REQUIRED COMPONENTS sim)
  add_executable(exodyn_consumer_sim sim_main.cpp)
  target_link_libraries(exodyn_consumer_sim PRIVATE exodyn::sim)
endif()
