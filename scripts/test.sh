#!/usr/bin/env bash
# Sets up, builds and runs the test suite.
#   bash scripts/test.sh            fast tests (what CI runs)
#   bash scripts/test.sh verify     the long verification suite as well
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh"
cd "$root/build/openmp"
if [ "${1:-}" = verify ]; then
  ctest --output-on-failure -j "$(nproc)" -L 'fast|verify'
else
  ctest --output-on-failure -j "$(nproc)" -L fast
fi
