#!/usr/bin/env bash
# Distributed runs on this machine: the same scenes as 1 rank x 2 threads and
# 2 ranks x 1 thread, alternated in one run (the median of R repeats each),
# with the particles compared bit for bit (by id) between the two.
#
#   bash perf/run_mpi.sh [REPEATS]         (default 3; needs build/openmp with MPI)
#   bash perf/run_mpi.sh REPEATS large     issue 18's sizes: the 3D box 64^3, Sedov 50^3
#   bash perf/run_mpi.sh REPEATS huge      and its largest: the 3D box 100^3, Sedov 100^3
#
# Prints a table: wall seconds of the step loop (summary.json wall_seconds),
# the 2x1 / 1x2 ratio, the exchange phase's share and the time inside MPI
# calls (moving data and waiting for the other rank) on rank 0, and whether
# the final snapshots are bitwise equal.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksph=$root/build/openmp/ksph
reps=${1:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_PROC_BIND=false OMPI_MCA_mpi_yield_when_idle=1
mpi=(mpirun --allow-run-as-root --oversubscribe --bind-to none)
cases=(
  "box3d_32|$root/inputs/uniform_box_3d.toml|--set initial.n=32 --set time.end=0.05"
  "sedov3d_32|$root/inputs/sedov_blast_3d.toml|--set initial.n=32 --set physics.time_steps=global --set time.end=0.02"
  "sedov3d_32_steps|$root/inputs/sedov_blast_3d.toml|--set initial.n=32 --set time.end=0.02"
  "kh2d_128|$root/inputs/kelvin_helmholtz_2d.toml|--set initial.n=128 --set time.end=0.2"
  "sod1d_3200|$root/inputs/sod_1d.toml|--set initial.n_left=3200 --set time.end=0.05"
)
if [ "${2:-}" = large ]; then
  cases=(
    "box3d_64|$root/inputs/uniform_box_3d.toml|--set initial.n=64 --set time.end=0.03"
    "sedov3d_50|$root/inputs/sedov_blast_3d.toml|--set initial.n=50 --set physics.time_steps=global --set time.end=0.02"
    "sedov3d_50_steps|$root/inputs/sedov_blast_3d.toml|--set initial.n=50 --set time.end=0.02"
  )
fi
if [ "${2:-}" = huge ]; then
  cases=(
    "box3d_100|$root/inputs/uniform_box_3d.toml|--set initial.n=100 --set time.end=0.01"
    "sedov3d_100_steps|$root/inputs/sedov_blast_3d.toml|--set initial.n=100 --set time.end=0.01"
  )
fi
printf "| case | particles | steps | 1x2 wall s | 2x1 wall s | 2x1 / 1x2 | exchange share (2x1) | in MPI (2x1) | bitwise |\n|---|---|---|---|---|---|---|---|---|\n"
for c in "${cases[@]}"; do
  IFS='|' read -r name scene args <<<"$c"
  # shellcheck disable=SC2086
  for r in $(seq "$reps"); do
    "${mpi[@]}" -np 1 "$ksph" run "$scene" $args --set time.snapshots=1 --out "$tmp/$name.1x2.$r" --kokkos-threads=2 >/dev/null 2>&1
    "${mpi[@]}" -np 2 "$ksph" run "$scene" $args --set time.snapshots=1 --out "$tmp/$name.2x1.$r" --kokkos-threads=1 >/dev/null 2>&1
  done
  /usr/bin/python3 - "$tmp" "$name" "$reps" <<'PY'
import glob, json, sys, h5py, numpy as np
tmp, name, reps = sys.argv[1], sys.argv[2], int(sys.argv[3])
def summ(kind):
    return [json.load(open(f"{tmp}/{name}.{kind}.{r}/summary.json")) for r in range(1, reps + 1)]
a, b = summ("1x2"), summ("2x1")
wa = float(np.median([s["wall_seconds"] for s in a])); wb = float(np.median([s["wall_seconds"] for s in b]))
ex = float(np.median([s["phases"]["exchange_seconds"] / s["wall_seconds"] for s in b]))
mpi = float(np.median([s["per_rank"]["mpi_seconds"][0] / s["wall_seconds"] for s in b]))
def final(kind):
    f = sorted(glob.glob(f"{tmp}/{name}.{kind}.1/snapshot_*.h5"))[-1]
    with h5py.File(f) as h:
        g = h["PartType0"]; o = np.argsort(g["ParticleIDs"][:])
        return {k: g[k][:][o] for k in g}
fa, fb = final("1x2"), final("2x1")
same = all(np.array_equal(fa[k].view(np.uint8), fb[k].view(np.uint8)) for k in fa)
print(f"| {name} | {a[0]['particles']} | {a[0]['steps']} | {wa:.2f} | {wb:.2f} | {wb / wa:.2f} | {100 * ex:.0f} % | {100 * mpi:.0f} % | {'yes' if same else 'NO'} |")
PY
done
