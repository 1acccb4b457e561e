#!/usr/bin/env bash
# Shows that the pair loops vectorise: compiles the 3D run loop with g++'s
# vectoriser report and lists the loops of the loop shapes it vectorised, then
# counts the 512-bit (zmm) instructions in the compiled pair loops of ksph.
#   bash perf/vector_report.sh            writes perf/results/vector_report.txt
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/build.sh" --target ksph >/dev/null
out="$root/perf/results/vector_report.txt"
mkdir -p "$root/perf/results"
build="$root/build/openmp"
# the compile command CMake uses for run_3d.cpp (its flags.make), with the report added
flags="$build/CMakeFiles/ksph.dir/flags.make"
get() { grep "^$1 = " "$flags" | cut -d= -f2-; }
cxx=$(grep '^CMAKE_CXX_COMPILER:' "$build/CMakeCache.txt" | cut -d= -f2-)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck disable=SC2046
"$cxx" $(get CXX_DEFINES) $(get CXX_INCLUDES) $(get CXX_FLAGS) -c "$root/src/app/run_3d.cpp" -o "$tmp/run_3d.o" \
  -fopt-info-vec-optimized="$tmp/vec.txt"
{
  echo "# $cxx $("$cxx" -dumpfullversion), flags:$(get CXX_FLAGS)"
  echo "# loops of the CPU loop shapes that g++ vectorised in src/app/run_3d.cpp (count per source line):"
  grep -E 'shape_(windows|half_shell)\.hpp:[0-9]+:[0-9]+: optimized: loop vectorized using 64 byte vectors' "$tmp/vec.txt" |
    sed -E 's|.*/src/|src/|; s/: optimized:.*//' | sort | uniq -c
  echo "# the ten functions of the ksph binary with the most 512-bit (zmm) instructions (the pair loops are inlined into them):"
  objdump -d -C --no-show-raw-insn "$build/ksph" | awk '
    /^[0-9a-f]+ <.*>:$/ { if (name != "") print n, name; name = substr($0, index($0, "<") + 1); n = 0; next }
    /zmm/ { n++ }
    END { if (name != "") print n, name }' | sort -rn | head -n 10 | cut -c1-220
} | tee "$out"
