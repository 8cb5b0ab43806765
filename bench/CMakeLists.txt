# exodyn's benchmarks on Google Benchmark (bench/README.md).
#
# Each binary is also a CTest test labelled "bench" that runs every case once, briefly
# (`ctest -L bench`), so that CI notices when a benchmark stops building or running. The
# default test command excludes the label (-LE bench). Real figures: run the binaries.

if(NOT TARGET benchmark::benchmark)
  find_package(benchmark QUIET)
endif()
if(NOT TARGET benchmark::benchmark)
  message(WARNING "EXODYN_BUILD_BENCH is ON but Google Benchmark was not found "
                  "(Debian: libbenchmark-dev): bench/ is skipped")
  return()
endif()

# -march=native for the benchmark targets only: the library is header-only, so this decides
# the code the figures measure, and nothing else in the build (tests, CLI, installed
# targets) changes. Turn it off on CI machines that build on one CPU and run on another.
option(EXODYN_BENCH_NATIVE "Compile the benchmarks with -march=native" ON)
set(EXODYN_BENCH_ARCH_FLAGS "")
if(EXODYN_BENCH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native EXODYN_BENCH_HAVE_MARCH_NATIVE)
  if(EXODYN_BENCH_HAVE_MARCH_NATIVE)
    set(EXODYN_BENCH_ARCH_FLAGS -march=native)
  else()
    message(STATUS "exodyn bench: the compiler does not take -march=native; built without it")
  endif()
endif()

# The flags the figures were compiled with, printed in each binary's context header.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bench_config)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bench_config}} ${EXODYN_BENCH_ARCH_FLAGS}"
       EXODYN_BENCH_FLAGS_STRING)

# Google Benchmark 1.7 takes --benchmark_min_time as a plain number of seconds; 1.8 wants a
# unit suffix ("0.01s", a bare number is deprecated).
if(DEFINED benchmark_VERSION AND benchmark_VERSION VERSION_GREATER_EQUAL 1.8)
  set(EXODYN_BENCH_BRIEF_MIN_TIME "0.01s")
else()
  set(EXODYN_BENCH_BRIEF_MIN_TIME "0.01")
endif()

if(EXODYN_BUILD_TESTS)
  # already enabled at the top level
else()
  enable_testing()  # `ctest --test-dir <build>/bench -L bench` still works without the tests
endif()

# exodyn_add_benchmark(<name> SOURCES <cpp>... [LIBS <target>...] [FILTER <regex>])
#   An executable bin/<name> and a CTest test bench.<name>: one brief run of the cases that
#   FILTER selects (default: all).
function(exodyn_add_benchmark name)
  cmake_parse_arguments(B "" "FILTER" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/bench")
  target_link_libraries(${name} PRIVATE exodyn::exodyn ${B_LIBS} benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${EXODYN_BENCH_ARCH_FLAGS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND EXODYN_BENCH_ARCH_FLAGS)
    # g++ 12 warns falsely inside its own AVX-512 intrinsics headers (avx512fintrin.h, ‘__Y’).
    target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
  endif()
  target_compile_definitions(${name} PRIVATE
    EXODYN_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
    EXODYN_BENCH_CXX_FLAGS="${EXODYN_BENCH_FLAGS_STRING}")
  if(NOT B_FILTER)
    set(B_FILTER ".")
  endif()
  add_test(NAME bench.${name}
           COMMAND ${name} --benchmark_min_time=${EXODYN_BENCH_BRIEF_MIN_TIME}
                   --benchmark_filter=${B_FILTER})
  # A case that stops with SkipWithError (a failed self-check, a failed simulation) leaves the
  # exit code 0 in Google Benchmark 1.7: its console message fails the test instead.
  set_tests_properties(bench.${name} PROPERTIES LABELS bench TIMEOUT 300
                       FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endfunction()

# Every case once (~2 s in Release; the n = 1000 cases allocate Data with a dense 3000 × 3000 M).
exodyn_add_benchmark(exodyn_bench_dynamics SOURCES bench_dynamics.cpp)

# Derivatives of the dynamics, analytic and by AutoDiff (issue #13); every case once (~2 s).
exodyn_add_benchmark(exodyn_bench_derivatives SOURCES bench_derivatives.cpp)

if(TARGET exodyn_sim)
  # The two scenarios, their right-hand sides and the cost per step of 10- and 100-link chains
  # (~3 s in Release); the option variants of
  # the three-link run (bdf_end_only, adams) only rerun the same model and are left out.
  exodyn_add_benchmark(exodyn_bench_simulation SOURCES bench_simulation.cpp LIBS exodyn::sim
                       FILTER "^(sim/three_link/bdf|sim/tree12/bdf|rhs/.*|step/chain/bdf_krylov/(10|100)/.*)$")
  # Forward sensitivities (sim/sensitivity.hpp): a run without and with 2 and 4 parameters,
  # side by side (~3 s).
  exodyn_add_benchmark(exodyn_bench_sensitivity SOURCES bench_sensitivity.cpp LIBS exodyn::sim)
else()
  message(STATUS "exodyn bench: exodyn::sim is not built (EXODYN_WITH_SIM=OFF): "
                 "exodyn_bench_simulation skipped")
endif()

# exosim sweep's benchmark (docs/sweep.md, "Performance"): whole studies side by side, not
# Google Benchmark; the test runs it briefly (--brief: 20 runs, one round, 200-run memory study).
if(TARGET exosim_run)
  add_executable(exodyn_bench_sweep sweep_bench.cpp)
  target_link_libraries(exodyn_bench_sweep PRIVATE exosim_run)
  target_compile_definitions(exodyn_bench_sweep PRIVATE EXODYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME bench.exodyn_bench_sweep COMMAND exodyn_bench_sweep --brief)
  set_tests_properties(bench.exodyn_bench_sweep PROPERTIES LABELS bench TIMEOUT 300)
endif()

# ---- peers: the same chains in other libraries, side by side in one binary (optional) ----
# Pinocchio: `pip install pin cmeel-urdfdom-headers` in a virtual environment, then configure
# with -DCMAKE_PREFIX_PATH=<venv>/lib/python3.X/site-packages/cmeel.prefix (bench/README.md).
# pinocchioConfig.cmake calls find_dependency(... REQUIRED) on its dependencies, which is a
# hard configure error when one is missing even under find_package(pinocchio QUIET); so the
# dependencies are looked up quietly first, and the peer benchmark is skipped with a message
# naming the missing one (the pip wheel `pin` does not pull in urdfdom_headers).
option(EXODYN_BENCH_PEERS "Build the peer benchmarks (bench/peers) when the peers are found" ON)
if(EXODYN_BENCH_PEERS)
  find_path(EXODYN_BENCH_PINOCCHIO_CONFIG_DIR pinocchioConfig.cmake
            PATH_SUFFIXES lib/cmake/pinocchio share/pinocchio/cmake)
  if(EXODYN_BENCH_PINOCCHIO_CONFIG_DIR)
    set(Boost_NO_WARN_NEW_VERSIONS ON)  # FindBoost of older CMake does not know cmeel's Boost
    set(_pin_missing "")
    foreach(_dep IN ITEMS urdfdom_headers urdfdom coal)
      find_package(${_dep} QUIET CONFIG)
      if(NOT ${_dep}_FOUND)
        list(APPEND _pin_missing ${_dep})
      endif()
    endforeach()
    if(_pin_missing)
      message(STATUS "exodyn bench: Pinocchio found (${EXODYN_BENCH_PINOCCHIO_CONFIG_DIR}) but not "
                     "its dependencies ${_pin_missing} (pip: cmeel-urdfdom-headers, ...): "
                     "bench/peers skipped")
    else()
      find_package(pinocchio QUIET CONFIG)
    endif()
  endif()
  if(TARGET pinocchio::pinocchio_headers)
    add_subdirectory(peers)
  elseif(NOT EXODYN_BENCH_PINOCCHIO_CONFIG_DIR)
    message(STATUS "exodyn bench: Pinocchio not found: bench/peers skipped (bench/README.md)")
  endif()
endif()
