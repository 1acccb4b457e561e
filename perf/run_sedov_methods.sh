#!/usr/bin/env bash
# Time to solution on the 3D Sedov blast by method (issue 15): the
# `sedov_blast` kind's default against variants of its step and smoothing
# settings, each to t = 0.1 on 2 threads from the same initial conditions,
# scored by ksph's analysis (binned L1 of rho against Sedov-Taylor) with the
# energy drift and the particle updates beside it. Writes
# perf/results/sedov_methods.csv. One script run; run it with nothing else on
# the machine (the wall times are compared with each other).
#
#   bash perf/run_sedov_methods.sh [sizes] [variants]
#
# A variant is label:key=value,key=value (no spaces; "default:" is the kind's
# own method; the others change one or more of its settings). Default sizes
# 24 32 48; ~12 min.
set -euo pipefail
source "$(dirname "$0")/common.sh" sedov-methods
sizes=${1:-"24 32 48"}
variants=${2:-"default: last_default:physics.cfl=0.3,physics.time_step_limiter_ratio=4 eta1.08:physics.eta=1.08 \
eta1.08_ratio4:physics.eta=1.08,physics.time_step_limiter_ratio=4 eta1.08_cfl0.3:physics.eta=1.08,physics.cfl=0.3 \
eta1.05:physics.eta=1.05 eta1.08_global:physics.eta=1.08,physics.time_steps=global"}
bash "$root/scripts/build.sh" --target ksph
bin="$root/build/openmp/ksph"
out="$root/perf/results/sedov_methods.csv"

echo "method,n,particles,wall_seconds,L1_rho_binned,peak_density,energy_drift,particle_updates" >"$out"
for n in $sizes; do
  for v in $variants; do
    label=${v%%:*}
    sets=()
    IFS=',' read -r -a kv <<<"${v#*:}"
    for s in "${kv[@]}"; do [ -n "$s" ] && sets+=(--set "$s"); done
    d="$work/$label$n"
    w=$(wall "$work/log" "$bin" run "$root/inputs/sedov_blast_3d.toml" --set initial.n="$n" --set time.end=0.1 \
      --set time.snapshots=1 "${sets[@]}" --out "$d" --kokkos-threads=2) || { cat "$work/log" >&2; exit 1; }
    $py - "$d/summary.json" "$label" "$n" "$w" >>"$out" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); e = s["errors"]
print(f"{sys.argv[2]},{sys.argv[3]},{s['particles']},{float(sys.argv[4]):.2f},{e['L1_rho_binned']:.5f},"
      f"{e['peak_density']:.4f},{s['conservation']['energy_relative_drift']:.3e},"
      f"{s['time_steps']['particle_updates']}")
PY
    tail -n 1 "$out" >&2
  done
done
