#!/usr/bin/env bash
# Where the time of each bench case goes, by library: perf samples of one
# `ascentopt bench --case NAME` run (the child that solves it included),
# summed per shared object and grouped. Prints a Markdown table
# (docs/bench.md, "Where the time goes").
#
#   bench/profile.sh [BUILD_DIR] [CASE...]     (default: build, every case)
#
# Needs perf (Debian's linux-perf) and kernel.perf_event_paranoid <= 2.
# The "flights" row profiles `ascentopt tune configs/delta2.yaml` (300
# hand-tuned flights).
set -euo pipefail
build=${1:-build}
shift || true
cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
  cases=("Delta III" "Goddard" "orbit raising" "SSTO" "delta2" "apollo11" "rabcc" "flights")
fi
command -v perf >/dev/null || { echo "profile.sh: perf is not installed (apt-get install linux-perf)" >&2; exit 2; }
exe="$build/ascentopt"
[ -x "$exe" ] || { echo "profile.sh: $exe not found (build first)" >&2; exit 2; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

echo "| case | ascentopt | Ipopt | MUMPS | BLAS/LAPACK | libm | libc (malloc, memset) | kernel (page faults) | loader | other | samples |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for c in "${cases[@]}"; do
  data="$scratch/perf.data"
  if [ "$c" = flights ]; then
    perf record -q -F 4000 -o "$data" "$exe" tune configs/delta2.yaml --out "$scratch/tune" >/dev/null 2>&1
  else
    perf record -q -F 4000 -o "$data" "$exe" bench --case "$c" --repeats 1 >/dev/null 2>&1
  fi
  perf report -i "$data" --sort dso --stdio -q -n 2>/dev/null | awk -v name="$c" '
    {
      pct = $1; sub("%", "", pct); nsamples += $2; dso = $3
      if (dso ~ /^ascentopt$/) k = "ours"
      else if (dso ~ /ipopt/) k = "ipopt"
      else if (dso ~ /mumps|metis|scotch|pord/) k = "mumps"
      else if (dso ~ /blas|lapack/) k = "blas"
      else if (dso ~ /^libm[.-]/) k = "libm"
      else if (dso ~ /^libc[.-]/) k = "libc"
      else if (dso ~ /kernel/) k = "kernel"
      else if (dso ~ /^ld-linux/) k = "loader"
      else k = "other"
      share[k] += pct
    }
    END {
      printf "| %s | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %s |\n", name,
        share["ours"], share["ipopt"], share["mumps"], share["blas"], share["libm"], share["libc"], share["kernel"],
        share["loader"], share["other"], nsamples
    }'
done
