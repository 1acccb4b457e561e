#!/usr/bin/env bash
# Sets up (scripts/setup.sh), configures and builds ksph with the openmp preset.
# Prints nothing but progress on stderr; the build folder is build/openmp.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
prefix=$(bash "$root/scripts/setup.sh" | tail -n 1)
cmake -S "$root" -B "$root/build/openmp" --preset openmp -DKokkos_ROOT="$prefix" >"$root/build-configure.log" 2>&1 ||
  { cat "$root/build-configure.log" >&2; exit 1; }
grep -E '^-- ksph:' "$root/build-configure.log" >&2 || true
rm -f "$root/build-configure.log"
cmake --build "$root/build/openmp" -j "$(nproc)" "$@" >&2
