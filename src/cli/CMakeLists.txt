# exosim: the command-line simulator (docs/config.md).
#
#   exosim_core  static library: config loading, diagnostics, eval, JSON writing
#                (links exodyn::exodyn and yaml-cpp; include directory src/cli)
#   exosim_run   static library: the simulation of a loaded config, its trajectory rows and
#                summary (run_core.cpp; with exodyn::sim), shared by `exosim run` and the
#                Python package (python/)
#   exosim_commands  the subcommands (object library); `run` exists when the target
#                exodyn::sim does (SUNDIALS)
#   exosim       the executable (main.cpp, CLI11), written to CMAKE_RUNTIME_OUTPUT_DIRECTORY
#   exosim_fault the same with a fault-injection hook, for the tests (EXODYN_BUILD_TESTS)
#
# Expects the including project to define the target exodyn::exodyn.

if(NOT TARGET exodyn::exodyn)
  message(FATAL_ERROR "src/cli needs the target exodyn::exodyn (defined by the top-level CMakeLists.txt)")
endif()

find_package(yaml-cpp REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)

# yaml-cpp 0.7 (Debian 12) exports the target `yaml-cpp`; 0.8 `yaml-cpp::yaml-cpp`.
if(TARGET yaml-cpp::yaml-cpp)
  set(EXOSIM_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(EXOSIM_YAML_TARGET yaml-cpp)
endif()

set(EXOSIM_WARNINGS
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic -Wshadow>)

add_library(exosim_core STATIC
  config.cpp
  config_args.cpp
  config_joints.cpp
  config_keys.cpp
  config_loader.cpp
  diagnostics.cpp
  equations.cpp
  equations_build.cpp
  equations_printer.cpp
  equations_sympy.cpp
  equations_writers.cpp
  eval.cpp
  inverse_core.cpp
  json.cpp
  key_path.cpp
  motion_file.cpp
  output_file.cpp
  output_formats.cpp
  overrides.cpp
  schema.cpp
  signal_reader.cpp
  signals.cpp
  simulation_block.cpp
  sweep_study.cpp
  symbolic.cpp
  table_csv.cpp
  yaml_merge.cpp
)
target_include_directories(exosim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(exosim_core PUBLIC exodyn::exodyn CLI11::CLI11 PRIVATE ${EXOSIM_YAML_TARGET})
target_compile_features(exosim_core PUBLIC cxx_std_17)
target_compile_options(exosim_core PRIVATE ${EXOSIM_WARNINGS})

if(TARGET exodyn::sim)
  add_library(exosim_run STATIC run_core.cpp run_sensitivity.cpp sweep_run.cpp)
  target_link_libraries(exosim_run PUBLIC exosim_core exodyn::sim)
  target_compile_options(exosim_run PRIVATE ${EXOSIM_WARNINGS})
endif()

# The viewer of `exosim animate` (src/cli/viewer/: HTML, CSS, JavaScript) embedded as one raw
# string literal, regenerated when a viewer file changes (docs/viewer.md).
set(EXOSIM_VIEWER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(EXOSIM_VIEWER_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_template.cpp)
add_custom_command(
  OUTPUT ${EXOSIM_VIEWER_CPP}
  COMMAND ${CMAKE_COMMAND} -DVIEWER_DIR=${EXOSIM_VIEWER_DIR} -DOUTPUT=${EXOSIM_VIEWER_CPP}
          -P ${EXOSIM_VIEWER_DIR}/embed.cmake
  DEPENDS ${EXOSIM_VIEWER_DIR}/viewer.html ${EXOSIM_VIEWER_DIR}/viewer.css ${EXOSIM_VIEWER_DIR}/viewer.js
          ${EXOSIM_VIEWER_DIR}/embed.cmake
  COMMENT "Embedding the viewer of exosim animate"
  VERBATIM)

# The subcommands, compiled once for exosim and exosim_fault (below).
add_library(exosim_commands OBJECT
  animate_command.cpp
  animate_export.cpp
  animate_html.cpp
  animate_read.cpp
  ${EXOSIM_VIEWER_CPP}
  eval_command.cpp
  validate_command.cpp
  equations_command.cpp
  template_command.cpp
  inverse_command.cpp
)
target_link_libraries(exosim_commands PUBLIC exosim_core CLI11::CLI11)
if(TARGET exodyn::sim)
  target_sources(exosim_commands PRIVATE run_command.cpp sweep_command.cpp)
  target_link_libraries(exosim_commands PUBLIC exosim_run)
  target_compile_definitions(exosim_commands PUBLIC EXOSIM_WITH_RUN)
endif()
target_compile_options(exosim_commands PRIVATE ${EXOSIM_WARNINGS})

add_executable(exosim main.cpp)
target_link_libraries(exosim PRIVATE exosim_commands)
target_compile_options(exosim PRIVATE ${EXOSIM_WARNINGS})
if(DEFINED yaml-cpp_VERSION)
  target_compile_definitions(exosim PRIVATE EXOSIM_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
endif()

include(GNUInstallDirs)
install(TARGETS exosim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# exosim_fault: exosim with a fault-injection hook for the tests of exit code 1 (an
# internal error): with EXOSIM_INJECT_FAULT set in the environment, the subcommand's action
# throws, as a bug would. Built with the tests only; never installed.
if(EXODYN_BUILD_TESTS)
  add_executable(exosim_fault main.cpp)
  target_link_libraries(exosim_fault PRIVATE exosim_commands)
  target_compile_definitions(exosim_fault PRIVATE EXOSIM_FAULT_INJECTION)
  target_compile_options(exosim_fault PRIVATE ${EXOSIM_WARNINGS})
  set_target_properties(exosim_fault PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
