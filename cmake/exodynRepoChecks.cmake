# Consistency checks that keep the docs honest (ctest -L repo):
#   * README.md quotes .ci/run's command verbatim, on a line of its own, and the run command
#     (RUN_COMMAND) whose exosim part repo.readme_run_command runs;
#   * README.md's C++ example is tests/install/consumer/main.cpp, verbatim (the install test
#     compiles and runs that file);
#   * include/exodyn/exodyn.hpp includes every public header.
# cmake -DSOURCE_DIR=<repo root> -P exodynRepoChecks.cmake
cmake_minimum_required(VERSION 3.16)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "exodynRepoChecks.cmake: SOURCE_DIR is not set")
endif()
set(failures 0)
macro(fail msg)
  message(SEND_ERROR "${msg}")
  math(EXPR failures "${failures} + 1")
endmacro()

file(READ "${SOURCE_DIR}/README.md" readme)

# 1. .ci/run's command: the line  cmd='...'
file(STRINGS "${SOURCE_DIR}/.ci/run" ci_cmd REGEX "^cmd='.*'$")
list(LENGTH ci_cmd n)
if(NOT n EQUAL 1)
  fail(".ci/run: expected exactly one line cmd='...', found ${n}")
else()
  string(REGEX REPLACE "^cmd='(.*)'$" "\\1" ci_cmd "${ci_cmd}")
  string(FIND "\n${readme}" "\n${ci_cmd}\n" at)
  if(at EQUAL -1)
    fail("README.md does not quote .ci/run's command on a line of its own: ${ci_cmd}")
  endif()
endif()

# 1b. The RUN command (-DRUN_COMMAND, from tests/CMakeLists.txt, whose repo.readme_run_command
#     runs its exosim part), on a line of its own.
if(DEFINED RUN_COMMAND)
  string(FIND "\n${readme}" "\n${RUN_COMMAND}\n" at)
  if(at EQUAL -1)
    fail("README.md does not quote the run command on a line of its own: ${RUN_COMMAND}")
  endif()
endif()

# 2. The C++ example: the ```cpp block right after the marker comment.
set(marker "<!-- example: tests/install/consumer/main.cpp -->\n```cpp\n")
string(FIND "${readme}" "${marker}" at)
if(at EQUAL -1)
  fail("README.md has no '<!-- example: tests/install/consumer/main.cpp -->' + ```cpp block")
else()
  string(LENGTH "${marker}" len)
  math(EXPR at "${at} + ${len}")
  string(SUBSTRING "${readme}" ${at} -1 rest)
  string(FIND "${rest}" "\n```\n" end)
  if(end EQUAL -1)
    fail("README.md: the C++ example's code block is not closed")
  else()
    math(EXPR end "${end} + 1")
    string(SUBSTRING "${rest}" 0 ${end} example)
    file(READ "${SOURCE_DIR}/tests/install/consumer/main.cpp" main_cpp)
    if(NOT example STREQUAL main_cpp)
      fail("README.md's C++ example differs from tests/install/consumer/main.cpp: copy the file into the README")
    endif()
  endif()
endif()

# 3. The umbrella header includes every header of include/exodyn/ (not its subfolders:
#    detail/ is internal, sim/ has its own dependency), except those listed here.
set(umbrella_exempt exodyn/exodyn.hpp)
file(READ "${SOURCE_DIR}/include/exodyn/exodyn.hpp" umbrella)
file(GLOB headers RELATIVE "${SOURCE_DIR}/include" "${SOURCE_DIR}/include/exodyn/*.hpp")
foreach(h IN LISTS headers)
  if(NOT h IN_LIST umbrella_exempt)
    string(FIND "${umbrella}" "#include \"${h}\"" a)
    string(FIND "${umbrella}" "#include <${h}>" b)
    if(a EQUAL -1 AND b EQUAL -1)
      fail("include/exodyn/exodyn.hpp does not include ${h}")
    endif()
  endif()
endforeach()

if(failures GREATER 0)
  message(FATAL_ERROR "${failures} repository check(s) failed")
endif()
message(STATUS "repository checks passed")
