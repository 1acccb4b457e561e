#!/usr/bin/env bash
# clang-format over src/ tests/ perf/; --check fails on any difference.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
command -v clang-format >/dev/null || { echo "[format] clang-format not installed; skipped" >&2; exit 0; }
mapfile -t files < <(git ls-files --cached --others --exclude-standard 'src/*.hpp' 'src/*.cpp' 'tests/*.hpp' 'tests/*.cpp' 'perf/*.cpp' 'perf/*.hpp')
[ ${#files[@]} -eq 0 ] && exit 0
if [ "${1:-}" = --check ]; then
  clang-format --dry-run --Werror "${files[@]}"
else
  clang-format -i "${files[@]}"
fi
