cmake_minimum_required(VERSION 3.16)

# The version has one source: include/exodyn/version.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/exodyn/version.hpp" _exodyn_version_line
     REGEX "^#define EXODYN_VERSION_STRING \"[0-9]+\\.[0-9]+\\.[0-9]+\"")
if(_exodyn_version_line MATCHES "\"([0-9]+\\.[0-9]+\\.[0-9]+)\"")
  set(_exodyn_version "${CMAKE_MATCH_1}")
else()
  set(_exodyn_version 0.1.0)
endif()

project(exodyn VERSION ${_exodyn_version} LANGUAGES CXX
        DESCRIPTION "Matrix-method dynamics of spatial rod systems with variable-length links")

# PROJECT_IS_TOP_LEVEL needs CMake 3.21.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(EXODYN_TOP_LEVEL ON)
else()
  set(EXODYN_TOP_LEVEL OFF)
endif()

option(EXODYN_BUILD_TESTS "Build the unit, header and install tests" ${EXODYN_TOP_LEVEL})
option(EXODYN_BUILD_CLI "Build the exosim command-line tool (src/cli)" ON)

if(EXODYN_TOP_LEVEL)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
    set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
  endif()
  if(NOT DEFINED CMAKE_RUNTIME_OUTPUT_DIRECTORY)
    set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")  # build/bin/exosim
  endif()
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- exodyn::exodyn: the header-only library ------------------------------------------
add_library(exodyn INTERFACE)
add_library(exodyn::exodyn ALIAS exodyn)
target_include_directories(exodyn INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(exodyn INTERFACE cxx_std_17)
target_link_libraries(exodyn INTERFACE Eigen3::Eigen)

# ---- exodyn::sim: time integration with SUNDIALS CVODE (include/exodyn/sim/) ----------
option(EXODYN_WITH_SIM "Build exodyn::sim (include/exodyn/sim, needs SUNDIALS 6 CVODE)" ON)
# CVODES (CVODE with forward sensitivities, a superset of CVODE's API, sim/sensitivity.hpp)
# rather than CVODE: linking both would give every CVode* symbol twice.
set(EXODYN_SUNDIALS_COMPONENTS cvodes arkode nvecserial sunmatrixdense sunlinsoldense sunlinsolspgmr
                               sunnonlinsolfixedpoint)
if(EXODYN_WITH_SIM)
  find_package(SUNDIALS 6 QUIET NO_MODULE COMPONENTS ${EXODYN_SUNDIALS_COMPONENTS})
  if(NOT SUNDIALS_FOUND)  # no SUNDIALSConfig.cmake: CVODE's headers and library directly
    include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/exodynFindCvode.cmake")
  endif()
  if(NOT SUNDIALS_FOUND)
    message(FATAL_ERROR "exodyn::sim needs SUNDIALS 6 (CVODE): install it (Debian: libsundials-dev, "
                        "or run tools/setup.sh), or configure with -DEXODYN_WITH_SIM=OFF")
  endif()
  add_library(exodyn_sim INTERFACE)
  add_library(exodyn::sim ALIAS exodyn_sim)
  set_target_properties(exodyn_sim PROPERTIES EXPORT_NAME sim)
  target_link_libraries(exodyn_sim INTERFACE exodyn)
  foreach(component IN LISTS EXODYN_SUNDIALS_COMPONENTS)
    target_link_libraries(exodyn_sim INTERFACE SUNDIALS::${component})
  endforeach()
endif()

# Warnings for the project's own targets only (directory scope: this file, src/cli, tests,
# bench); nothing reaches downstream users through the exported target. No -Werror: Eigen
# trips -Wmaybe-uninitialized under g++ 12 in Release builds.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra)
elseif(MSVC)
  add_compile_options(/W4)
endif()

# ---- fuzzers (fuzz/, run by tools/ci/fuzz.sh): libFuzzer on exosim's input readers -----
# A fuzzing build is a build of its own (clang): every target in it is instrumented for
# libFuzzer's coverage and the sanitizers, so exosim_core is; fuzz/ links libFuzzer's main.
option(EXODYN_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang with libFuzzer)" OFF)
set(EXODYN_FUZZ_SANITIZERS "address,undefined" CACHE STRING
    "Sanitizers of a fuzzing build (EXODYN_BUILD_FUZZERS), as for -fsanitize=")
if(EXODYN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EXODYN_BUILD_FUZZERS needs clang with libFuzzer, not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with -DCMAKE_CXX_COMPILER=clang++ (Debian 12: clang-14, libclang-rt-14-dev)")
  endif()
  if(NOT EXODYN_BUILD_CLI)
    message(FATAL_ERROR "EXODYN_BUILD_FUZZERS needs EXODYN_BUILD_CLI=ON (the fuzzers test exosim_core)")
  endif()
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer,${EXODYN_FUZZ_SANITIZERS})
  set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer,${EXODYN_FUZZ_SANITIZERS})
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]] EXODYN_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT EXODYN_HAVE_LIBFUZZER)
    message(FATAL_ERROR "EXODYN_BUILD_FUZZERS: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer,"
                        "${EXODYN_FUZZ_SANITIZERS} (Debian 12: apt-get install libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,${EXODYN_FUZZ_SANITIZERS}
                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${EXODYN_FUZZ_SANITIZERS})
endif()

# ---- the exosim CLI ------------------------------------------------------------------
# src/cli/CMakeLists.txt defines exosim_core (static library) and exosim (executable).
if(EXODYN_BUILD_CLI AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/cli/CMakeLists.txt")
  add_subdirectory(src/cli)
endif()

if(EXODYN_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- tests (after src/cli: they link exosim_core when it exists) ----------------------
if(EXODYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- benchmarks (a later issue): bench/CMakeLists.txt, tests labelled "bench" ---------
find_package(benchmark QUIET)
option(EXODYN_BUILD_BENCH "Build the benchmarks (bench/)" ${benchmark_FOUND})
if(EXODYN_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  enable_testing()  # ctest -L bench from the build root, also with the tests off
  add_subdirectory(bench)
endif()

# ---- the Python package (python/, docs/python.md): the module exodyn._exodyn ----------
# Needs nanobind in the environment of Python_EXECUTABLE (tools/setup.sh: build/venv). Its
# tests (python.*) and benchmark (bench.python) are registered there, with the tests/bench.
option(EXODYN_BUILD_PYTHON "Build the Python package exodyn (python/, nanobind) and its tests" OFF)
if(EXODYN_BUILD_PYTHON)
  add_subdirectory(python)
elseif(EXODYN_BUILD_TESTS AND DEFINED EXODYN_PYTHON_UNAVAILABLE)
  # tools/setup.sh could not set up the package (no PyPI): one skipped test that says why.
  find_program(EXODYN_SH sh)
  add_test(NAME python.unavailable
           COMMAND ${EXODYN_SH} -c "echo 'python.* tests skipped: $1; rerun tools/setup.sh with PyPI reachable'; exit 77"
                   python.unavailable "${EXODYN_PYTHON_UNAVAILABLE}")
  set_tests_properties(python.unavailable PROPERTIES LABELS python SKIP_RETURN_CODE 77)
endif()

# ---- install: headers, exodynTargets.cmake, exodynConfig[Version].cmake ---------------
set(EXODYN_INSTALL_CMAKEDIR "${CMAKE_INSTALL_DATADIR}/exodyn/cmake"
    CACHE STRING "Where exodynConfig.cmake is installed, relative to the prefix")
if(TARGET exodyn_sim)
  install(TARGETS exodyn exodyn_sim EXPORT exodynTargets)
else()
  install(TARGETS exodyn EXPORT exodynTargets)
endif()
install(DIRECTORY include/exodyn DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT exodynTargets NAMESPACE exodyn:: DESTINATION "${EXODYN_INSTALL_CMAKEDIR}")

configure_package_config_file(cmake/exodynConfig.cmake.in
  "${PROJECT_BINARY_DIR}/exodynConfig.cmake"
  INSTALL_DESTINATION "${EXODYN_INSTALL_CMAKEDIR}")
# 0.x: a new minor version may break the API; from 1.0 on, the major version decides.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_exodyn_compat SameMinorVersion)
else()
  set(_exodyn_compat SameMajorVersion)
endif()
write_basic_package_version_file("${PROJECT_BINARY_DIR}/exodynConfigVersion.cmake"
  COMPATIBILITY ${_exodyn_compat} ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/exodynConfig.cmake"
              "${PROJECT_BINARY_DIR}/exodynConfigVersion.cmake"
        DESTINATION "${EXODYN_INSTALL_CMAKEDIR}")
