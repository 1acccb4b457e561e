#!/usr/bin/env bash
# Full-step benchmark (issue 7): the 3D uniform box (~100 neighbours) and 3D
# Sedov, the default and the classic scheme, 1..P threads, double and float
# builds; writes perf/results/step.csv and perf/results/step.png.
#
#   bash perf/run_step.sh            64^3 and 100^3 box, Sedov 50^3 and 100^3
#   bash perf/run_step.sh quick      64^3 box and Sedov 50^3 only
#
# Peers, run in the same script run when their binaries are given (build them
# under /tmp from their public sources; the commands are in perf/README.md):
#   SWIFT_GADGET2=/path/to/swift  SWIFT_SPHENIX=/path/to/swift  SPHEXA=/path/to/sphexa
# The rate is particle-steps per second of the step loop (ksph: set-up and
# output excluded, from summary.json; SWIFT: the per-step wall-clock times of
# its timesteps file after the first step; SPH-EXA: its per-iteration times).
set -euo pipefail
source "$(dirname "$0")/common.sh" step
quick=${1:-}
bash "$root/scripts/build.sh" --target ksph ksph_float
out="$root/perf/results/step.csv"
threads=$(seq 1 "$(nproc)")
classic=(--set physics.kernel=cubic --set physics.formulation=entropy --set physics.viscosity.switch=none
  --set physics.viscosity.alpha=0.8 --set physics.viscosity.balsara=true)
if [ "$quick" = quick ]; then boxes=(64); sedovs=(50); else boxes=(64 100); sedovs=(50 100); fi

echo "code,scheme,problem,particles,threads,precision,steps,seconds,particle_steps_per_s,peak_rss_bytes_per_particle,candidates_density,candidates_force" >"$out"
ksph_case() {  # precision scheme problem n threads scene args...
  local prec=$1 scheme=$2 problem=$3 n=$4 t=$5 scene=$6
  shift 6
  local bin="$root/build/openmp/ksph"
  [ "$prec" = float ] && bin="$root/build/openmp/ksph_float"
  local extra=()
  [ "$scheme" = classic ] && extra=("${classic[@]}")
  "$bin" run "$root/inputs/$scene" --set initial.n="$n" "${extra[@]}" "$@" --out "$work/run" \
    --kokkos-threads="$t" >/dev/null 2>"$work/log" || { cat "$work/log" >&2; exit 1; }
  $py - "$work/run/summary.json" "$scheme" "$problem" "$t" "$prec" >>"$out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); scheme, problem, t, prec = sys.argv[2:6]
p = d["phases"]; c = d["candidates_per_neighbour"]
sec = d["wall_seconds"] - p["output_seconds"]
print(f"ksph,{scheme},{problem},{d['particles']},{t},{prec},{d['steps']},{sec:.4f},"
      f"{d['particle_steps_per_second_without_output']:.4e},{d['peak_rss_bytes_per_particle']:.0f},"
      f"{c['density']:.3f},{c['force']:.3f}")
PY
  tail -n 1 "$out" >&2
}

for t in $threads; do
  for n in "${boxes[@]}"; do
    for prec in double float; do
      for scheme in default classic; do ksph_case $prec $scheme box $n "$t" uniform_box_3d.toml --set time.end=0.04; done
    done
  done
  for n in "${sedovs[@]}"; do
    end=0.1
    [ "$n" -ge 100 ] && end=0.02  # 10^6 particles: the first steps only
    for prec in double float; do ksph_case $prec default sedov $n "$t" sedov_blast_3d.toml --set time.end=$end --set time.snapshots=1 --set physics.time_steps=global; done
  done
  [ -n "${SWIFT_GADGET2:-}" ] && $py "$root/perf/step_peers.py" swift "$SWIFT_GADGET2" classic 64 "$t" "$work" >>"$out" && tail -n 1 "$out" >&2
  [ -n "${SWIFT_SPHENIX:-}" ] && $py "$root/perf/step_peers.py" swift "$SWIFT_SPHENIX" default 64 "$t" "$work" >>"$out" && tail -n 1 "$out" >&2
  if [ -n "${SPHEXA:-}" ]; then
    for prop in ve std; do $py "$root/perf/step_peers.py" sphexa "$SPHEXA" "$prop" 50 "$t" "$work" >>"$out" && tail -n 1 "$out" >&2; done
  fi
done
$py "$root/perf/plot_step.py" "$out" "$root/perf/results/step.png"
echo "wrote $out and perf/results/step.png" >&2
