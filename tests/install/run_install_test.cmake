# The install test (ctest -L install): installs the current build tree into a prefix under
# the build directory, then configures, builds and runs tests/install/consumer against it,
# as a downstream project would: find_package(exodyn REQUIRED), exodyn::exodyn.
#
# cmake -DEXODYN_BINARY_DIR=... -DEXODYN_VERSION=... -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=...
#       [-DCONFIG=...] [-DGENERATOR=...] [-DCXX_COMPILER=...] [-DEigen3_DIR=...]
#       [-DWITH_SIM=1 -DSUNDIALS_DIR=...]
#       -P run_install_test.cmake
cmake_minimum_required(VERSION 3.16)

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
# The Eigen and SUNDIALS this build used; a downstream project finds them the same way.
foreach(dep Eigen3_DIR SUNDIALS_DIR)
  if(${dep})
    list(APPEND configure_args "-D${dep}=${${dep}}")
  endif()
endforeach()
if(CONFIG)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
if(WITH_SIM)  # the build has exodyn::sim: check the component too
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
