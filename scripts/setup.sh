#!/usr/bin/env bash
# Installs what ksph needs on a fresh Debian 12 machine (run as root) and builds
# Kokkos + Kokkos-Kernels 3.4.01 with the Serial and OpenMP backends from
# Debian's `trilinos` source package into a cache prefix outside the clone.
#
#   KSPH_CACHE   cache folder            (default: $HOME/.cache/ksph)
#   KSPH_NO_APT  set to 1 to skip apt    (packages already installed)
#
# Prints the Kokkos prefix on its last line. Reuses a complete install; rebuilds
# a missing or broken one. The system's apt configuration is left untouched: the
# source package is fetched through a private deb-src list derived from the
# machine's own apt sources.
set -euo pipefail

cache=${KSPH_CACHE:-${HOME:-/root}/.cache/ksph}
prefix="$cache/kokkos-3.4.01-openmp"
stamp="$prefix/.ksph-complete"
log() { echo "[setup] $*" >&2; }

packages=(g++ cmake make pkg-config dpkg-dev xz-utils openmpi-bin libopenmpi-dev libhdf5-openmpi-dev
  libhdf5-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev
  python3-numpy python3-h5py python3-matplotlib)

install_packages() {
  [ "${KSPH_NO_APT:-0}" = 1 ] && return 0
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >&2
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

# One-line deb-src entries from the machine's own apt sources (both formats).
private_source_list() {
  local out=$1
  : >"$out"
  if [ -f /etc/apt/sources.list ]; then
    sed -nE 's/^[[:space:]]*deb[[:space:]]+/deb-src /p' /etc/apt/sources.list >>"$out"
  fi
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk '
      function flush() {
        if (types ~ /(^| )deb( |$)/ && uris != "")
          { n = split(uris, u, " "); m = split(suites, s, " ");
            for (i = 1; i <= n; i++) for (j = 1; j <= m; j++)
              printf "deb-src%s %s %s %s\n", (key != "" ? " [signed-by=" key "]" : ""), u[i], s[j], comps }
        types = uris = suites = comps = key = "" }
      /^[[:space:]]*$/ { flush(); next }
      /^#/ { next }
      { k = $1; sub(/:$/, "", k); $1 = ""; sub(/^ /, "");
        if (k == "Types") types = $0; else if (k == "URIs") uris = $0;
        else if (k == "Suites") suites = $0; else if (k == "Components") comps = $0;
        else if (k == "Signed-By") key = $0 }
      END { flush() }' "$f" >>"$out"
  done
  for f in /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    sed -nE 's/^[[:space:]]*deb[[:space:]]+/deb-src /p' "$f" >>"$out"
  done
  [ -s "$out" ] || { log "no apt sources found to derive a deb-src list from"; exit 1; }
}

fetch_trilinos_source() {
  local work=$1 apt="$1/apt"
  mkdir -p "$apt/lists/partial" "$apt/cache/archives/partial"
  private_source_list "$apt/sources.list"
  local opts=(-o "Dir::Etc::SourceList=$apt/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
              -o "Dir::State::Lists=$apt/lists" -o "Dir::Cache=$apt/cache" -o "APT::Get::List-Cleanup=0" -o "APT::Sandbox::User=root")
  log "fetching the trilinos source package (private deb-src list)"
  apt-get "${opts[@]}" update -qq >&2
  (cd "$work" && apt-get "${opts[@]}" source --download-only -qq trilinos >&2)
  local tarball
  tarball=$(ls "$work"/trilinos_*.orig.tar.* | head -n 1)
  log "unpacking packages/kokkos and packages/kokkos-kernels from $(basename "$tarball")"
  tar -xf "$tarball" -C "$work" --wildcards '*/packages/kokkos/*' '*/packages/kokkos-kernels/*'
}

build_kokkos() {
  local work
  work=$(mktemp -d "${TMPDIR:-/tmp}/ksph-kokkos.XXXXXX")
  trap 'rm -rf "$work"' RETURN
  fetch_trilinos_source "$work"
  local src
  src=$(dirname "$(ls -d "$work"/*/packages/kokkos)")
  rm -rf "$prefix"
  local jobs
  jobs=$(nproc)
  log "building Kokkos (Serial + OpenMP) into $prefix"
  cmake -S "$src/kokkos" -B "$work/build-kokkos" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_CXX_STANDARD=17 \
    -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_OPENMP=ON \
    -DKokkos_ENABLE_TESTS=OFF -DBUILD_SHARED_LIBS=OFF >"$work/kokkos.cmake.log" 2>&1 ||
    { cat "$work/kokkos.cmake.log" >&2; exit 1; }
  cmake --build "$work/build-kokkos" -j "$jobs" >"$work/kokkos.build.log" 2>&1 ||
    { tail -50 "$work/kokkos.build.log" >&2; exit 1; }
  cmake --install "$work/build-kokkos" >/dev/null
  log "building Kokkos-Kernels (ETI off) into $prefix"
  cmake -S "$src/kokkos-kernels" -B "$work/build-kk" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DKokkos_ROOT="$prefix" -DCMAKE_CXX_STANDARD=17 \
    -DKokkosKernels_INST_DOUBLE=OFF -DKokkosKernels_INST_ORDINAL_INT=OFF \
    -DKokkosKernels_INST_OFFSET_INT=OFF -DKokkosKernels_INST_OFFSET_SIZE_T=OFF \
    -DKokkosKernels_INST_LAYOUTLEFT=OFF -DKokkosKernels_INST_LAYOUTRIGHT=OFF \
    -DKokkosKernels_ENABLE_TESTS=OFF -DBUILD_SHARED_LIBS=OFF >"$work/kk.cmake.log" 2>&1 ||
    { cat "$work/kk.cmake.log" >&2; exit 1; }
  cmake --build "$work/build-kk" -j "$jobs" >"$work/kk.build.log" 2>&1 ||
    { tail -50 "$work/kk.build.log" >&2; exit 1; }
  cmake --install "$work/build-kk" >/dev/null
  date -u +%FT%TZ >"$stamp"
}

kokkos_complete() {
  [ -f "$stamp" ] &&
    ls "$prefix"/lib*/cmake/Kokkos/KokkosConfig.cmake >/dev/null 2>&1 &&
    ls "$prefix"/lib*/cmake/KokkosKernels/KokkosKernelsConfig.cmake >/dev/null 2>&1 &&
    ls "$prefix"/lib*/libkokkoscore.a >/dev/null 2>&1 &&
    grep -q 'define KOKKOS_ENABLE_OPENMP' "$prefix/include/KokkosCore_config.h" 2>/dev/null
}

install_packages
if kokkos_complete; then
  log "reusing Kokkos in $prefix"
else
  build_kokkos
  kokkos_complete || { log "Kokkos install in $prefix is incomplete after the build"; exit 1; }
fi
echo "$prefix"
