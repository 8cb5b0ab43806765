#!/usr/bin/env bash
# tools/ci/fuzz.sh: builds the libFuzzer targets of fuzz/ with clang (EXODYN_BUILD_FUZZERS=ON,
# instrumented with AddressSanitizer and UndefinedBehaviorSanitizer) into build-fuzz/, then
# runs each for a bounded time from its seed corpus. Fails on any crash, leak, timeout,
# out-of-memory, broken invariant or sanitizer report, and prints the input that caused it.
#
#   bash tools/ci/fuzz.sh [SECONDS]      SECONDS per fuzzer (default 60, or EXODYN_FUZZ_SECONDS)
#
# Limits per input: -timeout=5 s, -rss_limit_mb=2048, -malloc_limit_mb=2048, -max_len=8192.
# Needs clang 14 with libFuzzer: installs Debian's clang-14 and libclang-rt-14-dev when they
# are missing (plus the libraries exosim needs, as tools/setup.sh does).
#
# Each fuzzer's files are in build-fuzz/fuzz/<name>/: log, corpus/ (grows and is kept for
# the next local run), seeds/ (copied afresh), artifacts/ (the failing inputs). Reproduce a
# failure with:  build-fuzz/bin/<name> build-fuzz/fuzz/<name>/artifacts/<file>
#
# Environment: EXODYN_FUZZ_BUILD_DIR (default build-fuzz), EXODYN_FUZZ_CXX (default
# clang++-14), EXODYN_FUZZ_JOBS (build jobs, default: the number of CPUs).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
CI_TAG=fuzz
source tools/ci/lib.sh
shopt -s nullglob

seconds=${1:-${EXODYN_FUZZ_SECONDS:-60}}
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || ci_die "SECONDS must be a positive integer, not '$seconds'"
build=${EXODYN_FUZZ_BUILD_DIR:-build-fuzz}
cxx=${EXODYN_FUZZ_CXX:-clang++-14}
jobs=${EXODYN_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}

# name | required (1) or built only when its sources exist (0) | dictionary | seed files
FUZZERS=(
  "fuzz_config|1|fuzz/config.dict|examples/*.yaml tests/cli/good/*.yaml tests/cli/bad/*.yaml tests/cli/features/*.yaml fuzz/seeds/config/*"
  "fuzz_table|0||fuzz/seeds/table/* tests/cli/tables/*.csv"
  "fuzz_motion|1||fuzz/seeds/motion/*"
  "fuzz_study|1|fuzz/study.dict|examples/studies/*.yaml tests/cli/study/*.yaml tests/cli/study_bad/*.yaml fuzz/seeds/study/*"
)

start=$SECONDS
if [[ "$cxx" == clang++-14 ]]; then
  ci_ensure_packages clang-14 libclang-rt-14-dev cmake make libeigen3-dev libyaml-cpp-dev libcli11-dev
fi
command -v "$cxx" >/dev/null || ci_die "$cxx not found"

# Line tables suffice for the sanitizers' file:line (-gline-tables-only; full -g costs build time).
if [[ "$cxx" == *clang* ]]; then debug=-gline-tables-only; else debug=-g1; fi
ci_say "configure $build: CXX=$cxx, EXODYN_BUILD_FUZZERS=ON (fuzzer-no-link,address,undefined), -O1 $debug"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS=-O1 $debug" \
  -DEXODYN_BUILD_FUZZERS=ON -DEXODYN_BUILD_TESTS=OFF -DEXODYN_WITH_SIM=OFF -DEXODYN_BUILD_BENCH=OFF
# Only the fuzzers and what they link (exosim_core), not exosim itself.
ci_say "build --target exodyn_fuzzers (-j$jobs)"
cmake --build "$build" -j"$jobs" --target exodyn_fuzzers
ci_say "built in $(ci_duration $((SECONDS - start)))"

# A failing fuzzer leaves its input in artifacts/; print it readably (and as hex).
show_artifacts() {
  local f
  for f in "$1"/*; do
    ci_say "failing input: $f ($(wc -c <"$f") bytes):"
    od -A d -c "$f" | head -n 40
  done
}

export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

failed=()
ran=0
for entry in "${FUZZERS[@]}"; do
  IFS='|' read -r name required dict seed_globs <<<"$entry"
  bin="$build/bin/$name"
  if [[ ! -x "$bin" ]]; then
    [[ "$required" == 1 ]] && ci_die "$bin was not built"
    ci_say "$name: not built (its sources are not in this tree yet; see fuzz/CMakeLists.txt): skipped"
    continue
  fi
  work="$build/fuzz/$name"
  rm -rf "$work/seeds" "$work/artifacts"
  mkdir -p "$work/corpus" "$work/seeds" "$work/artifacts"
  nseeds=0
  for f in $seed_globs; do
    cp -- "$f" "$work/seeds/$(echo "$f" | tr / _)"
    nseeds=$((nseeds + 1))
  done
  args=(-max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -malloc_limit_mb=2048
        -max_len=8192 -print_final_stats=1 -artifact_prefix="$work/artifacts/")
  [[ -n "$dict" ]] && args+=(-dict="$dict")
  ci_say "$name: ${seconds} s from $nseeds seeds (+ $(ls "$work/corpus" | wc -l) kept in corpus/): $bin ${args[*]} $work/corpus $work/seeds"
  t0=$SECONDS
  rc=0
  "$bin" "${args[@]}" "$work/corpus" "$work/seeds" >"$work/log" 2>&1 || rc=$?
  ran=$((ran + 1))
  artifacts=("$work/artifacts"/*)
  if [[ $rc -ne 0 || ${#artifacts[@]} -ne 0 ]] || grep -qE 'runtime error:|ERROR: (Address|Leak|UndefinedBehavior)Sanitizer' "$work/log"; then
    ci_say "$name: FAILED (exit $rc) after $((SECONDS - t0)) s; the end of $work/log:"
    tail -n 80 "$work/log"
    show_artifacts "$work/artifacts"
    failed+=("$name")
    continue
  fi
  done_line=$(grep -E '^Done [0-9]+ runs' "$work/log" | tail -n 1 || true)
  cov_line=$(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE).*cov:' "$work/log" | tail -n 1 || true)
  ci_say "$name: passed: ${done_line:-?}; last status: ${cov_line:-?}; corpus $(ls "$work/corpus" | wc -l) inputs"
done

ci_say "step total $(ci_duration $((SECONDS - start)))"
if [[ ${#failed[@]} -ne 0 ]]; then
  ci_say "FAILED: ${failed[*]}"
  exit 1
fi
[[ $ran -gt 0 ]] || ci_die "no fuzzer ran"
ci_say "$ran fuzzer(s) passed"
