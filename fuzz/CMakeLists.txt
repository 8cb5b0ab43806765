# libFuzzer targets (EXODYN_BUILD_FUZZERS=ON, clang; tools/ci/fuzz.sh builds and runs them).
# The top-level CMakeLists.txt instruments the whole fuzzing build (-fsanitize=
# fuzzer-no-link plus EXODYN_FUZZ_SANITIZERS); here each target links libFuzzer's main.
#
#   fuzz_config  exosim::loadConfig (src/cli/config.hpp) on arbitrary text, then what
#                `exosim eval` does with a config that loads; seeds: examples/*.yaml,
#                tests/cli/good/*.yaml, tests/cli/bad/*.yaml, fuzz/seeds/config/;
#                dictionary fuzz/config.dict
#   fuzz_table   the CSV reader of `table` signals (src/cli/table_csv.hpp) and exodyn::Table;
#                built once exosim_core compiles table_csv.cpp; seeds fuzz/seeds/table/
#   fuzz_motion  the motion files of `exosim inverse` (src/cli/motion_file.hpp), then their
#                preparation and inverse dynamics on a fixed leg; also the run outputs that
#                `exosim animate` reads (the same parser, one sample enough); seeds
#                fuzz/seeds/motion/
#   fuzz_study   the study files of `exosim sweep` (src/cli/sweep_study.hpp): loadStudy, the
#                design expanded (at most 2000 points), run ids, sharding, each point's
#                overrides on a fixed config, the table's cells; no run. Seeds:
#                examples/studies/, tests/cli/study*/, fuzz/seeds/study/; dictionary
#                fuzz/study.dict
#
# A new fuzzer: exodyn_add_fuzzer() here, and a line in FUZZERS in tools/ci/fuzz.sh.

if(NOT TARGET exosim_core)
  message(FATAL_ERROR "fuzz/ needs exosim_core (src/cli): configure with EXODYN_BUILD_CLI=ON")
endif()

# exodyn_fuzzers: every fuzzer (tools/ci/fuzz.sh builds this target, not all of exosim).
add_custom_target(exodyn_fuzzers)
function(exodyn_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE exosim_core ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(exodyn_fuzzers ${name})
endfunction()

exodyn_add_fuzzer(fuzz_config fuzz_config.cpp)
exodyn_add_fuzzer(fuzz_motion fuzz_motion.cpp)
# exosim animate's reader and the viewer's data (exosim_commands' sources, not in exosim_core).
target_sources(fuzz_motion PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/animate_read.cpp ${PROJECT_SOURCE_DIR}/src/cli/animate_html.cpp)
exodyn_add_fuzzer(fuzz_study fuzz_study.cpp)

get_target_property(_exosim_core_sources exosim_core SOURCES)
if("table_csv.cpp" IN_LIST _exosim_core_sources)
  exodyn_add_fuzzer(fuzz_table fuzz_table.cpp)
else()
  message(STATUS "fuzz/: exosim_core has no table_csv.cpp (yet): fuzz_table is not built")
endif()
