#!/usr/bin/env bash
# A suite's throughput in one process and over MPI, measured side by side in one run
# (docs/benchmarks.md "Suites over MPI"):
#   bench/suite_throughput.sh [PEGLAB] [REPEATS]
# Each repeat runs bench/suites/throughput.toml four ways, in turn: one process with
# --jobs 1 and --jobs 2, and mpirun with 1 and 2 workers (-n 2, -n 3: the coordinator
# needs no core of its own, it waits in 0.5 ms sleeps). Prints the wall times, the
# 2-worker efficiency T(1 worker) / (2 T(2 workers)) and the coordinator's time per unit.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
peglab="${1:-$here/../build/cli/peglab}"
repeats="${2:-3}"
suite="$here/suites/throughput.toml"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
launcher=(mpirun --oversubscribe)
[ "$(id -u)" = 0 ] && launcher+=(--allow-run-as-root)
seconds() {  # label command...: runs it into a fresh folder, prints the wall time
  local label="$1"
  shift
  rm -rf "$scratch/out"
  local t0 t1
  t0=$(date +%s.%N)
  "$@" --out "$scratch/out" --python /bin/false >"$scratch/$label.log" 2>&1
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}
printf "%-8s %10s %10s %10s %10s %12s %14s\n" repeat jobs1_s jobs2_s mpi1w_s mpi2w_s efficiency coord_ms/unit
for r in $(seq 1 "$repeats"); do
  j1=$(seconds j1 "$peglab" suite "$suite" --jobs 1)
  j2=$(seconds j2 "$peglab" suite "$suite" --jobs 2)
  m1=$(seconds m1 "${launcher[@]}" -n 2 "$peglab" suite "$suite")
  m2=$(seconds m2 "${launcher[@]}" -n 3 "$peglab" suite "$suite")
  coord=$(sed -n 's/.*units committed, \([0-9.]*\) ms each.*/\1/p' "$scratch/m2.log")
  eff=$(awk -v a="$m1" -v b="$m2" 'BEGIN { printf "%.3f", a / (2 * b) }')
  printf "%-8s %10.1f %10.1f %10.1f %10.1f %12s %14s\n" "$r" "$j1" "$j2" "$m1" "$m2" "$eff" "$coord"
done
