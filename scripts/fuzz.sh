#!/usr/bin/env bash
# Builds the mission-loader fuzzer (fuzz/config_fuzzer.cpp, clang libFuzzer
# with ASan+UBSan) in build-fuzz/ and runs it for a bounded time.
#   bash scripts/fuzz.sh [SECONDS]     default 60
# Seeds: fuzz/corpus/, fuzz/regressions/ and configs/*.yaml (read only); new
# inputs go to build-fuzz/corpus/, crashes to build-fuzz/artifacts/. Exits
# non-zero when the fuzzer finds a crash, a leak, a timeout or an
# out-of-memory: keep the input in fuzz/regressions/ once it is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}

# With clang and its runtime libraries (libFuzzer, the sanitizers), Debian's default version.
bash scripts/install_deps.sh clang libclang-rt-dev

CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DASCENTOPT_FUZZ=ON \
  -DASCENTOPT_BUILD_TESTS=OFF -DASCENTOPT_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz --target config_fuzzer

mkdir -p build-fuzz/corpus build-fuzz/artifacts build-fuzz/seeds
cp configs/*.yaml build-fuzz/seeds/ 2>/dev/null || true
echo "fuzzing the mission loader for ${seconds} s"
# -timeout: one input taking 10 s is a hang; -rss_limit_mb: a blow-up.
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ./build-fuzz/config_fuzzer build-fuzz/corpus fuzz/corpus fuzz/regressions build-fuzz/seeds \
  -dict=fuzz/config.dict -max_total_time="$seconds" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix=build-fuzz/artifacts/ -print_final_stats=1
