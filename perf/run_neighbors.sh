#!/usr/bin/env bash
# Neighbour-search benchmark at 1 and 2 OpenMP threads; writes perf/results/neighbors.csv.
#   bash perf/run_neighbors.sh [N ...]      (default 1e4 1e5 1e6)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh" --target bench_neighbors
mkdir -p "$root/perf/results"
out="$root/perf/results/neighbors.csv"
{
  OMP_PROC_BIND=false "$root/build/openmp/perf/bench_neighbors" --kokkos-threads=1 "$@"
  OMP_PROC_BIND=false "$root/build/openmp/perf/bench_neighbors" --kokkos-threads=2 "$@" | tail -n +2
} | tee "$out"
