# Shared setup of the perf scripts; source it after `set -euo pipefail`:
#   source "$(dirname "$0")/common.sh" NAME
# sets root (the clone), py (Debian's python3, which has numpy, h5py and
# matplotlib), a work folder removed on exit (ksph-NAME.* under TMPDIR),
# perf/results, OpenMP threads left unpinned, and wall().
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
py=/usr/bin/python3
mkdir -p "$root/perf/results"
work=$(mktemp -d "${TMPDIR:-/tmp}/ksph-$1.XXXXXX")
trap 'rm -rf "$work"' EXIT
export OMP_PROC_BIND=false

# wall LOG CMD...: runs CMD with its stdout and stderr in LOG, prints its wall seconds
wall() {
  local log=$1 t0 t1
  shift
  t0=$(date +%s.%N)
  "$@" >"$log" 2>&1 || return 1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
