#!/usr/bin/env bash
# The individual-step scaling model (perf/scaling_model_steps.py) and the runs
# it is checked against: the 3D Sedov blast on 1 rank x 1 thread and on
# 2 ranks x 1 thread, with snapshots for the time bins.
#
#   bash perf/run_scaling_steps.sh [N] [MODEL ARGS...]   (default N = 32, ~2 min; needs build/openmp with MPI)
#
# Writes perf/results/scaling_steps.txt (the model's check and predictions).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksph=$root/build/openmp/ksph
n=${1:-32}
shift || true
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_PROC_BIND=false OMPI_MCA_mpi_yield_when_idle=1
mpi=(mpirun --allow-run-as-root --oversubscribe --bind-to none)
args=(--set "initial.n=$n" --set time.snapshots=10)
"${mpi[@]}" -np 1 "$ksph" run "$root/inputs/sedov_blast_3d.toml" "${args[@]}" --out "$tmp/1x1" --kokkos-threads=1 >/dev/null 2>&1
"${mpi[@]}" -np 2 "$ksph" run "$root/inputs/sedov_blast_3d.toml" "${args[@]}" --out "$tmp/2x1" --kokkos-threads=1 >/dev/null 2>&1
/usr/bin/python3 "$root/perf/scaling_model_steps.py" "$tmp/1x1" "$tmp/2x1" --png "$root/perf/results/scaling_steps.png" "$@" |
  tee "$root/perf/results/scaling_steps.txt"
