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
# the exact compile command CMake uses for run_3d.cpp, with the report added
cmd=$(cd "$build" && make -n -B CMakeFiles/ksph.dir/src/app/run_3d.cpp.o 2>/dev/null | grep -E '(c\+\+|g\+\+).*run_3d\.cpp' | head -n 1)
[ -n "$cmd" ] || { echo "vector_report: cannot find the compile command" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$build" && eval "${cmd/ -o */ -o $tmp/run_3d.o} -fopt-info-vec-optimized=$tmp/vec.txt" >/dev/null 2>&1)
{
  echo "# g++ $(g++ -dumpfullversion), flags: $(grep CXX_FLAGS "$build/CMakeFiles/ksph.dir/flags.make" | cut -d= -f2-)"
  echo "# loops of the CPU loop shapes that g++ vectorised in src/app/run_3d.cpp (count per source line):"
  grep -E 'shape_(windows|half_shell)\.hpp:[0-9]+:[0-9]+: optimized: loop vectorized using 64 byte vectors' "$tmp/vec.txt" |
    sed -E 's|.*/src/|src/|; s/: optimized:.*//' | sort | uniq -c
  echo "# 512-bit instructions in each compiled pair loop of the ksph binary (3D instances):"
  nm -C --size-sort "$build/ksph" | grep -E 'window_sums(_sym)?<.*3, ksph::(DensityEval|ForceEval)' | while read -r addr size type name; do
    sym=$(nm "$build/ksph" | grep -i "^$addr " | awk '{print $3}' | head -n 1)
    zmm=$(objdump -d --no-show-raw-insn "$build/ksph" --disassemble="$sym" | grep -c zmm || true)
    printf '%6d zmm  %s\n' "$zmm" "$(echo "$name" | cut -c1-150)"
  done
} | tee "$out"
