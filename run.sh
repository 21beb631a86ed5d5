#!/usr/bin/env bash
# Installs what is missing, builds Release into build/, and runs the main job
# on the default mission: compare configs/delta2.yaml (hand-tuned, NLopt-tuned
# and Ipopt-optimal) and print the table.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build
./build/ascentopt compare configs/delta2.yaml --out out/delta2
