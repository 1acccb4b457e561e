#!/usr/bin/env bash
# Two ksph binaries on the same 3D Sedov blast, run alternately in one script
# run (this machine's wall times drift by tens of per cent between runs, so
# compare within one): wall of the whole process, the step loop's wall, the
# binned L1 of rho, the energy drift and the particle updates of each run.
#
#   bash perf/compare_builds.sh OLD_KSPH NEW_KSPH [n] [repeats] [--set key=value ...]
#
# e.g. a build of the last commit in a temporary folder against build/openmp/ksph.
# 2 threads, one snapshot, no last good state. Run it with nothing else on the machine.
set -euo pipefail
source "$(dirname "$0")/common.sh" compare
old=$1 new=$2 n=${3:-48} reps=${4:-2}
shift $(($# < 4 ? $# : 4))
echo "build,n,wall_seconds,loop_seconds,L1_rho_binned,energy_drift,particle_updates"
for _ in $(seq "$reps"); do
  for b in old new; do
    exe=$old
    [ "$b" = new ] && exe=$new
    rm -rf "$work/$b"
    w=$(wall "$work/log" "$exe" run "$root/inputs/sedov_blast_3d.toml" --set initial.n="$n" --set time.snapshots=1 \
      --set output.last_good_every=0 "$@" --out "$work/$b" --kokkos-threads=2) || { cat "$work/log" >&2; exit 1; }
    $py - "$work/$b/summary.json" "$b" "$n" "$w" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); t = s.get("time_steps", {})
print(f'{sys.argv[2]},{sys.argv[3]},{float(sys.argv[4]):.2f},{s["wall_seconds"]:.2f},{s["errors"]["L1_rho_binned"]:.5f},'
      f'{s["conservation"]["energy_relative_drift"]:.3e},{t.get("particle_updates", "")}')
PY
  done
done
