#!/usr/bin/env bash
# Shock-tube resolution ladders on one thread (default method and the seed's
# method); writes perf/results/ladder_sod.csv and perf/results/ladder_swift_sod.csv.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh" --target shock_tube_ladder
bin="$root/build/openmp/perf/shock_tube_ladder"
mkdir -p "$root/perf/results"
export OMP_PROC_BIND=false
{
  "$bin" --kokkos-threads=1 sod default 200 400 800 1600 3200
  "$bin" --kokkos-threads=1 sod seed 200 400 800 1600 3200 | tail -n +2
} | tee "$root/perf/results/ladder_sod.csv"
{
  "$bin" --kokkos-threads=1 swift_sod default 100 200 400 800 1600 3200 6400
  "$bin" --kokkos-threads=1 swift_sod seed 100 200 400 800 1600 3200 6400 | tail -n +2
} | tee "$root/perf/results/ladder_swift_sod.csv"
