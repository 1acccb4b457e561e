#!/usr/bin/env bash
# Compiles every target (ksph, ksph_float, every test, every perf program) with
# nvcc through Kokkos' nvcc_wrapper against a Kokkos 4.x built for CUDA, and
# fails on any compile error or any host-from-device warning. No GPU is needed:
# it only compiles and links.
#
#   bash scripts/check_cuda.sh /path/to/kokkos-4-cuda [build-dir]
#
# The Kokkos prefix must hold bin/nvcc_wrapper and lib*/cmake/Kokkos, with
# Kokkos-Kernels installed beside it (or found through CMAKE_PREFIX_PATH).
# Build folder: build/cuda-check unless given. Log: <build-dir>/build.log.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
kokkos=${1:?usage: check_cuda.sh KOKKOS_CUDA_PREFIX [BUILD_DIR]}
kokkos=$(cd "$kokkos" && pwd)
build=${2:-$root/build/cuda-check}
wrapper="$kokkos/bin/nvcc_wrapper"
[ -x "$wrapper" ] || { echo "check_cuda: no $wrapper (a Kokkos built with Kokkos_ENABLE_CUDA=ON?)" >&2; exit 2; }

mkdir -p "$build"
log="$build/build.log"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DKokkos_ROOT="$kokkos" \
  -DCMAKE_CXX_COMPILER="$wrapper" -DKSPH_BUILD_FLOAT=ON -DKSPH_BUILD_TESTS=ON -DKSPH_BUILD_PERF=ON >"$log" 2>&1 ||
  { tail -n 40 "$log" >&2; echo "check_cuda: configure failed (log: $log)" >&2; exit 1; }
grep -q 'ksph: Kokkos backends:.*CUDA' "$log" ||
  { grep 'ksph: Kokkos' "$log" >&2; echo "check_cuda: that Kokkos has no CUDA backend" >&2; exit 1; }
grep -E '^-- ksph:' "$log" >&2 || true

# Keep going past a failing target, so one run lists every error.
status=0
cmake --build "$build" -j "$(nproc)" -- -k >>"$log" 2>&1 || status=$?

# nvcc's warnings that mean device code would call host code (wrong at run time on a GPU).
bad='calling a __host__ function|calling a __host__ __device__ function from a __global__|cannot be called from a __device__|host function .* from a __device__|cross-execution'
if grep -nE "$bad" "$log" >&2; then
  echo "check_cuda: host-from-device calls (above; log: $log)" >&2
  status=1
fi
if grep -nE '(error|warning)( #[0-9A-Za-z-]+)?:|error:' "$log" | grep -v 'kokkos' >&2; then
  echo "check_cuda: compile errors or warnings (above; log: $log)" >&2
  status=1
fi
[ "$status" -eq 0 ] || exit 1

# Every target must exist as a linked program.
targets=$(cmake --build "$build" --target help | sed -nE 's/^\.\.\. ([A-Za-z0-9_]+)( .*)?$/\1/p' |
  grep -vE '^(all|clean|depend|edit_cache|rebuild_cache|install|list_install_components|test|ksph_scene_doc|ksph_comm|.*_autogen)$' || true)
missing=0
built=()
for t in $targets; do
  f=$(find "$build" -type f -name "$t" -perm -u+x -not -path '*/CMakeFiles/*' | head -n 1)
  if [ -z "$f" ]; then
    echo "check_cuda: target $t was not linked" >&2
    missing=1
  else
    built+=("$t")
  fi
done
[ "$missing" -eq 0 ] || exit 1
version=$(sed -nE 's/^-- ksph: Kokkos ([0-9.]+) .*/\1/p' "$log" | head -n 1)
nvcc_version=$("$kokkos/bin/nvcc_wrapper" --version 2>/dev/null | sed -nE 's/.*release ([0-9.]+).*/\1/p' | head -n 1)
echo "check_cuda: OK: ${#built[@]} targets compiled and linked with nvcc ${nvcc_version:-?} against Kokkos ${version:-?} (CUDA), no errors, no warnings: ${built[*]}"
