#!/usr/bin/env bash
# Installs what is missing, builds into build/, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build
ctest --test-dir build -j2 --output-on-failure
