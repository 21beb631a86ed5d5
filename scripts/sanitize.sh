#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer in
# build-asan/ (Debug at -O1; ASCENTOPT_ASAN_DIR overrides the folder) and runs the
# whole ctest suite there, less tests/sanitizer_skip.txt.
#   bash scripts/sanitize.sh [extra ctest arguments, e.g. -E 'Slow']
# Exits non-zero on a build failure, a failing test or any sanitizer report:
# ASan and UBSan (-fno-sanitize-recover) abort the process, which fails its test.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install_deps.sh
build_dir=${ASCENTOPT_ASAN_DIR:-build-asan}
# Debug (assertions on) at -O1, as the ASan documentation advises for
# usable speed: at -O0 the jet-based NLP tests run 60 times slower than in
# Release and the suite would not fit CI's time budget.
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1" -DASCENTOPT_SANITIZE=ON \
  -DASCENTOPT_BUILD_BENCH=OFF -DASCENTOPT_TEST_TIMEOUT=1500 >/dev/null
cmake --build "$build_dir"

export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
# The whole-mission optimisations listed in tests/sanitizer_skip.txt are left
# to the Release suite (the file says why); ASCENTOPT_SANITIZE_ALL=1 runs them.
skip=()
if [[ "${ASCENTOPT_SANITIZE_ALL:-0}" != 1 ]]; then
  names=$(grep -v '^[[:space:]]*#' tests/sanitizer_skip.txt | awk 'NF{print $1}' | sed 's/\./\\./g' | paste -sd'|' -)
  [[ -n "$names" ]] && skip=(-E "^(${names})\$")
fi
start=$(date +%s)
ctest --test-dir "$build_dir" -j2 --output-on-failure "${skip[@]}" "$@"
echo "sanitizer suite passed in $(( $(date +%s) - start )) s"
