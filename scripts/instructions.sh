#!/usr/bin/env bash
# Instructions the fast engine executes per face, at 1k, 100k and 1M faces: the check that its work
# grows with the face count and nothing faster (docs/performance.md, "Scaling"). Counted by callgrind
# inside pmtok::simplify() only, on one encode of each generated torus (4096 bins). Needs valgrind
# (apt-get install valgrind); takes about 5 minutes, most of it the 1M mesh.
#
#   scripts/instructions.sh              build-bench/ is built first, as scripts/bench.sh does
#   scripts/instructions.sh --no-build
#   scripts/instructions.sh torus1k torus100k    only these meshes
#
# Environment: PMTOK_BENCH_BUILD_DIR (default <repo>/build-bench).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${PMTOK_BENCH_BUILD_DIR:-$ROOT/build-bench}
build=1
meshes=()
for a in "$@"; do
  case "$a" in
    --no-build) build=0 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    torus1k|torus100k|torus1M) meshes+=("$a") ;;
    *) echo "instructions.sh: unknown argument '$a' (meshes: torus1k torus100k torus1M)" >&2; exit 1 ;;
  esac
done
[ ${#meshes[@]} -gt 0 ] || meshes=(torus1k torus100k torus1M)
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind not found (apt-get install valgrind)" >&2; exit 2; }

if [ "$build" = 1 ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DPMTOK_BUILD_BENCH=ON -DPMTOK_BUILD_TESTS=OFF >/dev/null
  cmake --build "$BUILD" -j2 --target pmtok_bench_memory >/dev/null
fi
probe="$BUILD/bench/pmtok_bench_memory"
[ -x "$probe" ] || { echo "instructions.sh: $probe missing (run without --no-build)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '| mesh | faces | instructions in simplify() | per face |\n|---|---:|---:|---:|\n'
for m in "${meshes[@]}"; do
  valgrind --tool=callgrind --callgrind-out-file="$work/$m.out" --toggle-collect='pmtok::simplify(*' \
    "$probe" --mesh="$m" >"$work/$m.txt" 2>"$work/$m.log" || { cat "$work/$m.log" >&2; exit 2; }
  faces=$(awk '$1 == "faces" { print $2 }' "$work/$m.txt")
  instructions=$(awk '$1 == "summary:" { print $2 }' "$work/$m.out")
  [ -n "$faces" ] && [ -n "$instructions" ] || { echo "instructions.sh: no count for $m" >&2; exit 2; }
  awk -v m="$m" -v f="$faces" -v i="$instructions" 'BEGIN { printf "| %s | %d | %.0f | %.0f |\n", m, f, i, i / f }'
done
