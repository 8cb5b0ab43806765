# The install tests (ctest -L install): install the current build tree into a prefix under
# the build directory, then configure, build and run a downstream project against it, as a
# downstream project would, with find_package(exodyn ...):
#   MODE=consumer    tests/install/consumer: exodyn::exodyn (and exodyn::sim with WITH_SIM);
#                    its output must name this version (install.consumer)
#   MODE=controller  examples/controller: find_package(exodyn REQUIRED COMPONENTS sim), a
#                    computed-torque controller closing the loop through the simulator; it
#                    must exit 0 and print PASS (install.controller)
#
# cmake -DEXODYN_BINARY_DIR=... -DEXODYN_VERSION=... -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=...
#       [-DMODE=consumer|controller] [-DCONFIG=...] [-DGENERATOR=...] [-DCXX_COMPILER=...]
#       [-DCXX_FLAGS=...] [-DEigen3_DIR=...] [-DWITH_SIM=1 -DSUNDIALS_DIR=...]
#       -P run_install_test.cmake
#
# CXX_FLAGS are the build's CMAKE_CXX_FLAGS: a sanitized build (tools/ci/sanitize.sh) builds
# the downstream project with the same -fsanitize flags, so it runs sanitized too.
cmake_minimum_required(VERSION 3.16)

if(NOT MODE)
  set(MODE consumer)
endif()
if(NOT MODE MATCHES "^(consumer|controller)$")
  message(FATAL_ERROR "run_install_test.cmake: MODE must be consumer or controller, not '${MODE}'")
endif()

foreach(var EXODYN_BINARY_DIR EXODYN_VERSION CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT ${var})
    message(FATAL_ERROR "run_install_test.cmake: ${var} is not set")
  endif()
endforeach()

function(run step)
  message(STATUS "install test: ${step}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message("${out}")
    message(FATAL_ERROR "install test: ${step} failed (${rc})")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(config_args)
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()
run("install" "${CMAKE_COMMAND}" --install "${EXODYN_BINARY_DIR}" --prefix "${prefix}" ${config_args})

foreach(f include/exodyn/exodyn.hpp include/exodyn/version.hpp)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install test: ${f} was not installed")
  endif()
endforeach()

set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${build}" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(GENERATOR)
  list(APPEND configure_args -G "${GENERATOR}")
endif()
if(CXX_COMPILER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(CXX_FLAGS)
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
endif()
# The Eigen and SUNDIALS this build used; a downstream project finds them the same way.
foreach(dep Eigen3_DIR SUNDIALS_DIR)
  if(${dep})
    list(APPEND configure_args "-D${dep}=${${dep}}")
  endif()
endforeach()
if(CONFIG)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
if(MODE STREQUAL "consumer" AND WITH_SIM)  # the build has exodyn::sim: check the component too
  list(APPEND configure_args -DCONSUMER_WITH_SIM=ON)
endif()
run("configure consumer" "${CMAKE_COMMAND}" ${configure_args})

# The package must come from the prefix just installed, not from the source or build tree.
file(STRINGS "${build}/CMakeCache.txt" exodyn_dir_line REGEX "^exodyn_DIR:")
string(REGEX REPLACE "^exodyn_DIR:[A-Z]+=" "" exodyn_dir "${exodyn_dir_line}")
get_filename_component(exodyn_dir "${exodyn_dir}" REALPATH)
get_filename_component(real_prefix "${prefix}" REALPATH)
string(FIND "${exodyn_dir}/" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install test: exodyn was found at '${exodyn_dir}', not in '${real_prefix}'")
endif()

run("build consumer" "${CMAKE_COMMAND}" --build "${build}" --parallel 2 ${config_args})

function(find_exe name out)
  set(exe)
  foreach(candidate "${build}/${name}" "${build}/${CONFIG}/${name}"
                    "${build}/${name}.exe" "${build}/${CONFIG}/${name}.exe")
    if(NOT exe AND EXISTS "${candidate}" AND NOT IS_DIRECTORY "${candidate}")
      set(exe "${candidate}")
    endif()
  endforeach()
  if(NOT exe)
    message(FATAL_ERROR "install test: ${name} was not built")
  endif()
  set(${out} "${exe}" PARENT_SCOPE)
endfunction()

if(MODE STREQUAL "controller")
  find_exe(exodyn_controller controller)
  run("run controller" "${controller}")
  message("${last_output}")
  if(NOT last_output MATCHES "\nPASS\n")
    message(FATAL_ERROR "install test: the controller did not print PASS")
  endif()
  message(STATUS "install test: passed")
  return()
endif()

find_exe(exodyn_consumer consumer)
run("run consumer" "${consumer}")
message("${last_output}")
if(NOT last_output MATCHES "exodyn ${EXODYN_VERSION}")
  message(FATAL_ERROR "install test: the consumer did not report exodyn ${EXODYN_VERSION}")
endif()
if(WITH_SIM)
  find_exe(exodyn_consumer_sim consumer_sim)
  run("run consumer_sim" "${consumer_sim}")
  message("${last_output}")
endif()
message(STATUS "install test: passed")
