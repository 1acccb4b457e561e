#!/usr/bin/env bash
# Individual against global time steps (issue 9): 3D Sedov (E = 1 into rho 1,
# P 1e-5) to t = 0.1, both ways, in one script run; writes
# perf/results/time_steps.csv (wall time, particle updates, substeps, the
# Sedov-Taylor L1 and the energy drift of each run).
#
#   bash perf/run_time_steps.sh          64^3 and 100^3
#   bash perf/run_time_steps.sh quick    32^3 and 48^3
#   bash perf/run_time_steps.sh 48 64    the sizes given
#
# Both runs write one snapshot and keep no last good state (output costs
# alike); the rate column is particle updates per second of the step loop.
set -euo pipefail
source "$(dirname "$0")/common.sh" time-steps
[ -x "$root/build/openmp/ksph" ] || bash "$root/scripts/build.sh" --target ksph
out="$root/perf/results/time_steps.csv"
if [ "${1:-}" = quick ]; then sizes=(32 48); elif [ $# -gt 0 ]; then sizes=("$@"); else sizes=(64 100); fi
echo "n,particles,mode,threads,wall_seconds,substeps,particle_updates,update_speedup,updates_per_second,L1_rho_binned,energy_drift" >"$out"
for n in "${sizes[@]}"; do
  for mode in global individual; do
    "$root/build/openmp/ksph" run "$root/inputs/sedov_blast_3d.toml" --set initial.n="$n" --set time.end=0.1 \
      --set time.snapshots=1 --set output.last_good_every=0 --set output.diagnostics_every=1000000 \
      --set physics.time_steps=$mode --out "$work/$mode$n" --kokkos-threads="$(nproc)" >/dev/null 2>"$work/log" ||
      { cat "$work/log" >&2; exit 1; }
    $py - "$work/$mode$n/summary.json" "$n" >>"$out" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); t = s["time_steps"]
print(f'{sys.argv[2]},{s["particles"]},{t["mode"]},{s["threads"]},{s["wall_seconds"]:.2f},{s["steps"]},'
      f'{t["particle_updates"]},{t["update_speedup"]:.3f},{t["particle_updates"] / s["wall_seconds"]:.4g},'
      f'{s["errors"]["L1_rho_binned"]:.5f},{s["conservation"]["energy_relative_drift"]:.3e}')
PY
    tail -n 1 "$out" >&2
  done
done
$py - "$out" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for n in sorted({r["n"] for r in rows}, key=int):
    g = next(r for r in rows if r["n"] == n and r["mode"] == "global")
    i = next(r for r in rows if r["n"] == n and r["mode"] == "individual")
    print(f"Sedov {n}^3: individual steps: {int(g['particle_updates']) / int(i['particle_updates']):.2f}x fewer "
          f"particle updates, {float(g['wall_seconds']) / float(i['wall_seconds']):.2f}x less wall time "
          f"({g['wall_seconds']} s -> {i['wall_seconds']} s); L1 {g['L1_rho_binned']} -> {i['L1_rho_binned']}",
          file=sys.stderr)
PY
