#!/usr/bin/env bash
# The study speed goals (docs/study.md, docs/bench.md): whole `ascentopt study`
# commands, each the median of REPEATS runs (default 3) on this machine, each
# into a fresh folder, plots off:
#   - the Delta II Monte Carlo (1000 hand-tuned flights) with --jobs 2, with
#     --jobs 1 (parallel efficiency = t1 / (2 t2)) and on two MPI ranks
#     (ratio to --jobs 2);
#   - the 21-point Delta II payload curve with continuation and cold, against
#     one cold `ascentopt optimize configs/delta2.yaml`.
# Usage: bash bench/study_bench.sh [BUILD_DIR] [REPEATS]; prints a Markdown table.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
repeats="${2:-3}"
bin="$build/ascentopt"
[ -x "$bin" ] || { echo "no $bin: build first (cmake --build build)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Median wall time (s) of REPEATS runs of a command; {OUT} is a fresh folder.
median() {
  local times=()
  for ((k = 0; k < repeats; ++k)); do
    local out="$work/run_$RANDOM$k"
    local cmd="${*//\{OUT\}/$out}"
    local t0 t1
    t0=$(date +%s.%N)
    eval "$cmd" >/dev/null 2>&1 || { echo "failed: $cmd" >&2; exit 1; }
    t1=$(date +%s.%N)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}')")
    rm -rf "$out"
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'
}

mc="$root/configs/studies/delta2_monte_carlo.yaml"
curve="$root/configs/studies/delta2_payload_vs_altitude.yaml"
cold_curve="$work/curve_cold.yaml"
sed "s|mission: ../delta2_leo.yaml|mission: $root/configs/delta2_leo.yaml|" "$curve" > "$cold_curve"
echo "continuation: false" >> "$cold_curve"

mc2=$(median "$bin study $mc --out {OUT} --jobs 2 --no-plots")
mc1=$(median "$bin study $mc --out {OUT} --jobs 1 --no-plots")
mpi=""
if command -v mpirun >/dev/null 2>&1; then
  mpi=$(median "mpirun --allow-run-as-root --oversubscribe -n 2 $bin study $mc --out {OUT} --no-plots")
fi
curve_warm=$(median "$bin study $curve --out {OUT} --jobs 2 --no-plots")
curve_cold=$(median "$bin study $cold_curve --out {OUT} --jobs 2 --no-plots")
one=$(median "$bin optimize $root/configs/delta2.yaml")

ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.3f", a / b}'; }
echo "| entry | median wall (s) | figure | goal |"
echo "|---|---|---|---|"
echo "| Monte Carlo, 1000 delta2 flights, --jobs 2 | $mc2 | $(ratio 1000 "$mc2") flights/s | <= 1 s |"
echo "| Monte Carlo, 1000 delta2 flights, --jobs 1 | $mc1 | parallel efficiency $(awk -v a="$mc1" -v b="$mc2" 'BEGIN {printf "%.3f", a / (2 * b)}') | >= 0.8 |"
[ -n "$mpi" ] && echo "| Monte Carlo, 1000 flights, mpirun -n 2 | $mpi | $(ratio "$mpi" "$mc2") x --jobs 2 | <= 1.1 |"
echo "| 21-point payload curve, continuation, --jobs 2 | $curve_warm | $(ratio "$curve_warm" "$one") x one cold delta2 optimize | <= 6 |"
echo "| 21-point payload curve, cold, --jobs 2 | $curve_cold | continuation gain $(ratio "$curve_cold" "$curve_warm") x | |"
echo "| one cold optimize configs/delta2.yaml | $one | | |"
