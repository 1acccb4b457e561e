#!/usr/bin/env bash
# Sets up, builds and runs a scene, then plots it.
#   bash scripts/run.sh                       the built-in default (seed Kelvin-Helmholtz, 2D)
#   bash scripts/run.sh inputs/sod_1d.toml    any scene; extra arguments go to `ksph run`
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh" --target ksph
out="$root/runs/${1:+$(basename "${1%.toml}")}"
[ $# -eq 0 ] && out="$root/runs/default"
"$root/build/openmp/ksph" run "$@" --out "$out"
/usr/bin/python3 "$root/perf/plot_run.py" "$out"
