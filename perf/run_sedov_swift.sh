#!/usr/bin/env bash
# Time to solution on a 3D Sedov blast (issue 15): ksph's defaults against
# SWIFT SPHENIX from the same particles, in one script run, both scored with
# ksph's Sedov analysis (the binned L1 of rho against the Sedov-Taylor
# solution, perf/score_sedov.cpp reads SWIFT's own densities). Writes
# perf/results/sedov_swift.csv and perf/results/sedov_swift.png.
#
#   SWIFT_SPHENIX=/path/to/swift bash perf/run_sedov_swift.sh [ksph sizes] [swift sizes]
#
# SWIFT is not built here (build it in a temporary folder from its public
# sources: perf/README.md). Its runs use its own SedovBlast_3D example's
# settings (resolution_eta 1.2348, CFL 0.1, dt_max 1e-2, --limiter) to
# t = 0.1 on 2 threads; the particles are ksph's t = 0 initial conditions
# (`ksph run --write-initial`) shifted into SWIFT's [0, 1) box. Wall seconds
# are the whole process for both codes. Without SWIFT_SPHENIX only ksph runs.
# Run it with nothing else on the machine.
set -euo pipefail
source "$(dirname "$0")/common.sh" sedov-swift
ksph_sizes=${1:-"24 32 40 48 56 64"}
swift_sizes=${2:-"32 48 64"}
bash "$root/scripts/build.sh" --target ksph score_sedov
bin="$root/build/openmp"
out="$root/perf/results/sedov_swift.csv"
threads=2

echo "code,method,n,particles,wall_seconds,L1_rho_binned,peak_density,shock_radius,shock_radius_exact,candidates_density,candidates_force" >"$out"
for n in $ksph_sizes; do
  d="$work/ksph$n"
  w=$(wall "$work/log" "$bin/ksph" run "$root/inputs/sedov_blast_3d.toml" --set initial.n="$n" --set time.end=0.1 \
    --set time.snapshots=1 --out "$d" --kokkos-threads=$threads) ||
    { cat "$work/log" >&2; exit 1; }
  $py - "$d/summary.json" "$n" "$w" >>"$out" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); e = s["errors"]
c = s["candidates_per_neighbour"]
print(f"ksph,default,{sys.argv[2]},{s['particles']},{float(sys.argv[3]):.2f},{e['L1_rho_binned']:.5f},"
      f"{e['peak_density']:.4f},{e['shock_radius']:.5f},{e['shock_radius_exact']:.5f},"
      f"{c['density']:.2f},{c['force']:.2f}")
PY
  tail -n 1 "$out" >&2
done

if [ -n "${SWIFT_SPHENIX:-}" ]; then
  for n in $swift_sizes; do
    d="$work/swift$n"
    mkdir -p "$d"
    "$bin/ksph" run "$root/inputs/sedov_blast_3d.toml" --set initial.n="$n" --write-initial "$d/ksph_ic.h5" \
      2>/dev/null
    $py - "$d/ksph_ic.h5" "$d/sedov.hdf5" "$root/tests" <<'PY'
import sys
import h5py
src, dst, tests = sys.argv[1:4]
sys.path.insert(0, tests)
from make_swift_ics import write  # SWIFT's layout (one writer for every script)
with h5py.File(src, "r") as f:
    lo = f["Header"].attrs["BoxLowerCorner"]
    p = f["PartType0"]
    x = p["Coordinates"][:] - lo          # SWIFT's box starts at 0
    v, m, h, u = p["Velocities"][:], p["Masses"][:], p["SmoothingLength"][:], p["InternalEnergy"][:]
write(dst, x, v, m, h, u, [1.0], 3)      # h: a first guess, SWIFT solves h as ksph does
PY
    cat >"$d/sedov.yml" <<'YML'
InternalUnitSystem:
  UnitMass_in_cgs:     1
  UnitLength_in_cgs:   1
  UnitVelocity_in_cgs: 1
  UnitCurrent_in_cgs:  1
  UnitTemp_in_cgs:     1
TimeIntegration:
  time_begin: 0.
  time_end:   0.1
  dt_min:     1e-9
  dt_max:     1e-2
Snapshots:
  basename:   sedov
  time_first: 0.
  delta_time: 0.1
Statistics:
  delta_time: 1e-3
SPH:
  resolution_eta: 1.2348
  CFL_condition:  0.1
InitialConditions:
  file_name: ./sedov.hdf5
  periodic:  1
YML
    w=$(cd "$d" && wall "$d/log" "$SWIFT_SPHENIX" --hydro --limiter --threads=$threads sedov.yml) ||
      { tail -n 30 "$d/log" >&2; exit 1; }
    snap=$(ls "$d"/sedov_*.hdf5 | sort | tail -n 1)
    "$bin/perf/score_sedov" "$snap" >"$d/score.json"
    $py - "$d/score.json" "$n" "$w" >>"$out" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"swift,sphenix,{sys.argv[2]},{e['particles']},{float(sys.argv[3]):.2f},{e['L1_rho_binned']:.5f},"
      f"{e['peak_density']:.4f},{e['shock_radius']:.5f},{e['shock_radius_exact']:.5f},,")
PY
    tail -n 1 "$out" >&2
  done
fi
$py "$root/perf/plot_sedov_swift.py" "$out" "$root/perf/results/sedov_swift.png"
