#!/usr/bin/env bash
# How OpenMP threads wait (issue 15): the default scene at 64^2 to t = 1 on
# every core, alone and beside one busy process (a single-threaded CPU hog, as
# a compiler or another user's job would be), for each wait setting; writes
# perf/results/wait_policy.csv (wall seconds of the whole process).
#
#   bash perf/run_wait_policy.sh [repetitions]
#
# Settings: GOMP_SPINCOUNT=N (spins before a waiting thread sleeps; 0 is
# OMP_WAIT_POLICY=passive, 300000 libgomp's default when nothing is set) and
# "ksph default" (nothing set: ksph looks at the machine and picks, src/app/wait_policy.hpp).
# Run it with nothing else on the machine.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
reps=${1:-3}
[ -x "$root/build/openmp/ksph" ] || bash "$root/scripts/build.sh" --target ksph
mkdir -p "$root/perf/results"
out="$root/perf/results/wait_policy.csv"
work=$(mktemp -d "${TMPDIR:-/tmp}/ksph-wait.XXXXXX")
hog=""
trap '[ -n "$hog" ] && kill "$hog" 2>/dev/null; rm -rf "$work"' EXIT
run() {  # setting -> wall seconds
  local setting=$1 t0 t1
  t0=$(date +%s.%N)
  if [ "$setting" = "ksph default" ]; then
    env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$root/build/openmp/ksph" run --set initial.n=64 --set time.end=1.0 \
      --set time.snapshots=1 --out "$work/run" >/dev/null 2>&1
  else
    env -u OMP_WAIT_POLICY GOMP_SPINCOUNT="$setting" "$root/build/openmp/ksph" run --set initial.n=64 \
      --set time.end=1.0 --set time.snapshots=1 --out "$work/run" >/dev/null 2>&1
  fi
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
echo "setting,load,repetition,wall_seconds" >"$out"
for load in idle busy; do
  if [ "$load" = busy ]; then
    /usr/bin/python3 -c "while True: pass" &
    hog=$!
  fi
  for r in $(seq 1 "$reps"); do
    for setting in 300000 3000 1000 0 "ksph default"; do
      t=$(run "$setting")
      echo "$setting,$load,$r,$t" >>"$out"
      echo "$setting,$load,$r,$t" >&2
    done
  done
  [ -n "$hog" ] && kill "$hog" && hog=""
done
/usr/bin/python3 - "$out" <<'PY'
import csv, sys, statistics
rows = list(csv.DictReader(open(sys.argv[1])))
best = {}
for r in rows:
    best.setdefault((r["setting"], r["load"]), []).append(float(r["wall_seconds"]))
idle = min(statistics.median(v) for (s, l), v in best.items() if l == "idle")
print("setting          idle (s)  busy (s)  idle/best-idle  busy/own-idle", file=sys.stderr)
for s in ["300000", "3000", "1000", "0", "ksph default"]:
    i, b = statistics.median(best[(s, "idle")]), statistics.median(best[(s, "busy")])
    print(f"{s:15s} {i:8.2f} {b:9.2f} {i / idle:14.3f} {b / i:14.2f}", file=sys.stderr)
PY
