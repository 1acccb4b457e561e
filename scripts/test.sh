#!/usr/bin/env bash
# Sets up, builds and runs the test suite.
#   bash scripts/test.sh            fast tests (what CI runs)
#   bash scripts/test.sh verify     the long verification suite as well
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh"
cd "$root/build/openmp"
# One test at a time: each test already runs Kokkos OpenMP on every core, and
# two OpenMP processes spinning on the same cores slow each other down 10-50x.
if [ "${1:-}" = verify ]; then
  ctest --output-on-failure -L 'fast|verify'
else
  ctest --output-on-failure -L fast
fi
